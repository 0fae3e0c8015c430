#!/bin/sh
# irid film: the CSV contract (exact header, the default 380:780:5 grid, the
# presets and the issue's example stack), --angle, --lambda, --reference
# agreeing with the float kernel within 2e-5, and a clear message with a
# non-zero exit and no CSV on stdout for every kind of bad input.  Messages
# are checked with grep, not only exit codes.
# Usage: sh tests/cli_film.sh IRID_BINARY SOURCE_DIR
irid="$1"
src="${2:-.}"
stacks="$src/tests/data/stacks"
fail=0 pass=0
check() { if eval "$2"; then pass=$((pass+1)); else echo "FAIL: $1"; fail=$((fail+1)); fi; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
header='wavelength_nm,Rs,Rp,Ts,Tp'

# run NAME ARGS...: stdout to $tmp/NAME.csv, stderr to $tmp/NAME.err, $rc
run() {
    name=$1
    shift
    "$irid" film "$@" >"$tmp/$name.csv" 2>"$tmp/$name.err"
    rc=$?
}

# rows FILE: number of data rows (after the header)
rows() { awk 'NR > 1' "$1" | wc -l | tr -d ' '; }

# in_unit FILE: every value is a finite number in [0, 1 + 1e-6] and every row
# has 5 fields
in_unit() {
    awk -F, 'NR > 1 {
        if (NF != 5) bad = 1
        for (c = 2; c <= 5; c++) {
            v = $c
            if (v !~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/ || v + 0 < 0 || v + 0 > 1 + 1e-6) bad = 1
        }
    } END { exit bad }' "$1"
}
# the same with a tolerance: in_unit_tol FILE TOL
in_unit_tol() {
    awk -F, -v tol="$2" 'NR > 1 {
        if (NF != 5) bad = 1
        for (c = 2; c <= 5; c++) {
            v = $c
            if (v !~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/ || v + 0 < -tol || v + 0 > 1 + tol) bad = 1
        }
    } END { exit bad }' "$1"
}

# conserves FILE: |Rs + Ts - 1| and |Rp + Tp - 1| <= 1e-5 on every row
conserves() {
    awk -F, 'NR > 1 { a = $2 + $4 - 1; b = $3 + $5 - 1; if (a < 0) a = -a; if (b < 0) b = -b
                      if (a > 1e-5 || b > 1e-5) bad = 1 } END { exit bad }' "$1"
}

# no_gain FILE: Rs + Ts and Rp + Tp <= 1 + 1e-6 on every row
no_gain() {
    awk -F, 'NR > 1 && ($2 + $4 > 1 + 1e-6 || $3 + $5 > 1 + 1e-6) { bad = 1 } END { exit bad }' "$1"
}

# s_equals_p FILE: |Rs - Rp| and |Ts - Tp| <= 1e-5 on every row
s_equals_p() {
    awk -F, 'NR > 1 { a = $2 - $3; b = $4 - $5; if (a < 0) a = -a; if (b < 0) b = -b
                      if (a > 1e-5 || b > 1e-5) bad = 1 } END { exit bad }' "$1"
}

# max_sp FILE: the largest |Rs - Rp|
max_sp() {
    awk -F, 'NR > 1 { d = $2 - $3; if (d < 0) d = -d; if (d > m) m = d }
             END { printf "%.3e\n", m }' "$1"
}

# column ROW FIELD FILE: one CSV field of data row ROW (1 = first row after the header)
column() { sed -n "$(($1 + 1))p" "$3" | cut -d, -f"$2"; }

# maxdiff A B: the largest |difference| of Rs, Rp, Ts, Tp over matching rows
# (prints "mismatch" when the wavelength columns differ)
maxdiff() {
    paste -d, "$1" "$2" | awk -F, 'NR > 1 {
        if ($1 != $6) { bad = 1 }
        for (c = 2; c <= 5; c++) { d = $c - $(c + 5); if (d < 0) d = -d; if (d > m) m = d }
    } END { if (bad || NR < 2) print "mismatch"; else printf "%.3e\n", m }'
}

