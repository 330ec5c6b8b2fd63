#!/bin/bash
# Rank a design campaign on a Slurm cluster with condor's MPI scheduler (docs/cluster.md).
#
#   sbatch share/slurm/condor-rank.sbatch designs/*/*.toml
#
# One worker rank per node, using all of that node's cores; rank 0 (the coordinator, nearly
# idle) shares the first node. Submit the same command again after a time-out or a failure:
# finished runs are reused, interrupted ones resume from their checkpoint.
#
# Adapt the #SBATCH lines (partition, account, time) to your site.
#SBATCH --job-name=condor-rank
#SBATCH --nodes=64
#SBATCH --ntasks-per-node=1
#SBATCH --exclusive
#SBATCH --time=12:00:00
#SBATCH --output=condor-rank-%j.log

set -euo pipefail

# Settings (override on the sbatch command line: sbatch --export=ALL,DELTAS=0.3,0.6 ...).
CONDOR=${CONDOR:-condor}                       # the MPI build of condor on every node's PATH
OUT=${OUT:-$SLURM_SUBMIT_DIR/condor-rank}      # on a file system every node shares
DELTAS=${DELTAS:-0.2,0.4,0.6,0.8}
SEEDS=${SEEDS:-1}
PRESET=${PRESET:-fast}
# A run not reported within this many seconds is counted failed and its rank dropped (0: off).
# Set it above your longest run: with mpirun --enable-recovery (below) a node that dies then costs
# only the runs it held, which the ranking lists as failed and the next submission redoes.
export CONDOR_RUN_TIMEOUT=${CONDOR_RUN_TIMEOUT:-0}

if [ "$#" -eq 0 ]; then
  echo "usage: sbatch condor-rank.sbatch DESIGN.toml..." >&2
  exit 2
fi
cd "$SLURM_SUBMIT_DIR"

threads=${SLURM_CPUS_ON_NODE:-0}  # 0: condor uses every core it sees
ranks=$((SLURM_JOB_NUM_NODES + 1))

# --map-by node places rank 0 and rank N on the first node, ranks 1..N-1 one per other node;
# --oversubscribe allows that second process on the first node; --bind-to none lets each rank's
# threads use the whole node; --enable-recovery keeps the job alive when one rank dies.
mpirun -np "$ranks" --map-by node --oversubscribe --bind-to none --enable-recovery \
  "$CONDOR" rank "$@" --delta "$DELTAS" --seeds "$SEEDS" --preset "$PRESET" \
  --threads "$threads" --out "$OUT" --progress
