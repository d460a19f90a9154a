#!/usr/bin/env bash
# `pushgrasp eval --plan` through a real Slurm: a single-node cluster on localhost
# (scripts/slurm-local), the plan submitted as a job array with the README's line, collected with
# `eval --collect`; the results must equal a `--jobs 2` run of the same trials (all but the
# measured-time columns). Four short trials (the one-stone scene, at most two actions each).
# Usage: slurm_local_test.sh PUSHGRASP SOURCE_DIR. Exit 77 (skipped) without root or Slurm.
set -euo pipefail
cli=$1
src=$2
if [ "$(id -u)" -ne 0 ] || ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "skipped: needs root and Debian's slurmctld, slurmd, slurm-client and munge"
  exit 77
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/pushgrasp-slurm.XXXXXX")
cluster=$work/cluster
cleanup() { "$src/scripts/slurm-local" stop "$cluster"; rm -rf "$work"; }
trap cleanup EXIT
eval "$("$src/scripts/slurm-local" start "$cluster")"
echo "cluster up: $(sinfo -h -o '%N %c CPUs %t')"

trials=(--experiment e1 --scenario single --trials 2 --max-actions 2 --quiet)
cd "$work"
"$cli" eval "${trials[@]}" --plan plan.txt --out planned
test "$(wc -l < plan.txt)" -eq 4
sbatch --wait --quiet --output="$work/task-%a.out" --array=1-"$(wc -l < plan.txt)" \
  --wrap 'sh -c "$(sed -n ${SLURM_ARRAY_TASK_ID}p plan.txt)"'
"$cli" eval --collect planned
"$cli" eval "${trials[@]}" --jobs 2 --out direct

# results.csv without the columns of measured time, which differ between two runs of a trial.
deterministic() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) skip[i] = ($i ~ /wall_time_s|_ms/) }
           { line = ""; for (i = 1; i <= NF; ++i) if (!skip[i]) line = line $i ","; print line }' "$1"
}
if ! diff <(deterministic direct/results.csv) <(deterministic planned/results.csv); then
  echo "FAIL: the Slurm array's results differ from the --jobs 2 run's" >&2
  exit 1
fi
test "$(wc -l < planned/results.csv)" -eq 5
grep -q ',ok,' planned/results.csv
echo "ok: 4 trials through a Slurm job array equal a --jobs 2 run"
