#!/bin/sh
# Robustness: the libFuzzer targets of tests/fuzz run for a while each (their
# executions and crashes), and a table of bad inputs given to `irid render`
# with the exit code and the first line of the message each gets.
# Usage: bench/robustness.sh [--quick] BUILD_DIR OUT_DIR
# Writes OUT_DIR/robustness.md.  FUZZ_SECONDS (default 30, quick 5) per target.
set -eu
# shellcheck source=bench/lib.sh
. "$(dirname "$0")/lib.sh"
bench_args "$@"

secs=${FUZZ_SECONDS:-30}
[ "$quick" = 1 ] && secs=${FUZZ_SECONDS:-5}
md=$out/robustness.md.tmp
failed=0
{
    echo "### Fuzzing"
    echo
    echo "\`FUZZ_SECONDS=$secs bash tests/fuzz/run.sh fuzz\` after \`make fuzz-build\` (libFuzzer with AddressSanitizer and"
    echo "UndefinedBehaviorSanitizer, one target at a time; tests/fuzz/README.md). \`make fuzz FUZZ_SECONDS=600\` is the long run."
    echo
} > "$md"
if make -C "$root" fuzz-build > "$out/raw/robustness-build.log" 2>&1; then
    row_load=$(load1)
    rc=0
    FUZZ_SECONDS=$secs FUZZ_BUILD="$root/build-fuzz" bash "$root/tests/fuzz/run.sh" fuzz \
        > "$out/raw/robustness-fuzz.out" 2> "$out/raw/robustness-fuzz.err" || rc=$?
    {
        echo "| target | executions | crashes | load |"
        echo "|---|---|---|---|"
        awk -v l="$row_load" '$3 == "execs" { print "| " $1 " | " $2 " | " $4 " | " l " |" }' "$out/raw/robustness-fuzz.out"
        echo
        [ "$rc" -eq 0 ] || echo "**FAILED**: a target crashed (exit $rc); its input is in tests/fuzz/regress/."
        echo
    } >> "$md"
    [ "$rc" -eq 0 ] || failed=1
else
    echo "**FAILED**: \`make fuzz-build\` did not build (see raw/robustness-build.log)." >> "$md"
    failed=1
fi

# bad inputs: each a command line of irid render, run in a scratch folder
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$root/scenes/plates-uniform.json" "$tmp/s.json"
sed 's|"patches/plate.bpt"|"'"$root"'/scenes/patches/plate.bpt"|g' "$root/scenes/plates-uniform.json" > "$tmp/s.json"
printf 'x\n' > "$tmp/bad.csv"
printf '{"ambient": {"material": "air"}, "layers": [{"table": "bad.csv", "thickness_nm": 100}], "substrate": {"n": 1.5}}\n' > "$tmp/stack-badcsv.json"
mkfifo "$tmp/fifo.json" 2> /dev/null || true
cp "$root/tests/fuzz/regress/stack/nested-empty-repeats.json" "$tmp/repeats.json" 2> /dev/null || true
scene_with_stack() { sed "s|\"stack\": \"preset:[a-z]*\"|\"stack\": \"$1\"|" "$tmp/s.json" > "$2"; }
scene_with_stack "$tmp/stack-badcsv.json" "$tmp/s-badcsv.json"
scene_with_stack "$tmp/repeats.json" "$tmp/s-repeats.json"
cp "$root/tests/fuzz/regress/env_exr/tile-height-0.exr" "$tmp/t0.exr" 2> /dev/null || true
sed 's|"environment": {|"environment": {"map": "'"$tmp"'/t0.exr", |' "$tmp/s.json" > "$tmp/s-exr.json"
{
    echo "### Bad inputs"
    echo
    echo "Each row is \`irid render\` on an input built from the scenes and tests/fuzz/regress/ (64x36, 1 spp where it renders)."
    echo
    echo "| input | exit code | first line of the message |"
    echo "|---|---|---|"
} >> "$md"
bad() {
    _what=$1; shift
    _rc=0
    (cd "$tmp" && env $bad_env timeout 60 "$irid" render --width 64 --height 36 --spp 1 "$@") \
        > "$tmp/o" 2> "$tmp/e" < /dev/null || _rc=$?
    _msg=$(grep -v 'warnings generated' "$tmp/e" | grep -m 1 . || true)
    echo "| $_what | $_rc | $(cell "${_msg:-(none)}") |" >> "$md"
}
bad_env=
bad "output equal to the scene (-o s.json)" s.json -o s.json
bad "--png equal to -o" s.json -o a.exr --png a.exr
bad "output folder missing" s.json -o nothere/a.exr
bad "--exposure abc" s.json -o a.exr --exposure abc
bad "--width 0" s.json -o a.exr --width 0
bad "a FIFO as the scene" fifo.json -o a.exr
bad "/dev/zero as the scene" /dev/zero -o a.exr
bad "a stack CSV holding just 'x'" s-badcsv.json -o a.exr
bad "nested empty repeats in a stack (4098^4 repeats of nothing: renders at once)" s-repeats.json -o a.exr
bad "a tiled EXR map of tile height 0" s-exr.json -o a.exr
bad_env=IRID_MEMORY_MB=64
bad "16384x16384 with IRID_MEMORY_MB=64" s.json -o a.exr --width 16384 --height 16384
publish "$md" "$out/robustness.md"
[ "$failed" -eq 0 ]
