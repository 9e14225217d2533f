set terminal pngcairo noenhanced size 900,900
set output 'fig4.png'
set grid
set key outside right top
set xlabel 'time since START (s)'
set multiplot layout 2,1 title 'Error decay, trial 0, ARM_SERVO'
set ylabel 'translation error (mm)'
set y2label 'rotation error (deg)'
set y2tics
set ytics nomirror
set title 'error norms'
plot 'fig45.dat' using 1:2 with lines lw 2 title '|t| (mm)', \
     'fig45.dat' using 1:3 axes x1y2 with lines lw 2 title '|theta u| (deg)'
set title 'error components'
plot 'fig45.dat' using 1:4 with lines title 't_x (mm)', \
     'fig45.dat' using 1:5 with lines title 't_y (mm)', \
     'fig45.dat' using 1:6 with lines title 't_z (mm)', \
     'fig45.dat' using 1:7 axes x1y2 with lines dt 2 title 'theta u_x (deg)', \
     'fig45.dat' using 1:8 axes x1y2 with lines dt 2 title 'theta u_y (deg)', \
     'fig45.dat' using 1:9 axes x1y2 with lines dt 2 title 'theta u_z (deg)'
unset multiplot
