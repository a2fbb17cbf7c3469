#!/usr/bin/env bash
# Runs an idlearn sweep on a Slurm cluster: a job array of N tasks, task K running `idlearn run CONFIG
# --shard K/N`, then a job that starts once every task has succeeded (--dependency=afterok) and merges the
# shards' folders with `idlearn merge` into the summary.json and table.md of the whole sweep.
#
# Usage: scripts/slurm_sweep.sh CONFIG N [extra `idlearn run` arguments, e.g. --set duration_sec=10 --threads 4]
#
# CONFIG is a provided scenario name or a YAML file; N the number of shards (at most the sweep's runs).
# Environment:
#   IDLEARN            the idlearn program (default: `idlearn` on PATH, else build/bin/idlearn of this checkout);
#                      it must be reachable under the same path on the compute nodes (a shared file system)
#   IDLEARN_SWEEP_OUT  output folder (default: out/<CONFIG's name without .yaml>); shard K writes
#                      OUT/shard-K-of-N, the merge writes OUT/summary.json and OUT/table.md, Slurm's logs go
#                      to OUT/slurm-*.out
#   SBATCH_PARTITION, SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ...: read by sbatch itself (see `man sbatch`)
# Prints the two job ids; exit code 2 for a usage error.
set -euo pipefail

usage() {
  echo "usage: $0 CONFIG N [extra idlearn run arguments]" >&2
  echo "  N: the number of shards, an integer >= 1 (at most the sweep's number of runs)" >&2
  exit 2
}
[ $# -ge 2 ] || usage
config=$1
shards=$2
shift 2
if ! [[ $shards =~ ^[1-9][0-9]*$ ]]; then
  echo "$0: N '$shards' is not an integer >= 1" >&2
  usage
fi
for argument in "$@"; do
  case $argument in
    --out | --out=* | --shard | --shard=*)
      echo "$0: '$argument' is set by this script (use IDLEARN_SWEEP_OUT for the output folder)" >&2
      exit 2
      ;;
  esac
done
command -v sbatch >/dev/null || { echo "$0: sbatch not found (is this a Slurm submission host?)" >&2; exit 2; }

here=$(cd "$(dirname "$0")/.." && pwd)
idlearn=${IDLEARN:-$(command -v idlearn || echo "$here/build/bin/idlearn")}
[ -x "$idlearn" ] || { echo "$0: idlearn program '$idlearn' is not executable (set IDLEARN)" >&2; exit 2; }
idlearn=$(cd "$(dirname "$idlearn")" && pwd)/$(basename "$idlearn")
# A scenario file is passed by absolute path (the jobs may start elsewhere); a provided name as it is.
if [ -f "$config" ]; then config=$(cd "$(dirname "$config")" && pwd)/$(basename "$config"); fi
name=$(basename "$config" .yaml)
out=${IDLEARN_SWEEP_OUT:-out/$name}
mkdir -p "$out"
out=$(cd "$out" && pwd)

q() { printf '%q' "$1"; }
run_command="$(q "$idlearn") run $(q "$config") --quiet"
for argument in "$@"; do run_command+=" $(q "$argument")"; done
merge_command="$(q "$idlearn") merge --out $(q "$out")"
for k in $(seq 1 "$shards"); do merge_command+=" $(q "$out/shard-$k-of-$shards")"; done

array_job=$(sbatch --parsable --array="1-$shards" --job-name="idlearn-$name" --output="$out/slurm-shard-%a.out" <<SCRIPT
#!/usr/bin/env bash
set -euo pipefail
exec $run_command --shard "\${SLURM_ARRAY_TASK_ID}/$shards" --out $(q "$out")/"shard-\${SLURM_ARRAY_TASK_ID}-of-$shards"
SCRIPT
)
array_job=${array_job%%;*}
merge_job=$(sbatch --parsable --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
  --job-name="idlearn-$name-merge" --output="$out/slurm-merge.out" <<SCRIPT
#!/usr/bin/env bash
set -euo pipefail
exec $merge_command
SCRIPT
)
merge_job=${merge_job%%;*}
echo "shards: job array $array_job (tasks 1-$shards), merge: job $merge_job (after all shards succeed)"
echo "outputs: $out/summary.json, $out/table.md (shards in $out/shard-K-of-$shards, Slurm logs $out/slurm-*.out)"
