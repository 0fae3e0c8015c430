#!/bin/sh
# The build's layers and the installed copy (issue: host/ split by layer):
#   - `cmake --install` puts the CLI, the library, its headers and the CMake
#     package under a fresh prefix, and the installed irid renders the
#     default scene from another directory (no source tree, no build tree);
#   - a program built against the installed package (find_package(irid))
#     links and runs;
#   - the irid CLI and the library link no OpenMP and are compiled without
#     -march=native (only irid-bench is);
#   - `irid bench` is gone from the CLI (irid-bench holds the benchmarks);
#   - every host source is named in host/CMakeLists.txt (no globs), and no
#     layer includes a header of a layer above it.
# usage: build_layout.sh BUILD_DIR SOURCE_DIR
build="$1"
src="$2"
fail=0 pass=0
check() { if eval "$2"; then pass=$((pass+1)); else echo "FAIL: $1"; fail=$((fail+1)); fi; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# --- install and render from elsewhere ------------------------------------------
out=$(cmake --install "$build" --prefix "$tmp/prefix" 2>&1); rc=$?
check "cmake --install succeeds" '[ $rc -eq 0 ]'
[ $rc -eq 0 ] || echo "$out"
check "the CLI is installed" '[ -x "$tmp/prefix/bin/irid" ]'
check "the library is installed" 'ls "$tmp/prefix"/lib*/libirid.a > /dev/null 2>&1'
check "the public headers are installed by layer" '[ -f "$tmp/prefix/include/irid/render/render.h" ] && [ -f "$tmp/prefix/include/irid/base/irid_error.h" ] && [ -f "$tmp/prefix/include/irid/kernels/film.h" ]'
check "the CMake package is installed" 'ls "$tmp/prefix"/lib*/cmake/irid/irid-config.cmake > /dev/null 2>&1'
check "irid-bench is not installed" '[ ! -e "$tmp/prefix/bin/irid-bench" ]'
mkdir "$tmp/elsewhere"

out=$(cd "$tmp/elsewhere" && IRID_KERNEL_DIR= "$tmp/prefix/bin/irid" render "$src/scenes/plates-uniform.json" -o a.exr --png a.png --width 64 --height 36 --spp 1 2>&1); rc=$?
echo "$out"
check "the installed irid renders the default scene from another directory" '[ $rc -eq 0 ] && [ -s "$tmp/elsewhere/a.exr" ] && [ -s "$tmp/elsewhere/a.png" ]'
check "the EXR it wrote is an OpenEXR file (magic 76 2f 31 01)" '[ "$(od -An -tx1 -N4 "$tmp/elsewhere/a.exr" | tr -d " ")" = "762f3101" ]'

# --- a consumer of the installed package ----------------------------------------
mkdir "$tmp/consumer"
cat > "$tmp/consumer/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.20)
project(consumer C)
find_package(irid REQUIRED)
add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE irid::irid)
CM
cat > "$tmp/consumer/main.c" <<'C'
#include <stdio.h>
#include "colour/spectrum.h"
#include "film/stack.h"
int main(void)
{
    irid_stack st;
    irid_err err;
    if (irid_stack_preset("nacre", &st, &err) != 0) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    printf("films=%d\n", irid_stack_layers(&st));
    irid_stack_free(&st);
    return 0;
}
C
out=$(cmake -S "$tmp/consumer" -B "$tmp/consumer/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" > "$tmp/consumer.log" 2>&1 &&
      cmake --build "$tmp/consumer/build" >> "$tmp/consumer.log" 2>&1 && "$tmp/consumer/build/consumer"); rc=$?
[ $rc -eq 0 ] || tail -20 "$tmp/consumer.log"
check "a program built with find_package(irid) against the installed copy runs" '[ $rc -eq 0 ] && echo "$out" | grep -Eq "^films=[0-9]+$"'

# --- what the shipped binary links and how it was compiled -----------------------
needed=$(readelf -d "$build/irid" 2>/dev/null | grep NEEDED)
check "readelf reads the irid binary" '[ -n "$needed" ]'
check "irid links no OpenMP runtime" '! echo "$needed" | grep -Eqi "gomp|libomp|iomp"'
flags=$(cat "$build"/host/CMakeFiles/irid.dir/flags.make "$build"/host/CMakeFiles/irid_cli.dir/flags.make 2>/dev/null)
check "the library and CLI flags were found" '[ -n "$flags" ]'
check "the library and CLI are not built with -march=native or OpenMP" '! echo "$flags" | grep -Eq "march=native|fopenmp"'
check "irid-bench is built with -march=native (its native peers)" 'grep -rq "march=native" "$build"/bench/src/CMakeFiles/'
out=$("$build/irid" bench film --preset nacre 2>&1); rc=$?
check "irid bench is no longer a CLI command" '[ $rc -eq 2 ] && echo "$out" | grep -q "unknown command"'

# --- explicit source lists and one-way layer dependencies -------------------------
cm="$src/host/CMakeLists.txt"
check "no CMakeLists.txt of the build uses file(GLOB)" '! grep -qi "file *( *GLOB" "$cm" "$src/CMakeLists.txt" "$src/bench/src/CMakeLists.txt" "$src/tests/CMakeLists.txt" "$src/tests/ref/CMakeLists.txt"'
unlisted=
for f in "$src"/tests/test_*.c "$src"/tests/cli_*.sh; do
    n=$(basename "$f"); n=${n%.*}
    grep -qw "$n" "$src/tests/CMakeLists.txt" || unlisted="$unlisted $n"
done
check "every tests/test_*.c and tests/cli_*.sh is a ctest (unlisted:$unlisted)" '[ -z "$unlisted" ]'
missing=
for f in $(cd "$src/host" && find . -name '*.c' | sed 's|^\./||'); do
    grep -q "$f" "$cm" || missing="$missing $f"
done
check "every host/*/*.c is named in host/CMakeLists.txt (unnamed:$missing)" '[ -z "$missing" ]'
# rank of each layer: a file may include only layers of a lower or equal rank
rank() { case $1 in base) echo 0;; cl|colour|io) echo 1;; film|geom) echo 2;; scene) echo 3;; render) echo 4;; cli) echo 5;; *) echo 9;; esac; }
bad=
for f in $(cd "$src/host" && find . -name '*.[ch]' | sed 's|^\./||'); do
    layer=${f%%/*}
    r=$(rank "$layer")
    for inc in $(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([a-z]*\)\/.*/\1/p' "$src/host/$f" | sort -u); do
        [ "$inc" = kernels ] && continue
        ri=$(rank "$inc")
        if [ "$ri" -gt "$r" ] || { [ "$ri" -eq "$r" ] && [ "$inc" != "$layer" ]; }; then bad="$bad $f->$inc"; fi
    done
done
check "no layer includes one above or beside it (violations:$bad)" '[ -z "$bad" ]'

echo "build_layout: $pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$pass" -gt 0 ]
