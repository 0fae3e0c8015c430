#!/bin/sh
# irid render's pieces and irid merge, end to end on a tiny image:
#  - crops (--crop), bands (--tile I/N) and several devices (PoCL with two
#    pthread devices, --device all / 0,1) give the same bytes as the one-shot
#    render once merged (the merged image is written by the same writer);
#  - sample ranges (--samples) merge (their numeric bound: test_scale);
#  - merge refuses another scene, other options, overlapping crops, gaps
#    (unless --allow-gaps), missing and overlapping sample ranges, each time
#    naming the file; bad piece options are refused.
irid="$1"
src="$2"
scene="$src/scenes/plates-uniform.json"
fail=0 pass=0
check() { if eval "$2"; then pass=$((pass+1)); else echo "FAIL: $1"; fail=$((fail+1)); fi; }
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
opts="--width 24 --height 16 --spp 4"

"$irid" render "$scene" -o "$t/full.exr" $opts >/dev/null; rc=$?
check "one-shot render" '[ $rc -eq 0 ] && [ -s "$t/full.exr" ]'

out=$("$irid" --verbose render "$scene" -o "$t/v.exr" $opts --tile 1/2 2>&1); rc=$?
check "--verbose prints the timing line bench/tiles.sh reads" \
    '[ $rc -eq 0 ] && echo "$out" | grep -Eq "^irid: timing: scene load [0-9.]+ ms, OpenCL set-up [0-9.]+ ms, render [0-9.]+ ms .*, output [0-9.]+ ms$" &&
     echo "$out" | grep -Eq "^irid: render.cl (compiled|loaded from kernel cache) in [0-9.]+ ms"'

# crops
"$irid" render "$scene" -o "$t/a.exr" $opts --crop 0,24,0,7 >/dev/null &&
"$irid" render "$scene" -o "$t/b.exr" $opts --crop 0,24,7,16 >/dev/null; rc=$?
check "two crops render" '[ $rc -eq 0 ]'
out=$("$irid" merge "$t/m.exr" "$t/a.exr" "$t/b.exr" 2>&1); rc=$?
echo "$out"
check "crops merge" '[ $rc -eq 0 ]'
check "merged crops are the one-shot render's bytes" 'cmp "$t/m.exr" "$t/full.exr"'
"$irid" render "$scene" -o "$t/c1.exr" $opts --crop 0,10,0,16 >/dev/null &&
"$irid" render "$scene" -o "$t/c2.exr" $opts --crop 10,24,0,5 >/dev/null &&
"$irid" render "$scene" -o "$t/c3.exr" $opts --crop 10,24,5,16 >/dev/null &&
"$irid" merge "$t/m3.exr" "$t/c3.exr" "$t/c1.exr" "$t/c2.exr" --png "$t/m3.png" >/dev/null; rc=$?
check "three unaligned crops merge (any order), with a PNG" '[ $rc -eq 0 ] && [ -s "$t/m3.png" ]'
check "three unaligned crops are the one-shot render's bytes" 'cmp "$t/m3.exr" "$t/full.exr"'

"$irid" render "$scene" -o "$t/whole.exr" $opts --piece >/dev/null &&
"$irid" merge "$t/mw.exr" "$t/whole.exr" >/dev/null; rc=$?
check "--piece: a piece of the whole image merges alone to the one-shot bytes" \
    '[ $rc -eq 0 ] && cmp "$t/mw.exr" "$t/full.exr"'
out=$("$irid" merge "$t/x.exr" "$t/a.exr" "$t/b.exr" "$t/a.exr" 2>&1); rc=$?
check "a piece given twice is refused, naming it" '[ $rc -ne 0 ] && echo "$out" | grep -q "a.exr: given twice"'

# --tile I/N: bands of 4-row tiles, and of pixel rows when N exceeds the tile rows
ok=1
for i in 0 1 2; do
    "$irid" render "$scene" -o "$t/t$i.exr" $opts --tile $i/3 --tile-size 4 >/dev/null || ok=0
done
check "--tile I/3 renders" '[ $ok -eq 1 ]'
"$irid" merge "$t/mt.exr" "$t/t0.exr" "$t/t1.exr" "$t/t2.exr" >/dev/null; rc=$?
check "--tile 0/3..2/3 merge to the one-shot bytes" '[ $rc -eq 0 ] && cmp "$t/mt.exr" "$t/full.exr"'
ok=1 list=""
for i in 0 1 2 3 4 5 6; do
    "$irid" render "$scene" -o "$t/r$i.exr" $opts --tile $i/7 --tile-size 8 >/dev/null || ok=0
    list="$list $t/r$i.exr"
