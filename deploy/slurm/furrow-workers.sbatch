#!/bin/bash
# furrow workers as a Slurm array job against one furrow-server (which runs elsewhere: a login
# or service node, with --listen, --tokens and ideally TLS).
#   FURROW_SERVER=head:50551 FURROW_TOKEN_FILE=$HOME/.furrow/worker-token \
#     sbatch --array=0-31 deploy/slurm/furrow-workers.sbatch
# Each array task is one worker that serves runs until the queue stays empty for
# FURROW_IDLE_EXIT_S seconds (so the allocation is given back) or the job's time runs out.
# Slurm sends SIGTERM before the time limit (--signal below): the worker hands its run back.
#SBATCH --job-name=furrow-workers
#SBATCH --cpus-per-task=4
#SBATCH --mem=4G
#SBATCH --time=04:00:00
#SBATCH --signal=TERM@60
#SBATCH --output=furrow-worker-%A_%a.log
set -euo pipefail
: "${FURROW_SERVER:?set FURROW_SERVER=host:port of the furrow-server}"
: "${FURROW_TOKEN_FILE:?set FURROW_TOKEN_FILE to a file holding a worker-role token}"
WORKER=${FURROW_WORKER:-furrow-worker}
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
args=(--server "$FURROW_SERVER" --token-file "$FURROW_TOKEN_FILE"
      --name "slurm-${SLURM_ARRAY_JOB_ID:-0}-${SLURM_ARRAY_TASK_ID:-0}"
      --threads "$OMP_NUM_THREADS" --bed-cache "${FURROW_BED_CACHE:-${TMPDIR:-/tmp}/furrow-beds}")
[ -n "${FURROW_TLS_CA:-}" ] && args+=(--tls-ca "$FURROW_TLS_CA")
[ -n "${FURROW_EXTRA_ARGS:-}" ] && read -r -a extra <<< "$FURROW_EXTRA_ARGS" && args+=("${extra[@]}")
# exec: Slurm's SIGTERM reaches the worker itself.
exec "$WORKER" "${args[@]}" --idle-exit-s "${FURROW_IDLE_EXIT_S:-120}"
