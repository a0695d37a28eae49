#!/usr/bin/env bash
# make run: partusd on the default scenario (the labour scene), in the foreground.
#   deploy/run-default.sh BUILD_DIR        PARTUS_PORT=8080 by default; Ctrl-C stops it cleanly.
# Writes BUILD_DIR/partusd-run.json with a fresh instructor token on every start; students use
# the plain URL (read-only viewers), instructors the URL with the token.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
port=${PARTUS_PORT:-8080}
make --no-print-directory BUILD="$build" "$build/partusd"
# the web viewer, when this tree has one
if make -n web >/dev/null 2>&1; then make --no-print-directory web; fi
token=$(head -c 18 /dev/urandom | base64 | tr '+/' '-_')
mkdir -p "$build/state" "$build/recordings"
cat >"$build/partusd-run.json" <<JSON
{
  "port": $port, "bind": "127.0.0.1",
  "web_root": "$PWD/web/dist", "scenario_dir": "$PWD/assets/scenarios",
  "state_dir": "$PWD/$build/state", "record_dir": "$PWD/$build/recordings", "checkpoint_s": 10,
  "anonymous_role": "viewer",
  "tokens": [{"token": "$token", "role": "instructor"}]
}
JSON
echo "partus: viewer (read-only)  http://127.0.0.1:$port/"
echo "partus: instructor          http://127.0.0.1:$port/?token=$token"
echo "partus: health and metrics  http://127.0.0.1:$port/healthz  http://127.0.0.1:$port/metrics"
exec "$build/partusd" --config "$build/partusd-run.json" --scenario labour-lot.json
