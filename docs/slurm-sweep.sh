#!/bin/bash
# A microcomp design study on a Slurm cluster: one MPI rank per core over
# several nodes. Rank 0 hands out the points and is the only writer of the
# study folder, which must be on a file system every node sees. Resubmitting
# the same script resumes the study where it stopped (finished points are kept
# in study.sqlite and skipped).
#
#   sbatch docs/slurm-sweep.sh validation/studies/diaphragm-thickness.yaml results/study
#
#SBATCH --job-name=microcomp-sweep
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=microcomp-sweep-%j.log
set -euo pipefail

study=${1:?usage: sbatch slurm-sweep.sh STUDY.yaml OUTPUT_FOLDER}
output=${2:?usage: sbatch slurm-sweep.sh STUDY.yaml OUTPUT_FOLDER}
microcomp=${MICROCOMP:-$(command -v microcomp || echo build/bin/microcomp)}

# Each rank computes one point at a time on one core.
export OMP_NUM_THREADS=1
srun --mpi=pmix "$microcomp" sweep "$study" -o "$output" -q
