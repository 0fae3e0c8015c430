#!/bin/sh
# The gallery (`make gallery`, issue 16): every scene at 1280x720, checked for
# convergence, Fig. 6(a) and (b) side by side, and two animations.
#
# For each scene:
#   - the image: build/gallery/NAME.piece.exr (irid render --piece: the sums,
#     for the check), merged to build/gallery/NAME.exr and
#     docs/gallery/NAME.png (1280x720), and docs/gallery/small/NAME.png
#     (640x360, the README's: tools/pngtool.py shrink, in linear light);
#   - the check: a second render with 4x the samples and another seed
#     (build/gallery/NAME.ref.exr), and `irid-bench compare --scene`: the mean
#     CIEDE2000 of the image against it over every pixel and over the
#     objects' own pixels (those that differ from the background by more
#     than 0.5).  The objects' mean must be at most MAX_DE (1): a scene over
#     it is reported and the script exits 1 at the end (after writing
#     everything else), so a gallery that has not converged cannot pass
#     unnoticed.
# Then docs/gallery/fig6.png (Fig. 6(a) and (b) side by side, each shrunk to
# 640x360), the angle sweep of the plates (docs/gallery/plates-sweep.png) and
# the turntable of the beetle (docs/gallery/beetle-turntable.png), animated
# PNGs of frames rendered with --set camera.from=[...].
# docs/gallery/times.md records every render's size, samples, time and error
# (regenerated, never edited by hand).
#
# Usage: tools/gallery.sh [IRID [IRID_BENCH]]
# GALLERY_QUICK=1: an eighth of the size in each direction, the samples
#   divided by 4 (min 2), and 4 frames per animation at a quarter of its size
#   and 2 spp: checks the script, not
#   the gallery (its output goes to build/gallery-quick/, docs/ is left alone;
#   the convergence bound is not applied).
set -eu
irid="${1:-build/irid}"
bench="${2:-$(dirname "$irid")/irid-bench}"
here=$(cd "$(dirname "$0")" && pwd)
pngtool="python3 $here/pngtool.py"
MAX_DE=1
quick="${GALLERY_QUICK:-0}"
if [ "$quick" = 1 ]; then
    out=build/gallery-quick
    docs=build/gallery-quick/docs
    div=8 frames_sweep=4 frames_turn=4
else
    out=build/gallery
    docs=docs/gallery
    div=1 frames_sweep=24 frames_turn=36
fi
mkdir -p "$out/frames" "$docs/small"
times=$docs/times.md
tmp=$times.tmp
fail=0

secs_of() { sed -n 's/.* in \([0-9.]*\) s,.*/\1/p'; }

{
    echo "| scene | size | samples per pixel | wavelengths | render time (s) | CIEDE2000 against 4x samples: all pixels | objects' pixels | the reference's time (s) | command |"
    echo "|---|---|---|---|---|---|---|---|---|"
} > "$tmp"

# scene width height spp
while read -r name w h spp; do
    [ -n "$name" ] || continue
    if [ "$quick" = 1 ]; then
        w=$((w / div)) h=$((h / div)) spp=$((spp / 4))
        [ "$spp" -ge 2 ] || spp=2
    fi
    rspp=$((4 * spp))
    cmd="irid render scenes/$name.json -o $out/$name.piece.exr --piece --width $w --height $h --spp $spp"
    line=$("$irid" render "scenes/$name.json" -o "$out/$name.piece.exr" --piece --width "$w" --height "$h" --spp "$spp" | grep "^rendered")
    echo "$line"
    secs=$(echo "$line" | secs_of)
    wl=$(echo "$line" | sed -n 's/.*spp, \([0-9]*\) wavelengths.*/\1/p')
    "$irid" merge "$out/$name.exr" "$out/$name.piece.exr" --png "$docs/$name.png" > /dev/null
    $pngtool shrink "$docs/$name.png" "$docs/small/$name.png" 2
    rline=$("$irid" render "scenes/$name.json" -o "$out/$name.ref.exr" --piece --width "$w" --height "$h" --spp "$rspp" --seed 1000 | grep "^rendered")
    rsecs=$(echo "$rline" | secs_of)
    cmp=$("$bench" compare --scene "scenes/$name.json" "$out/$name.ref.exr" "$out/$name.piece.exr")
    de=$(echo "$cmp" | sed -n 's/.* mean_ciede2000=\([0-9.]*\) .*/\1/p')
    de_obj=$(echo "$cmp" | sed -n 's/.*mean_ciede2000_object=\([0-9.]*\).*/\1/p')
    echo "  $name: mean CIEDE2000 against $rspp samples (seed 1000): $de over all pixels, $de_obj over the objects' pixels"
    if [ "$quick" != 1 ] && awk -v a="$de_obj" -v m="$MAX_DE" 'BEGIN { exit !(a > m) }'; then
        echo "gallery: FAIL: $name has not converged: mean CIEDE2000 $de_obj over its objects' pixels against 4x the samples (at most $MAX_DE); raise its samples in tools/gallery.sh" >&2
        fail=1
    fi
    echo "| $name | ${w}x$h | $spp | $wl | $secs | $de | $de_obj | $rsecs ($rspp spp) | \`$cmd\` |" >> "$tmp"