done
"$irid" merge "$t/mr.exr" $list >/dev/null; rc=$?
check "--tile I/7 (pixel-row bands) cover the image once: merge to the one-shot bytes" \
    '[ $ok -eq 1 ] && [ $rc -eq 0 ] && cmp "$t/mr.exr" "$t/full.exr"'
out=$("$irid" render "$scene" -o "$t/x.exr" $opts --tile 3/3 2>&1); rc=$?
check "--tile 3/3 is refused" '[ $rc -ne 0 ] && echo "$out" | grep -q "tile 3/3"'
out=$("$irid" render "$scene" -o "$t/x.exr" $opts --tile 0/17 2>&1); rc=$?
check "--tile 0/17 of a 16-row image is refused" '[ $rc -ne 0 ] && echo "$out" | grep -q "at most 16"'

# sample ranges
"$irid" render "$scene" -o "$t/s0.exr" $opts --samples 0:1 >/dev/null &&
"$irid" render "$scene" -o "$t/s1.exr" $opts --samples 1:4 >/dev/null; rc=$?
check "two sample ranges render" '[ $rc -eq 0 ]'
"$irid" merge "$t/ms.exr" "$t/s1.exr" "$t/s0.exr" >/dev/null; rc=$?
check "sample ranges merge" '[ $rc -eq 0 ] && [ -s "$t/ms.exr" ]'

# refusals, each naming the file
mkdir "$t/o1" "$t/o2" "$t/o3"
for d in o1 o2 o3; do cp -r "$src/scenes/patches" "$t/$d/"; done
cp "$scene" "$t/o1/same.json"
sed 's/"comment": "/"comment": "a copy: /' "$scene" > "$t/o2/other.json"
cp "$scene" "$t/o3/same.json"
echo >> "$t/o3/patches/plate.bpt"
"$irid" render "$t/o1/same.json" -o "$t/same.exr" $opts --crop 0,24,7,16 >/dev/null
out=$("$irid" merge "$t/x.exr" "$t/a.exr" "$t/same.exr" 2>&1); rc=$?
check "a piece of an identical copy of the scene and its files merges" '[ $rc -eq 0 ] && rm -f "$t/x.exr"'
"$irid" render "$t/o2/other.json" -o "$t/other.exr" $opts --crop 0,24,7,16 >/dev/null
out=$("$irid" merge "$t/x.exr" "$t/a.exr" "$t/other.exr" 2>&1); rc=$?
echo "$out"
check "a piece of another scene text is refused, naming it" \
    '[ $rc -ne 0 ] && echo "$out" | grep -q "other.exr: from another scene"'
"$irid" render "$t/o3/same.json" -o "$t/otherpatch.exr" $opts --crop 0,24,7,16 >/dev/null; rc=$?
out=$("$irid" merge "$t/x.exr" "$t/a.exr" "$t/otherpatch.exr" 2>&1); rc2=$?
echo "$out"
check "a piece of the scene with another patch file is refused, naming it" \
    '[ $rc -eq 0 ] && [ $rc2 -ne 0 ] && echo "$out" | grep -q "otherpatch.exr: from another scene"'
"$irid" render "$scene" -o "$t/seed.exr" $opts --seed 7 --crop 0,24,7,16 >/dev/null
out=$("$irid" merge "$t/x.exr" "$t/a.exr" "$t/seed.exr" 2>&1); rc=$?
echo "$out"
check "a piece with another seed is refused, naming it" \
    '[ $rc -ne 0 ] && echo "$out" | grep -q "seed.exr: rendered with other options: seed 7"'
"$irid" render "$scene" -o "$t/spp8.exr" --width 24 --height 16 --spp 8 --crop 0,24,7,16 >/dev/null
out=$("$irid" merge "$t/x.exr" "$t/a.exr" "$t/spp8.exr" 2>&1); rc=$?
check "a piece with another spp is refused, naming it" \
    '[ $rc -ne 0 ] && echo "$out" | grep -q "spp8.exr: rendered with other options: spp 8"'
"$irid" render "$scene" -o "$t/ov.exr" $opts --crop 0,24,6,16 >/dev/null
out=$("$irid" merge "$t/x.exr" "$t/a.exr" "$t/ov.exr" 2>&1); rc=$?
echo "$out"
check "overlapping crops are refused, naming both files" \
    '[ $rc -ne 0 ] && echo "$out" | grep -q "ov.exr: crop 0,24,6,16 overlaps crop 0,24,0,7 of .*a.exr"'
