#!/bin/sh
# Peers, measured in the same run: the Python tmm package against irid's film
# kernel (speed and agreement), PoCL against the native OpenMP builds of the
# same shared headers (film and distance), and each kernel's achieved
# fraction of the machine's peak floating-point rate (flop counts from the
# bench/opcount tool when it is built).
# Usage: bench/peers.sh [--quick] BUILD_DIR OUT_DIR
# Writes OUT_DIR/peers.md and OUT_DIR/peers.csv.
set -eu
# shellcheck source=bench/lib.sh
. "$(dirname "$0")/lib.sh"
bench_args "$@"

tp=tests/data/patches/teapot.bpt
stack=bench/stacks/nacre.json
if [ "$quick" = 1 ]; then
    fsecs=0.3 fopts="--points 4096" tsecs=0.5
    dopts="--points 4000 --seconds 0.3 --check 100"
    angles="0 15 30 45 60 75 85" lambda=380:780:10
else
    fsecs=3 fopts='' tsecs=3
    dopts="--points 50000 --seconds 3 --check 1000"
    angles="0 5 10 15 20 25 30 35 40 45 50 55 60 65 70 75 80 85" lambda=380:780:5
fi

md=$out/peers.md.tmp
csv=$out/peers.csv.tmp
echo "measurement,impl,arguments,throughput_per_s,throughput_per_cpu_s,error,load,status,note" > "$csv"
: > "$md"
failed=0

# measure NAME KIND ARGS...: one `irid-bench KIND` line; sets m_ok, m_impl,
# m_wall, m_cpu, m_err, m_load, m_note and appends a CSV row.
measure() {
    _name=$1; _kind=$2; shift 2
    run_row "peers-$_name" "$irid_bench" "$_kind" "$@"
    m_load=$row_load m_impl='' m_wall='' m_cpu='' m_err='' m_note='' m_ok=0
    if [ "$row_rc" -ne 0 ]; then
        if m_note=$(unavailable "$out/raw/peers-$_name.err"); then
            m_status="not available"
        else
            m_status=FAILED; failed=1; m_note=$(first_err "$out/raw/peers-$_name.err")
        fi
        m_note="exit $row_rc: $(cell "$m_note")"
    else
        m_ok=1 m_status=ok
        m_impl=$(kv impl "$row_line")
        _l=$(kv load "$row_line"); [ -n "$_l" ] && m_load=$_l
        if [ "$_kind" = film ]; then
            m_wall=$(kv evals_per_s "$row_line"); m_cpu=$(kv evals_per_cpu_s "$row_line")
            m_err=$(kv max_abs_err "$row_line")
        else
            m_wall=$(kv queries_per_s "$row_line"); m_cpu=$(kv queries_per_cpu_s "$row_line")
            m_err=$(kv err_over_diag "$row_line")
        fi
    fi
    echo "$_name,$m_impl,$_kind $*,$m_wall,$m_cpu,$m_err,$m_load,$m_status,$m_note" >> "$csv"
}
# mrow ARGS-SHOWN: a Markdown row of the last measurement.
mrow() {
    if [ "$m_ok" = 1 ]; then
        echo "| $m_impl | \`$1\` | $m_load | $(si "$m_wall") | $(si "$m_cpu") | $(g3 "$m_err") |"
    else
        echo "| $m_status ($m_note) | \`$1\` | $m_load | | | |"
    fi
}

# --- tmm ---------------------------------------------------------------------------
# The stack tmm is given is bench/stacks/nacre.json (explicit indices); it must
# give irid exactly the output of the preset, or the comparison is void.
{
    echo "### Thin film against the Python tmm package"
    echo
    echo "tmm (S. J. Byrnes, arXiv:1603.02720) multiplies 2x2 transfer matrices in double precision in Python;"
    echo "irid's float kernel uses the bottom-up Airy recurrence. Both evaluate the nacre stack"
    echo "(\`$stack\`, the preset's 28 films with their indices written out) on the same grid: angles"
    echo "$(echo "$angles" | sed 's/ /, /g') degrees and wavelengths $lambda nm, s and p. An evaluation is one"
    echo "grid point, both polarisations, R and T; tmm runs on one Python thread (\`coh_tmm\` per"
    echo "polarisation), irid's throughput is \`irid bench film\` on the same stack (its random angles and"
    echo "32 wavelengths per point, both cores)."
    echo
} >> "$md"

