#!/bin/bash
# The simulation-verified state map at d/l = 2.5 on a 1-degree grid: 91 x 181
# orientations, four initial phase differences a cell (65 884 direct
# simulations, each stopped when locked or drifting, tmax = 1e8 the cap;
# projective bursts of the full model, doc/sweeps.md). bin/sweep --dry-run
# predicts ~0.08 core-hours in all (measured: doc/sweeps.md); on 4 tasks a
# few minutes. Restartable: resubmit the same script after a time-out or a
# failure and it continues from the checkpoint.
#
#   sbatch examples/sweep-map.sbatch                       (the 1-degree map)
#   GRID="--axis theta1=0:90deg:3 --axis theta2=0:90deg:2" TMAX=600 \
#     OUT=small.h5 sbatch examples/sweep-map.sbatch         (a tiny test)
#SBATCH --job-name=es-sweep
#SBATCH --ntasks=4
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=es-sweep-%j.log
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
GRID=${GRID:---axis theta1=0:90deg:91 --axis theta2=0:180deg:181}
TMAX=${TMAX:-1e8}
OUT=${OUT:-data/sweep_dns_map.h5}
CKPT=${CKPT:-${OUT%.h5}.ckpt}
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
# mpirun takes its ranks and hosts from the Slurm allocation
mpirun ${MPIRUN_FLAGS:-} bin/sweep -q --method dns $GRID --d-over-l 2.5 --tmax "$TMAX" \
  --tile 1 --checkpoint "$CKPT" -o "$OUT"
