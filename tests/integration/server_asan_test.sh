#!/usr/bin/env bash
# The partusd integration suites again with the ASan+UBSan build of partusd; any sanitizer
# report in a daemon log is a failure.
set -u
root=${PARTUS_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
build=${PARTUS_BUILD:-$root/build}
export PARTUSD=$build/asan/partusd TMPDIR
TMPDIR=$(mktemp -d)
trap 'rm -rf "$TMPDIR"' EXIT
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1
rc=0
for t in control roles limits persist view lws js tissue; do
  f=$root/tests/integration/server_${t}_test.py
  [ -x "$f" ] || f=$root/tests/integration/server_${t}_test.sh
  "$f" | sed 's/^\(PASS\|FAIL\) \([^ :]*\)/\1 asan\/\2/' || rc=1
done
if grep -l "Sanitizer\|runtime error" "$TMPDIR"/*/partusd.log "$TMPDIR"/*/log 2>/dev/null; then
  grep -h -B2 -A20 "Sanitizer\|runtime error" "$TMPDIR"/*/partusd.log "$TMPDIR"/*/log 2>/dev/null | head -80
  echo "FAIL asan/sanitizer_reports"
  rc=1
else
  echo "PASS asan/sanitizer_reports"
fi
exit $rc
