#!/usr/bin/env bash
# The default labour scene headless (partus run), at the coarse pelvic floor it ships with and at
# the thesis's full resolution (19,008 tetrahedra, the same 2 ms step with selective mass scaling):
#   labour.default.rtf             simulated seconds per wall second over the first
#                                  LABOUR_BENCH_SECONDS (160: the head is born at 125 s)
#   labour.default.head_born_s     when the head is born (-1 if not within them)
#   labour.default.wall_to_head_born_s  wall seconds to it, at that run's mean rate
#   labour.default.final_station_cm
#   labour.default.rtf.t1          on one thread, the first quarter of them
#   labour.full.rtf                the full-resolution pelvic floor over the same seconds
#   labour.full.head_born_s
#   labour.full.wall_to_head_born_s  wall seconds to it, at that run's mean rate
#   labour.full.rtf.t1             on one thread, the first quarter of them
#   labour.full.step_speedup       the full scene's rate over its rate at a 1 ms step (the levator
#                                  at 1 ms too), over the same seconds, run after it
#   labour.full.head_born_s.1ms    when the head is born at that step
#   labour.fetal_axis_full.rtf     labour-lot-fetal-axis at the full resolution over its first
#                                  200 s (the head is born at 183 s), where the levator stretches
#                                  up to 9.6 times and its substep follows its stiffening
#   labour.fetal_axis_full.head_born_s
#   labour.fetal_axis_full.wall_to_head_born_s
#   labour.fetal_axis_full.substeps_per_step  the levator's substeps over the scene's steps
#   labour.fetal_axis_full.warnings           refused steps (0 expected)
#   labour.all_tissues.rtf         labour-lot-all-tissues (levator, sacrospinous ligaments and
#                                  cervix) over its first 200 s on all threads
#   labour.all_tissues.head_born_s, labour.all_tissues.delivered_s, labour.all_tissues.warnings
#   labour.all_tissues_full.*      the same with all three tissues at the full resolution
#                                  (19,008, 8,640 and 11,520 tetrahedra)
#   labour.vhf.rtf                 labour-lot-vhf (the default scene in the Visible Human Female
#                                  pelvis, coarse) over its first 200 s, when the anatomy is there
#   labour.vhf.head_born_s, labour.vhf.delivered_s, labour.vhf.warnings
#   labour.vhf_full.*              the same at the full resolution
set -euo pipefail
build=${PARTUS_BUILD:-$PWD/build}
root=${PARTUS_ROOT:-$PWD}
seconds=${LABOUR_BENCH_SECONDS:-160}
short=$((seconds / 4))
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
sed 's/"resolution": "coarse"/"resolution": "full"/' "$root/assets/scenarios/labour-lot.json" >"$dir/full.json"
key() { # $1: summary.json, $2: dotted key prefix
  /usr/bin/python3 -c "import json; print('$2', json.load(open('$1'))['real_time_factor'])"
}
PARTUS_DATA_DIR="$root/assets/data" "$build/partus" run "$root/assets/scenarios/labour-lot.json" --duration "$seconds" --out "$dir/d" >/dev/null
key "$dir/d/summary.json" labour.default.rtf
OMP_NUM_THREADS=1 PARTUS_DATA_DIR="$root/assets/data" "$build/partus" run "$root/assets/scenarios/labour-lot.json" --duration "$short" --out "$dir/d1" >/dev/null
key "$dir/d1/summary.json" labour.default.rtf.t1
/usr/bin/python3 - "$dir/d/events.json" "$dir/d/summary.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
rtf = json.load(open(sys.argv[2]))["real_time_factor"]
print("labour.default.final_station_cm", e.get("final_station_cm", 0))
born = [x["time_s"] for x in e["events"] if x["event"] == "head born"]
print("labour.default.head_born_s", born[0] if born else -1)
print("labour.default.wall_to_head_born_s", born[0] / rtf if born and rtf > 0 else -1)
PY
PARTUS_DATA_DIR="$root/assets/data" "$build/partus" run "$dir/full.json" --duration "$seconds" --out "$dir/f" >/dev/null
key "$dir/f/summary.json" labour.full.rtf
/usr/bin/python3 - "$dir/f/events.json" "$dir/f/summary.json" <<'PY'
import json, sys
rtf = json.load(open(sys.argv[2]))["real_time_factor"]
born = [x["time_s"] for x in json.load(open(sys.argv[1]))["events"] if x["event"] == "head born"]
print("labour.full.head_born_s", born[0] if born else -1)
print("labour.full.wall_to_head_born_s", born[0] / rtf if born and rtf > 0 else -1)
PY
OMP_NUM_THREADS=1 PARTUS_DATA_DIR="$root/assets/data" "$build/partus" run "$dir/full.json" --duration "$short" --out "$dir/f1" >/dev/null
key "$dir/f1/summary.json" labour.full.rtf.t1
sed 's/"time_step_s": 0.002/"time_step_s": 0.001/; s/"target_dt_s": 0.002/"target_dt_s": 0.001/' "$dir/full.json" >"$dir/full1ms.json"
PARTUS_DATA_DIR="$root/assets/data" "$build/partus" run "$dir/full1ms.json" --duration "$seconds" --out "$dir/g" >/dev/null
/usr/bin/python3 - "$dir/f/summary.json" "$dir/g/summary.json" "$dir/g/events.json" <<'PY'
import json, sys
fast, slow = (json.load(open(p))["real_time_factor"] for p in sys.argv[1:3])
born = [x["time_s"] for x in json.load(open(sys.argv[3]))["events"] if x["event"] == "head born"]
print("labour.full.step_speedup", fast / slow if slow > 0 else -1)
print("labour.full.head_born_s.1ms", born[0] if born else -1)
PY
sed 's/"resolution": "coarse"/"resolution": "full"/' "$root/assets/scenarios/labour-lot-fetal-axis.json" >"$dir/axis.json"
PARTUS_DATA_DIR="$root/assets/data" "$build/partus" run "$dir/axis.json" --duration 200 --out "$dir/x" >/dev/null
/usr/bin/python3 - "$dir/x/events.json" "$dir/x/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[2]))
rtf = s["real_time_factor"]
born = [x["time_s"] for x in json.load(open(sys.argv[1]))["events"] if x["event"] == "head born"]
print("labour.fetal_axis_full.rtf", rtf)
print("labour.fetal_axis_full.head_born_s", born[0] if born else -1)
print("labour.fetal_axis_full.wall_to_head_born_s", born[0] / rtf if born and rtf > 0 else -1)
print("labour.fetal_axis_full.substeps_per_step", s["tissues"][0]["substeps"] / s["steps"])
print("labour.fetal_axis_full.warnings", s["warnings"])
PY
# scene_keys NAME FILE: FILE run for 200 s, its keys labour.NAME.*
scene_keys() {
  PARTUS_DATA_DIR="$root/assets/data" "$build/partus" run "$2" --duration 200 --out "$dir/$1" >/dev/null
  /usr/bin/python3 - "$dir/$1" "labour.$1" <<'PY'
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
ev = json.load(open(sys.argv[1] + "/events.json"))["events"]
first = lambda name: next((x["time_s"] for x in ev if x["event"] == name), -1)
print(sys.argv[2] + ".rtf", s["real_time_factor"])
print(sys.argv[2] + ".head_born_s", first("head born"))
print(sys.argv[2] + ".delivered_s", first("expulsion"))
print(sys.argv[2] + ".warnings", s["warnings"])
PY
}
sed 's/"resolution": "coarse"/"resolution": "full"/' "$root/assets/scenarios/labour-lot-all-tissues.json" >"$dir/all_full.json"
scene_keys all_tissues "$root/assets/scenarios/labour-lot-all-tissues.json"
scene_keys all_tissues_full "$dir/all_full.json"
if "$build/partus" check "$root/assets/scenarios/labour-lot-vhf.json" >/dev/null 2>&1; then
  sed 's/"resolution": "coarse"/"resolution": "full"/' "$root/assets/scenarios/labour-lot-vhf.json" >"$dir/vhf_full.json"
  scene_keys vhf "$root/assets/scenarios/labour-lot-vhf.json"
  scene_keys vhf_full "$dir/vhf_full.json"
else
  echo "labour_bench: no Visible Human Female mirror, labour.vhf*.* skipped" >&2
fi
