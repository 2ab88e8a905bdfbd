# Fig. 4 (PHYSICS.md 7.4): made by superdem-fig4 from results/reduced_shear_spheres + results/reduced_shear_s3 + results/reduced_shear_s4.5 + results/reduced_shear_s6; rerun here with `gnuplot fig4.gp`.
# (a) mu~(I), lines: mu~ = mu~0 + d I^alpha per (s, mu) (fig4_fits.csv), open symbols at I = 0.16: mu~0.
# Colour: shape; symbol and dash: mu. Drawn: s = 2, 3, 6 as in the study when there (the CSVs have all).
# (b) mu~/mu~0 - 1 of the mu = 0 groups, dashed: the study's 5 I^(1/2); inset: mu~ - mu~0, mu > 0.
# Error bars: block errors of each run (mu~, and I in the bulk).
set encoding utf8
set datafile separator ','
set logscale x
set xrange [0.001:0.30572904835317627]
set samples 400
law0(x) = (x >= 0.0027675847082829445 && x <= 0.082165771258532264) ? 0.113791522181107 + 0.36852364921622988 * x**0.47781408212900311 : 1/0
excess0(x) = (x >= 0.0027675847082829445 && x <= 0.082165771258532264) ? 0.36852364921622988 * x**0.47781408212900311 : 1/0
law1(x) = (x >= 0.0024986710601662696 && x <= 0.084963758218388266) ? 0.27248388799523227 + 0.39387463081786261 * x**0.84348432932024542 : 1/0
excess1(x) = (x >= 0.0024986710601662696 && x <= 0.084963758218388266) ? 0.39387463081786261 * x**0.84348432932024542 : 1/0
law2(x) = (x >= 0.0024615512084949368 && x <= 0.077698088919284952) ? 0.36971265527709357 + 2.8559349103781408 * x**1.6963796567638574 : 1/0
excess2(x) = (x >= 0.0024615512084949368 && x <= 0.077698088919284952) ? 2.8559349103781408 * x**1.6963796567638574 : 1/0
law3(x) = (x >= 0.0018909714587081259 && x <= 0.0754018915521181) ? 0.37538910625642768 + 0.36650615624428068 * x**0.80150744759651871 : 1/0
excess3(x) = (x >= 0.0018909714587081259 && x <= 0.0754018915521181) ? 0.36650615624428068 * x**0.80150744759651871 : 1/0
law4(x) = (x >= 0.0062308244815740951 && x <= 0.16375929716948559) ? 0.14300612276853786 + 0.63499810541317125 * x**0.69691593385489636 : 1/0
excess4(x) = (x >= 0.0062308244815740951 && x <= 0.16375929716948559) ? 0.63499810541317125 * x**0.69691593385489636 : 1/0
law5(x) = (x >= 0.0072499132144937077 && x <= 0.12248013023837027) ? 0.34925954987741914 + 0.40390910790428175 * x**0.80384926598750306 : 1/0
excess5(x) = (x >= 0.0072499132144937077 && x <= 0.12248013023837027) ? 0.40390910790428175 * x**0.80384926598750306 : 1/0
law6(x) = (x >= 0.0074758500170802938 && x <= 0.094818484038715276) ? 0.42495186573465915 + 0.70179688784751648 * x**0.88398769917674891 : 1/0
excess6(x) = (x >= 0.0074758500170802938 && x <= 0.094818484038715276) ? 0.70179688784751648 * x**0.88398769917674891 : 1/0
law7(x) = (x >= 0.0073439854730261416 && x <= 0.10506452209413117) ? 0.45077172921236341 + 0.55562462063570994 * x**1.0742606536934973 : 1/0
excess7(x) = (x >= 0.0073439854730261416 && x <= 0.10506452209413117) ? 0.55562462063570994 * x**1.0742606536934973 : 1/0
law10(x) = (x >= 0.0064481524362328948 && x <= 0.096082215937295559) ? 0.49572040242758519 + 0.30838198211001827 * x**1.0127841057275733 : 1/0
excess10(x) = (x >= 0.0064481524362328948 && x <= 0.096082215937295559) ? 0.30838198211001827 * x**1.0127841057275733 : 1/0
law11(x) = (x >= 0.0079350219150315544 && x <= 0.11612030502883723) ? 0.46783183453993399 + 0.73303332143454103 * x**0.80299088970370336 : 1/0
excess11(x) = (x >= 0.0079350219150315544 && x <= 0.11612030502883723) ? 0.73303332143454103 * x**0.80299088970370336 : 1/0
law12(x) = (x >= 0.0035406730952053868 && x <= 0.13188137713233394) ? 0.20831880109909218 + 0.44426200687082135 * x**0.51266323549347603 : 1/0
excess12(x) = (x >= 0.0035406730952053868 && x <= 0.13188137713233394) ? 0.44426200687082135 * x**0.51266323549347603 : 1/0
law13(x) = (x >= 0.0040577225432784012 && x <= 0.12896536670720271) ? 0.44613695615248572 + 0.19866770166786449 * x**0.72685233084552625 : 1/0
excess13(x) = (x >= 0.0040577225432784012 && x <= 0.12896536670720271) ? 0.19866770166786449 * x**0.72685233084552625 : 1/0
law14(x) = (x >= 0.002036228586630068 && x <= 0.099666585858061985) ? 0.56299065862299291 + 0.10151856941985489 * x**0.60979513478366665 : 1/0
excess14(x) = (x >= 0.002036228586630068 && x <= 0.099666585858061985) ? 0.10151856941985489 * x**0.60979513478366665 : 1/0
law15(x) = (x >= 0.0031174780877526922 && x <= 0.085164535703752611) ? 0.50450056969047419 + 0.30704752017068726 * x**0.76258513971848674 : 1/0
excess15(x) = (x >= 0.0031174780877526922 && x <= 0.085164535703752611) ? 0.30704752017068726 * x**0.76258513971848674 : 1/0
do for [t in 'png svg'] {
  if (t eq 'png') {
    set terminal pngcairo enhanced size 1020,1479 font 'DejaVu Sans,24' linewidth 3
set output 'fig4.png'
fs = 24
  } else {
    set terminal svg enhanced size 340,493 font 'DejaVu Sans,8' linewidth 1
set output 'fig4.svg'
fs = 8
  }
  small = sprintf(',%g', 0.8 * fs)
  tiny = sprintf(',%g', 0.72 * fs)
  set multiplot
  set lmargin at screen 0.17
  set rmargin at screen 0.97
  set tmargin at screen 0.985
  set bmargin at screen 0.555
  set xtics ('' 1e-3, '' 1e-2, '' 1e-1) font ',' . fs offset 0, 0
  set ytics auto font ',' . fs offset 0, 0
  set format y '%g'
  unset logscale y
  set mxtics 10
  set autoscale yfix
  set offsets 0, 0, graph 0.45, graph 0.06
  unset xlabel
  set ylabel 'μ̃'
  set key top left maxrows 4 samplen 1.6 spacing 0.95 font small reverse Left width -2
  set label 1 '(a)' at graph 0.91, graph 0.9
  plot \
  'fig4.csv' skip 1 using ($1 == 0 ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '#000000' pt 7 ps 1.8 notitle, \
  law0(x) with lines lc rgb '#000000' dt 1 notitle, \
  'fig4_fits.csv' skip 1 using ($1 == 0 ? 0.16 : 1/0):11:12 with yerrorbars lc rgb '#000000' pt 6 ps 2.4 notitle, \
  'fig4.csv' skip 1 using ($1 == 1 ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '#000000' pt 5 ps 1.8 notitle, \
  law1(x) with lines lc rgb '#000000' dt 2 notitle, \
  'fig4_fits.csv' skip 1 using ($1 == 1 ? 0.16 : 1/0):11:12 with yerrorbars lc rgb '#000000' pt 4 ps 2.4 notitle, \
  'fig4.csv' skip 1 using ($1 == 2 ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '#000000' pt 9 ps 1.8 notitle, \
  law2(x) with lines lc rgb '#000000' dt 3 notitle, \
  'fig4_fits.csv' skip 1 using ($1 == 2 ? 0.16 : 1/0):11:12 with yerrorbars lc rgb '#000000' pt 8 ps 2.4 notitle, \
  'fig4.csv' skip 1 using ($1 == 3 ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '#000000' pt 13 ps 1.8 notitle, \
  law3(x) with lines lc rgb '#000000' dt 4 notitle, \
  'fig4_fits.csv' skip 1 using ($1 == 3 ? 0.16 : 1/0):11:12 with yerrorbars lc rgb '#000000' pt 12 ps 2.4 notitle, \
  'fig4.csv' skip 1 using ($1 == 4 ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '#7570b3' pt 7 ps 1.8 notitle, \
  law4(x) with lines lc rgb '#7570b3' dt 1 notitle, \
  'fig4_fits.csv' skip 1 using ($1 == 4 ? 0.16 : 1/0):11:12 with yerrorbars lc rgb '#7570b3' pt 6 ps 2.4 notitle, \
  'fig4.csv' skip 1 using ($1 == 5 ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '#7570b3' pt 5 ps 1.8 notitle, \
  law5(x) with lines lc rgb '#7570b3' dt 2 notitle, \
  'fig4_fits.csv' skip 1 using ($1 == 5 ? 0.16 : 1/0):11:12 with yerrorbars lc rgb '#7570b3' pt 4 ps 2.4 notitle, \
  'fig4.csv' skip 1 using ($1 == 6 ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '#7570b3' pt 9 ps 1.8 notitle, \
  law6(x) with lines lc rgb '#7570b3' dt 3 notitle, \
  'fig4_fits.csv' skip 1 using ($1 == 6 ? 0.16 : 1/0):11:12 with yerrorbars lc rgb '#7570b3' pt 8 ps 2.4 notitle, \
  'fig4.csv' skip 1 using ($1 == 7 ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '#7570b3' pt 13 ps 1.8 notitle, \
  law7(x) with lines lc rgb '#7570b3' dt 4 notitle, \
  'fig4_fits.csv' skip 1 using ($1 == 7 ? 0.16 : 1/0):11:12 with yerrorbars lc rgb '#7570b3' pt 12 ps 2.4 notitle, \
  'fig4.csv' skip 1 using ($1 == 12 ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '#1b9e77' pt 7 ps 1.8 notitle, \
  law12(x) with lines lc rgb '#1b9e77' dt 1 notitle, \
  'fig4_fits.csv' skip 1 using ($1 == 12 ? 0.16 : 1/0):11:12 with yerrorbars lc rgb '#1b9e77' pt 6 ps 2.4 notitle, \
  'fig4.csv' skip 1 using ($1 == 13 ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '#1b9e77' pt 5 ps 1.8 notitle, \
  law13(x) with lines lc rgb '#1b9e77' dt 2 notitle, \
  'fig4_fits.csv' skip 1 using ($1 == 13 ? 0.16 : 1/0):11:12 with yerrorbars lc rgb '#1b9e77' pt 4 ps 2.4 notitle, \
  'fig4.csv' skip 1 using ($1 == 14 ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '#1b9e77' pt 9 ps 1.8 notitle, \
  law14(x) with lines lc rgb '#1b9e77' dt 3 notitle, \
  'fig4_fits.csv' skip 1 using ($1 == 14 ? 0.16 : 1/0):11:12 with yerrorbars lc rgb '#1b9e77' pt 8 ps 2.4 notitle, \
  'fig4.csv' skip 1 using ($1 == 15 ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '#1b9e77' pt 13 ps 1.8 notitle, \
  law15(x) with lines lc rgb '#1b9e77' dt 4 notitle, \
  'fig4_fits.csv' skip 1 using ($1 == 15 ? 0.16 : 1/0):11:12 with yerrorbars lc rgb '#1b9e77' pt 12 ps 2.4 notitle, \
  keyentry with lines lc rgb '#000000' lw 2 title 's = 2', \
  keyentry with lines lc rgb '#7570b3' lw 2 title 's = 3', \
  keyentry with lines lc rgb '#1b9e77' lw 2 title 's = 6', \
  keyentry with linespoints lc rgb '#000000' pt 7 ps 1.8 dt 1 title 'μ = 0', \
  keyentry with linespoints lc rgb '#000000' pt 5 ps 1.8 dt 2 title 'μ = 0.1', \
  keyentry with linespoints lc rgb '#000000' pt 9 ps 1.8 dt 3 title 'μ = 0.5', \
  keyentry with linespoints lc rgb '#000000' pt 13 ps 1.8 dt 4 title 'μ = 1', \
  keyentry with points lc rgb '#000000' pt 6 ps 2.4 title 'μ̃_0 (fit, open)'
  set tmargin at screen 0.545
  set bmargin at screen 0.085
  set offsets 0, 0, graph 0.06, graph 0.06
  set xtics ('10^{-3}' 1e-3, '10^{-2}' 1e-2, '10^{-1}' 1e-1)
  set logscale y
  set format y '10^{%T}'
  set yrange [0.01:*]
  set xlabel 'I'
  set ylabel 'μ̃/μ̃_0 − 1'
  set key bottom right samplen 1.6 spacing 0.95 font small reverse Left width 0 maxrows 6
  set label 1 '(b)' at graph 0.04, graph 0.08
  plot \
  'fig4.csv' skip 1 using ($1 == 0 && $19 > 0 ? $10 : 1/0):($1 == 0 && $19 > 0 ? $19 : 1/0):($1 == 0 && $19 > 0 ? $11 : 1/0):($1 == 0 && $19 > 0 ? $20 : 1/0) with xyerrorbars lc rgb '#000000' pt 7 ps 1.8 title 's = 2', \
  'fig4.csv' skip 1 using ($1 == 4 && $19 > 0 ? $10 : 1/0):($1 == 4 && $19 > 0 ? $19 : 1/0):($1 == 4 && $19 > 0 ? $11 : 1/0):($1 == 4 && $19 > 0 ? $20 : 1/0) with xyerrorbars lc rgb '#7570b3' pt 7 ps 1.8 title 's = 3', \
  'fig4.csv' skip 1 using ($1 == 12 && $19 > 0 ? $10 : 1/0):($1 == 12 && $19 > 0 ? $19 : 1/0):($1 == 12 && $19 > 0 ? $11 : 1/0):($1 == 12 && $19 > 0 ? $20 : 1/0) with xyerrorbars lc rgb '#1b9e77' pt 7 ps 1.8 title 's = 6', \
  5 * x**0.5 with lines lc rgb '#808080' dt 2 title '5 I^{1/2} (study)'
  # inset of (b): the frictional groups, mu~ - mu~0 (points <= 0 cannot be drawn on log axes)
  set lmargin at screen 0.31
  set rmargin at screen 0.60
  set tmargin at screen 0.535
  set bmargin at screen 0.345
  set xtics ('10^{-3}' 1e-3, '10^{-2}' 1e-2, '10^{-1}' 1e-1) font tiny offset 0, 0.4
  set ytics 100 font tiny offset 0.6, 0
  set yrange [0.001:*]
  set format y '10^{%T}'
  unset xlabel
  unset ylabel
  unset label 1
  set key off
  set label 2 'μ > 0: μ̃ − μ̃_0' at graph 0.05, graph 0.86 font tiny
  set object 1 rectangle from graph 0, graph 0 to graph 1, graph 1 behind fc rgb '#ffffff' fs solid noborder
  plot \
  'fig4.csv' skip 1 using ($1 == 1 && $21 > 0 ? $10 : 1/0):($1 == 1 && $21 > 0 ? $21 : 1/0):($1 == 1 && $21 > 0 ? $22 : 1/0) with yerrorbars lc rgb '#000000' pt 5 ps 1.2 notitle, \
  excess1(x) with lines lc rgb '#000000' dt 2 notitle, \
  'fig4.csv' skip 1 using ($1 == 2 && $21 > 0 ? $10 : 1/0):($1 == 2 && $21 > 0 ? $21 : 1/0):($1 == 2 && $21 > 0 ? $22 : 1/0) with yerrorbars lc rgb '#000000' pt 9 ps 1.2 notitle, \
  excess2(x) with lines lc rgb '#000000' dt 3 notitle, \
  'fig4.csv' skip 1 using ($1 == 3 && $21 > 0 ? $10 : 1/0):($1 == 3 && $21 > 0 ? $21 : 1/0):($1 == 3 && $21 > 0 ? $22 : 1/0) with yerrorbars lc rgb '#000000' pt 13 ps 1.2 notitle, \
  excess3(x) with lines lc rgb '#000000' dt 4 notitle, \
  'fig4.csv' skip 1 using ($1 == 5 && $21 > 0 ? $10 : 1/0):($1 == 5 && $21 > 0 ? $21 : 1/0):($1 == 5 && $21 > 0 ? $22 : 1/0) with yerrorbars lc rgb '#7570b3' pt 5 ps 1.2 notitle, \
  excess5(x) with lines lc rgb '#7570b3' dt 2 notitle, \
  'fig4.csv' skip 1 using ($1 == 6 && $21 > 0 ? $10 : 1/0):($1 == 6 && $21 > 0 ? $21 : 1/0):($1 == 6 && $21 > 0 ? $22 : 1/0) with yerrorbars lc rgb '#7570b3' pt 9 ps 1.2 notitle, \
  excess6(x) with lines lc rgb '#7570b3' dt 3 notitle, \
  'fig4.csv' skip 1 using ($1 == 7 && $21 > 0 ? $10 : 1/0):($1 == 7 && $21 > 0 ? $21 : 1/0):($1 == 7 && $21 > 0 ? $22 : 1/0) with yerrorbars lc rgb '#7570b3' pt 13 ps 1.2 notitle, \
  excess7(x) with lines lc rgb '#7570b3' dt 4 notitle, \
  'fig4.csv' skip 1 using ($1 == 13 && $21 > 0 ? $10 : 1/0):($1 == 13 && $21 > 0 ? $21 : 1/0):($1 == 13 && $21 > 0 ? $22 : 1/0) with yerrorbars lc rgb '#1b9e77' pt 5 ps 1.2 notitle, \
  excess13(x) with lines lc rgb '#1b9e77' dt 2 notitle, \
  'fig4.csv' skip 1 using ($1 == 14 && $21 > 0 ? $10 : 1/0):($1 == 14 && $21 > 0 ? $21 : 1/0):($1 == 14 && $21 > 0 ? $22 : 1/0) with yerrorbars lc rgb '#1b9e77' pt 9 ps 1.2 notitle, \
  excess14(x) with lines lc rgb '#1b9e77' dt 3 notitle, \
  'fig4.csv' skip 1 using ($1 == 15 && $21 > 0 ? $10 : 1/0):($1 == 15 && $21 > 0 ? $21 : 1/0):($1 == 15 && $21 > 0 ? $22 : 1/0) with yerrorbars lc rgb '#1b9e77' pt 13 ps 1.2 notitle, \
  excess15(x) with lines lc rgb '#1b9e77' dt 4 notitle, \
  1/0 notitle
  unset label 2
  unset object 1
  unset multiplot
  unset label 1
  set key default
  unset logscale y
  set ytics autofreq
}