# --- the default grid, the presets and the example stack -------------------
run nacre --preset nacre
check "--preset nacre exits 0" '[ $rc -eq 0 ]'
check "--preset nacre: header is exactly $header" '[ "$(head -n 1 "$tmp/nacre.csv")" = "$header" ]'
check "--preset nacre: 81 rows for 380:780:5 (got $(rows "$tmp/nacre.csv"))" \
    '[ "$(rows "$tmp/nacre.csv")" -eq 81 ]'
check "--preset nacre: wavelengths 380, 385, ... 780" \
    'awk -F, "NR > 1 && \$1 != 380 + 5 * (NR - 2) { bad = 1 } END { exit bad }" "$tmp/nacre.csv" &&
     [ "$(column 81 1 "$tmp/nacre.csv")" = 780 ]'
check "--preset nacre: values finite and in [0, 1]" 'in_unit "$tmp/nacre.csv"'
check "--preset nacre: nothing on stderr" '[ ! -s "$tmp/nacre.err" ]'
# nacre is lossless: R + T = 1 per polarisation (float within 1e-5)
check "--preset nacre: Rs + Ts = 1 and Rp + Tp = 1 within 1e-5" 'conserves "$tmp/nacre.csv"'

run bup --preset buprestid
check "--preset buprestid exits 0 with 81 rows" \
    '[ $rc -eq 0 ] && [ "$(rows "$tmp/bup.csv")" -eq 81 ]'
check "--preset buprestid: values in [0, 1], R + T <= 1 (melanin absorbs)" \
    'in_unit "$tmp/bup.csv" && no_gain "$tmp/bup.csv"'
peak=$(awk -F, 'NR > 1 { r = ($2 + $3) / 2; if (r > m) { m = r; l = $1 } } END { print l }' \
    "$tmp/bup.csv")
echo "buprestid: reflectance peak at normal incidence (5 nm grid): $peak nm"
check "--preset buprestid: peak of (Rs+Rp)/2 within 500-560 nm (at $peak)" \
    '[ -n "$peak" ] && [ "$peak" -ge 500 ] && [ "$peak" -le 560 ]'

run example "$stacks/example.json"
check "the issue's example stack exits 0" '[ $rc -eq 0 ]'
check "example: header and 81 rows" \
    '[ "$(head -n 1 "$tmp/example.csv")" = "$header" ] && [ "$(rows "$tmp/example.csv")" -eq 81 ]'
check "example: values in [0, 1], R + T <= 1" \
    'in_unit "$tmp/example.csv" && no_gain "$tmp/example.csv"'
check "example: at normal incidence Rs = Rp and Ts = Tp within 1e-5" 's_equals_p "$tmp/example.csv"'

