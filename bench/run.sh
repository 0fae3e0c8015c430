#!/bin/sh
# The benchmark driver behind `make bench` and `make bench-quick`: runs every
# benchmark family, draws the plots and writes bench/REPORT.md.
# Usage: bench/run.sh [--quick] BUILD_DIR
#
# Each family is one script, bench/FAMILY.sh [--quick] BUILD_DIR OUT_DIR,
# writing its fragment and CSV files into OUT_DIR = BUILD_DIR/bench-out; each
# plot is one gnuplot script, bench/plots/NAME.gp, drawing
# bench/plots/NAME.png from those CSV files; bench/assemble.sh writes the
# report from the fragments. A family or plot that fails is marked FAILED in
# the report, the others still run, and this script exits 1 at the end.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
quick=
if [ "${1:-}" = --quick ]; then quick=--quick; shift; fi
if [ $# -ne 1 ] || [ ! -x "$1/irid" ] || [ ! -x "$1/irid-bench" ]; then
    echo "usage: bench/run.sh [--quick] BUILD_DIR   (BUILD_DIR/irid and BUILD_DIR/irid-bench must exist: make build)" >&2
    exit 2
fi
build=$(cd "$1" && pwd)
out=$build/bench-out
mode=full
[ -n "$quick" ] && mode=quick

rm -rf "$out"
mkdir -p "$out/raw" "$here/plots"
date -u '+%Y-%m-%d %H:%M:%S UTC' > "$out/started"
t_start=$(date +%s)
echo "bench: $mode run, build $build, output $out"

# The op-count tool of the peers section (bench/opcount/; configured only
# where a C++ compiler exists, and not part of the default build).
if cmake --build "$build" --target irid_opcount > "$out/opcount-build.log" 2>&1; then
    echo "bench: built irid_opcount"
else
    echo "bench: irid_opcount not built (see $out/opcount-build.log); the op counts will be not available"
fi

status=0
for f in machine film distance render march converge tiles peers mitsuba stability robustness; do
    t0=$(date +%s)
    echo "bench: == $f (load $(cut -d' ' -f1 /proc/loadavg))"
    # The family's progress goes to the terminal and to its log.
    { rc=0; sh "$here/$f.sh" $quick "$build" "$out" || rc=$?; echo "$rc" > "$out/$f.rc"; } 2>&1 | tee "$out/$f.log"
    rc=$(cat "$out/$f.rc")
    echo $(($(date +%s) - t0)) > "$out/$f.secs"
    echo "bench: == $f: exit $rc after $(cat "$out/$f.secs") s"
    [ "$rc" -eq 0 ] || status=1
done

# plot NAME SCRIPT [GNUPLOT-ASSIGNMENTS]: bench/plots/NAME.png, or NAME FAILED.
plot() {
    _name=$1 _gp=$2 _extra=${3:-}
    _png=$here/plots/$_name.png
    rm -f "$_png"
    _rc=0
    gnuplot -e "datadir='$out'; outfile='$_png.tmp'; mode='$mode'; $_extra" "$here/plots/$_gp.gp" \
        > "$out/plot-$_name.log" 2>&1 || _rc=$?
    if [ "$_rc" -eq 0 ] && [ -s "$_png.tmp" ]; then
        mv -f "$_png.tmp" "$_png"
    else
        [ "$_rc" -ne 0 ] || _rc=1
        rm -f "$_png.tmp"
        status=1
    fi
    echo "$_rc" > "$out/plot-$_name.rc"
    echo "bench: plot $_name: exit $_rc"
}
if command -v gnuplot > /dev/null 2>&1; then
    [ -s "$out/film-plot.csv" ] && plot film film
    [ -s "$out/distance-plot.csv" ] && plot distance distance
    [ -s "$out/distance-scaling.csv" ] && plot distance-scaling distance-scaling
    # the Mitsuba peer draws its plot only when it has rows (it may be unavailable)
    if [ -s "$out/mitsuba.csv" ] && [ "$(wc -l < "$out/mitsuba.csv")" -gt 1 ]; then plot mitsuba mitsuba; fi
    if [ -s "$out/render-plot.csv" ]; then
        for s in $(cut -d, -f4 "$out/render-plot.csv" | awk '!seen[$0]++'); do
            size=$(awk -F, -v s="$s" '$1 == s && $2 != "" { print " (" $2 ")"; exit }' "$out/render.csv")
            plot "render-$s" render "scene='$s'; size='$size'"
        done
    fi
else
    echo "gnuplot is not installed (tools/install-deps.sh installs gnuplot-nox)" > "$out/plots.missing"
    status=1
fi

echo $(($(date +%s) - t_start)) > "$out/total.secs"
if sh "$here/assemble.sh" $quick "$out" "$here/REPORT.md"; then
    echo "bench: wrote $here/REPORT.md in $(cat "$out/total.secs") s$( [ "$status" -eq 0 ] || echo "; something FAILED, see the report")"
else
    echo "bench: FAILED to write $here/REPORT.md (bench/assemble.sh); the fragments are in $out" >&2
    status=1
fi
exit "$status"
