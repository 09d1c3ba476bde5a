#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# slurm.sh -- the sweep as a Slurm job array: one array task per run target
# (make list), submitted with sbatch --wait, then the summary gathered on
# the submitting host once the array has ended.  The same targets and files
# as `make -j N`, so the same summary bytes; OUT must be on a file system the
# nodes share.
#   sh slurm.sh [VAR=VALUE ...]        (the Makefile's variables)
# Environment: SBATCH_ARGS, more sbatch options (e.g. "-p long --mem=1G");
# sbatch's own SBATCH_* variables work as usual.  The job script is written
# to OUT/sweep.sbatch (kept: it can be resubmitted by hand) and each task
# logs to OUT/slurm-JOB_TASK.log.  Exit 1 when a task fails.
set -eu
HERE=$(cd "$(dirname "$0")" && pwd)
command -v sbatch > /dev/null 2>&1 || { echo "slurm.sh: sbatch not found (Debian: slurm-client)" >&2; exit 1; }
q() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/'\\\\''/g")"; }   # one shell word
mk="make -s -f $(q "$HERE/Makefile")"
for a in "$@"; do mk="$mk $(q "$a")"; done
targets=$(eval "$mk list")
n=$(printf '%s\n' "$targets" | wc -l)
out=$(eval "$mk outdir")
mkdir -p "$out"
script="$out/sweep.sbatch"
{
	echo "#!/bin/sh"
	echo "#SBATCH --job-name=msk-fes-sweep"
	echo "#SBATCH --array=0-$((n - 1))"
	echo "#SBATCH --ntasks=1"
	echo "#SBATCH --output=$out/slurm-%A_%a.log"
	echo "set -eu"
	printf 'set --'; for t in $targets; do printf ' %s' "$(q "$t")"; done; echo
	echo 'shift "$SLURM_ARRAY_TASK_ID"'
	echo "exec $mk \"\$1\""
} > "$script.tmp"
mv "$script.tmp" "$script"
# shellcheck disable=SC2086
sbatch --wait --parsable ${SBATCH_ARGS:-} "$script" > /dev/null
eval "$mk"
