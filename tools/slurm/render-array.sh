#!/bin/sh
# tools/slurm/render-array.sh SCENE OUT.exr N [irid render options...]
#
# Submit a render as a Slurm job array of N pieces (`irid render --tile
# I/N`, the fixed split of docs/renderer.md) and a merge job that runs once
# every task has ended (--dependency=afterany), then print both job ids.
#
# It writes two scripts into the pieces folder, OUT.pieces/ (PIECES_DIR to
# change it), and submits them:
#  - task.sh renders piece I (OUT.pieces/piece-I.exr).  I is $IRID_TASK, else
#    the batch system's task index: Slurm's SLURM_ARRAY_TASK_ID, PBS Pro's
#    PBS_ARRAY_INDEX (both from 0), or SGE's SGE_TASK_ID (from 1, so
#    `qsub -t 1-N` runs the same pieces).  It also runs by hand:
#    `IRID_TASK=3 sh OUT.pieces/task.sh`.
#  - merge.sh checks that every piece is there and runs `irid merge`; a
#    missing piece (a task that failed or was cancelled) makes it fail with a
#    message naming the tile, its log and the commands that rerun it alone
#    and merge again.  Under afterok a failed task would instead leave the
#    merge pending for ever (Slurm's DependencyNeverSatisfied), naming
#    nothing; tests/slurm_real.sh checks this behaviour on a real Slurm.
# Logs: OUT.pieces/render-I.log and OUT.pieces/merge.log.  Pieces of an
# earlier submission into the same folder are removed first, so a failed
# task cannot be hidden by an old piece.
#
# Environment: IRID (the irid binary; default: irid on PATH, resolved now),
# SBATCH_OPTS (extra sbatch options for both jobs, e.g. "--partition=gpu
# --time=01:00:00"), MERGE_OPTS (extra irid merge options, e.g. "--png
# OUT.png").  The jobs run in the current directory, which every node must
# see (a shared file system).  Starts no Slurm daemon.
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
case $irid in /*) ;; *) irid=$(pwd)/$irid ;; esac

# single-quote a word for the job's shell
q() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/'\\\\''/g")"; }

dir=${PIECES_DIR:-${out%.exr}.pieces}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd) # absolute: the scripts and logs are found from anywhere
here=$(pwd)
opts=""
for a in "$@"; do opts="$opts $(q "$a")"; done

i=0 pieces=""
while [ $i -lt "$n" ]; do
    rm -f "$dir/piece-$i.exr"
    pieces="$pieces $(q "$dir/piece-$i.exr")"
    i=$((i + 1))
done

# how to resubmit pieces (after "--array=LIST") and the merge by hand; merge.sh prints these
resubmit_task=" --job-name=irid-render --output=$(q "$dir/render-%a.log") $(q "$dir/task.sh")"
resubmit_merge="sbatch --job-name=irid-merge --output=$(q "$dir/merge.log") $(q "$dir/merge.sh")"

cat > "$dir/task.sh.tmp" <<EOF
#!/bin/sh
# Piece I of $n of $scene, written by tools/slurm/render-array.sh (see there).
# I: \$IRID_TASK, else SLURM_ARRAY_TASK_ID or PBS_ARRAY_INDEX (from 0), else SGE_TASK_ID (from 1).
if [ -n "\${IRID_TASK:-}" ]; then i=\$IRID_TASK
elif [ -n "\${SLURM_ARRAY_TASK_ID:-}" ]; then i=\$SLURM_ARRAY_TASK_ID
elif [ -n "\${PBS_ARRAY_INDEX:-}" ]; then i=\$PBS_ARRAY_INDEX
elif [ -n "\${SGE_TASK_ID:-}" ] && [ "\$SGE_TASK_ID" != undefined ]; then i=\$((SGE_TASK_ID - 1))
else
    echo "task.sh: no task index (IRID_TASK, SLURM_ARRAY_TASK_ID, PBS_ARRAY_INDEX or SGE_TASK_ID)" >&2
    exit 2
fi
case \$i in
    ''|*[!0-9]*) echo "task.sh: the task index must be a number from 0 to $((n - 1)), not '\$i'" >&2; exit 2 ;;
esac
[ "\$i" -lt $n ] || { echo "task.sh: task index \$i, but there are $n pieces (0 to $((n - 1)))" >&2; exit 2; }
cd $(q "$here") || exit 1
exec $(q "$irid") render $(q "$scene") -o $(q "$dir")/piece-\$i.exr --tile \$i/$n$opts
EOF

cat > "$dir/merge.sh.tmp" <<EOF
#!/bin/sh
# The merge of the $n pieces of $scene, written by tools/slurm/render-array.sh (see there).
d=$(q "$dir")
cd $(q "$here") || exit 1
missing="" i=0
while [ \$i -lt $n ]; do
    if [ ! -s "\$d/piece-\$i.exr" ]; then
        echo "merge.sh: tile \$i/$n is missing: \$d/piece-\$i.exr was not written (its task failed or was cancelled; its log: \$d/render-\$i.log)" >&2
        missing="\$missing\${missing:+,}\$i"
    fi
    i=\$((i + 1))
done
if [ -n "\$missing" ]; then
    echo "merge.sh: nothing merged. Rerun the missing tasks alone, then merge again (with the sbatch options of the first submission, if any):" >&2
    printf '  sbatch --array=%s%s\n  %s\n' "\$missing" $(q "$resubmit_task") $(q "$resubmit_merge") >&2
    exit 1
fi
exec $(q "$irid") merge $(q "$out")$pieces ${MERGE_OPTS:-}
EOF
mv -f "$dir/task.sh.tmp" "$dir/task.sh"
mv -f "$dir/merge.sh.tmp" "$dir/merge.sh"
chmod +x "$dir/task.sh" "$dir/merge.sh"

# shellcheck disable=SC2086
array=$(sbatch --parsable ${SBATCH_OPTS:-} --job-name=irid-render --array=0-$((n - 1)) \
            --output="$dir/render-%a.log" "$dir/task.sh") ||
    { echo "$0: sbatch refused the job array (its message is above)" >&2; exit 1; }
array=${array%%;*} # "id;cluster" on federated set-ups
# shellcheck disable=SC2086
mid=$(sbatch --parsable ${SBATCH_OPTS:-} --job-name=irid-merge --dependency=afterany:"$array" \
          --output="$dir/merge.log" "$dir/merge.sh") ||
    { echo "$0: sbatch refused the merge job (its message is above); the array $array is queued: cancel it (scancel $array) or submit the merge yourself: sbatch --dependency=afterany:$array ${resubmit_merge#sbatch }" >&2; exit 1; }
mid=${mid%%;*}
echo "render array: $array ($n pieces in $dir)"
echo "merge: $mid (after every task has ended) -> $out"