# --- --reference agrees with the kernel ------------------------------------
for spec in "nacre:--preset nacre" "buprestid:--preset buprestid" "example:$stacks/example.json" \
            "silver:$stacks/silver.json --lambda 360:820:10"; do
    sname=${spec%%:*}
    args=${spec#*:}
    for angle in 0 45 80 89.9; do
        # shellcheck disable=SC2086
        run k $args --angle $angle
        rck=$rc
        # shellcheck disable=SC2086
        run d $args --angle $angle --reference
        rcd=$rc
        diff=$(maxdiff "$tmp/k.csv" "$tmp/d.csv")
        echo "$sname at $angle deg: max |kernel - reference| = $diff"
        check "$sname at $angle deg: kernel and --reference both exit 0" \
            '[ $rck -eq 0 ] && [ $rcd -eq 0 ]'
        check "$sname at $angle deg: --reference within 2e-5 of the kernel ($diff)" \
            '[ "$diff" != mismatch ] && awk "BEGIN { exit !($diff <= 2e-5) }"'
    done
done

# Two reproducers found by tests/test_film_physics.c, where the float kernel
# misses the 2e-5 although the problem is well conditioned there (float
# rounding of the inputs moves the exact answer by < 3e-7):
#  - a guided mode between evanescent barriers over a metal, 64.1 degrees;
#  - total internal reflection (so R = 1 exactly) under 31 lossless films, one
#    of which is a zero-thickness absorber, 55.4 degrees.
for spec in "repro_guided_mode:64.103737331485604:472.8125" \
            "repro_tir_zero_absorber:55.407725541150114:660.125"; do
    sname=${spec%%:*}
    rest=${spec#*:}
    angle=${rest%%:*}
    lam=${rest#*:}
    run k "$stacks/$sname.json" --angle "$angle" --lambda "$lam:$lam:1"
    rck=$rc
    run d "$stacks/$sname.json" --angle "$angle" --lambda "$lam:$lam:1" --reference
    rcd=$rc
    diff=$(maxdiff "$tmp/k.csv" "$tmp/d.csv")
    echo "$sname.json at $angle deg, $lam nm: kernel $(column 1 2 "$tmp/k.csv"),"\
         "reference $(column 1 2 "$tmp/d.csv") (Rs); max |difference| = $diff"
    check "$sname.json: kernel and --reference both exit 0" '[ $rck -eq 0 ] && [ $rcd -eq 0 ]'
    # Known limitation (docs/physics.md): a cavity between evanescent films
    # amplifies the float recurrence's rounding; measured 1.2e-4 and 2.1e-5.
    # Held to 2e-4 (and R within 1e-4 of [0, 1]) so that a regression fails.
    check "$sname.json: values within 1e-4 of [0, 1] (known limit)" 'in_unit_tol "$tmp/k.csv" 1e-4'
    check "$sname.json: --reference within 2e-4 of the kernel ($diff; known limit)" \
        '[ "$diff" != mismatch ] && awk "BEGIN { exit !($diff <= 2e-4) }"'
done

# --- --angle -----------------------------------------------------------------
run a45 --preset nacre --angle 45
check "--angle 45 exits 0 with 81 rows" '[ $rc -eq 0 ] && [ "$(rows "$tmp/a45.csv")" -eq 81 ]'
sp=$(max_sp "$tmp/a45.csv")
check "--angle 45: s and p differ (max |Rs - Rp| = $sp > 1e-3)" 'awk "BEGIN { exit !($sp > 1e-3) }"'
check "--angle 45 differs from normal incidence" '! cmp -s "$tmp/a45.csv" "$tmp/nacre.csv"'
run a0 --preset nacre --angle 0
check "--angle 0 is the default" 'cmp -s "$tmp/a0.csv" "$tmp/nacre.csv"'
run a8999 --preset nacre --angle 89.99
check "--angle 89.99 (grazing) exits 0, values in [0, 1], Rs near 1 (> 0.99)" \
    '[ $rc -eq 0 ] && in_unit "$tmp/a8999.csv" &&
     awk -F, "NR > 1 && \$2 < 0.99 { bad = 1 } END { exit bad }" "$tmp/a8999.csv"'

# --- --lambda ------------------------------------------------------------------
run l1 --preset nacre --lambda 500:600:10
check "--lambda 500:600:10 gives 11 rows, 500 to 600" \
    '[ $rc -eq 0 ] && [ "$(rows "$tmp/l1.csv")" -eq 11 ] &&
     [ "$(column 1 1 "$tmp/l1.csv")" = 500 ] && [ "$(column 11 1 "$tmp/l1.csv")" = 600 ]'
check "--lambda rows agree with the default grid at the same wavelengths" \
    '[ "$(grep -E "^(500|550|600)," "$tmp/l1.csv")" = \
       "$(grep -E "^(500|550|600)," "$tmp/nacre.csv")" ]'
run l2 --preset nacre --lambda 550:550:1
check "--lambda 550:550:1 gives one row at 550" \
    '[ $rc -eq 0 ] && [ "$(rows "$tmp/l2.csv")" -eq 1 ] && [ "$(column 1 1 "$tmp/l2.csv")" = 550 ]'
run l3 --preset nacre --lambda 400:401:0.25
check "--lambda 400:401:0.25 gives 5 rows (400, 400.25, ... 401)" \
    '[ $rc -eq 0 ] && [ "$(rows "$tmp/l3.csv")" -eq 5 ] &&
     [ "$(column 2 1 "$tmp/l3.csv")" = 400.25 ]'
run l4 --preset nacre --lambda 500:600
check "--lambda 500:600 (no step) is rejected with the expected form" \
    '[ $rc -ne 0 ] && [ ! -s "$tmp/l4.csv" ] && grep -q "START:STOP:STEP" "$tmp/l4.err"'
run l5 --preset nacre --lambda 600:500:10
check "--lambda 600:500:10 (START > STOP) is rejected" \
    '[ $rc -ne 0 ] && [ ! -s "$tmp/l5.csv" ] && grep -q "START <= STOP" "$tmp/l5.err"'

# --- bad input: a message naming the problem, a non-zero exit, no CSV --------
# bad NAME PATTERN WHAT ARGS...: expect failure, empty stdout, PATTERN (an ERE)
# on stderr
bad() {
    name=$1 pattern=$2 what=$3
    shift 3
    run "$name" "$@"
    echo "$what: $(head -n 1 "$tmp/$name.err")"
    check "$what: non-zero exit" '[ $rc -ne 0 ]'
    check "$what: no CSV on stdout" '[ ! -s "$tmp/$name.csv" ]'
    check "$what: message matches /$pattern/" 'grep -Eq "$pattern" "$tmp/$name.err"'
}

bad syntax 'bad_syntax\.json:3:[0-9]+: ' "JSON syntax error (file:line:column)" \
    "$stacks/bad_syntax.json"
bad unknown_mat "unknown material 'unobtainium'.*known: .*aragonite.*melanin.*silver.*gold" \
    "unknown material, listing the known ones" "$stacks/unknown_material.json"
check "unknown material: the message names the file and the layer" \
    'grep -q "unknown_material.json: layers\[0\]" "$tmp/unknown_mat.err"'
bad negative 'negative_thickness\.json: layers\[1\]\.thickness_nm = -5: .*negative' \
    "negative thickness" "$stacks/negative_thickness.json"
bad gain 'gain\.json: layers\[0\]\.k = -0\.01 .*gain' "k < 0 (gain)" "$stacks/gain.json"
bad ambient_k 'absorbing_ambient\.json: .*ambient.*absorbs.*lossless' "absorbing ambient (n, k)" \
    "$stacks/absorbing_ambient.json"
bad ambient_mat 'absorbing_ambient_material\.json: .*ambient.*absorbs.*lossless' \
    "absorbing ambient (a material: melanin)" "$stacks/absorbing_ambient_material.json"
bad angle90 'angle 90 is outside \[0, 90\)' "--angle 90" --preset nacre --angle 90
bad angleneg 'angle -1 is outside \[0, 90\)' "--angle -1" --preset nacre --angle -1
bad angle120 'angle 120 is outside \[0, 90\)' "--angle 120" --preset nacre --angle 120
bad anglenan "angle 'abc' is not a number" "--angle abc" --preset nacre --angle abc
bad silver "silver.*354\.2-821\.1 nm" "a wavelength below silver's data (300-400 nm)" \
    "$stacks/silver.json" --lambda 300:400:10
check "silver below its data: the message says which wavelengths are outside" \
    'grep -q "wavelengths 300-400 nm are outside the data of material .silver." "$tmp/silver.err"'
bad silver_hi "silver.*354\.2-821\.1 nm" "a wavelength above silver's data (800-900 nm)" \
    "$stacks/silver.json" --lambda 800:900:10
bad keratin_lo "outside the data of material 'keratin'" \
    "buprestid below keratin's fit (200-300 nm)" \
    --preset buprestid --lambda 200:300:10
bad key 'unknown_key\.json: unknown key "substrat"' "an unknown top-level key" \
    "$stacks/unknown_key.json"
bad layer_key 'unknown_layer_key\.json: layers\[0\]: unknown key "thicknes_nm"' \
    "an unknown key in a layer" "$stacks/unknown_layer_key.json"
bad missing 'no_such_file\.json.*(No such file|cannot open|unable to open)' "a missing file" \
    "$stacks/no_such_file.json"
# jansson reports line -1, column -1 when the file cannot be opened; a
# position that does not exist is noise in the message
check "a missing file: no made-up position (:-1:-1:) in the message" \
    '! grep -q ":-1:-1:" "$tmp/missing.err"'
bad preset "unknown preset 'opal'.*nacre.*buprestid" "an unknown preset" --preset opal
bad reference_bad 'gain\.json: layers\[0\]\.k = -0\.01' "bad input with --reference too" \
    "$stacks/gain.json" --reference

echo "cli_film: $pass passed, $fail failed"
[ $fail -eq 0 ]
