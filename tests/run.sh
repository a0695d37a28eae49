#!/usr/bin/env bash
# Runs every test suite, each in its own process with a time-out (a validation suite, one
# process per case), and prints the totals.
# PARTUS_TEST_JOBS sets how many compiled suites run at once (default: the number of cores).
# A suite reports one line per case: "PASS name" or "FAIL name". A suite that dies or
# times out without reporting counts as one failure.
#   tests/run.sh BUILD_DIR [PATTERN]
set -uo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
pattern=${2:-}
export PARTUS_BUILD=$PWD/$build PARTUS_ROOT=$PWD
logdir=$build/test-logs
mkdir -p "$logdir"

suites=()
while IFS= read -r f; do suites+=("$f"); done < <(
  find "$build/tests" "$build/asan/tests" -type f -perm -u+x -name '*_test' 2>/dev/null | sort
  find tests/integration tests/e2e -maxdepth 1 -type f -perm -u+x \
       \( -name '*_test.py' -o -name '*_test.sh' -o -name '*_test.mjs' \) 2>/dev/null | sort)

# A job is a suite, or a suite and one of its cases ("SUITE CASE"). One job into its log, with
# OpenMP teams of $2 threads and at niceness $3 (when given); its counts, exit status and seconds
# into the log's .result.
limit=900
log_of() { echo "$logdir/$(echo "$1" | tr '/ ' '__').log"; }
run_suite() {
  local s=${1%% *} case= log start rc
  [[ "$1" == *' '* ]] && case=${1#* }
  log=$(log_of "$1")
  start=$(date +%s)
  if [ -n "${2:-}" ]; then
    OMP_NUM_THREADS=$2 nice -n "${3:-0}" timeout --kill-after=10 "$limit" "$s" ${case:+"$case"} >"$log" 2>&1 </dev/null
  else
    timeout --kill-after=10 "$limit" "$s" >"$log" 2>&1 </dev/null
  fi
  rc=$?
  echo "$(grep -c '^PASS ' "$log") $(grep -c '^FAIL ' "$log") $rc $(( $(date +%s) - start ))" >"$log.result"
}

# The validation suites run one job per case (their cases take minutes each), the other suites
# one job each. A suite that cannot list its cases runs whole, and fails as a whole.
jobs_of() {
  local cases
  if [[ "$1" == "$build"/tests/validation/* ]] && cases=$("$1" --list 2>/dev/null) && [ -n "$cases" ]; then
    while IFS= read -r c; do echo "$1 $c"; done <<<"$cases"
  else
    echo "$1"
  fi
}

passed=0 failed=0
report() {
  local s=$1 log p f rc secs
  log=$(log_of "$1")
  read -r p f rc secs <"$log.result"
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
    f=1
    echo "FAIL $s (exit status $rc$([ "$rc" -eq 124 ] && echo ", timed out after ${limit}s"))"
  fi
  passed=$((passed + p)); failed=$((failed + f))
  printf '%-60s %4d passed %3d failed  %4ds\n' "$s" "$p" "$f" "$secs"
  if [ "$f" -gt 0 ]; then sed 's/^/    /' "$log" | grep -v '^    PASS ' | tail -40; fi
}

# The compiled suites run in-process, so they run side by side, one per core, each with the
# cores left to it as its OpenMP threads (teams spinning on a shared core slow each other down
# several times; the suites that compare thread counts set their own). The integration and
# browser suites start servers and browsers, so they run one at a time, beside the compiled
# suites and at normal priority, while the compiled suites run at the lowest (nice 19): these
# take the CPU the servers and browsers leave idle. A suite whose file says "partus-test: alone"
# checks timing against the wall clock (a servo loop's ticks, a real-time factor, a page at
# ease), which another process on the machine disturbs however low its priority: such suites
# run last, one at a time, with nothing beside them. Lines are printed once all have finished,
# validation cases first, in the order they were started.
jobs_max=${PARTUS_TEST_JOBS:-$(nproc)}
if ! [[ "$jobs_max" =~ ^[1-9][0-9]*$ ]]; then
  echo "tests/run.sh: PARTUS_TEST_JOBS must be a whole number from 1 up, not '$jobs_max'" >&2
  exit 2
fi
threads_each=${OMP_NUM_THREADS:-$(( $(nproc) / jobs_max > 0 ? $(nproc) / jobs_max : 1 ))}
side_by_side=() one_by_one=() alone=()
for s in "${suites[@]}"; do
  [ -n "$pattern" ] && [[ "$s" != *$pattern* ]] && continue
  if [[ "$s" == "$build"/* ]]; then side_by_side+=("$s")
  elif head -n 5 "$s" | grep -q 'partus-test: alone'; then alone+=("$s")
  else one_by_one+=("$s"); fi
done
# The validation suites, the long ones, start first: the last to finish is then a short one.
launch=()
for s in "${side_by_side[@]}"; do
  if [[ "$s" == "$build"/tests/validation/* ]]; then
    while IFS= read -r j; do launch+=("$j"); done < <(jobs_of "$s")
  fi
done
for s in "${side_by_side[@]}"; do [[ "$s" != "$build"/tests/validation/* ]] && launch+=("$s"); done
(
  for s in "${launch[@]}"; do
    while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n; done
    run_suite "$s" "$threads_each" 19 &
  done
  wait
) &
for s in "${one_by_one[@]}"; do run_suite "$s"; done
wait
for s in "${alone[@]}"; do run_suite "$s"; done
for s in "${launch[@]}" "${one_by_one[@]}" "${alone[@]}"; do report "$s"; done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
