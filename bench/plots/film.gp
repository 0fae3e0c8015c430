# Thin film: evaluations per second against the largest error, one panel per
# preset, log-log, with the Pareto front (the non-dominated rows) drawn as a
# line through ringed points.
# Usage: gnuplot -e "datadir='BUILD/bench-out'; outfile='bench/plots/film.png'; mode='quick'" bench/plots/film.gp
# Reads datadir/film-plot.csv and datadir/film-front.csv (bench/film.sh):
#   max_abs_err,evals_per_s,implementation,series,preset
if (!exists("mode")) mode = "full"
set terminal pngcairo size 1400,620 font "sans,11" enhanced
set output outfile
set datafile separator ","
data = datadir . "/film-plot.csv"
front = datadir . "/film-front.csv"
series = "opencl opencl-fast native reference"
name(s) = s eq "opencl" ? "OpenCL kernel on PoCL, 1 to 16 lanes" : \
          s eq "opencl-fast" ? "OpenCL, 16 lanes, -cl-fast-relaxed-math" : \
          s eq "native" ? "native: gcc -O3 -march=native, OpenMP" : \
          s eq "reference" ? "host double reference, one core" : s
# Only the series that have rows get a legend entry.
present = ""
do for [s in series] {
    stats data using ((strcol(4) eq s) ? 1 : 0) nooutput
    if (STATS_sum > 0) { present = present . " " . s }
}
series = present
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set grid xtics ytics mxtics mytics lc rgb "#dddddd"
set xlabel "max |error| in Rs, Rp, Ts, Tp against the double reference (reflectance units, log)"
set ylabel "evaluations per second, wall clock (log)"
set key top left box opaque font "sans,10"
set autoscale fix
set offsets graph 0.08, graph 0.4, graph 0.45, graph 0.08
set multiplot layout 1,2 title sprintf("Thin film: speed against error (irid bench film, %s mode)", mode)
do for [p in "nacre buprestid"] {
    set title sprintf("preset %s", p)
    plot for [i = 1:words(series)] data \
             using 1:((strcol(5) eq p && strcol(4) eq word(series, i)) ? $2 : NaN) \
             with points pt 7 ps 1.4 lc i title name(word(series, i)) noenhanced, \
         data using 1:((strcol(5) eq p) ? $2 : NaN):(" " . strcol(3)) with labels left offset 0.6,0 font "sans,9" noenhanced notitle, \
         front using 1:((strcol(5) eq p) ? $2 : NaN) with linespoints lw 2 dt 2 lc rgb "black" pt 6 ps 2.6 title "Pareto front"
}
unset multiplot
