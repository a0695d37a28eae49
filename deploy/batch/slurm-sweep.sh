#!/usr/bin/env bash
# A partus sweep as a Slurm job array: one array task per case, results in the sweep's
# out_dir (a directory every node sees), merged afterwards with `partus sweep SPEC --collect`.
#
#   n=$(python3 -c 'import json,sys,itertools; g=json.load(open(sys.argv[1]))["grid"]; print(len(list(itertools.product(*g.values()))))' SPEC.json)
#   sbatch --array=0-$((n - 1)) deploy/batch/slurm-sweep.sh SPEC.json
#   sbatch --dependency=afterok:JOBID --wrap "build/partus sweep SPEC.json --collect"
#
#SBATCH --job-name=partus-sweep
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --time=02:00:00
#SBATCH --output=partus-sweep-%A_%a.log
set -euo pipefail
spec=${1:?usage: slurm-sweep.sh SPEC.json}
exec "${PARTUS:-build/partus}" sweep "$spec" --index "${SLURM_ARRAY_TASK_ID:?run through sbatch --array}"
