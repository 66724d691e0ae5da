#!/bin/bash
# A dish of a million cells on Open MPI ranks (bin/culture-mpi, `make
# culture-mpi`): a random culture at 500 cells/mm^2 (a square of 44.7 mm),
# the pair network in the frozen geometry with pairs cut at 200 um, 1e4 time
# units, 11 saved times. Measured on a 2-core machine (doc/culture.md §9,
# `make culture-bench`): see there for the CPU time and memory a cell, from
# which the ranks below are sized. Restartable: resubmit after a time-out or
# a failure and it continues from the checkpoint at the last saved time; the
# output is the same bytes at any number of ranks and threads.
#
#   sbatch examples/culture.sbatch                         (1e6 cells)
#   CELLS=20000 TMAX=500 OUT=small.h5 sbatch examples/culture.sbatch   (a small test)
#   CELLS= TABLE=dish.csv PIXEL=0.65 sbatch examples/culture.sbatch    (a Fiji table)
#SBATCH --job-name=es-culture
#SBATCH --ntasks=8
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=2G
#SBATCH --time=02:00:00
#SBATCH --output=es-culture-%j.log
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
CELLS=${CELLS-1000000}
TMAX=${TMAX:-10000}
OUT=${OUT:-data/culture_1e6.h5}
CKPT=${CKPT:-${OUT%.h5}.ckpt}
if [ -n "$CELLS" ]; then
  DISH=(--generate "$CELLS" --density "${DENSITY:-500}" --order "${ORDER:-0}" --seed "${SEED:-1}")
else
  DISH=(--cells "$TABLE" ${PIXEL:+--pixel-size "$PIXEL"})
fi
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
# mpirun takes its ranks and hosts from the Slurm allocation
mpirun ${MPIRUN_FLAGS:-} bin/culture-mpi -q "${DISH[@]}" --geometry frozen --cycle self \
  --cutoff "${CUTOFF:-200}" --tmax "$TMAX" --n-save "${NSAVE:-11}" --checkpoint "$CKPT" -o "$OUT"
