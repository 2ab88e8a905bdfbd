# Time-step chart (issue 10): made by tests/perf/timestep.cpp; rerun here with `gnuplot timestep.gp`.
# (a) restitution error of binary collisions (this folder's timestep.csv); (b) the undamped
# frictionless s = 3 packing's largest energy error over 100 t_c (../stability/stability.csv,
# rotation no_squish), each against dt/t_c.
set datafile separator ','
set logscale xy
set xrange [0.003:0.5]
set format y '10^{%T}'
set key top left samplen 1.5 spacing 1.1
do for [t in 'png svg'] {
  if (t eq 'png') {
    set terminal pngcairo enhanced size 1020,1300 font 'DejaVu Sans,24' linewidth 3
    set output 'timestep.png'
  } else {
    set terminal svg enhanced size 340,433 font 'DejaVu Sans,8' linewidth 1
    set output 'timestep.svg'
  }
  set multiplot layout 2,1 margins 0.17,0.97,0.09,0.98 spacing 0,0.08
  set ylabel '|e / e_{ref} - 1|'
  unset xlabel
  set label 1 '(a) restitution' at graph 0.55, graph 0.1
  plot 'timestep.csv' skip 1 using (strcol(1) eq 'sphere pair' ? $2 : 1/0):6 with linespoints pt 7 lc rgb '#000000' title 'spheres (analytic e)', \
       '' skip 1 using (strcol(1) eq 'sphere on wall' ? $2 : 1/0):6 with linespoints pt 5 lc rgb '#666666' title 'sphere on wall (analytic)', \
       '' skip 1 using (strcol(1) eq 's6 face on' ? $2 : 1/0):6 with linespoints pt 13 lc rgb '#1b9e77' title 's = 6 face on (vs t_c/200)', \
       '' skip 1 using (strcol(1) eq 's6 edge on' ? $2 : 1/0):6 with linespoints pt 12 lc rgb '#1b9e77' dt 2 title 's = 6 edge on (vs t_c/200)'
  set xlabel 'dt / t_c   (the cost of a unit of time is ∝ t_c / dt)'
  set ylabel 'max |E - E_0| / E_0'
  set label 1 '(b) undamped packing, 100 t_c' at graph 0.35, graph 0.1
  plot '../stability/stability.csv' skip 1 using (strcol(1) eq 's3 dense packing' && strcol(2) eq 'no_squish' ? $3 : 1/0):5 with linespoints pt 9 lc rgb '#7570b3' title 's = 3 packing (no\_squish)'
  unset multiplot
}
