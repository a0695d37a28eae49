#!/usr/bin/env bash
# Runs every benchmark and writes bench/results.json, one flat object of dotted keys.
# A benchmark is a program build/tests/bench/*_bench or a script tests/bench/*_bench.{sh,py}
# that prints lines "dotted.key value" (value a number) on standard output.
#   tests/bench/run.sh BUILD_DIR [PATTERN]
set -uo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
pattern=${2:-}
export PARTUS_BUILD=$PWD/$build PARTUS_ROOT=$PWD
mkdir -p bench
raw=$(mktemp)
status=0
while IFS= read -r b; do
  [ -n "$pattern" ] && [[ "$b" != *$pattern* ]] && continue
  echo "bench: $b" >&2
  if ! "$b" >>"$raw"; then echo "bench: $b failed" >&2; status=1; fi
done < <(find "$build/tests/bench" -type f -perm -u+x -name '*_bench' 2>/dev/null | sort
         find tests/bench -maxdepth 1 -type f -perm -u+x \( -name '*_bench.sh' -o -name '*_bench.py' \) | sort)
/usr/bin/python3 - "$raw" bench/results.json <<'PY'
import json, sys
out = {}
try:
    out = json.load(open(sys.argv[2]))
except Exception:
    pass
for line in open(sys.argv[1]):
    parts = line.split()
    if len(parts) == 2:
        try:
            out[parts[0]] = float(parts[1])
        except ValueError:
            pass
json.dump(dict(sorted(out.items())), open(sys.argv[2], "w"), indent=1)
print(json.dumps(dict(sorted(out.items())), indent=1))
PY
rm -f "$raw"
exit $status
