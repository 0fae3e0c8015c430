#!/bin/sh
# The machine a report was measured on: CPU, cores, clock, memory, OpenCL
# device and driver, compiler and build type, date and git commit.
# Usage: bench/machine.sh [--quick] BUILD_DIR OUT_DIR
# Writes OUT_DIR/machine.md.
set -eu
# shellcheck source=bench/lib.sh
. "$(dirname "$0")/lib.sh"
bench_args "$@"

md=$out/machine.md.tmp
failed=0
cpuinfo() { sed -n "s/^$1[[:space:]]*:[[:space:]]*//p" /proc/cpuinfo | head -n 1; }
cores=$(awk -F: '/^physical id/ { p = $2 } /^core id/ { c[p "/" $2] = 1 } END { n = 0; for (k in c) n++; print n }' /proc/cpuinfo)
flags=$(cpuinfo flags)
simd=
for f in sse4_2 avx avx2 fma avx512f avx512vl avx512bw avx512dq avx512_fp16 amx_tile; do
    case " $flags " in *" $f "*) simd="$simd $f" ;; esac
done
mem=$(awk '/^MemTotal:/ { printf "%.1f GiB", $2 / 1048576 }' /proc/meminfo)
commit=$(git -C "$root" rev-parse HEAD 2>/dev/null || echo "unknown (not a git checkout)")
dirty=
if [ -n "$(git -C "$root" status --porcelain 2>/dev/null)" ]; then dirty=" + uncommitted changes"; fi
btype=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt" 2>/dev/null)
cc=$(sed -n 's/^CMAKE_C_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt" 2>/dev/null)
cflags=
if [ -n "$btype" ]; then
    bt=$(echo "$btype" | tr 'a-z' 'A-Z')
    cflags=$(sed -n "s/^CMAKE_C_FLAGS_$bt:[A-Z]*=//p" "$build/CMakeCache.txt")
fi
maxmhz=$(lscpu 2>/dev/null | sed -n 's/^CPU max MHz:[[:space:]]*//p' | head -n 1)
ccver=$("${cc:-gcc}" --version 2>/dev/null | head -n 1)
{
    echo "| | |"
    echo "|---|---|"
    echo "| date | $(date -u '+%Y-%m-%d %H:%M UTC') |"
    echo "| git commit | \`$commit\`$dirty |"
    echo "| CPU | $(cpuinfo 'model name') (family $(cpuinfo 'cpu family'), model $(cpuinfo model), stepping $(cpuinfo stepping)) |"
    echo "| cores | $cores physical, $(nproc) logical CPUs online |"
    echo "| clock | $(cpuinfo 'cpu MHz') MHz (/proc/cpuinfo \"cpu MHz\")${maxmhz:+; lscpu \"CPU max MHz\" $maxmhz} |"
    echo "| SIMD and FMA flags |$simd |"
    echo "| memory | $mem (/proc/meminfo MemTotal) |"
    echo "| kernel | $(uname -sr) |"
    echo "| compiler | \`gcc --version\`: $(gcc --version 2>/dev/null | head -n 1); CMake's C compiler \`${cc:-?}\`: $ccver |"
    echo "| CMake build type | ${btype:-(none)}${cflags:+ (\`$cflags\`)} |"
    echo "| load at the start | $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 minutes) |"
    echo
    echo "OpenCL devices (\`$irid_shown devices\`):"
    echo
    echo '```'
    if ! "$irid" devices 2>&1; then
        echo "(irid devices FAILED)"
        failed=1
    fi
    echo '```'
} > "$md"
publish "$md" "$out/machine.md"
exit "$failed"
