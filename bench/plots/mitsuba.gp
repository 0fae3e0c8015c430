# irid against Mitsuba 3 (bench/mitsuba.sh): CPU seconds against mean CIEDE2000
# from the shared reference, one panel per scene, both renderers, the spp as
# labels. Both axes logarithmic.
# Usage: gnuplot -e "datadir='BUILD/bench-out'; outfile='bench/plots/mitsuba.png'; mode='full'" bench/plots/mitsuba.gp
# Reads datadir/mitsuba.csv: scene,size,renderer,spp,seconds,cpu_seconds,mean_ciede2000,load
if (!exists("mode")) mode = "full"
set terminal pngcairo size 1200,520 font "sans,11" enhanced
set output outfile
set datafile separator ","
data = datadir . "/mitsuba.csv"
scenes = "plates-uniform seashell"
set logscale xy
set format x "%g"
set format y "%g"
set grid xtics ytics mxtics mytics lc rgb "#dddddd"
set xlabel "mean CIEDE2000 against the irid reference (log)"
set ylabel "CPU seconds of the render (log)"
set key top right box opaque font "sans,10"
set offsets graph 0.05, graph 0.15, graph 0.1, graph 0.1
set multiplot layout 1,2 title sprintf("irid against Mitsuba 3 (llvm\\_ad\\_spectral): time against error, %s mode", mode)
do for [i = 1:words(scenes)] {
    sc = word(scenes, i)
    set title sprintf("%s", sc) noenhanced
    # each renderer's rows of this scene, in the order rendered (spp rising)
    rows(r) = sprintf("< awk -F, '$1 == \"%s\" && $3 == \"%s\"' '%s'", sc, r, data)
    plot rows("irid") using 7:6 with linespoints pt 7 ps 1.4 lw 2 lc rgb "#0072b2" title "irid (the scene's wavelengths: plates 32, seashell 16)", \
         rows("mitsuba") using 7:6 with linespoints pt 5 ps 1.3 lw 2 lc rgb "#d55e00" title "Mitsuba 3 (4 wavelengths per sample)", \
         data using ((strcol(1) eq sc) ? $7 : NaN):6:(sprintf(" %s spp", strcol(4))) with labels left offset 0.5,0.4 font "sans,9" notitle
}
unset multiplot
