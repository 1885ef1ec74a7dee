#!/bin/bash
#SBATCH --job-name=visforce-merge
#SBATCH --time=00:10:00
# sbatch --dependency=afterok:JOB examples/slurm/merge.sh [OUT]
# Once every task of sweep-array.sh's job JOB is done: its parts joined into OUT/sweep.csv and
# OUT/sweep.json, byte for byte what one machine writes (a part missing is refused).
set -euo pipefail
out=${1:-out/robust}
"${VISFORCE_CLI:-./build/visforce}" sweep-merge "$out"/part-* --out "$out"
