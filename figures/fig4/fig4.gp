# Fig. 4 (PHYSICS.md 7.4): made by superdem-fig4 from results/reduced_shear_spheres + results/reduced_shear_s3 + results/reduced_shear_s4.5 + results/reduced_shear_s6; rerun here with `gnuplot fig4.gp`.
# (a) mu~(I), lines: mu~ = mu~0 + d I^alpha per (s, mu) (fig4_fits.csv), open symbols at I = 0.16: mu~0.
# Colour: shape; symbol and dash: mu. Drawn: s = 2, 3, 6 as in the study when there (the CSVs have all).
# (b) mu~/mu~0 - 1 of the mu = 0 groups, dashed: the study's 5 I^(1/2); inset: mu~ - mu~0, mu > 0.
# Error bars: block errors of each run (mu~, and I in the bulk).
set encoding utf8
set datafile separator ','
set logscale x
set xrange [0.0001:0.3193614162789399]
set samples 400
law0(x) = (x >= 0.00085797136845078205 && x <= 0.082165771258532264) ? 0.10378180564562195 + 0.31702002218734648 * x**0.3907584823835058 : 1/0
excess0(x) = (x >= 0.00085797136845078205 && x <= 0.082165771258532264) ? 0.31702002218734648 * x**0.3907584823835058 : 1/0
law1(x) = (x >= 0.00082304374661539394 && x <= 0.084963758218388266) ? 0.27477771219235098 + 0.4798498059927705 * x**1.0037611987423776 : 1/0
excess1(x) = (x >= 0.00082304374661539394 && x <= 0.084963758218388266) ? 0.4798498059927705 * x**1.0037611987423776 : 1/0
law2(x) = (x >= 0.00082767554789832149 && x <= 0.077698088919284952) ? 0.36888361023514066 + 19.407884689992489 * x**2.441883860431306 : 1/0
excess2(x) = (x >= 0.00082767554789832149 && x <= 0.077698088919284952) ? 19.407884689992489 * x**2.441883860431306 : 1/0
law3(x) = (x >= 0.00070763374523592185 && x <= 0.0754018915521181) ? 0.37474370025956821 + 0.3477350620801678 * x**0.7769818576981663 : 1/0
excess3(x) = (x >= 0.00070763374523592185 && x <= 0.0754018915521181) ? 0.3477350620801678 * x**0.7769818576981663 : 1/0
law4(x) = (x >= 0.0017909899633386534 && x <= 0.16375929716948559) ? 0.13117807601993781 + 0.51782113259076012 * x**0.56176010201583404 : 1/0
excess4(x) = (x >= 0.0017909899633386534 && x <= 0.16375929716948559) ? 0.51782113259076012 * x**0.56176010201583404 : 1/0
law5(x) = (x >= 0.0072499132144937077 && x <= 0.12248013023837027) ? 0.34122732075461332 + 0.56383057506622447 * x**0.97454796624236983 : 1/0
excess5(x) = (x >= 0.0072499132144937077 && x <= 0.12248013023837027) ? 0.56383057506622447 * x**0.97454796624236983 : 1/0
law6(x) = (x >= 0.0074758500170802938 && x <= 0.11213938873932069) ? 0.43395505903598214 + 0.58305254397060269 * x**0.88537996457751122 : 1/0
excess6(x) = (x >= 0.0074758500170802938 && x <= 0.11213938873932069) ? 0.58305254397060269 * x**0.88537996457751122 : 1/0
law7(x) = (x >= 0.0073057201599831152 && x <= 0.10871853415001463) ? 0.43233070875031471 + 0.62944592922361442 * x**1.0006801352365799 : 1/0
excess7(x) = (x >= 0.0073057201599831152 && x <= 0.10871853415001463) ? 0.62944592922361442 * x**1.0006801352365799 : 1/0
law8(x) = (x >= 0.0012805333479763772 && x <= 0.17470856485026737) ? 0.17989496550203288 + 0.39917053505721506 * x**0.4616767110540303 : 1/0
excess8(x) = (x >= 0.0012805333479763772 && x <= 0.17470856485026737) ? 0.39917053505721506 * x**0.4616767110540303 : 1/0
law9(x) = (x >= 0.0074855296832411367 && x <= 0.12205598668156517) ? 0.40237763344880811 + 29.01734152871563 * x**2.869032767366491 : 1/0
excess9(x) = (x >= 0.0074855296832411367 && x <= 0.12205598668156517) ? 29.01734152871563 * x**2.869032767366491 : 1/0
law10(x) = (x >= 0.0064481524362328948 && x <= 0.10837020761195636) ? 0.50117108355904649 + 0.38971842118564903 * x**0.94111656721624948 : 1/0
excess10(x) = (x >= 0.0064481524362328948 && x <= 0.10837020761195636) ? 0.38971842118564903 * x**0.94111656721624948 : 1/0
law11(x) = (x >= 0.006893584517589273 && x <= 0.11612030502883723) ? 0.48397682666132719 + 0.5517454510190567 * x**0.8284505250081311 : 1/0
excess11(x) = (x >= 0.006893584517589273 && x <= 0.11612030502883723) ? 0.5517454510190567 * x**0.8284505250081311 : 1/0
law12(x) = (x >= 0.0014521063370986243 && x <= 0.13188137713233394) ? 0.22546830029282383 + 0.54153559422181841 * x**0.62459899315210643 : 1/0
excess12(x) = (x >= 0.0014521063370986243 && x <= 0.13188137713233394) ? 0.54153559422181841 * x**0.62459899315210643 : 1/0
law13(x) = (x >= 0.0040577225432784012 && x <= 0.12896536670720271) ? 0.44622736166287963 + 0.28231567124530299 * x**1.0052118662502592 : 1/0
excess13(x) = (x >= 0.0040577225432784012 && x <= 0.12896536670720271) ? 0.28231567124530299 * x**1.0052118662502592 : 1/0
law14(x) = (x >= 0.002036228586630068 && x <= 0.099666585858061985) ? 0.55124207888869059 + 0.14972644284409886 * x**0.62198366972041175 : 1/0
excess14(x) = (x >= 0.002036228586630068 && x <= 0.099666585858061985) ? 0.14972644284409886 * x**0.62198366972041175 : 1/0
law15(x) = (x >= 0.0031174780877526922 && x <= 0.091728244442384588) ? 0.50766947548107788 + 0.23051081454279707 * x**0.6977872582579514 : 1/0
excess15(x) = (x >= 0.0031174780877526922 && x <= 0.091728244442384588) ? 0.23051081454279707 * x**0.6977872582579514 : 1/0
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
  set xtics ('' 1e-4, '' 1e-3, '' 1e-2, '' 1e-1) font ',' . fs offset 0, 0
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
  set xtics ('10^{-4}' 1e-4, '10^{-3}' 1e-3, '10^{-2}' 1e-2, '10^{-1}' 1e-1)
  set logscale y
  set format y '10^{%T}'
  set yrange [0.001:*]
  set xlabel 'I'
  set ylabel 'μ̃/μ̃_0 − 1'
  set key top left samplen 1.6 spacing 0.95 font small reverse Left width 0 maxrows 6
  set label 1 '(b)' at graph 0.04, graph 0.06
  plot \
  'fig4.csv' skip 1 using ($1 == 0 && $19 > 0 ? $10 : 1/0):($1 == 0 && $19 > 0 ? $19 : 1/0):($1 == 0 && $19 > 0 ? $11 : 1/0):($1 == 0 && $19 > 0 ? $20 : 1/0) with xyerrorbars lc rgb '#000000' pt 7 ps 1.8 title 's = 2', \
  'fig4.csv' skip 1 using ($1 == 4 && $19 > 0 ? $10 : 1/0):($1 == 4 && $19 > 0 ? $19 : 1/0):($1 == 4 && $19 > 0 ? $11 : 1/0):($1 == 4 && $19 > 0 ? $20 : 1/0) with xyerrorbars lc rgb '#7570b3' pt 7 ps 1.8 title 's = 3', \
  'fig4.csv' skip 1 using ($1 == 12 && $19 > 0 ? $10 : 1/0):($1 == 12 && $19 > 0 ? $19 : 1/0):($1 == 12 && $19 > 0 ? $11 : 1/0):($1 == 12 && $19 > 0 ? $20 : 1/0) with xyerrorbars lc rgb '#1b9e77' pt 7 ps 1.8 title 's = 6', \
  5 * x**0.5 with lines lc rgb '#808080' dt 2 title '5 I^{1/2} (study)'
  # inset of (b): the frictional groups, mu~ - mu~0 (points <= 0 cannot be drawn on log axes)
  set lmargin at screen 0.52
  set rmargin at screen 0.955
  set tmargin at screen 0.31
  set bmargin at screen 0.115
  set xtics ('10^{-4}' 1e-4, '10^{-3}' 1e-3, '10^{-2}' 1e-2, '10^{-1}' 1e-1) font tiny offset 0, 0.4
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
