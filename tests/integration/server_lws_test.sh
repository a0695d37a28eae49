#!/usr/bin/env bash
# A C client on the libwebsockets client API against a real partusd on loopback.
set -u
root=${PARTUS_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
build=${PARTUS_BUILD:-$root/build}
dir=$(mktemp -d -p "${TMPDIR:-/tmp}")
trap 'kill "$pid" 2>/dev/null; rm -rf "$dir"' EXIT
cat >"$dir/partusd.json" <<JSON
{"port": 0, "bind": "127.0.0.1", "scenario_dir": "$root/assets/scenarios", "web_root": "$dir",
 "anonymous_role": null, "tokens": [{"token": "instructor-token-c", "role": "instructor"}]}
JSON
coproc PD { exec "${PARTUSD:-$build/partusd}" --config "$dir/partusd.json" --scenario neck-bench.json 2>"$dir/log"; }
pid=$PD_PID
read -r -t 10 line <&"${PD[0]}"
port=$(sed -n 's|.*:\([0-9]*\)/.*|\1|p' <<<"$line")
if [ -z "$port" ]; then echo "FAIL server_lws/start: $line $(cat "$dir/log")"; exit 1; fi
timeout 60 "$build/tests/integration/server_lws_client" "$port" instructor-token-c
rc=$?
kill -TERM "$pid"
wait "$pid"
stop=$?
if [ "$stop" -eq 0 ]; then echo "PASS server_lws/sigterm_exits_cleanly"; else echo "FAIL server_lws/sigterm_exits_cleanly: status $stop"; rc=1; fi
exit $rc
