#!/bin/sh
# Rendering: time against mean CIEDE2000 from a 64-spp, 64-wavelength reference
# of the same scene, for each setting of `irid bench render`; a Markdown table.
# Usage: bench/render.sh [IRID_BINARY] SCENE...
irid="${1:-build/irid}"
shift
echo "| scene | setting | samples per pixel | wavelengths | seconds | mean CIEDE2000 vs reference |"
echo "|---|---|---|---|---|---|"
for scene in "$@"; do
    "$irid" bench render "$scene" | while read -r line; do
        v=$(echo "$line" | sed -n 's/.*variant=\([^ ]*\).*/\1/p')
        spp=$(echo "$line" | sed -n 's/.* spp=\([^ ]*\).*/\1/p')
        wl=$(echo "$line" | sed -n 's/.*wavelengths=\([^ ]*\).*/\1/p')
        s=$(echo "$line" | sed -n 's/.*seconds=\([^ ]*\).*/\1/p')
        e=$(echo "$line" | sed -n 's/.*mean_ciede2000=\([^ ]*\).*/\1/p')
        echo "| $(basename "$scene" .json) | $v | $spp | $wl | $s | ${e:-(reference)} |"
    done
done
