#!/usr/bin/env bash
# The JS decoder (protocol/js) against the golden vectors the C encoder wrote.
cd "${PARTUS_ROOT:-$(dirname "$0")/../..}" && exec node protocol/js/vectors_check.mjs
