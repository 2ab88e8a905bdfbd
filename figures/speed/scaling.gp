# Made by tests/perf/scaling.cpp: gnuplot scaling.gp (in this folder)
set datafile separator ','
set logscale xy
set logscale y2
set ytics nomirror
set y2tics
set y2label 'sphere-steps/s (dashed)'
set grid
set key below Left reverse maxrows 2
set bmargin 9
sel(series, s) = (strcol(1) eq series && $3 == s) ? 1 : 0
do for [t in 'png svg'] {
  if (t eq 'png') { set terminal pngcairo size 1400,620 font ',11'; set output 'scaling.png' }
  else { set terminal svg size 1400,620 font ',11'; set output 'scaling.svg' }
  set multiplot layout 1,2
  set title 'against N (s = 6, dense, mu 0.5, 1 core)'
  set xlabel 'bodies N'
  set ylabel 'body-steps/s (solid)'
  set xrange [70:30000]
  set yrange [*:*]
  plot 'scaling.csv' every ::1 using ($6):(sel('N',6) ? $9 : 1/0) with linespoints lw 2 pt 7 lc rgb '#1b9e77' title 'body-steps/s, compressed gas (s6_f0.95, 60 spheres)' noenhanced, \
       'scaling.csv' every ::1 using ($6):(sel('N-anchor',6) ? $9 : 1/0) with linespoints lw 2 pt 9 lc rgb '#e7298a' title 'body-steps/s, anchors jammed packing tiled (229 spheres)', \
       'scaling.csv' every ::1 using ($6):(sel('N-anchor',6) ? $10 : 1/0) with linespoints lw 2 pt 8 dt 2 lc rgb '#e7298a' title 'sphere-steps/s, anchors tiled' axes x1y2, \
       'scaling.csv' every ::1 using ($6):(sel('N',6) ? $10 : 1/0) with linespoints lw 2 pt 5 dt 2 lc rgb '#7570b3' title 'sphere-steps/s, compressed gas' axes x1y2
  set title 'against spheres per clump (200 bodies, dense, mu 0.5, 1 core)' noenhanced
  set xlabel 'spheres per clump'
  set xrange [0.8:300]
  plot 'scaling.csv' every ::1 using ($4):(sel('ladder',6) ? $9 : 1/0) with linespoints lw 2 pt 7 lc rgb '#1b9e77' title 's = 6 body-steps/s', \
       'scaling.csv' every ::1 using ($4):(sel('ladder',3) ? $9 : 1/0) with linespoints lw 2 pt 7 lc rgb '#d95f02' title 's = 3 body-steps/s', \
       'scaling.csv' every ::1 using ($4):(sel('ladder',6) ? $10 : 1/0) with linespoints lw 2 pt 5 dt 2 lc rgb '#1b9e77' title 's = 6 sphere-steps/s' axes x1y2, \
       'scaling.csv' every ::1 using ($4):(sel('ladder',3) ? $10 : 1/0) with linespoints lw 2 pt 5 dt 2 lc rgb '#d95f02' title 's = 3 sphere-steps/s' axes x1y2
  unset multiplot
}
