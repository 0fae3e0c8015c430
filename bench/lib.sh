# Shared helpers of the benchmark scripts (sourced, POSIX sh).
#
# Every family script is called as   bench/FAMILY.sh [--quick] BUILD_DIR OUT_DIR
# from anywhere (it works in the repository root) and writes its files into
# OUT_DIR (normally BUILD_DIR/bench-out): a Markdown fragment FAMILY.md (the
# body of its report section), CSV files for the plots, and the raw output of
# every command under OUT_DIR/raw/.  It exits non-zero
# when something it measures failed; the fragment is written all the same.
# shellcheck disable=SC2034  # the variables set here are used by the scripts that source this

# bench_args "$@": sets quick (0/1), mode (quick/full), build, out, irid,
# irid_bench (the benchmark binary), root.
bench_args() {
    quick=0
    if [ "${1:-}" = --quick ]; then quick=1; shift; fi
    if [ $# -ne 2 ]; then
        echo "usage: $0 [--quick] BUILD_DIR OUT_DIR" >&2
        exit 2
    fi
    mkdir -p "$2/raw"
    build=$(cd "$1" && pwd)
    out=$(cd "$2" && pwd)
    mode=full
    [ "$quick" = 1 ] && mode=quick
    root=$(cd "$(dirname "$0")/.." && pwd)
    irid=$build/irid
    irid_bench=$build/irid-bench
    # Relative paths in the commands (scenes/, tests/data/) are the repository's.
    cd "$root" || exit 2
    # How the binary is named in the report: relative to the repository root
    # where it lies below it.
    case $(cd "$build" && pwd) in
        "$root"/*) irid_shown=$(cd "$build" && pwd | sed "s|^$root/||")/irid ;;
        *) irid_shown=$irid ;;
    esac
    bench_shown=${irid_shown%/irid}/irid-bench
}

# kv KEY LINE: the value of KEY in a line of key=value pairs (values may be
# double-quoted and then hold spaces); empty when absent.
kv() {
    printf '%s\n' "$2" | awk -v k="$1" '
    {
        s = $0
        while (length(s) > 0) {
            sub(/^[ \t]+/, "", s)
            if (s == "") break
            eq = index(s, "="); sp = index(s, " ")
            if (eq == 0 || (sp > 0 && sp < eq)) { s = (sp > 0) ? substr(s, sp + 1) : ""; continue }
            key = substr(s, 1, eq - 1); rest = substr(s, eq + 1)
            if (substr(rest, 1, 1) == "\"") {
                rest = substr(rest, 2); q = index(rest, "\"")
                if (q == 0) { val = rest; s = "" } else { val = substr(rest, 1, q - 1); s = substr(rest, q + 1) }
            } else {
                sp = index(rest, " ")
                if (sp > 0) { val = substr(rest, 1, sp - 1); s = substr(rest, sp + 1) } else { val = rest; s = "" }
            }
            if (key == k) { print val; exit }
        }
    }'
}

# load1: the 1-minute load average now.
load1() { cut -d' ' -f1 /proc/loadavg; }

# run_row NAME CMD...: runs CMD with stdout in raw/NAME.out and stderr in
# raw/NAME.err (and the command line in raw/NAME.cmd); sets row_rc and
# row_line (the last stdout line) and row_load (load just before).
run_row() {
    _n=$1; shift
    printf '%s\n' "$*" > "$out/raw/$_n.cmd"
    row_load=$(load1)
    row_rc=0
    "$@" < /dev/null > "$out/raw/$_n.out" 2> "$out/raw/$_n.err" || row_rc=$?
    row_line=$(tail -n 1 "$out/raw/$_n.out" 2>/dev/null || true)
    echo "bench: $_n rc=$row_rc $row_line" >&2
}

# unavailable FILE: prints the first line of a stderr file when it says the
# option, method or subcommand does not exist (or is not supported for this
# input); prints nothing (and fails) otherwise.
unavailable() {
    grep -i -m 1 -E "bad option|unknown (method|option|command)|not implemented|unknown or incomplete|handles .* only|not (available|supported)" "$1" 2>/dev/null
}

# first_err FILE: the first non-empty line of a stderr file, for a table cell.
first_err() { grep -m 1 -v '^[[:space:]]*$' "$1" 2>/dev/null || echo "no message"; }

# cell TEXT: TEXT made safe for a Markdown table cell (and a CSV field).
cell() { printf '%s' "$1" | tr '\n,' ' ;' | sed 's/|/\\|/g'; }

# si NUMBER: 3 significant digits with k / M suffix ("25.6 M"); "-" when empty.
si() {
    [ -n "${1:-}" ] || { echo "-"; return; }
    awk -v x="$1" 'BEGIN {
        a = (x < 0) ? -x : x
        if (a >= 1e9) printf "%.3g G\n", x / 1e9
        else if (a >= 1e6) printf "%.3g M\n", x / 1e6
        else if (a >= 1e3) printf "%.3g k\n", x / 1e3
        else printf "%.3g\n", x }'
}

# g3 NUMBER: 3 significant digits; "-" when empty.
g3() {
    [ -n "${1:-}" ] || { echo "-"; return; }
    awk -v x="$1" 'BEGIN { printf "%.3g\n", x }'
}

# ratio A B: A / B to 3 digits, "-" if either is missing or B is 0.
ratio() {
    if [ -z "${1:-}" ] || [ -z "${2:-}" ]; then echo "-"; return; fi
    awk -v a="$1" -v b="$2" 'BEGIN { if (b + 0 == 0) print "-"; else printf "%.3g\n", a / b }'
}

# publish TMP DEST: moves a finished temporary file into place.
publish() { mv -f "$1" "$2"; }

# pareto_max / pareto_min: reads CSV rows "x,y,..." (x the error, lower is
# better) on stdin and prints the non-dominated ones in order of x: for
# pareto_max y is a speed (higher is better), for pareto_min a cost.
pareto_max() {
    sort -t, -k1,1g -k2,2gr | awk -F, 'NR == 1 || $2 > best { print; best = $2 }'
}
pareto_min() {
    sort -t, -k1,1g -k2,2g | awk -F, 'NR == 1 || $2 < best { print; best = $2 }'
}
