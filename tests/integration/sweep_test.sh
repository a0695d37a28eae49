#!/usr/bin/env bash
# partus sweep: the local worker pool, the batch path (--index per case, then --collect), bad sweep
# files, and the search for the smallest parameter value that reaches an event.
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

# search: the smallest peak expulsion force that delivers the head within 40 s, for a fetus
# pushed through free space against linear damping. Its inertia is negligible (2.5 kg against
# 10^4 N s/m), so the head moves by the integral of the force over the damping, linear in the
# peak: the minimum is (C D - A) / B with A and B integrals of the profile (labour_fields.c),
# computed here by quadrature, C the damping and D the head's top to the outlet plane.
export PARTUS_DATA_DIR="$PARTUS_ROOT/assets/data" # the scenario lies outside assets/scenarios
cat >"$tmp/push.json" <<'JSON'
{"time_step_s": 0.001, "duration_s": 40, "gravity": false,
 "bodies": [
  {"name": "trunk", "mass_kg": 2.5, "linear_damping_ns_per_m": 10000, "position_m": [0, -0.136, 0],
   "shape": {"type": "ellipsoid", "size_m": [0.06, 0.1, 0.045]}},
  {"name": "head", "mass_kg": 1.5, "linear_damping_ns_per_m": 1, "position_m": [0, 0, 0],
   "shape": {"type": "ellipsoid", "size_m": [0.047, 0.05, 0.0575]}}],
 "neck": {"preset": "NM03-table-4.5", "parent_anchor_m": [0, 0.1, 0]},
 "labour": {"fetal_position": "OA", "head_position_m": [0, 0, 0], "interspinous_y_m": -0.04, "outlet_y_m": -0.09,
            "expulsion": {"base_n": 10, "peak_start_n": 10, "peak_max_n": 100, "ramp_s": 30, "period_s": 10, "duty": 0.5}}}
JSON
cat >"$tmp/search.json" <<JSON
{"scenario": "$tmp/push.json", "out_dir": "$tmp/search",
 "grid": {"/bodies/0/linear_damping_ns_per_m": [8000, 10000], "expulsion.base_n": [5, 10]},
 "search": {"param": "expulsion.peak_max_n", "from": 20, "to": 400, "resolution": 1, "until": "head born"}}
JSON
out=$("$partus" sweep "$tmp/search.json" --jobs 2 2>&1); rc=$?
# columns: 2 damping, 3 base, 14 minimum, 15 largest value not reaching, 16 runs
ok=$(awk -F, 'NR > 1 {
  C = $2 + 1; D = 0.05 + 0.09; A = 0; B = 0; h = 1e-4
  for (k = 0; k < 40 / h; k++) {
    t = (k + 0.5) * h; ph = (t % 10) / 10; s2 = ph < 0.5 ? sin(3.141592653589793 * ph / 0.5) ^ 2 : 0
    r = t < 30 ? t / 30 : 1; A += ($3 * (1 - s2) + 10 * (1 - r) * s2) * h; B += r * s2 * h
  }
  want = (C * D - A) / B; n++
  if (!($15 < want + 0.05 && want < $14 + 0.05 && $14 - $15 <= 1 && $16 >= 3)) { bad = 1; print "case " $1 ": " $15 " to " $14 ", expected " want > "/dev/stderr" }
} END { print (n == 4 && !bad) ? 1 : 0 }' "$tmp/search/results.csv" 2>&1)
if [ $rc -eq 0 ] && [ "${ok##*$'\n'}" = 1 ] && python3 -c "import sys, xml.dom.minidom as x; x.parse(sys.argv[1])" "$tmp/search/results.svg" && grep -q "peak_max_n" "$tmp/search/results.svg"; then
  pass search_finds_the_analytic_minimum_force; else fail search_finds_the_analytic_minimum_force "rc=$rc ok=$ok $out"; fi

# a case not delivered at the top of the bracket says so: no minimum, not reached at the top;
sed "s|\"out_dir\": \"$tmp/search\"|\"out_dir\": \"$tmp/short\", \"duration_s\": 5|" "$tmp/search.json" >"$tmp/short.json"
"$partus" sweep "$tmp/short.json" --jobs 2 >/dev/null 2>&1; rc=$?
ok=$(awk -F, 'NR > 1 { n++; if ($14 != "" || $15 != 400 || $16 != 1 || $12 != "") bad = 1 } END { print (n == 4 && !bad) ? 1 : 0 }' "$tmp/short/results.csv" 2>/dev/null)
# and one delivered at the bottom already: the minimum is at most the bottom, nothing below it
sed "s|\"out_dir\": \"$tmp/search\"|\"out_dir\": \"$tmp/low\"|; s|\"from\": 20|\"from\": 300|" "$tmp/search.json" >"$tmp/low.json"
"$partus" sweep "$tmp/low.json" --jobs 2 >/dev/null 2>&1; rc2=$?
ok2=$(awk -F, 'NR > 1 { n++; if ($14 != 300 || $15 != "" || $16 != 2) bad = 1 } END { print (n == 4 && !bad) ? 1 : 0 }' "$tmp/low/results.csv" 2>/dev/null)
if [ $rc -eq 0 ] && [ "$ok" = 1 ] && [ $rc2 -eq 0 ] && [ "$ok2" = 1 ]; then pass search_reports_the_ends_of_its_bracket
else fail search_reports_the_ends_of_its_bracket "rc=$rc/$rc2 $(cat "$tmp/short/results.csv" "$tmp/low/results.csv" 2>&1)"; fi

# bad searches are refused before anything runs, each with what is expected
bad_search() { sed "s|\"search\": {.*}}|\"search\": $1}|" "$tmp/search.json" >"$tmp/bs.json"; "$partus" sweep "$tmp/bs.json" 2>&1; echo "rc=$?"; }
b1=$(bad_search '{"param": "expulsion.peak_max_n", "from": 50, "to": 50, "resolution": 1, "until": "head born"}')
b2=$(bad_search '{"param": "expulsion.peak_max_n", "from": 20, "to": 400, "resolution": 1, "until": "birth"}')
b3=$(bad_search '{"param": "expulsion.peak_max_n", "from": 20, "to": 400, "resolution": 0, "until": "head born"}')
b4=$(bad_search '{"param": "/labour/x", "from": 20, "to": 400, "resolution": 1, "until": "head born", "step": 2}')
if [[ $b1 == *"from below to"*"rc=2" ]] && [[ $b2 == *"expected an event name"*"rc=2" ]] && [[ $b3 == *"above 0"*"rc=2" ]] \
   && [[ $b4 == *"search.step: unknown field"*"rc=2" ]]; then
  pass bad_searches_rejected; else fail bad_searches_rejected "$b1 | $b2 | $b3 | $b4"; fi
