#!/bin/sh
# The hypertexture goal (issue 12), measured (`irid-bench converge`): the
# beetle (its elytra marched) at 640x480, and the seashell and the plates
# turned into hypertextures (--force-march) at 640x360, rendered whole at
# several samples per pixel, marched and exact, timed; the error is the mean
# CIEDE2000 over the object's pixels of a few windows against a
# high-sample reference of those windows alone. The summary gives the
# smallest spp that reaches mean CIEDE2000 <= 2, its time, and the
# marched / exact time at each spp.
# Usage: bench/converge.sh [--quick] BUILD_DIR OUT_DIR
# Writes OUT_DIR/converge.csv, OUT_DIR/converge-summary.csv and
# OUT_DIR/converge.md.
set -eu
# shellcheck source=bench/lib.sh
. "$(dirname "$0")/lib.sh"
bench_args "$@"

if [ "$quick" = 1 ]; then
    scenes="beetle:--width 48 --height 36 --spps 2,4 --ref-spp 16 --windows 2 --window 8
beetle-long:--width 48 --height 36 --spps 2,4 --ref-spp 16 --windows 2 --window 8
seashell:--width 48 --height 27 --spps 2,4 --ref-spp 16 --windows 2 --window 8 --force-march
plates-uniform:--width 48 --height 27 --spps 2,4 --ref-spp 16 --windows 2 --window 8 --force-march"
else
    scenes="beetle:--width 640 --height 480 --spps 64,72,80 --ref-spp 1024 --windows 8 --window 32 --samplers adaptive:1.5,sobol
beetle-long:--width 640 --height 480 --spps 64,72 --ref-spp 1024 --windows 8 --window 32 --samplers adaptive:1.5
seashell:--width 480 --height 270 --spps 16,32 --ref-spp 512 --windows 4 --window 32 --force-march --samplers sobol,independent
plates-uniform:--width 640 --height 360 --spps 16,64 --ref-spp 512 --windows 4 --window 32 --force-march"
fi
csv=$out/converge.csv.tmp
scsv=$out/converge-summary.csv.tmp
md=$out/converge.md.tmp
rows=$out/converge-rows.md.tmp
sums=$out/converge-sums.md.tmp
echo "scene,size,variant,sampler,spp,mean_spp,seconds,cpu_seconds,seconds_per_mpix_spp,mean_ciede2000_windows,window_object_pixels,steps_per_sample,queries_per_sample,clipped_share,exhausted,load" > "$csv"
echo "scene,size,sampler,windows,window,window_object_pixels,ref_spp,ref_seconds,ref_halves_ciede2000,ref_residual,goal_spp,goal_seconds,ratios" > "$scsv"
: > "$rows"
: > "$sums"
cmds=
failed=0
# CONVERGE_ONLY=beetle,seashell (optional): run only those scenes and take the
# others' rows from this OUT_DIR's earlier run (raw/converge-NAME.out and
# .rc), as the report's rerun notes say.
only=${CONVERGE_ONLY:-}
while IFS=: read -r name args; do
    if [ -n "$only" ] && ! printf ',%s,' "$only" | grep -q ",$name,"; then
        if [ ! -s "$out/raw/converge-$name.out" ]; then
            echo "converge: CONVERGE_ONLY leaves out $name, but $out/raw/converge-$name.out holds no earlier rows" >&2
            exit 1
        fi
        row_rc=$(cat "$out/raw/converge-$name.rc" 2>/dev/null || echo 0)
        row_load="(earlier run)"
        echo "bench: converge-$name: the earlier run's rows ($(date -u -r "$out/raw/converge-$name.out" '+%Y-%m-%d %H:%M UTC'))" >&2
    else
        # shellcheck disable=SC2086
        run_row "converge-$name" "$irid_bench" converge "scenes/$name.json" $args
        echo "$row_rc" > "$out/raw/converge-$name.rc"
    fi
    cmds="$cmds
