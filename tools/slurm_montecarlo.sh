#!/usr/bin/env bash
# Runs an `ezlift montecarlo` study on a Slurm cluster: a job array of n shards (each
# `ezlift montecarlo ARGS --shard i/n --out DIR/shard-i`), then a merge job (after all shards
# succeeded) into DIR/merged. Rerunning the same command resumes every shard where it stopped.
#
# Usage: tools/slurm_montecarlo.sh --shards N --out DIR [--ezlift PATH] [--jobs K] [--wait]
#                                  [--sbatch "EXTRA SBATCH OPTIONS"] -- MONTECARLO_ARGS...
#   --shards N   array size (one shard per array task)
#   --out DIR    study directory on a file system all nodes share (shard-i/, merged/, slurm logs)
#   --ezlift     the ezlift binary (default: build/bin/ezlift beside this script, else on PATH)
#   --jobs K     trials run at once inside each shard (default 1; ask Slurm for K CPUs with --sbatch)
#   --wait       block until the merge is done (sbatch --wait); exit non-zero if a job failed
# MONTECARLO_ARGS are the study's (`ezlift montecarlo --help`) without --out, --shard, --jobs.
# Example (the paper-size study on 10 shards):
#   tools/slurm_montecarlo.sh --shards 10 --out /shared/mc --wait -- \
#     --zones 4,8,16,20,24 --scenarios 50 --budgets 0.1,0.25,0.5,1,2,5 \
#     --planners rrtstar,rrtstar+discrete,informed-rrtstar --checkers analytic,mesh
set -euo pipefail

shards="" out="" ezlift="" jobs=1 wait=0 extra=""
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --ezlift) ezlift="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --wait) wait=1; shift ;;
    --sbatch) extra="$2"; shift 2 ;;
    --) shift; break ;;
    *) echo "slurm_montecarlo.sh: unknown option '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done
if ! [[ "$shards" =~ ^[1-9][0-9]*$ ]]; then echo "slurm_montecarlo.sh: --shards: expected a positive integer" >&2; exit 2; fi
if [ -z "$out" ]; then echo "slurm_montecarlo.sh: --out: required" >&2; exit 2; fi
if [ -z "$ezlift" ]; then
  here="$(cd "$(dirname "$0")/.." && pwd)"
  if [ -x "$here/build/bin/ezlift" ]; then ezlift="$here/build/bin/ezlift"; else ezlift="$(command -v ezlift || true)"; fi
fi
if [ -z "$ezlift" ] || [ ! -x "$ezlift" ]; then echo "slurm_montecarlo.sh: --ezlift: no ezlift binary found" >&2; exit 2; fi
ezlift="$(cd "$(dirname "$ezlift")" && pwd)/$(basename "$ezlift")"
# Check the study's arguments here (one-line error, exit 2) rather than in n failing jobs.
"$ezlift" montecarlo "$@" --shard 0/"$shards" --out "$out/shard-0" --dry-run --quiet

mkdir -p "$out"
out="$(cd "$out" && pwd)"

args=""
for a in "$@"; do args+=" $(printf '%q' "$a")"; done
q() { printf '%q' "$1"; }
shard_cmd="$(q "$ezlift") montecarlo$args --jobs $jobs --quiet --shard \${SLURM_ARRAY_TASK_ID}/$shards --out $(q "$out")/shard-\${SLURM_ARRAY_TASK_ID}"
dirs=""
for ((i = 0; i < shards; i++)); do dirs+=" $(q "$out/shard-$i")"; done
merge_cmd="rm -rf $(q "$out/merged.tmp") && $(q "$ezlift") montecarlo merge --out $(q "$out/merged.tmp")$dirs && rm -rf $(q "$out/merged") && mv $(q "$out/merged.tmp") $(q "$out/merged")"

wait_flag=()
[ "$wait" -eq 1 ] && wait_flag=(--wait)
# shellcheck disable=SC2086
array_id=$(sbatch --parsable "${wait_flag[@]}" --job-name=ezlift-mc --array=0-$((shards - 1)) \
  --output="$out/slurm-%A_%a.log" $extra --wrap="$shard_cmd")
array_id="${array_id%%;*}"
# shellcheck disable=SC2086
merge_id=$(sbatch --parsable "${wait_flag[@]}" --job-name=ezlift-mc-merge --dependency=afterok:"$array_id" \
  --output="$out/slurm-merge-%j.log" $extra --wrap="$merge_cmd")
merge_id="${merge_id%%;*}"
echo "slurm_montecarlo.sh: shards: job array $array_id (0-$((shards - 1))), merge: job $merge_id -> $out/merged" >&2
if [ "$wait" -eq 1 ]; then
  [ -f "$out/merged/protocol.json" ] || { echo "slurm_montecarlo.sh: the merge produced nothing (see $out/slurm-*.log)" >&2; exit 1; }
fi
