#!/bin/sh
# Thin film: evaluations per second against error, for every implementation
# and option of `irid-bench film`, on the presets nacre and buprestid.
# Usage: bench/film.sh [--quick] BUILD_DIR OUT_DIR
# Writes OUT_DIR/film.csv (all rows), film-plot.csv and film-front.csv (the
# measured rows and their Pareto fronts, for bench/plots/film.gp) and
# OUT_DIR/film.md (the report section's body).
set -eu
# shellcheck source=bench/lib.sh
. "$(dirname "$0")/lib.sh"
bench_args "$@"

# Quick mode: a shorter minimum time and smaller batches (16384 points by
# default; a batch of the one-lane kernel alone takes about 0.3 s).
secs=3 opts= widths="1 4 8 16"
# (quick: two lane widths, so that a cold kernel cache compiles few programs)
if [ "$quick" = 1 ]; then secs=0.3 opts="--points 4096" widths="1 16"; fi

csv=$out/film.csv.tmp
md=$out/film.md.tmp
echo "preset,arguments,impl,series,layers,evals_per_s,kernel_evals_per_s,evals_per_cpu_s,load,max_abs_err,status,note" > "$csv"
{
    echo "An evaluation is one stack at one angle and one wavelength, both polarisations, R and T. Each random"
    echo "shading point has one angle (0-85 degrees) and 32 stratified wavelengths, as the renderer evaluates them;"
    echo "the error is the largest |difference| in Rs, Rp, Ts, Tp from the host double reference. \`opencl-wW\` is"
    echo "the kernel at W lanes, \`-fast\` adds \`-cl-fast-relaxed-math\`, \`native-omp*\` the same header compiled"
    echo "by gcc with OpenMP, \`reference-double\` the host double path on one core."
    echo
    echo "Command: \`$bench_shown film ARGUMENTS --seconds $secs${opts:+ $opts}\`, with the arguments of each row."
    echo
    echo "| stack | implementation | arguments | evaluations/s (wall) | evaluations/s (kernel only) | evaluations per CPU-second | load | max abs error vs double |"
    echo "|---|---|---|---|---|---|---|---|"
} > "$md"

failed=0
n=0
row() {
    preset=$1; series=$2; shift 2
    n=$((n + 1))
    # shellcheck disable=SC2086
    run_row "film-$n" "$irid_bench" film --preset "$preset" "$@" --seconds "$secs" $opts
    args="--preset $preset $*"
    if [ "$row_rc" -ne 0 ]; then
        if why=$(unavailable "$out/raw/film-$n.err"); then
            status="not available"
        else
            status=FAILED; failed=1; why=$(first_err "$out/raw/film-$n.err")
        fi
        echo "$preset,$args,,$series,,,,,$row_load,,$status,$(cell "$why")" >> "$csv"
        echo "| preset $preset | $status (exit $row_rc): $(cell "$why") | \`$args\` | | | | $row_load | |" >> "$md"
        return 0
    fi
    l=$row_line
    impl=$(kv impl "$l"); layers=$(kv layers "$l"); eps=$(kv evals_per_s "$l")
    keps=$(kv kernel_evals_per_s "$l"); cps=$(kv evals_per_cpu_s "$l")
    err=$(kv max_abs_err "$l"); load=$(kv load "$l"); stack=$(kv stack "$l")
    [ -n "$load" ] || load=$row_load
    echo "$preset,$args,$impl,$series,$layers,$eps,$keps,$cps,$load,$err,ok," >> "$csv"
    echo "| $stack ($layers films) | $impl | \`$args\` | $(si "$eps") | $(si "$keps") | $(si "$cps") | $load | $(g3 "$err") |" >> "$md"
}

for preset in nacre buprestid; do
    for w in $widths; do row $preset opencl --width $w; done
    row $preset opencl-fast --width 16 --fast-math
    row $preset native --impl native
    row $preset reference --impl reference
done

# Plot data: error, speed, label, series, preset; and each preset's front.
plot=$out/film-plot.csv.tmp
front=$out/film-front.csv.tmp
awk -F, 'NR > 1 && $11 == "ok" { print $10 "," $6 "," $3 "," $4 "," $1 }' "$csv" > "$plot"
: > "$front"
for preset in nacre buprestid; do
    awk -F, -v p=$preset '$5 == p' "$plot" | pareto_max >> "$front"
done
{
    echo
    echo "The Pareto front (no other row both faster and at most as far off) per stack, in order of error:"
    for preset in nacre buprestid; do
        echo "- preset $preset: $(awk -F, -v p=$preset '$5 == p { printf "%s%s (error %.3g at %.3g M/s)", sep, $3, $1, $2 / 1e6; sep = "; " } END { if (NR == 0) printf "(no rows)" }' "$front")"
    done
} >> "$md"

publish "$plot" "$out/film-plot.csv"
publish "$front" "$out/film-front.csv"
publish "$csv" "$out/film.csv"
publish "$md" "$out/film.md"
exit "$failed"