tmm_status=ok
same=1
"$irid" film "$stack" --angle 40 > "$out/raw/peers-stack-file.csv" 2> "$out/raw/peers-stack-file.err" || same=0
"$irid" film --preset nacre --angle 40 > "$out/raw/peers-stack-preset.csv" 2> "$out/raw/peers-stack-preset.err" || same=0
if [ "$same" = 1 ] && cmp -s "$out/raw/peers-stack-file.csv" "$out/raw/peers-stack-preset.csv"; then
    echo "Check: \`irid film $stack --angle 40\` and \`irid film --preset nacre --angle 40\` print the same bytes." >> "$md"
else
    echo "**FAILED**: \`$stack\` and \`--preset nacre\` do not give irid the same output (see raw/peers-stack-*)." >> "$md"
    tmm_status=FAILED failed=1
fi
echo >> "$md"

grid=$out/peers-grid.csv
echo "angle_deg,wavelength_nm,Rs,Rp,Ts,Tp" > "$grid.tmp"
for a in $angles; do
    if ! "$irid" film --preset nacre --angle "$a" --lambda "$lambda" > "$out/raw/peers-film-$a.csv" 2> "$out/raw/peers-film-$a.err"; then
        echo "**FAILED**: \`irid film --preset nacre --angle $a --lambda $lambda\`: $(first_err "$out/raw/peers-film-$a.err")" >> "$md"
        tmm_status=FAILED failed=1
        break
    fi
    awk -v a="$a" -F, 'NR > 1 { print a "," $0 }' "$out/raw/peers-film-$a.csv" >> "$grid.tmp"
done
publish "$grid.tmp" "$grid"
echo "irid's grid: \`$irid_shown film --preset nacre --angle A --lambda $lambda\` for each angle A." >> "$md"
echo >> "$md"

# A Python that imports tmm: python3 itself, or a venv under the build dir
# with the pinned versions of tests/oracle/requirements.txt.
py=
tmm_why=
if python3 -c 'import tmm' > /dev/null 2>&1; then
    py=python3
elif [ -x "$build/bench-venv/bin/python" ] && "$build/bench-venv/bin/python" -c 'import tmm' > /dev/null 2>&1; then
    py=$build/bench-venv/bin/python
else
    echo "bench: installing tmm into $build/bench-venv" >&2
    if python3 -m venv "$build/bench-venv" > "$out/raw/peers-venv.log" 2>&1 &&
       timeout 300 "$build/bench-venv/bin/pip" install -q -r tests/oracle/requirements.txt >> "$out/raw/peers-venv.log" 2>&1 &&
       "$build/bench-venv/bin/python" -c 'import tmm' >> "$out/raw/peers-venv.log" 2>&1; then
        py=$build/bench-venv/bin/python
    else
        tmm_why=$(tail -n 1 "$out/raw/peers-venv.log")
    fi
fi

{
    echo "| implementation | command | load | evaluations/s (wall) | max abs dR vs tmm | max abs dT vs tmm |"
    echo "|---|---|---|---|---|---|"
} >> "$md"
tmm_eps='' tmm_worst=''
if [ -z "$py" ]; then
    echo "| tmm unavailable ($(cell "$tmm_why")) | \`python3 -m venv $build/bench-venv && $build/bench-venv/bin/pip install -r tests/oracle/requirements.txt\` | | | | |" >> "$md"
    echo "tmm,tmm,,,,,,not available,$(cell "$tmm_why")" >> "$csv"
elif [ "$tmm_status" = ok ]; then
    run_row peers-tmm "$py" bench/tmm_peer.py --stack "$stack" --irid-csv "$grid" --seconds "$tsecs"
    l=$row_line
    if [ "$row_rc" -eq 0 ]; then
        tmm_eps=$(kv evals_per_s "$l")
        echo "| tmm $(kv tmm_version "$l") coh_tmm (Python $(kv python "$l"), numpy $(kv numpy_version "$l")), $(kv points "$l") grid points | \`$py bench/tmm_peer.py --stack $stack --irid-csv GRID --seconds $tsecs\` | $row_load | $(si "$tmm_eps") | $(kv max_abs_dR "$l") | $(kv max_abs_dT "$l") |" >> "$md"
        echo "tmm,tmm-$(kv tmm_version "$l"),tmm_peer.py,$tmm_eps,,$(kv max_abs_dR "$l"),$row_load,ok,max_abs_dT=$(kv max_abs_dT "$l") worst at $(kv worst_angle_deg "$l") deg $(kv worst_wavelength_nm "$l") nm" >> "$csv"
        tmm_worst="$(kv worst_angle_deg "$l") degrees, $(kv worst_wavelength_nm "$l") nm"
    else
        failed=1
        echo "| tmm: FAILED (exit $row_rc: $(cell "$(first_err "$out/raw/peers-tmm.err")")) | \`bench/tmm_peer.py\` | $row_load | | | |" >> "$md"
        echo "tmm,tmm,,,,,$row_load,FAILED,exit $row_rc" >> "$csv"
    fi
