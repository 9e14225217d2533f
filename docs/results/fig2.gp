set terminal pngcairo size 900,400
set output 'fig2.png'
set multiplot layout 1,2
set xlabel 'distance (m)'
set ylabel 'detection rate'
set yrange [0:1.05]
set key bottom left
set title 'detection rate (every condition)'
plot 'fig2.dat' using 1:2 with linespoints title 'roundel', '' using 1:3 with linespoints title 'QR'
set ylabel 'full search (ms, median)'
set autoscale y
set logscale y
set key top left
set title 'update time, full search'
plot 'fig2.dat' using 1:4 with linespoints title 'roundel', '' using 1:5 with linespoints title 'QR'
unset multiplot
