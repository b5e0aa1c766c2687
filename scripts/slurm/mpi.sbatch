#!/usr/bin/env bash
# One crawlbench run over the ranks of an MPI job: srun starts one rank per task; rank 0 hands
# out trials and writes OUT, every rank runs -j CPUS_PER_TASK trial threads.
#   sbatch --nodes=4 --ntasks-per-node=1 --cpus-per-task=32 scripts/slurm/mpi.sbatch SUITE OUT [run options]
# A rerun of the same command continues the run (--resume) when OUT already holds one, e.g.
# after a node failure ended the job.
# Debian's OpenMPI 4.1 is built with PMIx and Slurm support: srun --mpi=pmix starts the ranks
# directly (SRUN_MPI=pmi2 or another `srun --mpi=list` entry where a site's Slurm differs).
#SBATCH --job-name=crawlbench-mpi
set -euo pipefail

if [[ $# -lt 2 ]]; then
  echo "usage: sbatch [--nodes N --ntasks-per-node 1 --cpus-per-task C] mpi.sbatch SUITE OUT [run options]" >&2
  exit 2
fi
suite=$1
out=$2
shift 2
resume=()
[[ -f $out/run.json ]] && resume=(--resume)
exec srun --mpi="${SRUN_MPI:-pmix}" "${CRAWLBENCH:-crawlbench}" run "$suite" --mpi \
  -j "${SLURM_CPUS_PER_TASK:-1}" -o "$out" "${resume[@]}" "$@"
