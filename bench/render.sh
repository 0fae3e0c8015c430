#!/bin/sh
# Rendering: time against mean CIEDE2000 from a high-sample reference of the
# same scene, for every setting `irid-bench render` prints (samples per pixel,
# wavelengths, march step, normal method, exact against marched intersection,
# and any variant the binary adds).
# Usage: bench/render.sh [--quick] BUILD_DIR OUT_DIR
# Writes OUT_DIR/render.csv (all rows), render-plot.csv and render-front.csv
# (per scene, for bench/plots/render.gp) and OUT_DIR/render.md.
set -eu
# shellcheck source=bench/lib.sh
. "$(dirname "$0")/lib.sh"
bench_args "$@"

# scene, then its arguments (the beetle is ray marched and far slower).
if [ "$quick" = 1 ]; then
    scenes="plates-uniform:--width 32 --height 18 --ref-spp 32 --quick
seashell:--width 32 --height 18 --ref-spp 32 --quick
beetle:--width 8 --height 6 --ref-spp 8 --quick"
else
    scenes="plates-uniform:--width 96 --height 54 --ref-spp 64
seashell:--width 96 --height 54 --ref-spp 64
beetle:--width 40 --height 30 --ref-spp 8"
fi

csv=$out/render.csv.tmp
md=$out/render.md.tmp
echo "scene,size,variant,spp,wavelengths,seconds,mean_ciede2000,load,status,note" > "$csv"
{
    echo "Each scene is rendered once at the reference setting (the \`--ref-spp\` samples per pixel and 64"
    echo "wavelengths), then at each setting (4 samples per pixel and 32 wavelengths unless the setting says"
    echo "otherwise); the error is the mean CIEDE2000 over pixels against the reference. Every setting is"
    echo "rendered twice and the second run timed, so kernel builds are not counted. \`intersect=marched\`"
    echo "renders the same unmodulated objects as hypertextures with H = D and ray marches them. The load is"
    echo "read once before each scene's command."
    echo
    echo "| scene | arguments | load | setting | samples per pixel | wavelengths | seconds | mean CIEDE2000 vs reference |"
    echo "|---|---|---|---|---|---|---|---|"
} > "$md"
cmds=

failed=0
while IFS=: read -r name args; do
    # shellcheck disable=SC2086
    run_row "render-$name" "$irid_bench" render "scenes/$name.json" $args
    cmds="$cmds
- \`$bench_shown render scenes/$name.json $args\`"
    nrows=0
    while read -r l; do
        case $l in *variant=*) ;; *) continue ;; esac
        v=$(kv variant "$l"); spp=$(kv spp "$l"); wl=$(kv wavelengths "$l")
        s=$(kv seconds "$l"); e=$(kv mean_ciede2000 "$l"); size=$(kv size "$l")
        echo "$name,$size,$v,$spp,$wl,$s,$e,$row_load,ok," >> "$csv"
        echo "| $name ($size) | \`$args\` | $row_load | $v | $spp | $wl | $s | ${e:-(reference)} |" >> "$md"
        nrows=$((nrows + 1))
    done < "$out/raw/render-$name.out"
    if [ "$row_rc" -ne 0 ]; then
        failed=1
        why=$(first_err "$out/raw/render-$name.err")
        echo "$name,,,,,,,$row_load,FAILED,exit $row_rc: $(cell "$why")" >> "$csv"
        echo "| $name | \`$args\` | $row_load | FAILED (exit $row_rc after $nrows settings): $(cell "$why") | | | | |" >> "$md"
    fi
done <<EOF_SCENES
$scenes
EOF_SCENES
{
    echo
    echo "Commands:"
    echo "$cmds"
    echo
    echo "The Pareto front per scene (no other setting both faster and at most as far off), in order of error:"
} >> "$md"

plot=$out/render-plot.csv.tmp
front=$out/render-front.csv.tmp
# error, seconds, setting, scene (the reference itself has no error)
awk -F, 'NR > 1 && $9 == "ok" && $7 != "" { print $7 "," $6 "," $3 "," $1 }' "$csv" > "$plot"
: > "$front"
for name in $(printf '%s\n' "$scenes" | cut -d: -f1); do
    awk -F, -v s="$name" '$4 == s' "$plot" | pareto_min > "$front.one"
    cat "$front.one" >> "$front"
    echo "- $name: $(awk -F, '{ printf "%s%s (%.3g at %.3g s)", sep, $3, $1, $2; sep = "; " } END { if (NR == 0) printf "(no rows)" }' "$front.one")" >> "$md"
done
rm -f "$front.one"

publish "$plot" "$out/render-plot.csv"
publish "$front" "$out/render-front.csv"
publish "$csv" "$out/render.csv"
publish "$md" "$out/render.md"
exit "$failed"
