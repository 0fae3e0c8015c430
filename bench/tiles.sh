#!/bin/sh
# Tiles (issue 15): the plates and the beetle cut into 1, 2, 4 and 8 pieces
# (`irid render --tile I/N`, the fixed split a Slurm job array renders:
# tools/slurm/render-array.sh) and merged (`irid merge`), on this machine,
# one piece after another, each process timed from start to exit.  Per split:
# the slowest piece and the merge (what N nodes would take, one piece each),
# the sum of the pieces (what the cluster spends), and each piece's overhead,
# its time not spent rendering: process start and exit, OpenCL set-up,
# scene load, the kernel program (loaded from the cache), the output, as
# `irid --verbose render` times them (its "timing:" and "render.cl loaded
# from kernel cache" lines, host/cli/cmd_render.c, host/cl/cl_runtime.c).
# Every merge is compared with the one-shot render, byte for byte (cmp).
# Then what the compiled-kernel cache saves: the middle piece of the 8 with
# both caches empty (irid's programs and PoCL's kernels below it), with
# irid's program cache only (PoCL's empty: a node whose PoCL cache is not
# shared), and warm.  Quick mode: smaller images and no empty-cache rows
# (a cold program build takes tens of seconds whatever the image size).
# The split rows use the caller's kernel cache (IRID_CACHE_DIR, as every
# benchmark does) after one untimed warm-up piece; the empty-cache rows use
# fresh folders below OUT_DIR, removed afterwards.
# Usage: bench/tiles.sh [--quick] BUILD_DIR OUT_DIR
# Writes OUT_DIR/tiles.csv, OUT_DIR/tiles-overhead.csv, OUT_DIR/tiles-cache.csv
# and OUT_DIR/tiles.md.
set -eu
# shellcheck source=bench/lib.sh
. "$(dirname "$0")/lib.sh"
bench_args "$@"

# scene:width:height:spp
if [ "$quick" = 1 ]; then
    scenes="plates-uniform:96:54:4 beetle:40:30:2"
    cold=0 reps=1
else
    scenes="plates-uniform:320:180:4 beetle:160:120:4"
    cold=1 reps=3
fi
splits="1 2 4 8"
work=$out/tiles-work
rm -rf "$work"
mkdir -p "$work"

now_ms() { date +%s%N | cut -c1-13; }

