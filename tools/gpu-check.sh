#!/bin/sh
# tools/gpu-check.sh [BUILD_DIR]: on a machine with a GPU OpenCL device,
# build irid, list the devices, pick the first GPU, run the kernel-level
# tests (tests/test_*.c) and irid-bench film, distance and render on it, and
# print one summary line per step and a verdict.  Exits non-zero when there
# is no GPU device or a step failed.  GPU_CHECK_DEVICE=N checks device N
# instead of the first GPU (a device whose type is not reported as GPU, or a
# dry run on a CPU).  Installs nothing.
set -u
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$src/build-gpu}
log=$build/gpu-check.log
mkdir -p "$build"
: > "$log"
summary=""
bad=0
step() { # name, status
    summary="$summary
  $1: $2"
    case $2 in ok*) ;; *) bad=1 ;; esac
}

if cmake -S "$src" -B "$build" -DIRID_WERROR=ON >>"$log" 2>&1 &&
   cmake --build "$build" -j"$(nproc 2>/dev/null || echo 2)" >>"$log" 2>&1; then
    step build ok
else
    step build "FAILED (see $log)"
    echo "gpu-check:$summary"
    exit 1
fi
irid=$build/irid
bench=$build/irid-bench
export IRID_CACHE_DIR="$build/kernel-cache"

devs=$("$irid" devices 2>&1)
echo "$devs"
gpu=${GPU_CHECK_DEVICE:-$(echo "$devs" | awk '$1 ~ /^[0-9]+$/ { for (i = 2; i <= NF; i++) if ($i == "GPU") { print $1; exit } }')}
if [ -z "$gpu" ]; then
    step devices "FAILED: no GPU OpenCL device"
    echo "gpu-check:$summary"
    exit 1
fi
step devices "ok, device $gpu ($(echo "$devs" | awk -v d="$gpu" '$1 == d { $1 = ""; print; exit }' | sed 's/^ *//'))"
export IRID_DEVICE=$gpu

if out=$(cd "$build" && ctest -j1 -R '^test_' --output-on-failure 2>&1); then
    step "kernel-level tests" "ok ($(echo "$out" | grep -E 'tests passed' | sed 's/^ *//'))"
else
    echo "$out" >>"$log"
    step "kernel-level tests" "FAILED: $(echo "$out" | grep -E 'tests passed|FAILED' | head -3 | tr '\n' ' ')"
fi

run_bench() { # name, args...
    name=$1
    shift
    if out=$("$bench" --device "$gpu" "$@" 2>&1); then
        step "bench $name" "ok: $(echo "$out" | tail -1)"
    else
        echo "$out" >>"$log"
        step "bench $name" "FAILED: $(echo "$out" | tail -1)"
    fi
}
run_bench film film --preset buprestid --seconds 2
run_bench distance distance "$src/scenes/patches/seashell.bpt" --seconds 2
run_bench render render "$src/scenes/plates-uniform.json" --quick

echo "gpu-check on device $gpu:$summary"
if [ $bad -eq 0 ]; then echo "gpu-check: all ok"; else echo "gpu-check: FAILED (details in $log)"; fi
[ $bad -eq 0 ]
