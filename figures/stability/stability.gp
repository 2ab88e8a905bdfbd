# Made by tests/perf/stability.cpp: gnuplot stability.gp (in this folder)
set datafile separator ','
set logscale xy
set format y '10^{%L}'
set xlabel 'dt / t_c'
set ylabel 'max |E(t) - E_0| / E_0'
set grid
set key top left
set yrange [1e-12:30]
set xrange [0.004:*]
sel(scene, scheme, blown) = (strcol(1) eq scene && strcol(2) eq scheme && $8 == blown) ? $3 : 1/0
cap(y) = y > 1 ? 3 : y
do for [t in 'png svg'] {
  if (t eq 'png') { set terminal pngcairo size 1400,560 font ',11'; set output 'stability.png' }
  else { set terminal svg size 1400,560 font ',11'; set output 'stability.svg' }
  set multiplot layout 1,2
  set title 'torque-free asymmetric clump (I = 1.00 : 2.14 : 2.46, |omega| t_c = 0.05, 2000 t_c)' noenhanced
  plot 'stability.csv' every ::1 using (sel('rotor','no_squish',0)):5 with linespoints lw 2 pt 7 lc rgb '#1b9e77' title 'no_squish' noenhanced, 'stability.csv' every ::1 using (sel('rotor','no_squish',1)):(cap($5)) with points pt 2 ps 2.5 lw 2 lc rgb '#1b9e77' notitle, \
       'stability.csv' every ::1 using (sel('rotor','richardson',0)):5 with linespoints lw 2 pt 7 lc rgb '#d95f02' title 'richardson' noenhanced, 'stability.csv' every ::1 using (sel('rotor','richardson',1)):(cap($5)) with points pt 2 ps 2.5 lw 2 lc rgb '#d95f02' notitle, \
       'stability.csv' every ::1 using (sel('rotor','explicit_euler',0)):5 with linespoints lw 2 pt 7 lc rgb '#7570b3' title 'explicit_euler' noenhanced, 'stability.csv' every ::1 using (sel('rotor','explicit_euler',1)):(cap($5)) with points pt 2 ps 2.5 lw 2 lc rgb '#7570b3' notitle
  set title 'dense s = 3 packing, 512 x 69 spheres, mu = 0, no damping (100 t_c)' noenhanced
  plot 'stability.csv' every ::1 using (sel('s3 dense packing','no_squish',0)):5 with linespoints lw 2 pt 7 lc rgb '#1b9e77' title 'no_squish' noenhanced, 'stability.csv' every ::1 using (sel('s3 dense packing','no_squish',1)):(cap($5)) with points pt 2 ps 2.5 lw 2 lc rgb '#1b9e77' notitle, \
       'stability.csv' every ::1 using (sel('s3 dense packing','richardson',0)):5 with linespoints lw 2 pt 7 lc rgb '#d95f02' title 'richardson' noenhanced, 'stability.csv' every ::1 using (sel('s3 dense packing','richardson',1)):(cap($5)) with points pt 2 ps 2.5 lw 2 lc rgb '#d95f02' notitle, \
       'stability.csv' every ::1 using (sel('s3 dense packing','explicit_euler',0)):5 with linespoints lw 2 pt 7 lc rgb '#7570b3' title 'explicit_euler' noenhanced, 'stability.csv' every ::1 using (sel('s3 dense packing','explicit_euler',1)):(cap($5)) with points pt 2 ps 2.5 lw 2 lc rgb '#7570b3' notitle
  unset multiplot
}
