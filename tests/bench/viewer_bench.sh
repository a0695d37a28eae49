#!/usr/bin/env bash
# The browser viewer's draw time per frame in the coarse and full-resolution labour scenes
# (viewer_bench.mjs, through the e2e harness and its playwright-core).
set -euo pipefail
exec node "$(dirname "$0")/viewer_bench.mjs"
