#!/bin/sh
# Mitsuba 3 as a peer (issue 13, item 6): the Fig. 6(a) plates and the seashell
# rendered by irid and by Mitsuba 3 (llvm_ad_spectral, a Python BSDF of irid's
# film over irid's bases: bench/mitsuba/), the same scene, size and spp,
# interleaved in one run; time (wall and CPU) against the mean CIEDE2000 from
# one shared reference (irid at high spp), the agreement of the converged
# images, and irid's CPU time over Mitsuba's at equal error.
# Usage: bench/mitsuba.sh [--quick] BUILD_DIR OUT_DIR
# Writes OUT_DIR/mitsuba.md, OUT_DIR/mitsuba.csv (the rows, for the plot) and
# OUT_DIR/mitsuba-ratio.csv. Mitsuba lives in BUILD_DIR/mitsuba-venv (made on
# first use by a full run, with bench/mitsuba/requirements.txt); when it cannot
# be installed or does not run, the section says why and the family exits 0.
# --quick renders tiny images, and only when the venv already exists.
set -eu
# shellcheck source=bench/lib.sh
. "$(dirname "$0")/lib.sh"
bench_args "$@"

venv=$build/mitsuba-venv
py=$venv/bin/python
md=$out/mitsuba.md.tmp
csv=$out/mitsuba.csv.tmp
rcsv=$out/mitsuba-ratio.csv.tmp
echo "scene,size,renderer,spp,seconds,cpu_seconds,mean_ciede2000,load" > "$csv"
echo "scene,irid_spp,mean_ciede2000,irid_cpu_seconds,mitsuba_cpu_seconds,ratio,how" > "$rcsv"
: > "$md"

if [ "$quick" = 1 ]; then
    scenes="plates-uniform:--width 64 --height 36 --spps 4,16 --ref-spp 32 --tess 16
seashell:--width 48 --height 36 --spps 4 --mitsuba-spps 16 --ref-spp 16 --tess 16"
else
    scenes="plates-uniform:--width 640 --height 360 --spps 4,16,64 --mitsuba-spps 256 --ref-spp 256 --tess 96
seashell:--width 320 --height 240 --spps 4,16,64 --mitsuba-spps 256 --ref-spp 256 --tess 96"
fi

intro() {
    echo "irid against Mitsuba 3 on the same scenes (issue 13, item 6): the Fig. 6(a) plates"
    echo "(\`scenes/plates-uniform.json\`) and the seashell (\`scenes/seashell.json\`), with the same camera, lights,"
    echo "environment, size and samples per pixel in both, rendered interleaved (irid, then Mitsuba, per spp)"
    echo "in one run. Mitsuba renders them through \`bench/mitsuba/\`: a Python \`mi.BSDF\` of irid's multilayer"
    echo "film (complex indices per wavelength, the Airy recurrence for s and p, the materials and presets of"
    echo "irid's library, the modulation chains with Perlin's noise) over irid's bases (black, diffuse with the"
    echo "film's underside interreflection, clear slab), irid's GGX roughness, irid's gradient sky and sphere"
    echo "light as Python emitters, the .bpt patches tessellated into meshes (with the patches' normals and"
    echo "(u, v)); its own path tracer (\`path\`, next-event estimation with MIS), its \`ldsampler\` (a"
    echo "(0,2)-sequence, so spp are powers of 4) and its 4 importance-sampled wavelengths per sample. irid"
    echo "renders with the scene's settings (its wavelengths per sample, 32 stratified for the plates, 16 drawn by the CIE observer for the seashell; both branches of the first hit traced, at later hits the branch not taken probed for the light beyond it, docs/renderer.md). The error is the mean"
    echo "CIEDE2000 over all pixels against one reference, irid at \`ref spp\` as two halves with seeds of"
    echo "their own (the rows use the scene's seed); \`ref residual\` = the halves' mean CIEDE2000 / 2, roughly"
    echo "the reference's own error, which every row's error includes in quadrature. Times: irid's are its"
    echo "whole \`irid render\` process (kernel program from the cache; wall, and CPU of the process with its"
    echo "threads), Mitsuba's its \`mi.render\` call in a process that has loaded the scene (CPU of the process"
    echo "during the call; a render that compiled a kernel is rendered again and the second one timed)."
    echo "Both use both cores, under \`nice\` as the whole bench runs."
    echo
}

