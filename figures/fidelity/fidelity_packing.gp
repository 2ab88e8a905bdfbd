# Speed against accuracy, packings (issue 10; figures/fidelity/README.md): made by
# superdem-fidelity from results/fidelity_packing; rerun here with `gnuplot fidelity_packing.gp`.
# Points: mean over seeds, error bars: standard error; bands: the richest rung's mean +- one
# seed standard deviation (the rule's tolerance, fidelity_rule.csv).
set datafile separator ','
set logscale x
set xrange [6:343.5]
set xtics (1, 3, 10, 30, 100, 300)
set offsets 0, 0, graph 0.08, graph 0.08
do for [t in 'png svg'] {
  if (t eq 'png') {
    set terminal pngcairo enhanced size 1020,1938 font 'DejaVu Sans,24' linewidth 3
set output 'fidelity_packing.png'
fs = 24
  } else {
    set terminal svg enhanced size 340,646 font 'DejaVu Sans,8' linewidth 1
set output 'fidelity_packing.svg'
fs = 8
  }
  set multiplot layout 4,2 margins 0.17,0.98,0.07,0.99 spacing 0.08,0.012
  set label 1 '(a) s = 3' at graph 0.96, graph 0.88 right
  unset logscale y
  unset xlabel
  set format x ''
  set ylabel '{/Symbol f}'
  set key off
  plot \
  [6:343.5] '+' using 1:(0.700596):(0.713222) with filledcurves lc rgb '#7570b3' fs transparent solid 0.18 noborder notitle, \
  [6:343.5] '+' using 1:(0.551974):(0.569293) with filledcurves lc rgb '#7570b3' fs transparent solid 0.1 noborder notitle, \
  'fidelity_packing.csv' skip 1 using (abs($1 - 3) < 1e-9 && abs($4 - 0) < 1e-12 ? $3 : 1/0):6:7 with yerrorlines lc rgb '#7570b3' pt 7 ps 1.1 dt 1 title '', \
  'fidelity_packing.csv' skip 1 using (abs($1 - 3) < 1e-9 && abs($4 - 1) < 1e-12 ? $3 : 1/0):6:7 with yerrorlines lc rgb '#7570b3' pt 4 ps 1.1 dt 2 title ''
  set label 1 '(b) s = 6' at graph 0.96, graph 0.88 right
  unset logscale y
  unset xlabel
  set format x ''
  unset ylabel
  set key off
  plot \
  [6:343.5] '+' using 1:(0.728476):(0.74426) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.18 noborder notitle, \
  [6:343.5] '+' using 1:(0.547285):(0.570858) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.1 noborder notitle, \
  'fidelity_packing.csv' skip 1 using (abs($1 - 6) < 1e-9 && abs($4 - 0) < 1e-12 ? $3 : 1/0):6:7 with yerrorlines lc rgb '#1b9e77' pt 7 ps 1.1 dt 1 title '', \
  'fidelity_packing.csv' skip 1 using (abs($1 - 6) < 1e-9 && abs($4 - 1) < 1e-12 ? $3 : 1/0):6:7 with yerrorlines lc rgb '#1b9e77' pt 4 ps 1.1 dt 2 title ''
  set label 1 '(c) s = 3' at graph 0.96, graph 0.88 right
  unset logscale y
  unset xlabel
  set format x ''
  set ylabel 'z'
  set key off
  plot \
  [6:343.5] '+' using 1:(7.42839):(7.74913) with filledcurves lc rgb '#7570b3' fs transparent solid 0.18 noborder notitle, \
  [6:343.5] '+' using 1:(3.9714):(4.14719) with filledcurves lc rgb '#7570b3' fs transparent solid 0.1 noborder notitle, \
  'fidelity_packing.csv' skip 1 using (abs($1 - 3) < 1e-9 && abs($4 - 0) < 1e-12 ? $3 : 1/0):9:10 with yerrorlines lc rgb '#7570b3' pt 7 ps 1.1 dt 1 title '', \
  'fidelity_packing.csv' skip 1 using (abs($1 - 3) < 1e-9 && abs($4 - 1) < 1e-12 ? $3 : 1/0):9:10 with yerrorlines lc rgb '#7570b3' pt 4 ps 1.1 dt 2 title ''
  set label 1 '(d) s = 6' at graph 0.96, graph 0.88 right
  unset logscale y
  unset xlabel
  set format x ''
  unset ylabel
  set key off
  plot \
  [6:343.5] '+' using 1:(7.49286):(7.79591) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.18 noborder notitle, \
  [6:343.5] '+' using 1:(3.83039):(4.12716) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.1 noborder notitle, \
  'fidelity_packing.csv' skip 1 using (abs($1 - 6) < 1e-9 && abs($4 - 0) < 1e-12 ? $3 : 1/0):9:10 with yerrorlines lc rgb '#1b9e77' pt 7 ps 1.1 dt 1 title '', \
  'fidelity_packing.csv' skip 1 using (abs($1 - 6) < 1e-9 && abs($4 - 1) < 1e-12 ? $3 : 1/0):9:10 with yerrorlines lc rgb '#1b9e77' pt 4 ps 1.1 dt 2 title ''
  set label 1 '(e) s = 3' at graph 0.96, graph 0.88 right
  unset logscale y
  unset xlabel
  set format x ''
  set ylabel 'face-face'
  set key off
  plot \
  [6:343.5] '+' using 1:(0.98134):(1.00116) with filledcurves lc rgb '#7570b3' fs transparent solid 0.18 noborder notitle, \
  [6:343.5] '+' using 1:(0.508863):(0.643637) with filledcurves lc rgb '#7570b3' fs transparent solid 0.1 noborder notitle, \
  'fidelity_packing.csv' skip 1 using (abs($1 - 3) < 1e-9 && abs($4 - 0) < 1e-12 ? $3 : 1/0):12:13 with yerrorlines lc rgb '#7570b3' pt 7 ps 1.1 dt 1 title '', \
  'fidelity_packing.csv' skip 1 using (abs($1 - 3) < 1e-9 && abs($4 - 1) < 1e-12 ? $3 : 1/0):12:13 with yerrorlines lc rgb '#7570b3' pt 4 ps 1.1 dt 2 title ''
  set label 1 '(f) s = 6' at graph 0.96, graph 0.88 right
  unset logscale y
  unset xlabel
  set format x ''
  unset ylabel
  set key off
  plot \
  [6:343.5] '+' using 1:(0.992263):(1.00202) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.18 noborder notitle, \
  [6:343.5] '+' using 1:(0.609844):(0.737656) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.1 noborder notitle, \
  'fidelity_packing.csv' skip 1 using (abs($1 - 6) < 1e-9 && abs($4 - 0) < 1e-12 ? $3 : 1/0):12:13 with yerrorlines lc rgb '#1b9e77' pt 7 ps 1.1 dt 1 title '', \
  'fidelity_packing.csv' skip 1 using (abs($1 - 6) < 1e-9 && abs($4 - 1) < 1e-12 ? $3 : 1/0):12:13 with yerrorlines lc rgb '#1b9e77' pt 4 ps 1.1 dt 2 title ''
  set label 1 '(g) s = 3' at graph 0.96, graph 0.88 right
  set logscale y
  set xlabel 'spheres per clump'
  set format x '%g'
  set ylabel 'CPU s per packing'
  set key top left samplen 1.5 maxrows 2
  plot \
  'fidelity_packing.csv' skip 1 using (abs($1 - 3) < 1e-9 && abs($4 - 0) < 1e-12 ? $3 : 1/0):15:16 with yerrorlines lc rgb '#7570b3' pt 7 ps 1.1 dt 1 title '{/Symbol m} = 0', \
  'fidelity_packing.csv' skip 1 using (abs($1 - 3) < 1e-9 && abs($4 - 1) < 1e-12 ? $3 : 1/0):15:16 with yerrorlines lc rgb '#7570b3' pt 4 ps 1.1 dt 2 title '{/Symbol m} = 1'
  set label 1 '(h) s = 6' at graph 0.96, graph 0.88 right
  set logscale y
  set xlabel 'spheres per clump'
  set format x '%g'
  unset ylabel
  set key top left samplen 1.5 maxrows 2
  plot \
  'fidelity_packing.csv' skip 1 using (abs($1 - 6) < 1e-9 && abs($4 - 0) < 1e-12 ? $3 : 1/0):15:16 with yerrorlines lc rgb '#1b9e77' pt 7 ps 1.1 dt 1 title '{/Symbol m} = 0', \
  'fidelity_packing.csv' skip 1 using (abs($1 - 6) < 1e-9 && abs($4 - 1) < 1e-12 ? $3 : 1/0):15:16 with yerrorlines lc rgb '#1b9e77' pt 4 ps 1.1 dt 2 title '{/Symbol m} = 1'
  unset multiplot
}
