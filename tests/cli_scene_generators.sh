#!/bin/sh
# The committed patch files are exactly what scenes/tools/gen_patches.py
# writes (issue: "running it rewrites the committed files byte for byte").
src="$2"
tmp=$(mktemp -d)
pass=0 fail=0
if python3 "$src/scenes/tools/gen_patches.py" --out "$tmp" > /dev/null; then
    pass=$((pass+1))
else
    echo "FAIL: the generator did not run"; fail=$((fail+1))
fi
n=0
for f in "$src"/scenes/patches/*.bpt; do
    n=$((n+1))
    b=$(basename "$f")
    if cmp -s "$f" "$tmp/$b"; then pass=$((pass+1)); else echo "FAIL: $b differs from the generator's output"; fail=$((fail+1)); fi
done
[ $n -ge 4 ] && pass=$((pass+1)) || { echo "FAIL: only $n patch files"; fail=$((fail+1)); }
rm -rf "$tmp"
echo "cli_scene_generators: $pass passed, $fail failed"
[ $fail -eq 0 ]
