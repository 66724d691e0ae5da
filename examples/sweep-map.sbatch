#!/bin/bash
# The simulation-verified state map at d/l = 2.5 on a 1-degree grid: 91 x 181
# orientations, four initial phase differences a cell (65 884 direct
# simulations of 1e5 time units, 1e6 RK4 steps, each). Measured here with
# --dry-run (doc/sweeps.md): 2.16 s a cell on one core, 9.9 core-hours in
# all; on 4 nodes of 32 cores about 5 minutes. Restartable: resubmit the same
# script after a time-out or a failure and it continues from the checkpoint.
#
#   sbatch examples/sweep-map.sbatch                       (the 1-degree map)
#   GRID="--axis theta1=0:90deg:3 --axis theta2=0:90deg:2" TMAX=600 \
#     OUT=small.h5 sbatch examples/sweep-map.sbatch         (a tiny test)
#SBATCH --job-name=es-sweep
#SBATCH --ntasks=4
#SBATCH --cpus-per-task=1
#SBATCH --time=12:00:00
#SBATCH --output=es-sweep-%j.log
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
GRID=${GRID:---axis theta1=0:90deg:91 --axis theta2=0:180deg:181}
TMAX=${TMAX:-100000}
OUT=${OUT:-data/sweep_dns_map.h5}
CKPT=${CKPT:-${OUT%.h5}.ckpt}
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
# mpirun takes its ranks and hosts from the Slurm allocation
mpirun ${MPIRUN_FLAGS:-} bin/sweep -q --method dns $GRID --d-over-l 2.5 --tmax "$TMAX" \
  --tile 1 --checkpoint "$CKPT" -o "$OUT"