# piece NAME ENV... -- ARGS...: runs `env ENV... irid --verbose ARGS...` with
# its output in raw/NAME.*, timed; sets p_rc, p_wall, p_render, p_kernel,
# p_scene, p_cl, p_output (milliseconds) and p_how (compiled / cache).
piece() {
    _n=$1; shift
    _env=
    while [ "$1" != -- ]; do _env="$_env $1"; shift; done
    shift
    printf '%s\n' "${_env# } $irid --verbose $*" > "$out/raw/$_n.cmd"
    _t0=$(now_ms)
    p_rc=0
    # shellcheck disable=SC2086
    env $_env "$irid" --verbose "$@" < /dev/null > "$out/raw/$_n.out" 2> "$out/raw/$_n.err" || p_rc=$?
    p_wall=$(($(now_ms) - _t0))
    _l=$(grep -m 1 '^irid: timing:' "$out/raw/$_n.err" || true)
    p_scene=$(printf '%s\n' "$_l" | sed -n 's/.*scene load \([0-9.]*\) ms.*/\1/p')
    p_cl=$(printf '%s\n' "$_l" | sed -n 's/.*OpenCL set-up \([0-9.]*\) ms.*/\1/p')
    p_render=$(printf '%s\n' "$_l" | sed -n 's/.*, render \([0-9.]*\) ms.*/\1/p')
    p_output=$(printf '%s\n' "$_l" | sed -n 's/.*output \([0-9.]*\) ms.*/\1/p')
    # every program the piece built or loaded ("X.cl compiled in T ms", "X.cl loaded from kernel cache in T ms")
    p_kernel=$(awk '/^irid: [a-z_]*\.cl (compiled|loaded from kernel cache) in [0-9.]+ ms/ {
                        match($0, / in [0-9.]+ ms/); s += substr($0, RSTART + 4, RLENGTH - 7) }
                    END { print s + 0 }' "$out/raw/$_n.err")
    p_how=cache
    grep -q '^irid: [a-z_]*\.cl compiled in' "$out/raw/$_n.err" && p_how=compiled
    if [ "$p_rc" -eq 0 ] && [ -z "$p_render" ]; then
        p_rc=99 # no timing line: this irid cannot be measured here
        echo "no 'irid: timing:' line on stderr (an irid without it?)" >> "$out/raw/$_n.err"
    fi
    echo "bench: $_n rc=$p_rc wall=${p_wall}ms render=${p_render}ms kernel=${p_kernel}ms ($p_how)" >&2
}
# best_piece NAME ENV... -- ARGS...: piece, $reps times (NAME-r1, NAME-r2, ...);
# keeps the fastest run's figures (the machine is shared: the minimum is the
# steadiest), or the first failure
best_piece() {
    _bn=$1; shift
    _k=1 _b_wall=
    while [ $_k -le "$reps" ]; do
        piece "$_bn-r$_k" "$@"
        if [ "$p_rc" -ne 0 ]; then p_raw=$_bn-r$_k; return; fi
        if [ -z "$_b_wall" ] || [ "$p_wall" -lt "$_b_wall" ]; then
            _b_wall=$p_wall _b_render=$p_render _b_kernel=$p_kernel _b_scene=$p_scene _b_cl=$p_cl
            _b_output=$p_output _b_how=$p_how
        fi
        _k=$((_k + 1))
    done
    p_wall=$_b_wall p_render=$_b_render p_kernel=$_b_kernel p_scene=$_b_scene p_cl=$_b_cl
    p_output=$_b_output p_how=$_b_how p_raw=$_bn-r1
}
# s MS: milliseconds as seconds, 3 significant digits
s() { [ -n "${1:-}" ] && awk -v x="$1" 'BEGIN { printf "%.3g\n", x / 1000 }' || echo "-"; }
# ms MS: 3 significant digits, in milliseconds
ms() { [ -n "${1:-}" ] && awk -v x="$1" 'BEGIN { printf "%.3g\n", x }' || echo "-"; }
# fp X: a number for awk (a missing one is 0)
fp() { echo "${1:-0}"; }

csv=$out/tiles.csv.tmp
ocsv=$out/tiles-overhead.csv.tmp
ccsv=$out/tiles-cache.csv.tmp
md=$out/tiles.md.tmp
rows=$work/rows.md
orows=$work/orows.md
crows=$work/crows.md
echo "scene,size,spp,tiles,load,slowest_piece_s,sum_pieces_s,merge_s,slowest_plus_merge_s,speedup_vs_1,mean_overhead_s,overhead_share,same_bytes,status,note" > "$csv"
echo "scene,size,spp,pieces,opencl_ms,kernel_ms,scene_ms,output_ms,rest_ms,overhead_ms,render_ms,wall_ms" > "$ocsv"
echo "scene,size,spp,caches,load,wall_s,render_s,kernel_ms,kernel_how,vs_warm,status" > "$ccsv"
: > "$rows"; : > "$orows"; : > "$crows"
cmds=
failed=0
# the warm rows need the caller's cache on: IRID_CACHE_DIR=off makes every piece cold
cache_note=
case ${IRID_CACHE_DIR:-} in off|none) cache_note=" (IRID_CACHE_DIR=$IRID_CACHE_DIR: the kernel cache is off, so every piece compiles its programs)" ;; esac

