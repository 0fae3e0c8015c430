# Point-Bezier distance: time per query against the patch count
# (synth:random:P), with the BVH and by brute force, log-log.
# Usage: gnuplot -e "datadir='BUILD/bench-out'; outfile='bench/plots/distance-scaling.png'; mode='quick'" bench/plots/distance-scaling.gp
# Reads datadir/distance-scaling.csv (bench/distance.sh):
#   patches,us_per_query_bvh,us_per_query_brute (empty where a row failed)
if (!exists("mode")) mode = "full"
set terminal pngcairo size 900,620 font "sans,11" enhanced
set output outfile
set datafile separator ","
data = datadir . "/distance-scaling.csv"
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xrange [5:20000]
set grid xtics ytics lc rgb "#dddddd"
set title sprintf("Point-Bezier distance: query time against patch count (synth:random:P, %s mode)", mode)
set xlabel "patches in the model (log)"
set ylabel "microseconds per query, wall clock (log)"
set key top left box opaque
plot data using 1:2 with linespoints lw 2 pt 7 ps 1.4 lc 1 title "Bezier clipping with the BVH", \
     data using 1:3 with linespoints lw 2 pt 5 ps 1.4 lc 2 title "Bezier clipping, every patch (--brute)"
