#!/bin/sh
# Point-to-Bezier-surface distance: queries per second against error for every
# method and setting of `irid-bench distance` on the teapot, and the query time
# against the patch count (synth:random:P, BVH and brute force).
# Usage: bench/distance.sh [--quick] BUILD_DIR OUT_DIR
# Writes OUT_DIR/distance.csv (all rows), distance-plot.csv and
# distance-front.csv (teapot rows and their Pareto front, for
# bench/plots/distance.gp), distance-scaling.csv (patches, us per query
# with the BVH and by brute force, for
# bench/plots/distance-scaling.gp) and OUT_DIR/distance.md.
set -eu
# shellcheck source=bench/lib.sh
. "$(dirname "$0")/lib.sh"
bench_args "$@"

tp=tests/data/patches/teapot.bpt
if [ "$quick" = 1 ]; then
    common="--points 4000 --seconds 0.3 --check 100"
    scommon="--seconds 0.3 --check 50"
    spoints=4000 brute1k=1000 brute10k=300
    tols="0.3 0.03" iters="4" samples="16"
else
    common="--points 50000 --seconds 3 --check 1000"
    scommon="--seconds 3 --check 200"
    spoints=50000 brute1k=20000 brute10k=3000
    tols="0.3 0.1 0.03 0.01 0.003" iters="2 4 8 16" samples="8 16 32 64"
fi

csv=$out/distance.csv.tmp
echo "group,model,series,setting,arguments,impl,patches,queries_per_s,queries_per_cpu_s,max_abs_err,err_over_diag,wrong,bytes_per_patch,load,status,note" > "$csv"
failed=0
n=0
# row GROUP SERIES SETTING ARGS...: one `irid-bench distance` run, one CSV row.
row() {
    group=$1; series=$2; setting=$3; shift 3
    n=$((n + 1))
    run_row "distance-$n" "$irid_bench" distance "$@"
    args="$*"
    if [ "$row_rc" -ne 0 ]; then
        if why=$(unavailable "$out/raw/distance-$n.err"); then
            status="not available"
        else
            status=FAILED; failed=1; why=$(first_err "$out/raw/distance-$n.err")
        fi
        echo "$group,$1,$series,$setting,$args,,,,,,,,,$row_load,$status,exit $row_rc: $(cell "$why")" >> "$csv"
        return 0
    fi
    l=$row_line
    load=$(kv load "$l")      # where the bench line has a reading, that one
    [ -n "$load" ] || load=$row_load
    echo "$group,$1,$series,$setting,$args,$(kv impl "$l"),$(kv patches "$l"),$(kv queries_per_s "$l"),$(kv queries_per_cpu_s "$l"),$(kv max_abs_err "$l"),$(kv err_over_diag "$l"),$(kv wrong "$l"),$(kv bytes_per_patch "$l"),$load,ok," >> "$csv"
}

# shellcheck disable=SC2086
{
    for t in $tols; do row teapot clip "tol_uv $t" $tp --tol-uv $t $common; done
    row teapot clip-brute "tol_uv 0.03 (no BVH)" $tp --brute $common
    for k in $iters; do row teapot newton "$k steps" $tp --method newton --iters $k $common; done
    for s in $samples; do row teapot sample "$s x $s per patch" $tp --method sample --samples $s $common; done
    # seeded and verified queries run on points along rays (32-step
    # sequences, as a ray march asks them), so clipping is timed on the same set.
    row teapot clip-rays "32-step rays" $tp --method clip --rays 32 $common
    for r in 0.02 0.005; do
        row teapot seeded "32-step rays; hint radius $r diag" $tp --method seeded --hint-radius $r $common
        row teapot verified "32-step rays; hint radius $r diag" $tp --method verified --hint-radius $r $common
    done
    for p in 10 100 1000 10000; do
        row scaling bvh "BVH" synth:random:$p --points $spoints $scommon
        bp=$spoints
        [ $p = 1000 ] && bp=$brute1k
        [ $p = 10000 ] && bp=$brute10k
        row scaling brute "brute force" synth:random:$p --brute --points $bp $scommon
    done
    row other clip "default" synth:mixed $common
    row other clip "default" synth:sphere $common
}