else
    echo "| tmm: not run (the irid side above FAILED) | | | | | |" >> "$md"
fi
# irid's side: the PoCL film measurement of the next table, taken here.
# shellcheck disable=SC2086
measure film-pocl film --preset nacre --width 16 --seconds $fsecs $fopts
fp_ok=$m_ok fp_impl=$m_impl fp_load=$m_load fp_err=$m_err fp_w=$m_wall fp_c=$m_cpu fp_status=$m_status fp_note=$m_note
if [ "$m_ok" = 1 ]; then
    echo "| irid $m_impl (float, OpenCL) | \`$bench_shown film --preset nacre --width 16 --seconds $fsecs${fopts:+ $fopts}\` | $m_load | $(si "$m_wall") | (the grid above) | |" >> "$md"
    echo >> "$md"
    echo "irid / tmm throughput: $(ratio "$m_wall" "$tmm_eps") (wall)${tmm_worst:+; the largest difference is at $tmm_worst}." >> "$md"
else
    echo "| irid: $m_status ($m_note) | \`bench film --preset nacre --width 16\` | $m_load | | | |" >> "$md"
fi
echo >> "$md"

# --- PoCL against native -------------------------------------------------------------
{
    echo "### PoCL against native code"
    echo
    echo "The same shared headers (kernels/film.h, kernels/bezier_distance.h) compiled by gcc -O3 -march=native"
    echo "with OpenMP, on the same inputs, measured back to back with the OpenCL kernel on PoCL."
    echo
    echo "| implementation | command | load | per second (wall) | per CPU-second | error |"
    echo "|---|---|---|---|---|---|"
} >> "$md"
# shellcheck disable=SC2086
{
    m_ok=$fp_ok m_impl=$fp_impl m_load=$fp_load m_err=$fp_err m_wall=$fp_w m_cpu=$fp_c m_status=$fp_status m_note=$fp_note
    mrow "$bench_shown film --preset nacre --width 16 --seconds $fsecs${fopts:+ $fopts}" >> "$md"
    measure film-native film --preset nacre --impl native --seconds $fsecs $fopts
    mrow "$bench_shown film --preset nacre --impl native --seconds $fsecs${fopts:+ $fopts}" >> "$md"
    fn_w=$m_wall fn_c=$m_cpu
    measure dist-pocl distance $tp $dopts
    mrow "$bench_shown distance $tp $dopts" >> "$md"
    dp_w=$m_wall dp_c=$m_cpu
    measure dist-native distance-native $tp $dopts
    mrow "$bench_shown distance-native $tp $dopts" >> "$md"
    dn_w=$m_wall dn_c=$m_cpu
    measure film-bup film --preset buprestid --width 16 --seconds $fsecs $fopts
    fb_w=$m_wall fb_c=$m_cpu
}
{
    echo
    echo "Film errors are the largest |difference| from the host double reference; distance errors are"
    echo "max_abs_err over the model's diagonal. Film: evaluations; distance: queries."
    echo
    echo "| kernel | PoCL / native (wall) | PoCL / native (per CPU-second) |"
    echo "|---|---|---|"
    r1=$(ratio "$fp_w" "$fn_w"); r2=$(ratio "$fp_c" "$fn_c")
    echo "| thin film, nacre | $( [ "$r1" = - ] && echo "not available" || echo "$r1") | $( [ "$r2" = - ] && echo "not available" || echo "$r2") |"
    r1=$(ratio "$dp_w" "$dn_w"); r2=$(ratio "$dp_c" "$dn_c")
    echo "| point-Bezier distance, teapot | $( [ "$r1" = - ] && echo "not available" || echo "$r1") | $( [ "$r2" = - ] && echo "not available" || echo "$r2") |"
    echo
} >> "$md"

# --- fraction of peak ------------------------------------------------------------------
cores=$(awk -F: '/^physical id/ { p = $2 } /^core id/ { c[p "/" $2] = 1 } END { n = 0; for (k in c) n++; print n }' /proc/cpuinfo)
[ "${cores:-0}" -gt 0 ] || cores=$(nproc)
mhz=$(lscpu 2>/dev/null | sed -n 's/^CPU max MHz:[[:space:]]*//p' | head -n 1)
mhz_from="lscpu \"CPU max MHz\""
if [ -z "$mhz" ]; then
    mhz=$(sed -n 's/^cpu MHz[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo | head -n 1)
    mhz_from="/proc/cpuinfo \"cpu MHz\" (no maximum is reported, e.g. under a hypervisor; turbo clocks, if any, are not counted)"
fi
flags=$(sed -n 's/^flags[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo | head -n 1)
lanes=4 isa=SSE
case " $flags " in
    *" avx512f "*) lanes=16 isa=AVX-512F ;;
    *" avx "*) lanes=8 isa=AVX ;;
