# Point-to-Bezier distance on the teapot: queries per second against the
# largest error (a fraction of the model's diagonal), log-log, one series per
# method, with the Pareto front drawn as a line through ringed points.
# Usage: gnuplot -e "datadir='BUILD/bench-out'; outfile='bench/plots/distance.png'; mode='quick'" bench/plots/distance.gp
# Reads datadir/distance-plot.csv and datadir/distance-front.csv (bench/distance.sh):
#   err_over_diag,queries_per_s,method,setting
if (!exists("mode")) mode = "full"
set terminal pngcairo size 1000,680 font "sans,11" enhanced
set output outfile
set datafile separator ","
data = datadir . "/distance-plot.csv"
front = datadir . "/distance-front.csv"
series = "clip clip-brute newton sample clip-rays seeded verified"
name(s) = s eq "clip" ? "Bezier clipping, BVH (label: tol_uv)" : \
          s eq "clip-brute" ? "Bezier clipping, no BVH" : \
          s eq "newton" ? "Newton from the BVH's patches (label: steps)" : \
          s eq "sample" ? "dense sampling (label: grid per patch)" : \
          s eq "clip-rays" ? "Bezier clipping, points along rays" : \
          s eq "seeded" ? "seeded Newton along rays, clipping fallback" : \
          s eq "verified" ? "seeded, then the other patches clipped" : s
# Fixed colours per method; squares for the rows on ray sequences.
colour(s) = s eq "clip" ? 1 : s eq "clip-brute" ? 2 : s eq "newton" ? 3 : s eq "sample" ? 4 : \
            s eq "clip-rays" ? 6 : s eq "seeded" ? 7 : 8
ptype(s) = (s eq "clip-rays" || s eq "seeded" || s eq "verified") ? 5 : 7
# Only the series that have rows get a legend entry.
present = ""
do for [s in series] {
    stats data using ((strcol(3) eq s) ? 1 : 0) nooutput
    if (STATS_sum > 0) { present = present . " " . s }
}
series = present
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set autoscale fix
set offsets graph 0.05, graph 0.2, graph 0.35, graph 0.08
set grid xtics ytics lc rgb "#dddddd"
set title sprintf("Point-Bezier distance on the 32-patch teapot: speed against error (irid bench distance, %s mode)", mode)
set xlabel "max |distance error| / bounding-box diagonal, against the double reference (log)"
set ylabel "queries per second, wall clock (log)"
set key top right box opaque font "sans,10"
plot for [i = 1:words(series)] data \
         using 1:((strcol(3) eq word(series, i)) ? $2 : NaN) \
         with points pt ptype(word(series, i)) ps 1.4 lc colour(word(series, i)) title name(word(series, i)) noenhanced, \
     data using 1:2:(" " . strcol(4)) with labels left offset 0.6,0 font "sans,9" noenhanced notitle, \
     front using 1:2 with linespoints lw 2 dt 2 lc rgb "black" pt 6 ps 2.6 title "Pareto front"
