#!/usr/bin/env bash
# make run: the default scenario, headless, with its results written to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
"$build/partus" run assets/scenarios/neck-bench.json --out out/neck-bench
