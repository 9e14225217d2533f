set terminal pngcairo size 900,420
set output 'push.png'
set termoption noenhanced
set xlabel 't since START (s, sim)'
set ylabel 'error (mm)'
set grid
set key top right
set arrow from 6.8, graph 0 to 6.8, graph 1 nohead dt 2 lc rgb 'red'
set label 'push' at 6.8, graph 0.95 offset 0.5,0 tc rgb 'red'
plot 'push_hand.dat' using 1:2 with lines lw 2 title 'hand error (servo, ARM_SERVO)', 'push_object.dat' using 1:2 with points pt 7 ps 0.4 title 'object pose error (tracker against truth)'
