#!/usr/bin/env bash
# A Slurm job array over a sweep's manifest (sweeps/README.md): one array task per manifest line.
#   build/release/pfsph sweep sweeps/sliding-drops.toml --manifest --threads 2   # writes OUTPUT/manifest.txt
#   sbatch --array=1-$(wc -l < sweeps/results/sliding-drops/manifest.txt) sweeps/slurm-array.sh \
#          sweeps/results/sliding-drops/manifest.txt
#   build/release/pfsph sweep sweeps/sliding-drops.toml --collect                # after the array: tables, report
# Slurm sends SIGTERM at the time limit (and --signal=B:TERM@120 asks for it 120 s early): pfsph writes the
# run's checkpoint and exits 130 (B: signals the batch step, which exec made pfsph itself); resubmitting the same array (or `--requeue`) resumes every interrupted
# run from its checkpoint and skips the finished ones.
#SBATCH --job-name=pfsph-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --signal=B:TERM@120
#SBATCH --output=pfsph-sweep-%A_%a.log
set -euo pipefail
manifest=${1:?usage: sbatch --array=1-N slurm-array.sh MANIFEST}
line=$(sed -n "${SLURM_ARRAY_TASK_ID}p" "$manifest")
[ -n "$line" ] || { echo "no line ${SLURM_ARRAY_TASK_ID} in $manifest" >&2; exit 1; }
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
# exec: the signal reaches pfsph itself, not a shell that would die without a checkpoint
eval "exec $line"
