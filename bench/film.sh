#!/bin/sh
# Thin-film speed against error: every implementation and option of
# `irid bench film` on the presets, as a Markdown table on stdout.
# Usage: bench/film.sh [IRID_BINARY] [SECONDS]
irid="${1:-build/irid}"
secs="${2:-3}"
echo "| stack | implementation | evaluations/s (wall) | evaluations/s (kernel only) | evaluations per CPU-second | load | max abs error vs double |"
echo "|---|---|---|---|---|---|---|"
row() {
    line=$("$irid" bench film "$@" --seconds "$secs") || { echo "| $* | FAILED | | | | | |"; return; }
    cps=$(echo "$line" | sed -n 's/.*evals_per_cpu_s=\([^ ]*\).*/\1/p')
    load=$(echo "$line" | sed -n 's/.* load=\([^ ]*\).*/\1/p')
    impl=$(echo "$line" | sed -n 's/.*impl=\([^ ]*\).*/\1/p')
    layers=$(echo "$line" | sed -n 's/.*layers=\([^ ]*\).*/\1/p')
    eps=$(echo "$line" | sed -n 's/.* evals_per_s=\([^ ]*\).*/\1/p')
    keps=$(echo "$line" | sed -n 's/.*kernel_evals_per_s=\([^ ]*\).*/\1/p')
    err=$(echo "$line" | sed -n 's/.*max_abs_err=\([^ ]*\).*/\1/p')
    stack=$(echo "$line" | sed -n 's/.*stack="\([^"]*\)".*/\1/p')
    printf '| %s (%s films) | %s | %.3g M | %s | %.3g M | %s | %s |\n' "$stack" "$layers" "$impl" \
        "$(echo "$eps" | awk '{print $1/1e6}')" \
        "$( [ -n "$keps" ] && echo "$keps" | awk '{printf "%.3g M", $1/1e6}' || echo "-")" \
        "$(echo "$cps" | awk '{print $1/1e6}')" "$load" "$err"
}
for preset in nacre buprestid; do
    for w in 1 4 8 16; do row --preset $preset --width $w; done
    row --preset $preset --width 16 --fast-math
    [ $preset = nacre ] && row --preset $preset --impl native
    row --preset $preset --impl reference
done