why=
# Mitsuba: the venv (made by a full run when missing), Dr.Jit's LLVM
if [ ! -x "$py" ] || ! "$py" -c 'import mitsuba, drjit, numpy' > /dev/null 2>&1; then
    if [ "$quick" = 1 ]; then
        why="quick mode does not install Mitsuba: \`$venv\` is missing (a full \`make bench\` or \`bench/mitsuba.sh BUILD_DIR OUT_DIR\` makes it)"
    else
        echo "bench: installing Mitsuba 3 into $venv" >&2
        if python3 -m venv "$venv" > "$out/raw/mitsuba-venv.log" 2>&1 &&
           timeout 900 "$venv/bin/pip" install -q -r bench/mitsuba/requirements.txt >> "$out/raw/mitsuba-venv.log" 2>&1 &&
           "$py" -c 'import mitsuba, drjit, numpy' >> "$out/raw/mitsuba-venv.log" 2>&1; then
            :
        else
            why="Mitsuba 3 could not be installed into \`$venv\` (\`pip install -r bench/mitsuba/requirements.txt\`): $(cell "$(tail -n 1 "$out/raw/mitsuba-venv.log")")"
        fi
    fi
fi
# Dr.Jit's LLVM backend loads libLLVM at run time. Debian 12's libLLVM-15 makes
# it abort ("LLVM ERROR: Cannot select: ... fminimum"); its libllvm19 package
# (bookworm main, 1:19.1.7; tools/install-deps.sh installs it) works. An
# explicit DRJIT_LIBLLVM_PATH wins.
if [ -z "$why" ] && [ -z "${DRJIT_LIBLLVM_PATH:-}" ]; then
    for l in /usr/lib/x86_64-linux-gnu/libLLVM.so.19.1 /usr/lib/x86_64-linux-gnu/libLLVM-19.so \
             /usr/lib/llvm-19/lib/libLLVM.so.1 /usr/lib/llvm-19/lib/libLLVM-19.so; do
        if [ -e "$l" ]; then DRJIT_LIBLLVM_PATH=$l; break; fi
    done
    if [ -z "${DRJIT_LIBLLVM_PATH:-}" ]; then
        why="no libLLVM 19 found (Debian: \`apt-get install libllvm19\`, which tools/install-deps.sh does; Debian 12's libLLVM-15 crashes Dr.Jit); set DRJIT_LIBLLVM_PATH to another LLVM that Dr.Jit accepts"
    fi
fi
[ -n "${DRJIT_LIBLLVM_PATH:-}" ] && export DRJIT_LIBLLVM_PATH
# a crash of Dr.Jit or Mitsuba shows here, before any timing
if [ -z "$why" ]; then
    run_row mitsuba-check "$py" bench/mitsuba/peer.py --scene scenes/plates-uniform.json --irid "$irid" \
        --work "$out/raw/mitsuba-work" --check-only
    if [ "$row_rc" -ne 0 ]; then
        why="Mitsuba 3 does not run here (\`bench/mitsuba/peer.py --check-only\` exited $row_rc): $(cell "$(grep -v '^ *$' "$out/raw/mitsuba-check.err" | grep -i -m 1 -E 'error|peer.py|abort|cannot' || first_err "$out/raw/mitsuba-check.err")")"
    fi
fi

if [ -n "$why" ]; then
    echo "bench: mitsuba: not available: $why" >&2
    {
        intro
        echo "**Mitsuba 3 not available**: $why. The other families are not affected."
        echo
    } >> "$md"
    publish "$csv" "$out/mitsuba.csv"
    publish "$rcsv" "$out/mitsuba-ratio.csv"
    publish "$md" "$out/mitsuba.md"
    exit 0
fi

