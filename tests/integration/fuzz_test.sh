#!/usr/bin/env bash
# Runs every libFuzzer target for a bounded time (FUZZ_SECONDS, default 15) from its seed
# corpus in tests/fuzz/corpus/NAME/ (copied, so the tree is not written to). Each target runs on
# one thread, so as many run at once as there are cores; results print in target order.
set -u
cd "$PARTUS_ROOT"
secs=${FUZZ_SECONDS:-15}
jobs_max=$(nproc)
results=$(mktemp -d)
trap 'rm -rf "$results"' EXIT

fuzz_one() { # $1: target binary, $2: result file
  local f=$1 out=$2 name work
  name=$(basename "$f" _fuzz)
  work=$(mktemp -d)
  [ -d "tests/fuzz/corpus/$name" ] && cp -r "tests/fuzz/corpus/$name/." "$work/"
  if "$f" -max_total_time="$secs" -rss_limit_mb=2048 -print_final_stats=0 "$work" >"$work.log" 2>&1; then
    echo "PASS fuzz/$name ($(grep -o 'Done [0-9]* runs' "$work.log" | head -1))" >"$out"
  else
    { echo "FAIL fuzz/$name"; grep -E 'ERROR|SUMMARY|Test unit written' "$work.log" | head -5; } >"$out"
  fi
  rm -rf "$work" "$work.log"
}

targets=()
for f in "$PARTUS_BUILD"/fuzz/*_fuzz; do [ -x "$f" ] && targets+=("$f"); done
if [ ${#targets[@]} -eq 0 ]; then
  echo "FAIL fuzz/no_targets_built"
  exit 0
fi
for i in "${!targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n; done
  fuzz_one "${targets[$i]}" "$results/$i" &
done
wait
for i in "${!targets[@]}"; do cat "$results/$i"; done
