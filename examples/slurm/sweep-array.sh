#!/bin/bash
#SBATCH --job-name=visforce-sweep
#SBATCH --array=1-16
#SBATCH --cpus-per-task=8
#SBATCH --time=01:00:00
# sbatch [--array=LIST] examples/slurm/sweep-array.sh [SWEEP [PARTS [OUT]]]
# Task I of the array runs part I of PARTS of the sweep on its own machine, into OUT/part-I,
# resumably: a task requeued, or submitted again alone (--array=I), continues from its journal.
# PARTS is the number of parts the sweep is cut into, not the number of tasks of this submission.
set -euo pipefail
sweep=${1:-sweeps/gain_a_robustness.yaml}
parts=${2:-16}
out=${3:-out/robust}
status=0
srun "${VISFORCE_CLI:-./build/visforce}" sweep "$sweep" \
  --shard "${SLURM_ARRAY_TASK_ID}/${parts}" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --out "${out}/part-${SLURM_ARRAY_TASK_ID}" || status=$?
# 4: some rows failed, all written ("N of M rows failed" in the task's log): the part is complete,
# so the task succeeds and merge.sh (afterok) follows.
[ "$status" -eq 4 ] && status=0
exit "$status"