# --- tables ------------------------------------------------------------------
md=$out/distance.md.tmp
label() {
    case $1 in
        clip) echo "Bezier clipping" ;;
        clip-brute) echo "Bezier clipping, no BVH" ;;
        newton) echo "Newton from the BVH's patches" ;;
        sample) echo "dense sampling" ;;
        clip-rays) echo "Bezier clipping, points along rays" ;;
        seeded) echo "seeded Newton along rays, clipping fallback" ;;
        verified) echo "seeded, then the other patches clipped" ;;
        bvh) echo "Bezier clipping, BVH" ;;
        brute) echo "Bezier clipping, brute force" ;;
        *) echo "$1" ;;
    esac
}
# table GROUP: the Markdown rows of one group.
table() {
    awk -F, -v g="$1" 'NR > 1 && $1 == g' "$csv" | while IFS=, read -r _group model series setting args impl patches qps qcps _err eod wrong bpp load status note; do
        if [ "$status" != ok ]; then
            echo "| $model | $(label "$series") | $setting | \`$args\` | $load | $status ($note) | | | | | |"
        else
            us=$(awk -v q="$qps" 'BEGIN { printf "%.3g", 1e6 / q }')
            echo "| $model ($patches patches) | $(label "$series") ($impl) | $setting | \`$args\` | $load | $(si "$qps") | $(si "$qcps") | $us | $(g3 "$eod") | $wrong | $bpp |"
        fi
    done
}
head="| model | method | setting | arguments | load | queries/s (wall) | queries per CPU-second | us per query (wall) | max_abs_err / diagonal | wrong (> 1e-5 diag) | bytes per patch |
|---|---|---|---|---|---|---|---|---|---|---|"
{
    echo "The points are half uniform in the model's box inflated by 10% of its diagonal on every side, half"
    echo "within 5% of the diagonal of the surface (fixed seed). \`queries/s\` is wall time over the batched kernel"
    echo "runs after a warm-up run; the error is against the host double reference on the \`--check\` points,"
    echo "as a fraction of the model's bounding-box diagonal; \`wrong\` counts checked points off by more than"
    echo "1e-5 of the diagonal. The \`32-step rays\` rows query points in 32-step sequences along rays"
    echo "(\`--rays 32\`), the order in which a ray march asks them; seeded queries start from the previous"
    echo "answer of their sequence, and trust a Newton answer only closer to the surface than the hint radius"
    echo "(the renderer uses the shell's softness): farther out, or when Newton fails, clipping answers."
    echo
    echo "### Methods on the 32-patch bicubic teapot"
    echo
    echo "Command: \`$bench_shown distance ARGUMENTS\`, with the arguments of each row."
    echo
    echo "$head"
    table teapot
    echo
    echo "The Pareto front (no other row both faster and at most as far off), in order of error:"
    awk -F, 'NR > 1 && $1 == "teapot" && $15 == "ok" && $11 + 0 > 0 { print $11 "," $8 "," $3 "," $4 }' "$csv" | pareto_max |
        awk -F, '{ printf "%s%s, %s (%.3g of the diagonal at %.3g k queries/s)", sep, $3, $4, $1, $2 / 1e3; sep = "; " } END { if (NR == 0) printf "(no rows)"; print "" }'
    echo
    echo "### Scaling with the patch count (synth:random:P, unit-square bicubic patches)"
    echo
    echo "Command: \`$bench_shown distance ARGUMENTS\`, with the arguments of each row."
    echo
    echo "$head"
    table scaling
    echo
    echo "### Other models (synth:mixed: 6 patches of degrees 1x1 to 7x7; synth:sphere: 8 octants)"
    echo
    echo "$head"
    table other
} > "$md"

# --- plot data -----------------------------------------------------------------
plot=$out/distance-plot.csv.tmp
front=$out/distance-front.csv.tmp
scaling=$out/distance-scaling.csv.tmp
awk -F, 'NR > 1 && $1 == "teapot" && $15 == "ok" && $11 + 0 > 0 { print $11 "," $8 "," $3 "," $4 }' "$csv" > "$plot"
pareto_max < "$plot" > "$front"
# patches, microseconds per query with the BVH, by brute force
awk -F, 'NR > 1 && $1 == "scaling" && $15 == "ok" && $8 + 0 > 0 {
        p = $7 + 0; us[p "," $3] = 1e6 / $8; if (!(p in seen)) { seen[p] = 1; order[++n] = p } }
    END { for (i = 1; i <= n; i++) { p = order[i]; print p "," us[p ",bvh"] "," us[p ",brute"] } }' "$csv" > "$scaling"
publish "$plot" "$out/distance-plot.csv"
publish "$front" "$out/distance-front.csv"
publish "$scaling" "$out/distance-scaling.csv"
publish "$csv" "$out/distance.csv"
publish "$md" "$out/distance.md"
exit "$failed"
