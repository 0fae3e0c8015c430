# Rendering: seconds against mean CIEDE2000 from the high-sample reference for
# one scene, one series per kind of setting (samples per pixel, wavelengths,
# march step, normal method, intersection, distance method), with the Pareto
# front (no other setting both faster and at most as far off) drawn as a
# line through ringed points. Seconds on a log scale, the error linear.
# Usage: gnuplot -e "datadir='BUILD/bench-out'; scene='seashell'; outfile='bench/plots/render-seashell.png'; mode='quick'" bench/plots/render.gp
# Reads datadir/render-plot.csv and datadir/render-front.csv (bench/render.sh):
#   mean_ciede2000,seconds,setting,scene
if (!exists("mode")) mode = "full"
if (!exists("size")) size = ""
set terminal pngcairo size 1000,650 font "sans,11" enhanced
set output outfile
set datafile separator ","
data = datadir . "/render-plot.csv"
front = datadir . "/render-front.csv"
kind(s) = (strstrt(s, "=") > 0) ? s[1:strstrt(s, "=") - 1] : s
series = "spp wavelengths march normal intersect distance"
name(s) = s eq "spp" ? "samples per pixel (32 wavelengths)" : \
          s eq "wavelengths" ? "wavelengths per sample (4 spp)" : \
          s eq "march" ? "march step (4 spp, 32 wavelengths)" : \
          s eq "normal" ? "normal method" : \
          s eq "intersect" ? "exact against marched intersection" : \
          s eq "distance" ? "distance method" : s
present = ""
do for [s in series] {
    stats data using ((strcol(4) eq scene && kind(strcol(3)) eq s) ? 1 : 0) nooutput
    if (STATS_sum > 0) { present = present . " " . s }
}
series = present
set logscale y
set format y "%g"
set autoscale fix
set offsets graph 0.04, graph 0.2, graph 0.3, graph 0.08
set xrange [0:*]
set grid xtics ytics mytics lc rgb "#dddddd"
set title sprintf("Rendering %s%s: time against error (irid bench render, %s mode)", scene, size, mode) noenhanced
set xlabel "mean CIEDE2000 against the reference image (linear)"
set ylabel "render time, seconds (log)"
set key top right box opaque font "sans,10"
plot for [i = 1:words(series)] data \
         using 1:((strcol(4) eq scene && kind(strcol(3)) eq word(series, i)) ? $2 : NaN) \
         with points pt 7 ps 1.4 lc i title name(word(series, i)) noenhanced, \
     data using 1:((strcol(4) eq scene) ? $2 : NaN):(" " . strcol(3)) with labels left offset 0.6,0 font "sans,9" noenhanced notitle, \
     front using 1:((strcol(4) eq scene) ? $2 : NaN) with linespoints lw 2 dt 2 lc rgb "black" pt 6 ps 2.6 title "Pareto front"
