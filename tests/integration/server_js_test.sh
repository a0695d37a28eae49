#!/usr/bin/env bash
# The browser's decoder (protocol/js) on a live partusd, through node's WebSocket client.
set -u
root=${PARTUS_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
build=${PARTUS_BUILD:-$root/build}
# node gained a WebSocket client in 20.10 (behind --experimental-websocket); older ones cannot run this
if ! node --experimental-websocket --no-warnings -e 'process.exit(typeof WebSocket === "function" ? 0 : 1)' 2>/dev/null; then
  echo "SKIP server_js: node $(node --version 2>/dev/null) has no WebSocket client"
  exit 0
fi
dir=$(mktemp -d -p "${TMPDIR:-/tmp}")
trap 'kill "$pid" 2>/dev/null; rm -rf "$dir"' EXIT
cat >"$dir/partusd.json" <<JSON
{"port": 0, "bind": "127.0.0.1", "scenario_dir": "$root/assets/scenarios", "web_root": "$dir",
 "anonymous_role": null, "tokens": [{"token": "instructor-token-js", "role": "instructor"}]}
JSON
coproc PD { exec "${PARTUSD:-$build/partusd}" --config "$dir/partusd.json" --scenario neck-bench.json 2>"$dir/log"; }
pid=$PD_PID
read -r -t 10 line <&"${PD[0]}"
port=$(sed -n 's|.*:\([0-9]*\)/.*|\1|p' <<<"$line")
if [ -z "$port" ]; then echo "FAIL server_js/start: $line $(cat "$dir/log")"; exit 1; fi
timeout 60 node --experimental-websocket --no-warnings "$root/protocol/js/live_check.mjs" \
  "ws://127.0.0.1:$port/?token=instructor-token-js"
