# Speed against accuracy, flow (issue 10; figures/fidelity/README.md): made by superdem-fidelity
# from results/fidelity_shear; rerun here with `gnuplot fidelity_flow.gp`. Points: mean over seeds, error bars:
# standard error; band: the reference's mean +- one seed standard deviation (the rule's tolerance).
set datafile separator ','
$panel_a << EOD
# x, mu~, standard error, CPU s per run
9,0.5112511826,0.007206084375,26.16422717
21,0.5241733311,0.01124286464,41.6902686
37,0.5288116209,0.01426451035,56.3893422
60,0.5226375907,0.0148439416,75.1809256
84,0.5230780479,0.01033518602,89.09583783
125,0.5273937385,0.01003929272,120.3737037
229,0.5088818234,0.00842234049,210.6879617
EOD
$panel_b << EOD
# x, mu~, standard error, CPU s per run
0.005,0.5081670605,0.008518651889,139.5939762
0.01,0.5272727758,0.02075844043,98.000128
0.02,0.5226375907,0.0148439416,75.1809256
0.04,0.5237750999,0.003423299598,59.20036
EOD
set logscale x
set logscale y2
set ytics nomirror
set y2tics
set ylabel 'μ̃'
set y2label 'CPU s per run'
set key bottom right samplen 1.5
do for [t in 'png svg'] {
  if (t eq 'png') {
    set terminal pngcairo enhanced size 1020,1376 font 'DejaVu Sans,24' linewidth 3
set output 'fidelity_flow.png'
fs = 24
  } else {
    set terminal svg enhanced size 340,458 font 'DejaVu Sans,8' linewidth 1
set output 'fidelity_flow.svg'
fs = 8
  }
  set multiplot layout 2,1 margins 0.17,0.79,0.12,0.98 spacing 0,0.12
  set label 1 '(a) s = 6, {/Symbol m} = 0.5, I = 0.013' at graph 0.04, graph 0.92
  set xlabel 'spheres per clump (dt = 0.02 t_c)'
  set xrange [6:343.5]
  set offsets 0, 0, graph 0.1, graph 0.1
  plot '+' using 1:(0.488251):(0.529512) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.18 noborder notitle, \
    $panel_a using 1:2:3 with yerrorlines lc rgb '#1b9e77' pt 13 ps 1.2 title 'μ̃', \
    $panel_a using 1:4 axes x1y2 with linespoints lc rgb '#666666' pt 6 dt 2 title 'CPU s per run'
  set label 1 '(b) s = 6, {/Symbol m} = 0.5, I = 0.013' at graph 0.04, graph 0.92
  set xlabel 'dt / t_c (60 spheres per clump)'
  set xrange [0.00333333:0.06]
  set offsets 0, 0, graph 0.1, graph 0.1
  plot '+' using 1:(0.49113):(0.525204) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.18 noborder notitle, \
    $panel_b using 1:2:3 with yerrorlines lc rgb '#1b9e77' pt 13 ps 1.2 title 'μ̃', \
    $panel_b using 1:4 axes x1y2 with linespoints lc rgb '#666666' pt 6 dt 2 title 'CPU s per run'
  unset multiplot
}
