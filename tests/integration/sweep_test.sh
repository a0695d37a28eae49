#!/usr/bin/env bash
# partus sweep: the local worker pool, the batch path (--index per case, then --collect) and
# bad sweep files.
set -u
cd "$PARTUS_ROOT"
partus="$PARTUS_BUILD/partus"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass() { echo "PASS sweep/$1"; }
fail() { echo "FAIL sweep/$1: $2"; }

cat >"$tmp/sweep.json" <<JSON
{"scenario": "$PARTUS_ROOT/assets/scenarios/neck-bench.json", "duration_s": 7.5, "out_dir": "$tmp/pool",
 "grid": {"neck.k_flexion_nm_per_deg": [0.02, 0.04], "/neck/length_m": [0.012, 0.036]}}
JSON
out=$("$partus" sweep "$tmp/sweep.json" --jobs 2 2>&1); rc=$?
rows=$(($(wc -l <"$tmp/pool/results.csv" 2>/dev/null || echo 0) - 1))
# steady flexion under 0.2 N m is 0.2 / k degrees whatever the neck length
ok=$(awk -F, 'NR > 1 { if ($4 < 0.2 / $2 * 0.999 || $4 > 0.2 / $2 * 1.001) bad = 1 } END { print bad ? 0 : 1 }' "$tmp/pool/results.csv" 2>/dev/null)
if [ $rc -eq 0 ] && [ "$rows" -eq 4 ] && [ "$ok" = 1 ]; then pass local_pool; else fail local_pool "rc=$rc rows=$rows ok=$ok $out"; fi

# the batch path: each case on its own (as a Slurm array task would), then collect
sed "s|$tmp/pool|$tmp/batch|" "$tmp/sweep.json" >"$tmp/batch.json"
for i in 0 1 2 3; do "$partus" sweep "$tmp/batch.json" --index $i || fail batch_index "case $i"; done
out=$("$partus" sweep "$tmp/batch.json" --collect 2>&1); rc=$?
if [ $rc -eq 0 ] && diff <(cut -d, -f1-3,9 "$tmp/pool/results.csv") <(cut -d, -f1-3,9 "$tmp/batch/results.csv") >/dev/null; then
  pass batch_equals_pool; else fail batch_equals_pool "rc=$rc $out"; fi

# collect with a case missing says which, and fails
rm "$tmp/batch/case-000002.json"
out=$("$partus" sweep "$tmp/batch.json" --collect 2>&1); rc=$?
if [ $rc -ne 0 ] && [[ $out == *"case 2 has no result"* ]]; then pass collect_reports_missing; else fail collect_reports_missing "rc=$rc $out"; fi

# bad sweep files and arguments
echo '{"scenario": "x.json", "grid": {"a": []}}' >"$tmp/bad1.json"
echo '{"grid": {"a": [1]}}' >"$tmp/bad2.json"
printf '{"scenario": ' >"$tmp/bad3.json"
o1=$("$partus" sweep "$tmp/bad1.json" 2>&1); r1=$?
o2=$("$partus" sweep "$tmp/bad2.json" 2>&1); r2=$?
o3=$("$partus" sweep "$tmp/bad3.json" 2>&1); r3=$?
o4=$("$partus" sweep "$tmp/sweep.json" --index 7 2>&1); r4=$?
if [ $r1 -eq 2 ] && [[ $o1 == *"non-empty list"* ]] && [ $r2 -eq 2 ] && [[ $o2 == *"scenario: missing"* ]] \
   && [ $r3 -eq 2 ] && [[ $o3 == *"not readable JSON"* ]] && [ $r4 -eq 2 ] && [[ $o4 == *"has 4 cases"* ]]; then
  pass bad_sweeps_rejected; else fail bad_sweeps_rejected "$r1 $o1 | $r2 $o2 | $r3 $o3 | $r4 $o4"; fi

# an out-of-range parameter fails that case with the parameter's range in the message
cat >"$tmp/range.json" <<JSON
{"scenario": "$PARTUS_ROOT/assets/scenarios/neck-bench.json", "duration_s": 0.1, "out_dir": "$tmp/range",
 "list": [{"neck.k_flexion_nm_per_deg": -1}]}
JSON
out=$("$partus" sweep "$tmp/range.json" 2>&1); rc=$?
if [ $rc -ne 0 ] && [[ $out == *"outside the allowed range 0 to 10000 N m/deg"* ]]; then pass out_of_range_case; else fail out_of_range_case "rc=$rc $out"; fi
