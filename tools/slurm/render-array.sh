#!/bin/sh
# tools/slurm/render-array.sh SCENE OUT.exr N [irid render options...]
#
# Submit a render as a Slurm job array of N pieces (`irid render --tile
# $SLURM_ARRAY_TASK_ID/N`, the fixed split of docs/renderer.md) and a merge
# job that runs once every piece succeeded (--dependency=afterok), then print
# both job ids.  The pieces and the logs go to OUT.pieces/ (PIECES_DIR to
# change it).  Environment: IRID (the irid binary; default: irid on PATH,
# resolved now), SBATCH_OPTS (extra sbatch options for both jobs, e.g.
# "--partition=gpu --time=01:00:00"), MERGE_OPTS (extra irid merge options,
# e.g. "--png OUT.png").  Jobs run in the current directory, which every
# node must see (a shared file system).  Starts no Slurm daemon.
set -eu

if [ $# -lt 3 ]; then
    echo "usage: $0 SCENE OUT.exr N [irid render options...]" >&2
    exit 2
fi
scene=$1 out=$2 n=$3
shift 3
case $n in
    ''|*[!0-9]*|0) echo "$0: N must be a positive number, not '$n'" >&2; exit 2 ;;
esac
[ -r "$scene" ] || { echo "$0: cannot read the scene $scene" >&2; exit 1; }
command -v sbatch >/dev/null 2>&1 || { echo "$0: sbatch not found (is Slurm installed?)" >&2; exit 1; }
irid=${IRID:-$(command -v irid || true)}
[ -n "$irid" ] && [ -x "$irid" ] || { echo "$0: no irid binary (set IRID)" >&2; exit 1; }

# single-quote a word for the job's shell
q() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/'\\\\''/g")"; }

dir=${PIECES_DIR:-${out%.exr}.pieces}
mkdir -p "$dir"
opts=""
for a in "$@"; do opts="$opts $(q "$a")"; done

# the array: piece I of N; $SLURM_ARRAY_TASK_ID is expanded in the job
render="$(q "$irid") render $(q "$scene") -o $(q "$dir")/piece-\$SLURM_ARRAY_TASK_ID.exr --tile \$SLURM_ARRAY_TASK_ID/$n$opts"
# shellcheck disable=SC2086
array=$(sbatch --parsable ${SBATCH_OPTS:-} --job-name=irid-render --array=0-$((n - 1)) \
            --output="$dir/render-%a.log" --wrap="$render")
array=${array%%;*} # "id;cluster" on federated set-ups

pieces=""
i=0
while [ $i -lt "$n" ]; do
    pieces="$pieces $(q "$dir/piece-$i.exr")"
    i=$((i + 1))
done
merge="$(q "$irid") merge $(q "$out")$pieces ${MERGE_OPTS:-}"
# shellcheck disable=SC2086
mid=$(sbatch --parsable ${SBATCH_OPTS:-} --job-name=irid-merge --dependency=afterok:"$array" \
          --output="$dir/merge.log" --wrap="$merge")
mid=${mid%%;*}
echo "render array: $array ($n pieces in $dir)"
echo "merge: $mid (after the array succeeds) -> $out"
