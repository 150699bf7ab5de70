#!/usr/bin/env bash
# Runs a command with an X display: the current one, or a private Xvfb started for it.
# (Used instead of xvfb-run, whose exit status becomes 5 when it fails to clean up its own
# temporary folder, which would fail a green test run.)
# Usage: tools/with-display.sh COMMAND [ARGS...]
set -euo pipefail
if [ -n "${DISPLAY:-}" ]; then
    exec "$@"
fi
display_file="$(mktemp)"
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$display_file" 2>/dev/null &
xvfb_pid=$!
trap 'kill "$xvfb_pid" 2>/dev/null || true; rm -f "$display_file"' EXIT
for _ in $(seq 1 100); do
    [ -s "$display_file" ] && break
    kill -0 "$xvfb_pid" 2>/dev/null || { echo "with-display: Xvfb failed to start" >&2; exit 1; }
    sleep 0.1
done
[ -s "$display_file" ] || { echo "with-display: Xvfb did not report a display" >&2; exit 1; }
export DISPLAY=":$(tr -d '[:space:]' < "$display_file")"
set +e
"$@"
status=$?
set -e
exit "$status"
