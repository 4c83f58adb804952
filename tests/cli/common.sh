# Shared by the CLI tests: a temporary folder removed on exit, and checks with clear messages.
set -euo pipefail
TDSWITCH=${TDSWITCH:?set TDSWITCH to the tdswitch binary}
WORK=$(mktemp -d /tmp/tdswitch-test.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# run_t SECONDS CMD...: every command gets a timeout, so a hang fails instead of blocking CI.
run_t() { local t=$1; shift; timeout --kill-after=5 "$t" "$@"; }