- \`$bench_shown converge scenes/$name.json $args\`"
    win=; nwin=; ref_spp=; ref_s=; halves=; resid=; refpix=; first_smp=
    while read -r l; do
        case $l in
            *" summary "*)
                gspp=$(kv goal_spp "$l"); gs=$(kv goal_seconds "$l"); size=$(kv size "$l"); smp=$(kv sampler "$l")
                ratios=$(printf '%s\n' "$l" | tr ' ' '\n' | sed -n 's/^ratio_spp\([0-9]*\)=\(.*\)/\1: \2/p' | paste -sd ';' - | sed 's/;/; /g')
                # the exact rows are rendered with the first sampler only: no ratio for the others
                [ -z "${first_smp:-}" ] && first_smp=$smp
                [ "$smp" = "$first_smp" ] || ratios="- (the exact rows use $first_smp)"
                echo "$name,$size,$smp,$nwin,$win,$refpix,$ref_spp,$ref_s,$halves,$resid,$gspp,$gs,$(cell "$ratios")" >> "$scsv"
                echo "| $name | $size | $smp | $nwin x ${win}x$win | $refpix | $ref_spp | $ref_s | $halves | $resid | $gspp | $gs | $ratios |" >> "$sums"
                ;;
            *variant=reference*)
                ref_spp=$(kv spp "$l"); ref_s=$(kv seconds "$l"); halves=$(kv ref_halves_ciede2000 "$l")
                resid=$(kv ref_residual "$l"); refpix=$(kv window_object_pixels "$l")
                nwin=$(kv windows "$l"); win=$(kv window "$l")
                ;;
            *variant=marched*|*variant=exact*)
                v=$(kv variant "$l"); size=$(kv size "$l"); spp=$(kv spp "$l"); s=$(kv seconds "$l")
                smp=$(kv sampler "$l"); mspp=$(kv mean_spp "$l")
                cpu=$(kv cpu_seconds "$l"); sm=$(kv seconds_per_mpix_spp "$l"); e=$(kv mean_ciede2000_windows "$l")
                px=$(kv window_object_pixels "$l"); st=$(kv steps_per_sample "$l"); q=$(kv queries_per_sample "$l")
                c=$(kv clipped_share "$l"); x=$(kv exhausted "$l"); ld=$(kv load "$l")
                shown=$e
                [ "$v" = exact ] && shown="($e)"
                echo "$name,$size,$v,$smp,$spp,$mspp,$s,$cpu,$sm,$e,$px,$st,$q,$c,$x,$ld" >> "$csv"
                echo "| $name | $size | $ld | $v | $smp | $spp | $mspp | $s | $cpu | $sm | $shown | $st | $q | $c | $x |" >> "$rows"
                ;;
        esac
    done < "$out/raw/converge-$name.out"
    if [ "$row_rc" -ne 0 ]; then
        failed=1
        why=$(first_err "$out/raw/converge-$name.err")
        echo "| $name | | $row_load | FAILED (exit $row_rc): $(cell "$why") | | | | | | | | | | | |" >> "$rows"
    fi
done <<EOF_SCENES
$scenes
EOF_SCENES
{
    echo "The goal (issue 12): the beetle at 640x480 reaches mean CIEDE2000 <= 2 over its own pixels against a"
    echo "converged reference in <= 120 s; marching costs at most 3x the exact intersection of the same patches"
    echo "(the seashell and the plates, marched, at most 2x). \`beetle-long\` is the beetle with the elytra issue 12"
    echo "was written against (48 long narrow strips whose boxes overlap widely: scenes/beetle-long.json), under the"
    echo "same goal. Each scene is rendered whole at each spp with its"
    echo "own settings (\`marched\`: the march as \`irid render\` does it) and with every hypertexture removed"
    echo "(\`exact\`: the same patches intersected exactly), timed with the kernel program already built (the"
    echo "cached program's load and the scene's upload are counted, as \`irid render\` pays them). The error is"
    echo "the mean CIEDE2000 over the object's pixels of K windows (placed with a fixed seed where the object"
    echo "covers at least 75% of the window) against a reference of those windows alone at \`ref spp\`, two"
    echo "independent halves with their own seeds; for \`exact\` (in parentheses) it measures another surface"
    echo "(no hypertexture), so only its time compares. \`ref residual\` estimates how far the reference itself is"
    echo "from converged (the halves' mean difference / 2): a row's error includes it, roughly in quadrature."
    echo "\`sampler\`: the frames' samples (docs/renderer.md): \`sobol\` (the default), \`independent\` (a hash per"
    echo "draw, as before the Sobol sampler), \`adaptive:E\` (Sobol, render.adaptive.error E, min_spp 16; spp is then"
    echo "the most a pixel gets, and \`mean spp\` what the frame took). The exact rows use the first sampler; the"
    echo "reference uses the scene's (Sobol)."
    echo
    echo "| scene | size | sampler | windows | object pixels | ref spp | ref seconds | ref halves' CIEDE2000 | ref residual | smallest spp with error <= 2 | its seconds | marched / exact seconds at each spp |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
    cat "$sums"
    echo
    echo "| scene | size | load | variant | sampler | spp | mean spp | seconds | CPU seconds | s/Mpix/spp | mean CIEDE2000 (windows) | steps/sample | queries/sample | by clipping | out of steps |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    cat "$rows"
    echo
    echo "Commands:"
    echo "$cmds"
} > "$md"
rm -f "$rows" "$sums"
publish "$csv" "$out/converge.csv"
publish "$scsv" "$out/converge-summary.csv"
publish "$md" "$out/converge.md"
[ "$failed" -eq 0 ]
