# Fig. 5 (PHYSICS.md 7.5): made by superdem-fig5 from results/reduced_shear_spheres + results/reduced_shear_s3 + results/reduced_shear_s4.5 + results/reduced_shear_s6; rerun here with `gnuplot fig5.gp`.
# The fit parameters of mu~ = mu~0 + d I^alpha (fig5.csv) against mu; mu = 0 is drawn at 5e-4.
# Error bars: the fits' resampling errors. Open symbols: the study's values (fig5_study.csv).
set encoding utf8
set datafile separator ','
set logscale x
set xrange [3e-4:1.6]
set mxtics 10
set autoscale yfix
set offsets 0, 0, graph 0.1, graph 0.1
do for [t in 'png svg'] {
  if (t eq 'png') {
    set terminal pngcairo enhanced size 1020,1734 font 'DejaVu Sans,24' linewidth 3
set output 'fig5.png'
fs = 24
  } else {
    set terminal svg enhanced size 340,578 font 'DejaVu Sans,8' linewidth 1
set output 'fig5.svg'
fs = 8
  }
  small = sprintf(',%g', 0.8 * fs)
  tiny = sprintf(',%g', 0.72 * fs)
  set multiplot layout 3,1 margins 0.17,0.97,0.08,0.985 spacing 0,0.012
  unset xlabel
  set xtics ('' 5e-4, '' 1e-3, '' 1e-2, '' 0.1, '' 1)
  set key top left samplen 1.5 spacing 0.95 font small reverse Left maxrows 3
  set ylabel 'μ̃_0'
  set label 1 '(a)' at graph 0.93, graph 0.1
  plot \
  'fig5_study.csv' skip 1 using (strcol(1) eq 'mu0' && column(2) == 2 && strcol(3) eq '' ? $5 : 1/0):(strcol(1) eq 'mu0' && column(2) == 2 && strcol(3) eq '' ? $6 : 1/0):(strcol(1) eq 'mu0' && column(2) == 2 && strcol(3) eq '' ? $7 : 1/0) with yerrorbars lc rgb '#000000' pt 6 ps 2.4 notitle, \
  'fig5.csv' skip 1 using (column(3) == 2 && strcol(4) eq '' ? $6 : 1/0):(column(3) == 2 && strcol(4) eq '' ? $11 : 1/0):(column(3) == 2 && strcol(4) eq '' ? $12 : 1/0) with yerrorlines lc rgb '#000000' pt 7 ps 1.8 dt 1 title 's = 2', \
  'fig5_study.csv' skip 1 using (strcol(1) eq 'mu0' && column(2) == 3 && strcol(3) eq '' ? $5 : 1/0):(strcol(1) eq 'mu0' && column(2) == 3 && strcol(3) eq '' ? $6 : 1/0):(strcol(1) eq 'mu0' && column(2) == 3 && strcol(3) eq '' ? $7 : 1/0) with yerrorbars lc rgb '#7570b3' pt 8 ps 2.4 notitle, \
  'fig5.csv' skip 1 using (column(3) == 3 && strcol(4) eq '' ? $6 : 1/0):(column(3) == 3 && strcol(4) eq '' ? $11 : 1/0):(column(3) == 3 && strcol(4) eq '' ? $12 : 1/0) with yerrorlines lc rgb '#7570b3' pt 9 ps 1.8 dt 1 title 's = 3', \
  'fig5_study.csv' skip 1 using (strcol(1) eq 'mu0' && column(2) == 4.5 && strcol(3) eq '' ? $5 : 1/0):(strcol(1) eq 'mu0' && column(2) == 4.5 && strcol(3) eq '' ? $6 : 1/0):(strcol(1) eq 'mu0' && column(2) == 4.5 && strcol(3) eq '' ? $7 : 1/0) with yerrorbars lc rgb '#e7298a' pt 10 ps 2.4 notitle, \
  'fig5.csv' skip 1 using (column(3) == 4.5 && strcol(4) eq '' ? $6 : 1/0):(column(3) == 4.5 && strcol(4) eq '' ? $11 : 1/0):(column(3) == 4.5 && strcol(4) eq '' ? $12 : 1/0) with yerrorlines lc rgb '#e7298a' pt 11 ps 1.8 dt 1 title 's = 4.5', \
  'fig5_study.csv' skip 1 using (strcol(1) eq 'mu0' && column(2) == 6 && strcol(3) eq '' ? $5 : 1/0):(strcol(1) eq 'mu0' && column(2) == 6 && strcol(3) eq '' ? $6 : 1/0):(strcol(1) eq 'mu0' && column(2) == 6 && strcol(3) eq '' ? $7 : 1/0) with yerrorbars lc rgb '#1b9e77' pt 12 ps 2.4 notitle, \
  'fig5.csv' skip 1 using (column(3) == 6 && strcol(4) eq '' ? $6 : 1/0):(column(3) == 6 && strcol(4) eq '' ? $11 : 1/0):(column(3) == 6 && strcol(4) eq '' ? $12 : 1/0) with yerrorlines lc rgb '#1b9e77' pt 13 ps 1.8 dt 1 title 's = 6', \
  keyentry with points lc rgb '#000000' pt 6 ps 2.4 title 'study, refs.'
  set key off
  set logscale y
  set yrange [0.04991:87.05]
  set format y '%g'
  set ylabel 'd'
  set label 1 '(b)' at graph 0.93, graph 0.1
  plot \
  'fig5_study.csv' skip 1 using (strcol(1) eq 'd' && column(2) == 2 && strcol(3) eq '' ? $5 : 1/0):(strcol(1) eq 'd' && column(2) == 2 && strcol(3) eq '' ? $6 : 1/0):(strcol(1) eq 'd' && column(2) == 2 && strcol(3) eq '' ? $7 : 1/0) with yerrorbars lc rgb '#000000' pt 6 ps 2.4 notitle, \
  'fig5.csv' skip 1 using (column(3) == 2 && strcol(4) eq '' ? $6 : 1/0):(column(3) == 2 && strcol(4) eq '' ? $13 : 1/0):(column(3) == 2 && strcol(4) eq '' ? $14 : 1/0) with yerrorlines lc rgb '#000000' pt 7 ps 1.8 dt 1 notitle, \
  'fig5_study.csv' skip 1 using (strcol(1) eq 'd' && column(2) == 3 && strcol(3) eq '' ? $5 : 1/0):(strcol(1) eq 'd' && column(2) == 3 && strcol(3) eq '' ? $6 : 1/0):(strcol(1) eq 'd' && column(2) == 3 && strcol(3) eq '' ? $7 : 1/0) with yerrorbars lc rgb '#7570b3' pt 8 ps 2.4 notitle, \
  'fig5.csv' skip 1 using (column(3) == 3 && strcol(4) eq '' ? $6 : 1/0):(column(3) == 3 && strcol(4) eq '' ? $13 : 1/0):(column(3) == 3 && strcol(4) eq '' ? $14 : 1/0) with yerrorlines lc rgb '#7570b3' pt 9 ps 1.8 dt 1 notitle, \
  'fig5_study.csv' skip 1 using (strcol(1) eq 'd' && column(2) == 4.5 && strcol(3) eq '' ? $5 : 1/0):(strcol(1) eq 'd' && column(2) == 4.5 && strcol(3) eq '' ? $6 : 1/0):(strcol(1) eq 'd' && column(2) == 4.5 && strcol(3) eq '' ? $7 : 1/0) with yerrorbars lc rgb '#e7298a' pt 10 ps 2.4 notitle, \
  'fig5.csv' skip 1 using (column(3) == 4.5 && strcol(4) eq '' ? $6 : 1/0):(column(3) == 4.5 && strcol(4) eq '' ? $13 : 1/0):(column(3) == 4.5 && strcol(4) eq '' ? $14 : 1/0) with yerrorlines lc rgb '#e7298a' pt 11 ps 1.8 dt 1 notitle, \
  'fig5_study.csv' skip 1 using (strcol(1) eq 'd' && column(2) == 6 && strcol(3) eq '' ? $5 : 1/0):(strcol(1) eq 'd' && column(2) == 6 && strcol(3) eq '' ? $6 : 1/0):(strcol(1) eq 'd' && column(2) == 6 && strcol(3) eq '' ? $7 : 1/0) with yerrorbars lc rgb '#1b9e77' pt 12 ps 2.4 notitle, \
  'fig5.csv' skip 1 using (column(3) == 6 && strcol(4) eq '' ? $6 : 1/0):(column(3) == 6 && strcol(4) eq '' ? $13 : 1/0):(column(3) == 6 && strcol(4) eq '' ? $14 : 1/0) with yerrorlines lc rgb '#1b9e77' pt 13 ps 1.8 dt 1 notitle, \
  1/0 notitle
  set xtics ('0' 5e-4, '10^{-3}' 1e-3, '10^{-2}' 1e-2, '10^{-1}' 0.1, '1' 1)
  unset logscale y
  set yrange [*:*]
  set xlabel 'μ'
  set ylabel 'α'
  set label 1 '(c)' at graph 0.93, graph 0.1
  plot \
  'fig5_study.csv' skip 1 using (strcol(1) eq 'alpha' && column(2) == 2 && strcol(3) eq '' ? $5 : 1/0):(strcol(1) eq 'alpha' && column(2) == 2 && strcol(3) eq '' ? $6 : 1/0):(strcol(1) eq 'alpha' && column(2) == 2 && strcol(3) eq '' ? $7 : 1/0) with yerrorbars lc rgb '#000000' pt 6 ps 2.4 notitle, \
  'fig5.csv' skip 1 using (column(3) == 2 && strcol(4) eq '' ? $6 : 1/0):(column(3) == 2 && strcol(4) eq '' ? $15 : 1/0):(column(3) == 2 && strcol(4) eq '' ? $16 : 1/0) with yerrorlines lc rgb '#000000' pt 7 ps 1.8 dt 1 notitle, \
  'fig5_study.csv' skip 1 using (strcol(1) eq 'alpha' && column(2) == 3 && strcol(3) eq '' ? $5 : 1/0):(strcol(1) eq 'alpha' && column(2) == 3 && strcol(3) eq '' ? $6 : 1/0):(strcol(1) eq 'alpha' && column(2) == 3 && strcol(3) eq '' ? $7 : 1/0) with yerrorbars lc rgb '#7570b3' pt 8 ps 2.4 notitle, \
  'fig5.csv' skip 1 using (column(3) == 3 && strcol(4) eq '' ? $6 : 1/0):(column(3) == 3 && strcol(4) eq '' ? $15 : 1/0):(column(3) == 3 && strcol(4) eq '' ? $16 : 1/0) with yerrorlines lc rgb '#7570b3' pt 9 ps 1.8 dt 1 notitle, \
  'fig5_study.csv' skip 1 using (strcol(1) eq 'alpha' && column(2) == 4.5 && strcol(3) eq '' ? $5 : 1/0):(strcol(1) eq 'alpha' && column(2) == 4.5 && strcol(3) eq '' ? $6 : 1/0):(strcol(1) eq 'alpha' && column(2) == 4.5 && strcol(3) eq '' ? $7 : 1/0) with yerrorbars lc rgb '#e7298a' pt 10 ps 2.4 notitle, \
  'fig5.csv' skip 1 using (column(3) == 4.5 && strcol(4) eq '' ? $6 : 1/0):(column(3) == 4.5 && strcol(4) eq '' ? $15 : 1/0):(column(3) == 4.5 && strcol(4) eq '' ? $16 : 1/0) with yerrorlines lc rgb '#e7298a' pt 11 ps 1.8 dt 1 notitle, \
  'fig5_study.csv' skip 1 using (strcol(1) eq 'alpha' && column(2) == 6 && strcol(3) eq '' ? $5 : 1/0):(strcol(1) eq 'alpha' && column(2) == 6 && strcol(3) eq '' ? $6 : 1/0):(strcol(1) eq 'alpha' && column(2) == 6 && strcol(3) eq '' ? $7 : 1/0) with yerrorbars lc rgb '#1b9e77' pt 12 ps 2.4 notitle, \
  'fig5.csv' skip 1 using (column(3) == 6 && strcol(4) eq '' ? $6 : 1/0):(column(3) == 6 && strcol(4) eq '' ? $15 : 1/0):(column(3) == 6 && strcol(4) eq '' ? $16 : 1/0) with yerrorlines lc rgb '#1b9e77' pt 13 ps 1.8 dt 1 notitle, \
  1/0 notitle
  unset multiplot
  set key on
  unset logscale y
  set yrange [*:*]
}
