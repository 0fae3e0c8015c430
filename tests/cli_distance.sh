#!/bin/sh
# irid distance / irid intersect / irid-bench distance from the command
# line: the exact CSV headers, analytic answers on a flat JSON patch, the
# float kernel against --reference on the Utah teapot, misses, --output,
# and errors that name file and line and exit non-zero.
irid="$1"
src="$2"
irid_bench="$3"
fail=0 pass=0
check() { if eval "$2"; then pass=$((pass+1)); else echo "FAIL: $1"; fail=$((fail+1)); fi; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
teapot="$src/tests/data/patches/teapot.bpt"

# a unit square in z = 0, as JSON (bilinear)
cat > "$tmp/plane.json" <<'EOF'
{"patches": [{"degree": [1, 1], "points": [[0,0,0], [0,1,0], [1,0,0], [1,1,0]]}]}
EOF
printf 'x,y,z\n0.5,0.25,2\n2,0.5,0\n2,2,1\n0.5,0.5,0\n' > "$tmp/p.csv"
out=$("$irid" distance "$tmp/plane.json" "$tmp/p.csv" 2>&1); rc=$?
echo "$out"
check "distance exits 0" '[ $rc -eq 0 ]'
check "distance header" '[ "$(echo "$out" | head -1)" = "x,y,z,distance,patch,u,v" ]'
check "one row per point" '[ $(echo "$out" | wc -l) -eq 5 ]'
# expected: (2, patch 0, u 0.5, v 0.25), (1, 0, 1, 0.5), (sqrt 3, 0, 1, 1), (0, 0, 0.5, 0.5)
check "analytic distances on the plane" 'echo "$out" | awk -F, '"'"'
  function ab(x) { return x < 0 ? -x : x }
  NR == 2 { ok += ab($4 - 2) < 1e-6 && $5 == 0 && ab($6 - 0.5) < 1e-5 && ab($7 - 0.25) < 1e-5 }
  NR == 3 { ok += ab($4 - 1) < 1e-6 && ab($6 - 1) < 1e-6 && ab($7 - 0.5) < 1e-5 }
  NR == 4 { ok += ab($4 - sqrt(3)) < 1e-6 && ab($6 - 1) < 1e-6 && ab($7 - 1) < 1e-6 }
  NR == 5 { ok += ab($4) < 1e-6 }
  END { exit ok == 4 ? 0 : 1 }'"'"''
ref=$("$irid" distance "$tmp/plane.json" "$tmp/p.csv" --reference 2>&1); rc=$?
check "--reference on the plane" '[ $rc -eq 0 ] && [ "$(echo "$ref" | head -1)" = "x,y,z,distance,patch,u,v" ]'

# the teapot: float kernel against the double reference, 1e-5 of the
# diagonal (8.276)
awk 'BEGIN { srand(7); print "x,y,z"; for (i = 0; i < 300; i++) printf "%.6f,%.6f,%.6f\n", 8*rand()-4, 6*rand()-3, 4.5*rand()-0.7 }' > "$tmp/t.csv"
"$irid" distance "$teapot" "$tmp/t.csv" > "$tmp/k.csv"; rk=$?
"$irid" distance "$teapot" "$tmp/t.csv" --reference > "$tmp/r.csv"; rr=$?
check "teapot: both run" '[ $rk -eq 0 ] && [ $rr -eq 0 ]'
check "teapot: 300 rows each" '[ $(wc -l < "$tmp/k.csv") -eq 301 ] && [ $(wc -l < "$tmp/r.csv") -eq 301 ]'
worst=$(paste -d, "$tmp/k.csv" "$tmp/r.csv" | awk -F, 'NR > 1 { d = $4 - $11; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }')
echo "teapot: worst |kernel - reference| = $worst"
check "teapot: kernel within 1e-5 of the diagonal of the reference" 'awk "BEGIN { exit !($worst <= 8.276e-5) }"'
check "teapot: u and v in [0, 1], patch in 0..31" 'awk -F, '"'"'NR > 1 && ($6 < 0 || $6 > 1 || $7 < 0 || $7 > 1 || $5 < 0 || $5 > 31) { bad = 1 } END { exit bad }'"'"' "$tmp/k.csv"'
"$irid" distance "$teapot" "$tmp/t.csv" --brute > "$tmp/b.csv"
worst=$(paste -d, "$tmp/k.csv" "$tmp/b.csv" | awk -F, 'NR > 1 { d = $4 - $11; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }')
check "teapot: BVH and brute force agree ($worst)" 'awk "BEGIN { exit !($worst <= 8.276e-6) }"'

# --output writes the same CSV to a file
"$irid" distance "$tmp/plane.json" "$tmp/p.csv" --output "$tmp/o.csv"; rc=$?
check "--output writes the file" '[ $rc -eq 0 ] && [ "$(cat "$tmp/o.csv")" = "$out" ]'

# intersect
printf 'ox,oy,oz,dx,dy,dz\n0.5,0.25,1,0,0,-1\n0.5,0.5,1,0,0,1\n3,3,1,0,0,-1\n0.5,0.5,-2,0,0,2\n' > "$tmp/r.csv"
out=$("$irid" intersect "$tmp/plane.json" "$tmp/r.csv" 2>&1); rc=$?
echo "$out"
check "intersect exits 0" '[ $rc -eq 0 ]'
check "intersect header" '[ "$(echo "$out" | head -1)" = "t,patch,u,v" ]'
check "intersect: a hit, two misses, a hit at t = 1 (d not unit)" 'echo "$out" | awk -F, '"'"'
  function ab(x) { return x < 0 ? -x : x }
  NR == 2 { ok += ab($1 - 1) < 1e-6 && $2 == 0 && ab($3 - 0.5) < 1e-5 && ab($4 - 0.25) < 1e-5 }
  NR == 3 { ok += $0 == "-1,-1,-1,-1" }
  NR == 4 { ok += $0 == "-1,-1,-1,-1" }
  NR == 5 { ok += ab($1 - 1) < 1e-6 && $2 == 0 }
  END { exit ok == 4 ? 0 : 1 }'"'"''
ref=$("$irid" intersect "$tmp/plane.json" "$tmp/r.csv" --reference 2>&1); rc=$?
check "intersect --reference agrees" '[ $rc -eq 0 ] && [ "$(echo "$ref" | sed -n 3,4p)" = "$(echo "$out" | sed -n 3,4p)" ]'
printf '0,0,5,0,0,-1\n0.5,0.3,5,0.01,0,-1\n' > "$tmp/tr.csv"
out=$("$irid" intersect "$teapot" "$tmp/tr.csv" 2>&1); rc=$?
ref=$("$irid" intersect "$teapot" "$tmp/tr.csv" --reference 2>&1)
echo "$out"; echo "$ref"
check "teapot: the ray down the axis hits the lid apex at t = 1.85" 'echo "$out" | awk -F, '"'"'NR == 2 { d = $1 - 1.85; exit !(d < 1e-5 && d > -1e-5) }'"'"''
echo "$out" > "$tmp/ka.csv"; echo "$ref" > "$tmp/ra.csv"
check "teapot: kernel t within 1e-5 of the diagonal of the reference" 'paste -d, "$tmp/ka.csv" "$tmp/ra.csv" | awk -F, '"'"'NR > 1 { d = $1 - $5; if (d < 0) d = -d; if (d > 8.276e-5 || ($2 < 0) != ($6 < 0)) bad = 1 } END { exit bad }'"'"''

# errors name the file and line, and exit non-zero
printf 'x,y,z\n1,2,3\n4,,6\n' > "$tmp/bad.csv"
out=$("$irid" distance "$tmp/plane.json" "$tmp/bad.csv" 2>&1); rc=$?
echo "$out"
check "a bad CSV line fails" '[ $rc -ne 0 ]'
check "... naming file, line and column" 'echo "$out" | grep -q "bad.csv:3:3:"'
printf '1\n3 3\n0 0 0\n1 x 0\n' > "$tmp/bad.bpt"
out=$("$irid" distance "$tmp/bad.bpt" "$tmp/p.csv" 2>&1); rc=$?
echo "$out"
check "a bad .bpt fails naming file and line" '[ $rc -ne 0 ] && echo "$out" | grep -q "bad.bpt:4:3:"'
printf '{"patches": [\n {"degree": [1, 1] "points": []}]}' > "$tmp/bad.json"
out=$("$irid" intersect "$tmp/bad.json" "$tmp/r.csv" 2>&1); rc=$?
echo "$out"
check "a JSON syntax error fails naming file, line and column" '[ $rc -ne 0 ] && echo "$out" | grep -q "bad.json:2:2[0-9]: JSON syntax error"'
out=$("$irid" distance "$tmp/nothere.bpt" "$tmp/p.csv" 2>&1); rc=$?
check "a missing patch file fails naming it" '[ $rc -ne 0 ] && echo "$out" | grep -q "nothere.bpt"'
out=$("$irid" distance "$tmp/plane.json" "$tmp/nothere.csv" 2>&1); rc=$?
check "a missing points file fails naming it" '[ $rc -ne 0 ] && echo "$out" | grep -q "nothere.csv"'
"$irid" distance "$tmp/plane.json" "$tmp/p.csv" --bogus > /dev/null 2>&1; rc=$?
check "an unknown option is a usage error" '[ $rc -eq 2 ]'
"$irid" intersect "$tmp/plane.json" > /dev/null 2>&1; rc=$?
check "a missing argument is a usage error" '[ $rc -eq 2 ]'

# the benchmark prints its key=value line
out=$("$irid_bench" distance synth:random:10 --points 200 --seconds 0.05 --check 20 2>&1); rc=$?
echo "$out"
check "bench distance runs" '[ $rc -eq 0 ]'
check "bench distance prints the keys" 'echo "$out" | grep -Eq "^impl=clip-bicubic-bvh patches=10 queries=[0-9]+ seconds=[0-9.]+ queries_per_s=[0-9]+ max_abs_err=[-0-9.e+]+ bytes_per_patch=[0-9.]+ "'
check "bench distance error within 1e-5 of the diagonal" 'echo "$out" | grep -q "wrong=0/20"'

echo "cli_distance: $pass passed, $fail failed"
[ $fail -eq 0 ]