out=$("$irid" merge "$t/x.exr" "$t/a.exr" 2>&1); rc=$?
echo "$out"
check "a gap is refused, naming the pieces" \
    '[ $rc -ne 0 ] && echo "$out" | grep -q "a.exr: the 1 piece leaves 216 of the 24x16 pixels uncovered"'
check "the refused merge wrote nothing" '[ ! -e "$t/x.exr" ]'
out=$("$irid" merge "$t/x.exr" "$t/a.exr" --allow-gaps 2>&1); rc=$?
check "--allow-gaps merges with a gap" '[ $rc -eq 0 ] && echo "$out" | grep -q "216 pixels not covered"'
out=$("$irid" merge "$t/y.exr" "$t/s0.exr" 2>&1); rc=$?
echo "$out"
check "missing samples at the end are refused, naming the file" \
    '[ $rc -ne 0 ] && echo "$out" | grep -q "s0.exr: samples 1:4 of crop 0,24,0,16 are missing"'
"$irid" render "$scene" -o "$t/s23.exr" $opts --samples 2:4 >/dev/null
out=$("$irid" merge "$t/y.exr" "$t/s0.exr" "$t/s23.exr" 2>&1); rc=$?
echo "$out"
check "missing samples in the middle are refused, naming the file" \
    '[ $rc -ne 0 ] && echo "$out" | grep -q "s23.exr: samples 1:2 of crop 0,24,0,16 are missing"'
"$irid" render "$scene" -o "$t/s02.exr" $opts --samples 0:2 >/dev/null
out=$("$irid" merge "$t/y.exr" "$t/s02.exr" "$t/s1.exr" 2>&1); rc=$?
echo "$out"
check "overlapping sample ranges are refused, naming both files" \
    '[ $rc -ne 0 ] && echo "$out" | grep -q "s1.exr: samples 1:4 overlap samples 0:2 of .*s02.exr"'
out=$("$irid" merge "$t/y.exr" "$t/full.exr" 2>&1); rc=$?
check "a plain render is not a piece, naming it" \
    '[ $rc -ne 0 ] && echo "$out" | grep -q "full.exr: not an irid piece"'
out=$("$irid" render "$scene" -o "$t/x.exr" $opts --crop 0,30,0,5 2>&1); rc=$?
check "a crop outside the image is refused" '[ $rc -ne 0 ] && echo "$out" | grep -q "crop 0,30,0,5"'
out=$("$irid" render "$scene" -o "$t/x.exr" $opts --samples 3:2 2>&1); rc=$?
check "an empty sample range is refused" '[ $rc -ne 0 ] && echo "$out" | grep -q "samples 3:2"'
out=$("$irid" render "$scene" -o "$t/x.exr" $opts --samples 0:5 2>&1); rc=$?
check "samples beyond spp are refused" '[ $rc -ne 0 ] && echo "$out" | grep -q "samples 0:5"'

# several devices in one process: PoCL with two pthread devices
out=$(POCL_DEVICES="pthread pthread" "$irid" devices 2>&1); rc=$?
echo "$out"
check "POCL_DEVICES='pthread pthread' gives two devices" \
    '[ $rc -eq 0 ] && echo "$out" | grep -Eq "^0 " && echo "$out" | grep -Eq "^1 "'
out=$(POCL_DEVICES="pthread pthread" "$irid" --device all render "$scene" -o "$t/two.exr" $opts --tile-size 8 2>&1); rc=$?
echo "$out"
check "--device all renders" '[ $rc -eq 0 ]'
check "--device all: both devices rendered tiles" \
    'echo "$out" | grep -Eq "devices: 0 \(.*\) [1-9][0-9]* tiles, 1 \(.*\) [1-9][0-9]* tiles"'
check "--device all: the one-device bytes" 'cmp "$t/two.exr" "$t/full.exr"'
out=$(POCL_DEVICES="pthread pthread" "$irid" --device 1,0 render "$scene" -o "$t/two10.exr" $opts --tile-size 4 2>&1); rc=$?
check "--device 1,0: the one-device bytes" '[ $rc -eq 0 ] && cmp "$t/two10.exr" "$t/full.exr"'
POCL_DEVICES="pthread pthread" "$irid" --device 0,1 render "$scene" -o "$t/tb.exr" $opts --crop 0,24,7,16 --tile-size 4 >/dev/null; rc=$?
"$irid" merge "$t/mtb.exr" "$t/a.exr" "$t/tb.exr" >/dev/null; rc2=$?
check "a crop on two devices merges with a one-device crop to the one-shot bytes" \
    '[ $rc -eq 0 ] && [ $rc2 -eq 0 ] && cmp "$t/mtb.exr" "$t/full.exr"'
