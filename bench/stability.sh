#!/bin/sh
# Numerical stability: the Markdown table of `irid bench stability` (every
# hard case of the kernel tests against the host double reference), verbatim,
# with its summary line. A failure is shown (exit code and stderr), not dropped.
# Usage: bench/stability.sh [--quick] BUILD_DIR OUT_DIR
# Writes OUT_DIR/stability.md.
set -eu
# shellcheck source=bench/lib.sh
. "$(dirname "$0")/lib.sh"
bench_args "$@"

opt=
[ "$quick" = 1 ] && opt=--quick
md=$out/stability.md.tmp
# shellcheck disable=SC2086
run_row stability "$irid_bench" stability $opt
rc=$row_rc
{
    echo "Command: \`$bench_shown stability${opt:+ $opt}\` (load $row_load)."
    echo
    if [ "$rc" -ne 0 ]; then
        echo "**FAILED**: exit code $rc. Its stderr:"
        echo
        echo '```'
        cat "$out/raw/stability.err"
        echo '```'
        echo
        if grep -q . "$out/raw/stability.out"; then
            echo "Its stdout, as printed:"
            echo
            cat "$out/raw/stability.out"
            echo
        else
            echo "It printed nothing on stdout."
        fi
    else
        cat "$out/raw/stability.out"
        echo
        summary=$(grep -m 1 '^stability:' "$out/raw/stability.err" || true)
        if [ -n "$summary" ]; then
            echo "\`$summary\`"
            nfail=$(echo "$summary" | sed -n 's/.* \([0-9][0-9]*\) failing.*/\1/p')
            if [ "${nfail:-0}" -gt 0 ]; then
                echo
                echo "**FAILED**: $nfail rows are outside their bounds (marked FAIL in the table)."
                rc=1
            fi
        else
            echo "(no summary line \"stability: N rows, F failing\" on stderr)"
        fi
    fi
} > "$md"
publish "$md" "$out/stability.md"
[ "$rc" -eq 0 ]