esac
fma=no
case " $flags " in *" fma "*) fma=yes ;; esac
flops_per_lane=2
[ "$fma" = yes ] || flops_per_lane=1
model=$(sed -n 's/^model[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo | head -n 1)
family=$(sed -n 's/^cpu family[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo | head -n 1)
# peak CORES FMA-UNITS [LANES]: GFLOP/s (LANES defaults to the SIMD width).
peak() { awk -v c="$1" -v m="$mhz" -v l="${3:-$lanes}" -v u="$2" -v f="$flops_per_lane" 'BEGIN { printf "%.4g", c * m * 1e6 * l * u * f / 1e9 }'; }
peak2=$(peak "$cores" 2) peak1=$(peak "$cores" 1) core2=$(peak 1 2) core1=$(peak 1 1)

sc2=$(peak "$cores" 2 1) sc1=$(peak "$cores" 1 1)

# The op counts: bench/opcount's irid_opcount (built by bench/run.sh where a
# C++ compiler is configured). Its lines used here (key=value pairs after a
# label; the flops key is "flops"):
#   film preset=nacre ...                                        (which stack)
#   film per_evaluation_with_precompute/32 (1 lane): ... flops=F          (native)
#   film per_evaluation_with_precompute/32 (16 lanes: ...): ... flops=F  (OpenCL w16)
#   distance model=PATH ...                                      (which model)
#   distance mean_per_query: ... flops=F                         (clip, BVH)
opc=
if [ -x "$build/irid_opcount" ]; then
    opc=$build/irid_opcount
else
    opc=$(find "$build" -maxdepth 3 -type f -perm -u+x \( -name 'irid_opcount' -o -name 'opcount' -o -name 'bench-opcount' \) ! -path '*/CMakeFiles/*' 2>/dev/null | sort | head -n 1)
fi
opc_rc=
opc_out=$out/raw/peers-opcount.out
: > "$opc_out"
if [ -n "$opc" ]; then
    opc_rc=0
    "$opc" > "$opc_out" 2> "$out/raw/peers-opcount.err" < /dev/null || opc_rc=$?
fi
opline() { grep -m 1 -E "$1" "$opc_out" || true; }
op_preset=$(kv preset "$(opline '^film preset=')")
op_model=$(kv model "$(opline '^distance model=')")
op_film1=$(kv flops "$(opline '^film per_evaluation_with_precompute/32 \(1 lane\)')")
op_film16=$(kv flops "$(opline '^film per_evaluation_with_precompute/32 \(16 lanes')")
op_dist=$(kv flops "$(opline '^distance mean_per_query:')")
[ "$op_preset" = nacre ] || { op_film1=''; op_film16=''; }
[ "$(basename "${op_model:-none}")" = teapot.bpt ] || op_dist=

{
    echo "### Achieved fraction of the machine's peak"
    echo
    echo "Peak = cores x clock x SIMD lanes (single precision) x FMA units per core x 2 flops per FMA:"
    echo
    echo "- cores: $cores (distinct physical id / core id pairs in /proc/cpuinfo; $(nproc) logical CPUs online);"
    echo "- clock: $mhz MHz, from $mhz_from;"
    echo "- SIMD: $isa, $lanes float lanes (from the flags in /proc/cpuinfo); FMA: $fma ($flops_per_lane flops per lane per instruction);"
    echo "- FMA units per core: not readable from software. The CPU is family $family model $model"
    echo "  ($(sed -n 's/^model name[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo | head -n 1))."
    if [ "$family" = 6 ] && [ "$model" = 207 ]; then
        echo "  Model 207 is a 5th-generation Xeon Scalable (Emerald Rapids), whose Gold and Platinum parts have"
        echo "  2 AVX-512 FMA units per core, so 2 is assumed; the 1-unit figures are shown as well."
    else
        echo "  2 is assumed (as on Xeon Scalable Gold and Platinum parts); the 1-unit figures are shown as well."
    fi
    echo "- The scalar peak (1 lane) is the fairer yardstick for the distance kernel, which PoCL runs one query"
    echo "  per work item without vectorising across work items; the table gives it for the distance rows only."
    echo
    echo "| FMA units per core | SIMD peak, all $cores cores (GFLOP/s) | SIMD peak, one core | scalar peak, all $cores cores | scalar peak, one core |"
    echo "|---|---|---|---|---|"
    echo "| 2 (assumed) | $peak2 | $core2 | $sc2 | $(peak 1 2 1) |"
    echo "| 1 | $peak1 | $core1 | $sc1 | $(peak 1 1 1) |"
    echo
    echo "The flops per evaluation or query come from the op-counting tool (bench/opcount/README.md: flops ="
    echo "2 per fma + 1 per every other counted operation on reals, at the source level)."
    if [ -z "$opc" ]; then
        echo "It is not built in this build directory (\`cmake --build BUILD --target irid_opcount\`, which needs a"
        echo "C++ compiler), so the fraction columns say \"op count not available\"."
    elif [ "$opc_rc" != 0 ]; then
        echo "\`$opc\` exited $opc_rc: \`$(cell "$(first_err "$out/raw/peers-opcount.err")")\`; op count not available."
    else
        echo "Its output (\`$opc\`):"
        echo
        echo '```'
        cat "$opc_out"
        echo '```'
    fi
    echo
    echo "Achieved = measured throughput x flops per operation. \"wall\" is the throughput in wall time against"
    echo "the peak of all cores; \"per CPU-second\" is the throughput per CPU-second of the process (all its"
    echo "threads) against the peak of one core, the steadier figure on a shared machine."
    echo
    echo "| kernel | measured (wall) | measured per CPU-second | flops per operation | GFLOP/s (wall) | of the SIMD peak, all cores, 2 / 1 FMA units | of the scalar peak, all cores, 2 / 1 units | GFLOP/s per CPU-second | of one core's SIMD peak, 2 / 1 units |"
    echo "|---|---|---|---|---|---|---|---|---|"
} >> "$md"
# frac NAME WALL CPU FLOPS SOURCE [WHY]: one row of the fraction table (WHY:
# why there is no op count, when known).
frac() {
    if [ -z "$2" ]; then
        echo "| $1 | not available | | | | | | | |"
    elif [ -z "$4" ]; then
        echo "| $1 | $(si "$2") | $(si "$3") | op count not available${6:+ ($6)} | | | | | |"
    else
        awk -v n="$1" -v w="$2" -v c="$3" -v f="$4" -v src="$5" -v p2="$peak2" -v p1="$peak1" \
            -v s2="$sc2" -v s1="$sc1" -v c2="$core2" -v c1="$core1" '
        function s(x) { return x >= 1e6 ? sprintf("%.3g M", x / 1e6) : (x >= 1e3 ? sprintf("%.3g k", x / 1e3) : sprintf("%.3g", x)) }
        function pc(x) { return sprintf("%.3g%%", 100 * x) }
        BEGIN {
            gw = w * f / 1e9; gc = (c == "") ? 0 : c * f / 1e9
            printf "| %s | %s | %s | %.6g%s | %.3g | %s / %s | %s / %s | %s | %s |\n", n, s(w), (c == "") ? "-" : s(c), f, src, gw,
                pc(gw / p2), pc(gw / p1), (n ~ /distance/) ? pc(gw / s2) : "-", (n ~ /distance/) ? pc(gw / s1) : "-",
                (c == "") ? "-" : sprintf("%.3g", gc), (c == "") ? "-" : pc(gc / c2) " / " pc(gc / c1)
        }'
    fi
}
{
    frac "thin film, nacre, opencl-w16" "$fp_w" "$fp_c" "$op_film16" " (16 lanes, precompute shared by 32 wavelengths)"
    frac "thin film, nacre, native-omp" "$fn_w" "$fn_c" "$op_film1" " (1 lane, precompute shared by 32 wavelengths)"
    frac "thin film, buprestid, opencl-w16" "$fb_w" "$fb_c" "" "" "the tool counts the nacre preset only"
    frac "point-Bezier distance, teapot, clip (OpenCL)" "$dp_w" "$dp_c" "$op_dist" " (mean over irid-bench distance's first 1000 points)"
    frac "point-Bezier distance, teapot, native-omp" "$dn_w" "$dn_c" "$op_dist" " (the same count)"
    echo
    echo "The throughputs are those of the PoCL / native table above (the buprestid one: \`$bench_shown film --preset buprestid --width 16 --seconds $fsecs${fopts:+ $fopts}\`, load $m_load)."
    echo
} >> "$md"

publish "$csv" "$out/peers.csv"
publish "$md" "$out/peers.md"
exit "$failed"
