#!/usr/bin/env bash
# Runs every libFuzzer target for a bounded time (FUZZ_SECONDS, default 15) from its seed
# corpus in tests/fuzz/corpus/NAME/ (copied, so the tree is not written to).
set -u
cd "$PARTUS_ROOT"
secs=${FUZZ_SECONDS:-15}
found=0
for f in "$PARTUS_BUILD"/fuzz/*_fuzz; do
  [ -x "$f" ] || continue
  found=1
  name=$(basename "$f" _fuzz)
  work=$(mktemp -d)
  [ -d "tests/fuzz/corpus/$name" ] && cp -r "tests/fuzz/corpus/$name/." "$work/"
  if "$f" -max_total_time="$secs" -rss_limit_mb=2048 -print_final_stats=0 "$work" >"$work.log" 2>&1; then
    echo "PASS fuzz/$name ($(grep -o 'Done [0-9]* runs' "$work.log" | head -1))"
  else
    echo "FAIL fuzz/$name"
    grep -E 'ERROR|SUMMARY|Test unit written' "$work.log" | head -5
  fi
  rm -rf "$work" "$work.log"
done
[ $found -eq 1 ] || echo "FAIL fuzz/no_targets_built"