for sc in $scenes; do
    name=${sc%%:*}; r=${sc#*:}; w=${r%%:*}; r=${r#*:}; h=${r%%:*}; spp=${r#*:}
    size=${w}x$h
    opts="--width $w --height $h --spp $spp"
    sfile=scenes/$name.json
    cmds="$cmds
- \`$irid_shown render $sfile -o ONE.exr $opts\`, \`$irid_shown --verbose render $sfile -o piece-I.exr $opts --tile I/N\` for I = 0 .. N-1, \`$irid_shown merge OUT.exr piece-0.exr ... piece-N-1.exr\`"

    # the empty-cache rows first (they cannot come after a warm run of the same folder)
    if [ "$cold" = 1 ]; then
        mid=4
        c=$work/cache-$name-cold
        rm -rf "$c"; mkdir -p "$c"
        l=$(load1)
        # shellcheck disable=SC2086
        piece "tiles-$name-cold" "IRID_CACHE_DIR=$c" "POCL_CACHE_DIR=$c/pocl" -- \
            render "$sfile" -o "$work/cold.exr" $opts --tile $mid/8
        cold_rc=$p_rc cold_wall=$p_wall cold_render=$p_render cold_kernel=$p_kernel cold_how=$p_how cold_load=$l
        c2=$work/cache-$name-irid
        rm -rf "$c2"; mkdir -p "$c2"
        cp "$c"/*.clbin "$c2"/ 2> /dev/null || true
        l=$(load1)
        # shellcheck disable=SC2086
        piece "tiles-$name-irid-cache" "IRID_CACHE_DIR=$c2" "POCL_CACHE_DIR=$c2/pocl" -- \
            render "$sfile" -o "$work/irid.exr" $opts --tile $mid/8
        ic_rc=$p_rc ic_wall=$p_wall ic_render=$p_render ic_kernel=$p_kernel ic_how=$p_how ic_load=$l
        l=$(load1)
        # shellcheck disable=SC2086
        piece "tiles-$name-warm" "IRID_CACHE_DIR=$c" "POCL_CACHE_DIR=$c/pocl" -- \
            render "$sfile" -o "$work/warm.exr" $opts --tile $mid/8
        wm_rc=$p_rc wm_wall=$p_wall wm_render=$p_render wm_kernel=$p_kernel wm_how=$p_how wm_load=$l
        rm -rf "$c" "$c2"
        for row in "cold:both empty (cold):$cold_rc:$cold_load:$cold_wall:$cold_render:$cold_kernel:$cold_how" \
                   "irid-cache:irid's programs only, PoCL's empty:$ic_rc:$ic_load:$ic_wall:$ic_render:$ic_kernel:$ic_how" \
                   "warm:both warm:$wm_rc:$wm_load:$wm_wall:$wm_render:$wm_kernel:$wm_how"; do
            raw=tiles-$name-${row%%:*}; r=${row#*:}
            what=${r%%:*}; r=${r#*:}
            rc=${r%%:*}; r=${r#*:}; l=${r%%:*}; r=${r#*:}; wall=${r%%:*}; r=${r#*:}
            rend=${r%%:*}; r=${r#*:}; kern=${r%%:*}; how=${r#*:}
            if [ "$rc" -eq 0 ]; then
                vs=$(ratio "$wall" "$wm_wall")
                [ "$how" = compiled ] && kwhat="built from source" || kwhat="loaded from the cache"
                echo "$name,$size,$spp,$what,$l,$(s "$wall"),$(s "$rend"),$(ms "$kern"),$how,$vs,ok" >> "$ccsv"
                echo "| $name ($size, $spp spp) | $what | $l | $(s "$wall") | $(s "$rend") | $(ms "$kern") ($kwhat) | $vs |" >> "$crows"
            else
                failed=1
                echo "$name,$size,$spp,$what,$l,,,,,,FAILED" >> "$ccsv"
                echo "| $name ($size, $spp spp) | $what | $l | FAILED (exit $rc): $(cell "$(first_err "$out/raw/$raw.err")") | | | |" >> "$crows"
            fi
        done
    fi

    # the one-shot render, and one untimed piece to warm the caller's cache
    # shellcheck disable=SC2086
    run_row "tiles-$name-one-shot" "$irid" render "$sfile" -o "$work/one.exr" $opts
    if [ "$row_rc" -ne 0 ]; then
        failed=1
        echo "$name,$size,$spp,,$row_load,,,,,,,,,FAILED,one-shot render exit $row_rc: $(cell "$(first_err "$out/raw/tiles-$name-one-shot.err")")" >> "$csv"
        echo "| $name ($size, $spp spp) | | $row_load | FAILED: the one-shot render exited $row_rc: $(cell "$(first_err "$out/raw/tiles-$name-one-shot.err")") | | | | | | | |" >> "$rows"
        continue
    fi
    # shellcheck disable=SC2086
    piece "tiles-$name-warmup" -- render "$sfile" -o "$work/warmup.exr" $opts --tile 0/8
    one_wall=
    osum_cl=0 osum_k=0 osum_sc=0 osum_o=0 osum_rest=0 osum_ov=0 osum_r=0 osum_w=0 on=0
    for n in $splits; do
        l=$(load1)
        slow=0 sum=0 ovsum=0 rc=0 list='' why=''
        i=0
        while [ $i -lt "$n" ]; do
            # shellcheck disable=SC2086
            best_piece "tiles-$name-$n-$i" -- render "$sfile" -o "$work/piece-$i.exr" $opts --tile $i/$n
            if [ "$p_rc" -ne 0 ]; then
                rc=$p_rc; why=$(first_err "$out/raw/$p_raw.err"); break
            fi
            [ "$p_wall" -gt "$slow" ] && slow=$p_wall
            sum=$((sum + p_wall))
            # overhead: the process's time less the rendering (render less its kernel program)
            ov=$(awk -v w="$p_wall" -v r="$(fp "$p_render")" -v k="$(fp "$p_kernel")" 'BEGIN { printf "%.1f\n", w - (r - k) }')
            ovsum=$(awk -v a="$ovsum" -v b="$ov" 'BEGIN { print a + b }')
            if [ "$n" = 8 ]; then
                osum_cl=$(awk -v a="$osum_cl" -v b="$(fp "$p_cl")" 'BEGIN { print a + b }')
                osum_k=$(awk -v a="$osum_k" -v b="$(fp "$p_kernel")" 'BEGIN { print a + b }')
                osum_sc=$(awk -v a="$osum_sc" -v b="$(fp "$p_scene")" 'BEGIN { print a + b }')
                osum_o=$(awk -v a="$osum_o" -v b="$(fp "$p_output")" 'BEGIN { print a + b }')
                osum_rest=$(awk -v a="$osum_rest" -v w="$p_wall" -v c="$(fp "$p_cl")" -v r="$(fp "$p_render")" \
                                -v sc="$(fp "$p_scene")" -v o="$(fp "$p_output")" 'BEGIN { print a + w - c - r - sc - o }')
                osum_ov=$(awk -v a="$osum_ov" -v b="$ov" 'BEGIN { print a + b }')
                osum_r=$(awk -v a="$osum_r" -v r="$(fp "$p_render")" -v k="$(fp "$p_kernel")" 'BEGIN { print a + r - k }')
                osum_w=$((osum_w + p_wall))
                on=$((on + 1))
            fi
            list="$list $work/piece-$i.exr"
            i=$((i + 1))
        done
        if [ "$rc" -ne 0 ]; then
            failed=1
            echo "$name,$size,$spp,$n,$l,,,,,,,,,FAILED,piece $i exit $rc: $(cell "$why")" >> "$csv"
            echo "| $name ($size, $spp spp) | $n | $l | FAILED: piece $i/$n exited $rc: $(cell "$why") | | | | | | | |" >> "$rows"
            continue
        fi
        merge='' mrc=0 k=1
        while [ $k -le "$reps" ] && [ "$mrc" -eq 0 ]; do
            rm -f "$work/merged.exr"
            t0=$(now_ms)
            # shellcheck disable=SC2086
            "$irid" merge "$work/merged.exr" $list < /dev/null > "$out/raw/tiles-$name-$n-merge.out" \
                2> "$out/raw/tiles-$name-$n-merge.err" || mrc=$?
            m=$(($(now_ms) - t0))
            echo "bench: tiles-$name-$n-merge rc=$mrc wall=${m}ms" >&2
            if [ -z "$merge" ] || [ "$m" -lt "$merge" ]; then merge=$m; fi
            k=$((k + 1))
        done
        if [ "$mrc" -ne 0 ]; then
            failed=1
            why=$(first_err "$out/raw/tiles-$name-$n-merge.err")
            echo "$name,$size,$spp,$n,$l,$(s $slow),$(s $sum),,,,,,,FAILED,merge exit $mrc: $(cell "$why")" >> "$csv"
            echo "| $name ($size, $spp spp) | $n | $l | $(s $slow) | $(s $sum) | FAILED: merge exited $mrc: $(cell "$why") | | | | | |" >> "$rows"
            continue
        fi
        same=yes
        cmp -s "$work/merged.exr" "$work/one.exr" || { same=NO; failed=1; }
        crit=$((slow + merge))
        [ -n "$one_wall" ] || one_wall=$crit
        speed=$(ratio "$one_wall" "$crit")
        mov=$(awk -v a="$ovsum" -v n="$n" 'BEGIN { print a / n }')
        share=$(awk -v a="$ovsum" -v b="$sum" 'BEGIN { if (b > 0) printf "%.0f%%\n", 100 * a / b; else print "-" }')
        st=ok; [ "$same" = yes ] || st=FAILED
        echo "$name,$size,$spp,$n,$l,$(s $slow),$(s $sum),$(s $merge),$(s $crit),$speed,$(s "$mov"),$share,$same,$st," >> "$csv"
        echo "| $name ($size, $spp spp) | $n | $l | $(s $slow) | $(s $merge) | $(s $crit) | $speed | $(s $sum) | $(s "$mov") | $share | $same |" >> "$rows"
    done
    if [ "$on" -gt 0 ]; then
        avg() { awk -v a="$1" -v n="$on" 'BEGIN { printf "%.3g\n", a / n }'; }
        echo "$name,$size,$spp,$on,$(avg "$osum_cl"),$(avg "$osum_k"),$(avg "$osum_sc"),$(avg "$osum_o"),$(avg "$osum_rest"),$(avg "$osum_ov"),$(avg "$osum_r"),$(avg "$osum_w")" >> "$ocsv"
        echo "| $name ($size, $spp spp) | $(avg "$osum_w") | $(avg "$osum_r") | $(avg "$osum_ov") | $(avg "$osum_cl") | $(avg "$osum_k") | $(avg "$osum_sc") | $(avg "$osum_o") | $(avg "$osum_rest") |" >> "$orows"
    fi
done

{
    echo "A render cut into N pieces with \`irid render --tile I/N\` (the fixed split of docs/renderer.md that"
    echo "\`tools/slurm/render-array.sh\` submits as a job array) and merged with \`irid merge\`, on this machine: the"
    echo "pieces run one after another, each a fresh process timed from start to exit, with the caller's warm kernel"
    echo "cache$cache_note; each piece (and each merge) is run $reps time(s) and its fastest run kept. **slowest + merge** is what N nodes would take with one piece each (and a merge"
    echo "after), **sum of pieces** what the cluster spends; a piece's **overhead** is its time not spent"
    echo "rendering (process start and exit, OpenCL set-up, scene load, the kernel program from the cache, writing"
    echo "the piece), from \`irid --verbose render\`'s timing line. Every merge is compared with the one-shot render"
    echo "(\`cmp\`). The load is read before each split."
    echo
    echo "| scene | tiles | load | slowest piece (s) | merge (s) | slowest + merge (s) | speed-up vs 1 tile | sum of pieces (s) | overhead per piece (s) | overhead share of the pieces | merge = one-shot bytes |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|"
    cat "$rows"
    echo
    echo "Where a piece's time goes, the mean over the 8 pieces of each scene (milliseconds): the overhead is"
    echo "OpenCL set-up + kernel program + scene load + output + the rest (process start, the ICD loader, the"
    echo "scene's content hash, exit)."
    echo
    echo "| scene | piece wall | rendering | overhead | OpenCL set-up | kernel program (cache) | scene load | output | rest |"
    echo "|---|---|---|---|---|---|---|---|---|"
    cat "$orows"
    echo
    if [ "$cold" = 1 ]; then
        echo "What the compiled-kernel cache saves a piece: the middle piece of the 8 (\`--tile 4/8\`) with both caches"
        echo "empty (irid's compiled programs, \`IRID_CACHE_DIR\`, and PoCL's kernels, \`POCL_CACHE_DIR\`, below it),"
        echo "with irid's programs but an empty PoCL cache (PoCL then compiles the kernels for this CPU at the first"
        echo "launch, inside the rendering), and with both warm; fresh cache folders, the load read before each."
        echo
        echo "| scene | caches | load | piece wall (s) | render incl. program (s) | kernel program (ms) | vs warm |"
        echo "|---|---|---|---|---|---|---|"
        cat "$crows"
    else
        echo "(Quick mode: no empty-cache rows; \`make bench\` measures what the kernel cache saves.)"
    fi
    echo
    echo "Commands (sizes and samples per pixel in the tables):"
    echo "$cmds"
} > "$md"

rm -rf "$work"
publish "$csv" "$out/tiles.csv"
publish "$ocsv" "$out/tiles-overhead.csv"
publish "$ccsv" "$out/tiles-cache.csv"
publish "$md" "$out/tiles.md"
exit "$failed"