done <<EOF_SCENES
plates-uniform 1280 720 16
plates-fluctuated 1280 720 16
seashell 1280 720 32
beetle 1280 720 160
plates-sky 1280 720 16
plates-studio 1280 720 16
EOF_SCENES

# Fig. 6(a) and (b) side by side, as in the paper
$pngtool montage "$docs/fig6.png" 2 "$docs/plates-uniform.png" "$docs/plates-fluctuated.png"

# anim NAME SCENE W H SPP DELAY_MS FRAME_COUNT: frames from camera positions
# (one "x y z" line per frame on stdin), then the animated PNG
anim() {
    name=$1 scene=$2 aw=$3 ah=$4 aspp=$5 delay=$6
    if [ "$quick" = 1 ]; then
        aw=$((aw / 4)) ah=$((ah / 4)) aspp=2
    fi
    k=0 total=0 list=""
    while read -r x y z; do
        f=$(printf '%s/frames/%s-%03d' "$out" "$name" "$k")
        line=$("$irid" render "scenes/$scene.json" -o "$f.exr" --png "$f.png" --width "$aw" --height "$ah" --spp "$aspp" \
               --set "camera.from=[$x,$y,$z]" | grep "^rendered")
        total=$(awk -v a="$total" -v b="$(echo "$line" | secs_of)" 'BEGIN { printf "%.2f", a + b }')
        list="$list $f.png"
        k=$((k + 1))
    done
    echo "$name: $k frames, ${aw}x$ah, $aspp spp, $total s"
    # shellcheck disable=SC2086
    $pngtool apng "$docs/$name.png" "$delay" $list
    echo "| $name (animation, $k frames) | ${aw}x$ah | $aspp | | $total | | | | \`irid render scenes/$scene.json --set camera.from=[...]\` per frame |" >> "$tmp"
}

# The plates from 10 to 75 degrees off their normal (+y) and back, in the
# plane x = 0 through the scene's camera target (0, 0, 0.1), at its distance.
awk -v n="$frames_sweep" 'BEGIN {
    d = sqrt(3.4 * 3.4 + 5.1 * 5.1); pi = atan2(0, -1)
    for (k = 0; k < n; k++) {
        t = k / n; s = t < 0.5 ? 2 * t : 2 - 2 * t          # there and back
        a = (10 + 65 * (0.5 - 0.5 * cos(pi * s))) * pi / 180  # eased
        printf "0 %.5f %.5f\n", d * cos(a), 0.1 + d * sin(a)
    }
}' | anim plates-sweep plates-uniform 480 270 16 120

# The beetle turned once about its up axis (z) under its fixed light: the
# camera circles the target (0, 0.1, 0) at the scene's height and distance.
awk -v n="$frames_turn" 'BEGIN {
    pi = atan2(0, -1); r = sqrt(2.2 * 2.2 + 2.5 * 2.5); a0 = atan2(-2.5, 2.2)
    for (k = 0; k < n; k++) {
        a = a0 + 2 * pi * k / n
        printf "%.5f %.5f 3.6\n", r * cos(a), 0.1 + r * sin(a)
    }
}' | anim beetle-turntable beetle 400 300 32 110

cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
{
    echo
    echo "Measured on: $cpu, $(nproc) cores, OpenCL device: $("$irid" devices | sed -n 's/^0 *\(.*\) CPU .*/\1/p' | sed 's/ *$//'); $(date -u +%Y-%m-%d), commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)."
    echo "Each scene's check: its image against a render with 4x the samples and seed 1000 (\`irid-bench compare --scene\`); the bound is $MAX_DE over the objects' pixels."
} >> "$tmp"
mv "$tmp" "$times"
cat "$times"
ls -l "$docs"/*.png "$docs"/small/*.png
if [ "$fail" != 0 ]; then
    echo "gallery: FAIL: a scene has not converged (above)" >&2
    exit 1
fi
