# Speed against accuracy, flow (issue 10; figures/fidelity/README.md): made by superdem-fidelity
# from results/fidelity_shear; rerun here with `gnuplot fidelity_flow.gp`. Points: mean over seeds, error bars:
# standard error; band: the reference's mean +- one seed standard deviation (the rule's tolerance).
set datafile separator ','
$panel_a << EOD
# x, mu~, standard error, CPU s per run
9,0.5250944443,0.007543894855,30.35597383
21,0.5404161531,0.01213395035,45.6799764
37,0.5466273083,0.01490551546,62.54016115
60,0.5434379154,0.01599405071,75.744287
84,0.5455459128,0.01257043052,82.95447567
125,0.5506420222,0.01060353512,120.3379433
229,0.5311613147,0.01102410262,218.4024747
EOD
$panel_b << EOD
# x, mu~, standard error, CPU s per run
0.005,0.5260540474,0.01117332163,150.3384315
0.01,0.5450586839,0.02256337178,91.90561967
0.02,0.5434379154,0.01599405071,75.744287
0.04,0.5428187934,0.005086450348,56.63734475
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
  plot '+' using 1:(0.504158):(0.558165) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.18 noborder notitle, \
    $panel_a using 1:2:3 with yerrorlines lc rgb '#1b9e77' pt 13 ps 1.2 title 'μ̃', \
    $panel_a using 1:4 axes x1y2 with linespoints lc rgb '#666666' pt 6 dt 2 title 'CPU s per run'
  set label 1 '(b) s = 6, {/Symbol m} = 0.5, I = 0.013' at graph 0.04, graph 0.92
  set xlabel 'dt / t_c (60 spheres per clump)'
  set xrange [0.00333333:0.06]
  set offsets 0, 0, graph 0.1, graph 0.1
  plot '+' using 1:(0.503707):(0.548401) with filledcurves lc rgb '#1b9e77' fs transparent solid 0.18 noborder notitle, \
    $panel_b using 1:2:3 with yerrorlines lc rgb '#1b9e77' pt 13 ps 1.2 title 'μ̃', \
    $panel_b using 1:4 axes x1y2 with linespoints lc rgb '#666666' pt 6 dt 2 title 'CPU s per run'
  unset multiplot
}
