#!/bin/sh
# Every kernel entry point must compile as standard OpenCL C 1.2 for a
# non-CPU target with clang (spir64 by default; nvptx64-nvidia-nvcl for
# NVIDIA GPUs), at several lane widths, so PoCL-only constructs cannot creep
# in.  Also enforces the kernel house rules: no `double`, no printf.
# usage: kernels_portable.sh CLANG KERNEL_DIR [TRIPLE]
clang="$1"
dir="$2"
triple="${3:-spir64}"
name=$(echo "$triple" | cut -d- -f1)
pass=0 fail=0
n=0
for f in "$dir"/*.cl; do
    [ -e "$f" ] || continue
    n=$((n+1))
    for w in 1 4 16; do
        if "$clang" -cc1 -triple "$triple" -cl-std=CL1.2 -finclude-default-header \
            -I "$dir" -DIRID_WIDTH=$w -emit-llvm-bc -o /dev/null "$f"; then
            pass=$((pass+1))
        else
            echo "FAIL: $f does not compile for $triple at IRID_WIDTH=$w"
            fail=$((fail+1))
        fi
    done
done
# render.cl's optional paths, the way the host turns them on (host/render/render.c)
if [ -e "$dir/render.cl" ]; then
    for w in 1 16; do
        if "$clang" -cc1 -triple "$triple" -cl-std=CL1.2 -finclude-default-header -I "$dir" -DIRID_WIDTH=$w \
            -DIRID_RENDER_PROBE=1 -DIRID_RENDER_SPLIT=1 -DIRID_RENDER_MIS=2 -DIRID_RENDER_LAM_IS=1 \
            -DIRID_FILM_TRANSMIT=1 -DIRID_RENDER_FILM_TABLES=1 \
            -DIRID_RENDER_MARCH=1 -DIRID_RENDER_MARCH_HINT=1 -DIRID_BZ_GENERAL=3 \
            -emit-llvm-bc -o /dev/null "$dir/render.cl"; then
            pass=$((pass+1))
        else
            echo "FAIL: render.cl does not compile for $triple at IRID_WIDTH=$w with its optional paths"
            fail=$((fail+1))
        fi
    done
fi
if [ $n -eq 0 ]; then echo "FAIL: no kernels found in $dir"; fail=$((fail+1)); fi
if grep -nE '\bdouble\b' "$dir"/*.cl; then echo "FAIL: 'double' in a kernel"; fail=$((fail+1)); else pass=$((pass+1)); fi
if grep -nE '\bprintf[[:space:]]*\(' "$dir"/*.cl "$dir"/*.h; then echo "FAIL: printf in a kernel"; fail=$((fail+1)); else pass=$((pass+1)); fi
echo "kernels_portable_$name: $pass passed, $fail failed"
[ $fail -eq 0 ]