setup=$(grep "kind=setup" "$out/raw/mitsuba-check.out" | tail -n 1)
rows=$out/mitsuba-rows.md.tmp
agree=$out/mitsuba-agree.md.tmp
ratios=$out/mitsuba-ratios.md.tmp
refs=$out/mitsuba-refs.md.tmp
: > "$rows"; : > "$agree"; : > "$ratios"; : > "$refs"; : > "$refs.notes"
mi_failed=
cmds=
failed=0
while IFS=: read -r name args; do
    # shellcheck disable=SC2086
    run_row "mitsuba-$name" "$py" bench/mitsuba/peer.py --scene "scenes/$name.json" --irid "$irid" \
        --work "$out/raw/mitsuba-work" $args
    cmds="$cmds
- \`DRJIT_LIBLLVM_PATH=$DRJIT_LIBLLVM_PATH $(echo "$venv" | sed "s|^$root/||")/bin/python bench/mitsuba/peer.py --scene scenes/$name.json --irid $irid_shown --work DIR $args\`"
    while read -r l; do
        case $l in
            *kind=row*)
                r=$(kv renderer "$l"); sz=$(kv size "$l"); spp=$(kv spp "$l"); s=$(kv seconds "$l")
                c=$(kv cpu_seconds "$l"); e=$(kv mean_ciede2000 "$l"); ld=$(kv load "$l")
                echo "$name,$sz,$r,$spp,$s,$c,$e,$ld" >> "$csv"
                echo "| $name | $sz | $ld | $r | $spp | $(g3 "$s") | $(g3 "$c") | $e |" >> "$rows"
                ;;
            *kind=reference*)
                echo "| $name | $(kv size "$l") | $(kv load "$l") | $(kv spp "$l") ($(kv seeds "$l")) | $(g3 "$(kv seconds "$l")") | $(g3 "$(kv cpu_seconds "$l")") | $(kv halves_ciede2000 "$l") | $(kv residual "$l") |" >> "$refs"
                ;;
            *kind=agreement*)
                echo "| $name | $(kv size "$l") | $(kv mitsuba_spp "$l") | $(kv irid_spp "$l") | $(kv mean_ciede2000 "$l") | $(kv block8_ciede2000 "$l") | $(kv irid_halves_block8_ciede2000 "$l") | $(kv mean_Y_mitsuba "$l") / $(kv mean_Y_irid "$l") = $(kv mean_Y_ratio "$l") |" >> "$agree"
                ;;
            *kind=equal_error*)
                echo "$name,$(kv irid_spp "$l"),$(kv mean_ciede2000 "$l"),$(kv irid_cpu_seconds "$l"),$(kv mitsuba_cpu_seconds "$l"),$(kv ratio "$l"),$(kv how "$l")" >> "$rcsv"
                echo "| $name | $(kv irid_spp "$l") | $(kv mean_ciede2000 "$l") | $(g3 "$(kv irid_cpu_seconds "$l")") | $(g3 "$(kv mitsuba_cpu_seconds "$l")") | **$(kv ratio "$l")** | $(kv how "$l") |" >> "$ratios"
                ;;
            *kind=mitsuba_scene*)
                echo "- $name: $(kv triangles "$l") triangles in Mitsuba (the patches at \`--tess\` segments a side; flat plates at 4)." >> "$refs.notes"
                ;;
        esac
    done < "$out/raw/mitsuba-$name.out"
    if [ "$row_rc" -ne 0 ]; then
        msg=$(cell "$(grep -m 1 'peer.py' "$out/raw/mitsuba-$name.err" || first_err "$out/raw/mitsuba-$name.err")")
        if grep -q 'irid render failed\|irid film failed\|checks failed' "$out/raw/mitsuba-$name.err"; then
            failed=1
            echo "| $name | | $row_load | FAILED (exit $row_rc): $msg | | | | |" >> "$rows"
        else # Mitsuba's side: said, and the bench goes on
            echo "| $name | | $row_load | Mitsuba stopped (exit $row_rc): $msg | | | | |" >> "$rows"
            mi_failed="$mi_failed
- $name: Mitsuba stopped (exit $row_rc): $msg (\`$out/raw/mitsuba-$name.err\`)"
        fi
    fi
done <<EOF_SCENES
$scenes
EOF_SCENES

{
    intro
    if [ -n "$mi_failed" ]; then
        echo "**Mitsuba did not finish every scene** (the rows below stop there; the family still exits 0):"
        echo "$mi_failed"
        echo
    fi
    echo "Setup: Mitsuba $(kv mitsuba "$setup"), Dr.Jit $(kv drjit "$setup"), variant \`$(kv variant "$setup")\`, LLVM \`$(kv llvm "$setup")\` (\`DRJIT_LIBLLVM_PATH=$DRJIT_LIBLLVM_PATH\`), Python $(kv python "$setup")."
    echo "Checks before any render: CIEDE2000 within $(kv ciede2000_vs_sharma "$setup") of Sharma, Wu & Dalal's test pairs;"
    echo "the NumPy film within $(kv film_numpy_vs_irid_reference "$setup") of \`irid film --reference\` (nacre and buprestid at 0, 40, 75"
    echo "degrees, R and T); Mitsuba's float film (the BSDF's code) within $(kv film_mitsuba_vs_numpy "$setup") of the NumPy one;"
    echo "Mitsuba's XYZ put on irid's scale by a render of a uniform D65 sky (factor $(kv mitsuba_y_scale "$setup"); the white"
    echo "then within $(kv mitsuba_white_err "$setup") of irid's D65 white)."
    [ -s "$refs.notes" ] && cat "$refs.notes"
    echo
    echo "**Equal error**: irid's CPU seconds over Mitsuba's at irid's error, Mitsuba's CPU time read off its"
    echo "rows by log-log interpolation in the error (extrapolated along its two nearest rows where irid's"
    echo "error lies outside Mitsuba's range). The goal of issue 13 is a ratio of at most 0.5 on both scenes."
    echo
    echo "| scene | irid spp | mean CIEDE2000 | irid CPU s | Mitsuba CPU s at that error | irid / Mitsuba | how |"
    echo "|---|---|---|---|---|---|---|"
    cat "$ratios"
    echo
    echo "**Agreement** of the converged images: Mitsuba's highest-spp row against the irid reference, per pixel"
    echo "(noise included) and over the means of 8x8-pixel blocks (noise mostly averaged out; what is left"
    echo "compares with the same figure between the reference's two halves)."
    echo
    echo "| scene | size | Mitsuba spp | irid spp | mean CIEDE2000 | 8x8-block means' CIEDE2000 | irid halves' 8x8-block CIEDE2000 | mean Y, Mitsuba / irid |"
    echo "|---|---|---|---|---|---|---|---|"
    cat "$agree"
    echo
    echo "The reference:"
    echo
    echo "| scene | size | load | spp (seeds) | seconds | CPU seconds | halves' mean CIEDE2000 | ref residual |"
    echo "|---|---|---|---|---|---|---|---|"
    cat "$refs"
    echo
    echo "Every row, in the order rendered:"
    echo
    echo "| scene | size | load | renderer | spp | seconds | CPU seconds | mean CIEDE2000 |"
    echo "|---|---|---|---|---|---|---|---|"
    cat "$rows"
    echo
    echo "Differences of the model that remain (bench/README.md, \"Mitsuba 3\"): Mitsuba's \`max_depth\` is"
    echo "irid's, so it lacks the lights' direct term at the last of irid's hits; the meshes' flat triangles"
    echo "with interpolated normals stand for the exact patches; Mitsuba samples 360-830 nm and irid's spectra"
    echo "are 0 outside 380-780 nm."
    echo
    echo "Commands (run by \`bench/mitsuba.sh\`; the venv from \`bench/mitsuba/requirements.txt\`):"
    echo "$cmds"
} >> "$md"
rm -f "$rows" "$agree" "$ratios" "$refs" "$refs.notes"
publish "$csv" "$out/mitsuba.csv"
publish "$rcsv" "$out/mitsuba-ratio.csv"
publish "$md" "$out/mitsuba.md"
[ "$failed" -eq 0 ]
