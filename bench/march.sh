#!/bin/sh
# The hypertexture's cost against the surface it displaces (`irid-bench
# march`): for the beetle (its elytra marched) and for the seashell and the
# plates turned into hypertextures (--force-march), the exact intersection,
# the march before its levers (clipping at every query, patches not split,
# central-difference normals) and each lever added in turn, with the mean
# CIEDE2000 over the object's own pixels against a high-sample reference and
# the march's work per sample.
# Usage: bench/march.sh [--quick] BUILD_DIR OUT_DIR
# Writes OUT_DIR/march.csv and OUT_DIR/march.md.
set -eu
# shellcheck source=bench/lib.sh
. "$(dirname "$0")/lib.sh"
bench_args "$@"

if [ "$quick" = 1 ]; then
    scenes="beetle:--width 24 --height 18 --ref-spp 8 --spps 2
seashell:--width 24 --height 18 --ref-spp 8 --spps 2 --force-march
plates-uniform:--width 24 --height 14 --ref-spp 8 --spps 2 --force-march"
else
    scenes="beetle:--width 48 --height 36 --ref-spp 64 --spps 4,16,64
seashell:--width 48 --height 36 --ref-spp 64 --spps 4,16 --force-march
plates-uniform:--width 64 --height 36 --ref-spp 64 --spps 4,16 --force-march"
fi
csv=$out/march.csv.tmp
md=$out/march.md.tmp
echo "scene,size,variant,spp,seconds,seconds_per_mpix_spp,mean_ciede2000_object,steps_per_sample,queries_per_sample,clipped_share,exhausted,load" > "$csv"
{
    echo "Each scene is rendered at a reference (the scene's own settings, \`--ref-spp\` samples, another seed),"
    echo "then per setting, timed on the second of two runs. \`exact\`: every hypertexture removed, the same"
    echo "patches intersected exactly. \`clip\`: the march before its levers (Bezier clipping at every distance"
    echo "query, patches not split, normals by central differences). \`split\`: long patches split into pieces"
    echo "with tight boxes. \`split+seeded\`: queries seeded by the previous step. \`default\`: also the"
    echo "chain-rule normal, i.e. what \`irid render\` does. The error is the mean CIEDE2000 over the object's own"
    echo "pixels (those where the reference differs from the scene without its objects by more than 0.5); for"
    echo "\`exact\` it measures the surface without its hypertexture, so only its time is comparable."
    echo "\`s/Mpix/spp\` is seconds per million pixel-samples: time scales with it at a given spp, so a row"
    echo "predicts a larger image (640x480 at 64 spp is 19.7 Mpix-spp)."
    echo
    echo "| scene | size | load | setting | spp | seconds | s/Mpix/spp | mean CIEDE2000 (object) | steps/sample | queries/sample | by clipping | out of steps |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
} > "$md"
cmds=
failed=0
while IFS=: read -r name args; do
    # shellcheck disable=SC2086
    run_row "march-$name" "$irid_bench" march "scenes/$name.json" $args
    cmds="$cmds
- \`$bench_shown march scenes/$name.json $args\`"
    while read -r l; do
        case $l in *variant=*) ;; *) continue ;; esac
        v=$(kv variant "$l")
        [ "$v" = reference ] && continue
        size=$(kv size "$l"); spp=$(kv spp "$l"); s=$(kv seconds "$l"); sm=$(kv seconds_per_mpix_spp "$l")
        e=$(kv mean_ciede2000_object "$l"); st=$(kv steps_per_sample "$l"); q=$(kv queries_per_sample "$l")
        c=$(kv clipped_share "$l"); x=$(kv exhausted "$l")
        echo "$name,$size,$v,$spp,$s,$sm,$e,$st,$q,$c,$x,$row_load" >> "$csv"
        echo "| $name | $size | $row_load | $v | $spp | $s | $sm | $e | $st | $q | $c | $x |" >> "$md"
    done < "$out/raw/march-$name.out"
    if [ "$row_rc" -ne 0 ]; then
        failed=1
        why=$(first_err "$out/raw/march-$name.err")
        echo "| $name | | $row_load | FAILED (exit $row_rc): $(cell "$why") | | | | | | | | |" >> "$md"
    fi
done <<EOF_SCENES
$scenes
EOF_SCENES
{
    echo
    echo "Commands:"
    echo "$cmds"
} >> "$md"
publish "$csv" "$out/march.csv"
publish "$md" "$out/march.md"
[ "$failed" -eq 0 ]
