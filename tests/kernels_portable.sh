#!/bin/sh
# Every kernel entry point must compile as standard OpenCL C 1.2 for a
# non-CPU target (spir64) with clang, at several lane widths, so PoCL-only
# constructs cannot creep in.  Also enforces the kernel house rules: no
# `double`, no printf.
clang="$1"
dir="$2"
pass=0 fail=0
n=0
for f in "$dir"/*.cl; do
    [ -e "$f" ] || continue
    n=$((n+1))
    for w in 1 4 16; do
        if "$clang" -cc1 -triple spir64 -cl-std=CL1.2 -finclude-default-header \
            -I "$dir" -DIRID_WIDTH=$w -emit-llvm-bc -o /dev/null "$f"; then
            pass=$((pass+1))
        else
            echo "FAIL: $f does not compile for spir64 at IRID_WIDTH=$w"
            fail=$((fail+1))
        fi
    done
done
if [ $n -eq 0 ]; then echo "FAIL: no kernels found in $dir"; fail=$((fail+1)); fi
if grep -nE '\bdouble\b' "$dir"/*.cl; then echo "FAIL: 'double' in a kernel"; fail=$((fail+1)); else pass=$((pass+1)); fi
if grep -nE '\bprintf[[:space:]]*\(' "$dir"/*.cl "$dir"/*.h; then echo "FAIL: printf in a kernel"; fail=$((fail+1)); else pass=$((pass+1)); fi
echo "kernels_portable_spir64: $pass passed, $fail failed"
[ $fail -eq 0 ]
