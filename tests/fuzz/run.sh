#!/usr/bin/env bash
# irid: tests/fuzz/run.sh -- run or replay the libFuzzer targets
# (tests/fuzz/README.md).
#
#   tests/fuzz/run.sh fuzz   [TARGET...]   fuzz each target for $FUZZ_SECONDS
#   tests/fuzz/run.sh replay [TARGET...]   replay corpus/ and regress/ once
#
# The binaries come from $FUZZ_BUILD/fuzz (default build-fuzz/fuzz; `make
# fuzz` and `make fuzz-replay` build them).  Fuzzing runs one target at a
# time, one process; new inputs go to $FUZZ_BUILD/corpus/TARGET (the
# committed seeds in corpus/TARGET are only read), crashes, leaks, timeouts
# and out-of-memory inputs to regress/TARGET/.  After a crash the target
# restarts for the time left, at most $FUZZ_MAX_CRASHES times.  Both modes
# exit non-zero when any target failed, after running every target.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
mode="${1:-}"
shift || true
FUZZ_BUILD="${FUZZ_BUILD:-$root/build-fuzz}"
FUZZ_SECONDS="${FUZZ_SECONDS:-60}"
FUZZ_MAX_CRASHES="${FUZZ_MAX_CRASHES:-5}"
all=(scene scene_set stack material_csv modulation bpt patches_json env_exr render_options)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")

# Longest input per target: small enough that a parser's super-linear case
# (nested stack repeats) stays under the timeout, large enough for the seeds.
max_len() {
  case "$1" in
    stack|modulation|material_csv) echo 4096 ;;
    render_options|scene_set) echo 1024 ;;
    *) echo 16384 ;;
  esac
}

# Every failure libFuzzer leaves is reported with its kind; one
# AddressSanitizer/UBSan setting for both modes (leaks count: the targets
# open no OpenCL driver).
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:allocator_may_return_null=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
common=(-timeout=10 -rss_limit_mb=2048)

status=0
summary=()
case "$mode" in
fuzz)
  for t in "${targets[@]}"; do
    bin="$FUZZ_BUILD/fuzz/fuzz_$t"
    [ -x "$bin" ] || { echo "fuzz: no $bin (make fuzz builds it)" >&2; exit 2; }
    work="$FUZZ_BUILD/corpus/$t"
    regress="$here/regress/$t"
    log="$FUZZ_BUILD/fuzz-$t.log"
    mkdir -p "$work" "$regress"
    : > "$log"
    before=$(find "$regress" -type f ! -name '.gitkeep' | wc -l)
    start=$(date +%s)
    execs=0 crashes=0
    while :; do
      left=$(( FUZZ_SECONDS - ($(date +%s) - start) ))
      [ "$left" -gt 0 ] || break
      echo "fuzz: $t for ${left} s" >&2
      "$bin" "${common[@]}" -max_len="$(max_len "$t")" -dict="$here/dict/$t.dict" \
        -max_total_time="$left" -print_final_stats=1 -artifact_prefix="$regress/" \
        "$work" "$here/corpus/$t" >> "$log" 2>&1
      rc=$?
      n=$(grep -a 'stat::number_of_executed_units' "$log" | awk '{s += $2} END {print s + 0}')
      execs=$n
      [ "$rc" -eq 0 ] && break
      crashes=$((crashes + 1))
      grep -a -m1 -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|SUMMARY' "$log" | tail -1 >&2
      [ "$crashes" -ge "$FUZZ_MAX_CRASHES" ] && break
    done
    after=$(find "$regress" -type f ! -name '.gitkeep' | wc -l)
    new=$((after - before))
    summary+=("$(printf '%-15s %10s execs  %d crashes  %d new files in regress/%s  (log %s)' \
                 "$t" "$execs" "$crashes" "$new" "$t" "$log")")
    [ "$crashes" -gt 0 ] && status=1
  done
  ;;
replay)
  # The dictionaries that `fuzz` passes to libFuzzer, checked here (replay runs
  # in CI): libFuzzer stops at a malformed line without running a single input
  # (ParseDictionaryFile), so a bad entry would only show in a long fuzz run.
  # A line is blank, a # comment, or an optional name= and one double-quoted
  # string (escapes \\, \" and \xNN).
  for t in "${targets[@]}"; do
    d="$here/dict/$t.dict"
    [ -f "$d" ] || { echo "fuzz-replay: no dictionary $d" >&2; status=1; continue; }
    bad=$(grep -n -v -E '^[[:space:]]*(#.*)?$|^[[:space:]]*([A-Za-z0-9_]+[[:space:]]*=[[:space:]]*)?"([^"\\]|\\\\|\\"|\\x[0-9A-Fa-f]{2})*"[[:space:]]*$' "$d")
    if [ -n "$bad" ]; then
      echo "fuzz-replay: $d: lines libFuzzer cannot parse (an entry is a double-quoted string):" >&2
      echo "$bad" | head -5 >&2
      summary+=("$(printf '%-15s dictionary FAILED (%s)' "$t" "$d")")
      status=1
    fi
  done
  for t in "${targets[@]}"; do
    bin="$FUZZ_BUILD/fuzz/fuzz_$t"
    [ -x "$bin" ] || { echo "fuzz-replay: no $bin (make fuzz-replay builds it)" >&2; exit 2; }
    mapfile -t inputs < <(find "$here/corpus/$t" "$here/regress/$t" -type f ! -name '.gitkeep' 2>/dev/null | sort)
    if [ ${#inputs[@]} -eq 0 ]; then
      echo "fuzz-replay: $t has no inputs" >&2
      status=1
      continue
    fi
    log="$FUZZ_BUILD/replay-$t.log"
    if "$bin" "${common[@]}" "${inputs[@]}" > "$log" 2>&1; then
      summary+=("$(printf '%-15s %4d inputs  ok' "$t" "${#inputs[@]}")")
    else
      cat "$log" >&2
      summary+=("$(printf '%-15s %4d inputs  FAILED (log %s)' "$t" "${#inputs[@]}" "$log")")
      status=1
    fi
  done
  ;;
*)
  echo "usage: tests/fuzz/run.sh fuzz|replay [TARGET...]" >&2
  exit 2
  ;;
esac
printf '%s\n' "${summary[@]}"
[ "$status" -eq 0 ] || echo "fuzz: FAILED" >&2
exit "$status"
