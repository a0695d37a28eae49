#!/usr/bin/env bash
# Runs every test suite, each in its own process with a time-out, and prints the totals.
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

passed=0 failed=0
for s in "${suites[@]}"; do
  [ -n "$pattern" ] && [[ "$s" != *$pattern* ]] && continue
  log="$logdir/$(echo "$s" | tr '/' '_').log"
  limit=900
  start=$(date +%s)
  timeout --kill-after=10 "$limit" "$s" >"$log" 2>&1 </dev/null
  rc=$?
  p=$(grep -c '^PASS ' "$log")
  f=$(grep -c '^FAIL ' "$log")
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
    f=1
    echo "FAIL $s (exit status $rc$([ "$rc" -eq 124 ] && echo ", timed out after ${limit}s"))"
  fi
  passed=$((passed + p)); failed=$((failed + f))
  printf '%-60s %4d passed %3d failed  %4ds\n' "$s" "$p" "$f" "$(( $(date +%s) - start ))"
  if [ "$f" -gt 0 ]; then sed 's/^/    /' "$log" | grep -v '^    PASS ' | tail -40; fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