out=$("$irid" --device 0,0 render "$scene" -o "$t/x.exr" $opts 2>&1); rc=$?
check "--device 0,0 is refused" '[ $rc -ne 0 ] && echo "$out" | grep -q "twice"'
out=$("$irid" --device 0,99 render "$scene" -o "$t/x.exr" $opts 2>&1); rc=$?
check "--device 0,99 is refused with the valid range" '[ $rc -ne 0 ] && echo "$out" | grep -q "valid range"'
out=$("$irid" --device all render "$scene" -o "$t/x.exr" $opts --spectral-exr "$t/sp.exr" 2>&1); rc=$?
check "--spectral-exr with several devices is refused" '[ $rc -ne 0 ] && echo "$out" | grep -q "spectral"'


# tools/slurm/render-array.sh against a stand-in sbatch that runs each job
# at once (the array's tasks one by one) and records its options; a real
# one-node Slurm runs it in tests/slurm_real.sh (make test-slurm)
mkdir "$t/bin"
cat > "$t/bin/sbatch" <<'SB'
#!/bin/sh
array="" script=""
for a in "$@"; do
    case $a in
        --array=*) array=${a#--array=} ;;
        -*) ;;
        *) script=$a ;;
    esac
done
echo "$*" >> "$SBATCH_LOG"
id=$(( $(wc -l < "$SBATCH_LOG") + 100 ))
if [ -n "$array" ]; then
    i=${array%-*}
    while [ "$i" -le "${array#*-}" ]; do
        SLURM_ARRAY_TASK_ID=$i sh "$script" > /dev/null || exit 1
        i=$((i + 1))
    done
else
    sh "$script" > /dev/null || exit 1
fi
echo "$id;cluster"
SB
chmod +x "$t/bin/sbatch"
out=$(PATH="$t/bin:$PATH" SBATCH_LOG="$t/sbatch.log" IRID="$irid" \
      sh "$src/tools/slurm/render-array.sh" "$scene" "$t/slurm.exr" 3 $opts --tile-size 4 2>&1); rc=$?
echo "$out"
check "render-array.sh submits and prints both job ids" \
    '[ $rc -eq 0 ] && echo "$out" | grep -q "^render array: 101 " && echo "$out" | grep -q "^merge: 102 "'
check "render-array.sh: the merge runs after every task has ended (afterany)" \
    'grep -q -- "--dependency=afterany:101" "$t/sbatch.log" && grep -q -- "--array=0-2" "$t/sbatch.log"'
check "render-array.sh: the array's pieces merge to the one-shot bytes" 'cmp "$t/slurm.exr" "$t/full.exr"'
pd=$t/slurm.pieces
rm -f "$pd/piece-1.exr" "$t/slurm.exr"
out=$(sh "$pd/merge.sh" 2>&1); rc=$?
echo "$out"
check "merge.sh with a piece missing fails, naming the tile and the command that reruns it" \
    '[ $rc -ne 0 ] && [ ! -e "$t/slurm.exr" ] && echo "$out" | grep -q "tile 1/3 is missing: $pd/piece-1.exr" &&
     echo "$out" | grep -q "^  sbatch --array=1 .*task.sh"'
(cd / && IRID_TASK=1 sh "$pd/task.sh" > /dev/null 2>&1) && sh "$pd/merge.sh" > /dev/null 2>&1; rc=$?
check "IRID_TASK=1 task.sh (from another folder) reruns the piece: merge.sh gives the one-shot bytes" \
    '[ $rc -eq 0 ] && cmp "$t/slurm.exr" "$t/full.exr"'
cp "$pd/piece-2.exr" "$t/piece-2.first"
rm -f "$pd/piece-2.exr"
SGE_TASK_ID=3 sh "$pd/task.sh" > /dev/null 2>&1; rc=$?
check "SGE_TASK_ID=3 (from 1) renders piece 2" '[ $rc -eq 0 ] && cmp "$pd/piece-2.exr" "$t/piece-2.first"'
out=$(env -u SLURM_ARRAY_TASK_ID -u PBS_ARRAY_INDEX -u SGE_TASK_ID -u IRID_TASK sh "$pd/task.sh" 2>&1); rc=$?
check "task.sh without a task index is refused" '[ $rc -ne 0 ] && echo "$out" | grep -q "no task index"'
out=$(IRID_TASK=3 sh "$pd/task.sh" 2>&1); rc=$?
check "task.sh with index 3 of 3 pieces is refused" '[ $rc -ne 0 ] && echo "$out" | grep -q "there are 3 pieces"'

echo "cli_scale: $pass passed, $fail failed"
[ $fail -eq 0 ]
