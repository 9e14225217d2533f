set terminal pngcairo noenhanced size 900,500
set output 'fig5.png'
set grid
set key outside right top
set xlabel 'time since START (s)'
set title 'Commanded arm joint velocities, trial 0, ARM_SERVO'
set ylabel 'joint velocity (rad/s)'
plot 'fig45.dat' using 1:10 with lines lw 2 title 'RShoulderPitch', \
     'fig45.dat' using 1:11 with lines lw 2 title 'RShoulderRoll', \
     'fig45.dat' using 1:12 with lines lw 2 title 'RElbowYaw', \
     'fig45.dat' using 1:13 with lines lw 2 title 'RElbowRoll', \
     'fig45.dat' using 1:14 with lines lw 2 title 'RWristYaw'
