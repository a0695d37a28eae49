#!/usr/bin/env bash
# The headless runner as a user runs it: partus check and partus run on real files.
set -u
cd "$PARTUS_ROOT"
partus="$PARTUS_BUILD/partus"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass() { echo "PASS cli/$1"; }
fail() { echo "FAIL cli/$1: $2"; }

# check: a valid scenario
if out=$("$partus" check assets/scenarios/neck-bench.json 2>&1) && [[ $out == *"ok (2 bodies, 1 bushings"* ]]; then
  pass check_valid; else fail check_valid "$out"; fi

# The Visible Human Female pelvis is not part of the repository: scenarios on it need a mirror.
have_vhf() { [ -n "${PARTUS_ANATOMY_DIR:-}" ] || [ -d assets/anatomy/vhf ] || [ -d ../shared/anatomy/vhf-pelvis ]; }

# check: every scenario and sweep the project ships is valid (those on the Visible Human Female
# pelvis only where a mirror of it is configured; without one they must say that it is missing)
bad=""
for f in assets/scenarios/*.json; do
  out=$("$partus" check "$f" 2>&1) && continue
  if ! have_vhf && grep -q '"vhf"' "$f" && [[ $out == *"no anatomy directory for 'vhf'"* ]]; then
    echo "note: no Visible Human Female mirror, $f not checked"
  else
    bad="$bad $f"
  fi
done
if [ -z "$bad" ]; then pass shipped_scenarios_are_valid; else fail shipped_scenarios_are_valid "$bad"; fi

# run: a scenario on the Visible Human Female pelvis finds the anatomy beside its repository
# from any working directory (skipped, with a note, without a mirror of it)
if have_vhf; then
  out=$(cd "$tmp" && env -u PARTUS_ANATOMY_DIR "$partus" run "$PARTUS_ROOT/assets/scenarios/labour-lot-vhf.json" \
        --duration 0.01 --out "$tmp/vhf" 2>&1); rc=$?
  if [ $rc -eq 0 ] && [ -s "$tmp/vhf/metrics.csv" ]; then pass vhf_scene_runs_from_any_directory
  else fail vhf_scene_runs_from_any_directory "rc=$rc $out"; fi
  # what is written from the real pelvis carries the credit its licence asks for; the rest does not
  doi='https://doi.org/10.48539/HBM427.CCRP.887, CC BY 4.0'
  "$partus" anatomy --pelvis vhf --out "$tmp/anat-vhf" >/dev/null 2>&1
  "$partus" anatomy --out "$tmp/anat-gyn" >/dev/null 2>&1
  if grep -qF "$doi" "$tmp/vhf/summary.json" && grep -qF "$doi" "$tmp/anat-vhf/anatomy.json" &&
     /usr/bin/python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$tmp/anat-vhf/anatomy.json" &&
     sed -n 2p "$tmp/anat-vhf/hip_bone_L.obj" | grep -qF "$doi" && grep -qF "$doi" "$tmp/anat-vhf/pelvic_floor.obj" &&
     ! grep -qF "$doi" "$tmp/anat-vhf/fetal_head.obj" && ! grep -q credit "$tmp/anat-gyn/anatomy.json"; then
    pass vhf_outputs_carry_the_credit
  else fail vhf_outputs_carry_the_credit "summary, anatomy.json or OBJ without the credit"; fi
else
  echo "note: no Visible Human Female mirror, vhf_scene_runs_from_any_directory and vhf_outputs_carry_the_credit skipped"
  pass vhf_scene_runs_from_any_directory
  pass vhf_outputs_carry_the_credit
fi

# check: every problem of a broken file at once, non-zero exit
cat >"$tmp/bad.json" <<'JSON'
{"time_step_s": -1, "bodies": [{"name": "trunk", "mass_kg": 1e9, "inertia_kg_m2": [1, 1, 1]}],
 "neck": {"preset": "NM03-table-4.5", "k_lateral_nm_per_deg": "stiff"}}
JSON
out=$("$partus" check "$tmp/bad.json" 2>&1); rc=$?
if [ $rc -eq 1 ] && [[ $out == *"time_step_s: -1 s is outside"* ]] && [[ $out == *"bodies[0].mass_kg: 1e+09 kg is outside the allowed range 0.001 to 1000 kg"* ]] \
   && [[ $out == *"neck.k_lateral_nm_per_deg: is a string"* ]] && [[ $out == *"neck.child: 'head' is not a body"* ]]; then
  pass check_reports_every_error; else fail check_reports_every_error "rc=$rc $out"; fi

# check: not JSON, missing file
printf '{"bodies": [' >"$tmp/trunc.json"
out=$("$partus" check "$tmp/trunc.json" "$tmp/none.json" 2>&1); rc=$?
if [ $rc -eq 1 ] && [[ $out == *"not valid JSON at line 1"* ]] && [[ $out == *"cannot open"* ]]; then
  pass check_malformed_and_missing; else fail check_malformed_and_missing "rc=$rc $out"; fi

# run: files with units in the header, a summary that parses, and the physics it should show
out=$("$partus" run assets/scenarios/neck-bench.json --duration 8 --out "$tmp/run" 2>&1); rc=$?
header=$(head -1 "$tmp/run/metrics.csv" 2>/dev/null)
flex=$(awk -F, 'NR > 1 && $1 == "7.990000" { print $16 }' "$tmp/run/metrics.csv" 2>/dev/null)
if [ $rc -eq 0 ] && [[ $header == time_s,*head_y_m*neck_flexion_deg* ]] \
   && /usr/bin/python3 -c "import json,sys; d=json.load(open('$tmp/run/summary.json')); sys.exit(0 if d['steps']==8000 and d['warnings']==0 else 1)" \
   && awk -v f="$flex" 'BEGIN { exit !(f > 19.9 && f < 20.01) }'; then
  pass run_writes_metrics_and_summary; else fail run_writes_metrics_and_summary "rc=$rc flex=$flex $out"; fi
if /usr/bin/python3 -c "import json,sys; d=json.load(open('$tmp/run/events.json')); sys.exit(0 if d['events']==[] and d['delivered'] is False else 1)" \
   && grep -q "<svg" "$tmp/run/plot.svg" && [ "$(grep -c '<polyline' "$tmp/run/plot.svg")" -eq 5 ]; then
  pass run_writes_events_and_plot; else fail run_writes_events_and_plot "$(ls "$tmp/run")"; fi
if ls "$tmp/run" | grep -q partial; then fail run_leaves_no_partial_files "$(ls "$tmp/run")"; else pass run_leaves_no_partial_files; fi

# run: an invalid scenario writes nothing
out=$("$partus" run "$tmp/bad.json" --out "$tmp/badrun" 2>&1); rc=$?
if [ $rc -ne 0 ] && [ ! -e "$tmp/badrun" ] && [[ $out == *"is invalid"* ]]; then
  pass run_invalid_writes_nothing; else fail run_invalid_writes_nothing "rc=$rc $out"; fi

# run: bad options and an unwritable output directory
out=$("$partus" run assets/scenarios/neck-bench.json --duration -3 2>&1); rc=$?
if [ $rc -eq 2 ] && [[ $out == *"--duration takes seconds"* ]]; then pass run_bad_option; else fail run_bad_option "rc=$rc $out"; fi
touch "$tmp/file"
out=$("$partus" run assets/scenarios/neck-bench.json --duration 0.1 --out "$tmp/file/sub" 2>&1); rc=$?
if [ $rc -ne 0 ] && [[ $out == *"cannot write"* ]]; then pass run_unwritable_out; else fail run_unwritable_out "rc=$rc $out"; fi

# run: a scene with a soft tissue reports it in the summary and the metrics
cat >"$tmp/tissue.json" <<'JSON'
{"name": "ball-on-block", "time_step_s": 0.001, "duration_s": 1, "gravity": true,
 "bodies": [{"name": "ball", "mass_kg": 1, "linear_damping_ns_per_m": 40, "position_m": [0, 0.07, 0],
             "shape": {"type": "sphere", "size_m": [0.03, 0, 0]}}],
 "tissues": [{"name": "block", "box": {"lo_m": [-0.06, 0, -0.06], "hi_m": [0.06, 0.04, 0.06], "cells": [8, 3, 8]},
              "damping_per_s": 60, "target_dt_s": 0.001, "fix_plane": {"normal": [0, 1, 0], "offset_m": 0}}]}
JSON
out=$("$partus" run "$tmp/tissue.json" --out "$tmp/tissue" 2>&1); rc=$?
header=$(head -1 "$tmp/tissue/metrics.csv" 2>/dev/null)
if [ $rc -eq 0 ] && [[ $header == *block_force_n,block_max_stretch,block_inverted_elements* ]] \
   && /usr/bin/python3 -c "
import csv, json, sys
t = json.load(open('$tmp/tissue/summary.json'))['tissues'][0]
rows = list(csv.DictReader(open('$tmp/tissue/metrics.csv')))
last = rows[-1]
ok = (t['name'] == 'block' and t['elements'] == 8 * 3 * 8 * 5 and t['mass_scale'] > 1 and t['rollbacks'] == 0
      and 1.0 < t['max_stretch'] < 1.5 and abs(float(last['block_force_n']) - 9.81) < 0.2
      and t['inverted_elements'] == 0 and last['block_inverted_elements'] == '0'
      and 0 < t['last_substep_s'] <= t['stable_substep_s']
      and 0 < t['largest_frequency_rad_s'] * t['last_substep_s'] <= 1.8 + 1e-9)
sys.exit(0 if ok else 1)"; then
  pass run_reports_tissues; else fail run_reports_tissues "rc=$rc $out $(cat "$tmp/tissue/summary.json" 2>/dev/null)"; fi

# run: the bony contact force on each body from each body carrying meshes, as columns of the
# metrics; a ball at rest on one of two floors is held by its weight from that floor alone
cat >"$tmp/floors.json" <<'JSON'
{"name": "two-floors", "time_step_s": 0.001, "duration_s": 1.5, "gravity": true,
 "bodies": [{"name": "floor", "mass_kg": 1, "fixed": true, "inertia_kg_m2": [1, 1, 1]},
            {"name": "shelf", "mass_kg": 1, "fixed": true, "inertia_kg_m2": [1, 1, 1], "position_m": [0.5, 0.3, 0]},
            {"name": "ball", "mass_kg": 1.3, "linear_damping_ns_per_m": 20, "position_m": [0.013, 0.042, -0.021],
             "shape": {"type": "sphere", "size_m": [0.04, 0, 0]}}],
 "contact": {"meshes": [{"body": "floor", "grid": {"size_m": [1, 0, 1], "cells": [20, 0, 20]}},
                        {"body": "shelf", "grid": {"size_m": [0.2, 0, 0.2], "cells": [4, 0, 4]}}]}}
JSON
out=$("$partus" run "$tmp/floors.json" --out "$tmp/floors" 2>&1); rc=$?
if [ $rc -eq 0 ] && /usr/bin/python3 -c "
import csv, sys
rows = list(csv.DictReader(open('$tmp/floors/metrics.csv')))
last = rows[-1]
ok = ('contact_ball_floor_n' in last and 'contact_ball_shelf_n' in last and 'contact_floor_ball_n' not in last
      and abs(float(last['contact_ball_floor_n']) - 1.3 * 9.81) < 0.01 * 1.3 * 9.81
      and float(last['contact_ball_shelf_n']) == 0 and float(rows[0]['contact_ball_floor_n']) == 0)
sys.exit(0 if ok else 1)"; then
  pass run_reports_contact_forces_by_body; else fail run_reports_contact_forces_by_body "rc=$rc $out $(head -1 "$tmp/floors/metrics.csv" 2>/dev/null) $(tail -1 "$tmp/floors/metrics.csv" 2>/dev/null)"; fi

# the reports stay valid JSON whatever the scenario's path holds (quotes, backslashes, tabs)
odd="$tmp/odd \"quoted\" back\\slash	tab.json"
cp assets/scenarios/neck-bench.json "$odd"
if PARTUS_DATA_DIR="$PWD/assets/data" "$partus" run "$odd" --duration 0.1 --out "$tmp/odd" >/dev/null 2>&1 \
   && /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1]+'/summary.json')); e=json.load(open(sys.argv[1]+'/events.json')); sys.exit(0 if s['scenario_file']==sys.argv[2] and s['steps']==100 and e['delivered'] is False else 1)" "$tmp/odd" "$odd"; then
  pass reports_escape_the_scenario_path; else fail reports_escape_the_scenario_path "$(cat "$tmp/odd/summary.json" 2>/dev/null)"; fi

# the reports are text files: each ends with a newline
if [ "$(tail -c 1 "$tmp/odd/summary.json" | od -An -c | tr -d ' ')" = '\n' ] \
   && [ "$(tail -c 1 "$tmp/odd/events.json" | od -An -c | tr -d ' ')" = '\n' ]; then
  pass reports_end_with_a_newline; else fail reports_end_with_a_newline "$(tail -c 20 "$tmp/odd/summary.json" | od -c)"; fi

# the same run twice gives the same state hash (deterministic)
"$partus" run assets/scenarios/neck-bench.json --duration 2 --out "$tmp/a" >/dev/null
"$partus" run assets/scenarios/neck-bench.json --duration 2 --out "$tmp/b" >/dev/null
ha=$(grep state_hash "$tmp/a/summary.json"); hb=$(grep state_hash "$tmp/b/summary.json")
if [ -n "$ha" ] && [ "$ha" = "$hb" ]; then pass run_is_deterministic; else fail run_is_deterministic "$ha vs $hb"; fi

# anatomy: the procedural pelvis, head and trunk as OBJ in the pelvis frame, with pelvimetry, and
# the tissue surfaces (the OBJ's faces are the boundary the summary counts)
out=$("$partus" anatomy --pelvis android --out "$tmp/anat" 2>&1); rc=$?
faces=$(grep -c '^f ' "$tmp/anat/sacrum.obj" 2>/dev/null)
floor=$(grep -c '^f ' "$tmp/anat/pelvic_floor.obj" 2>/dev/null)
if [ $rc -eq 0 ] && [ -s "$tmp/anat/hip_bone_L.obj" ] && [ -s "$tmp/anat/fetal_head.obj" ] && [ "${faces:-0}" -gt 100 ] \
   && [ -s "$tmp/anat/cervix.obj" ] && [ -s "$tmp/anat/sacrospinous.obj" ] \
   && /usr/bin/python3 -c "import json,sys; d=json.load(open('$tmp/anat/anatomy.json')); t=d['tissues']; sys.exit(0 if d['pelvis']=='android' and 8 < d['pelvimetry_cm']['interspinous'] < 12 and t['pelvic_floor']['surface_triangles']==${floor:-0} > 0 and t['pelvic_floor']['fixed_nodes'] > 0 else 1)"; then
  pass anatomy_writes_meshes; else fail anatomy_writes_meshes "rc=$rc $out"; fi
out=$("$partus" anatomy --pelvis oval 2>&1); rc=$?
if [ $rc -eq 2 ] && [[ $out == *"'oval' is not a pelvis"* ]]; then pass anatomy_bad_pelvis; else fail anatomy_bad_pelvis "rc=$rc $out"; fi
