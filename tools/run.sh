#!/usr/bin/env bash
# README command 1: install, build, and start LaserGrasp on the simulated demo scene.
# Extra arguments go to the app (e.g. --scene resources/scenes/ycb-kitchen.json).
# Without a display it runs under xvfb-run, saves a screenshot and prints its path.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/build.sh" dev --target lasergrasp lasergrasp-cli
app="$root/build/dev/app/gui/lasergrasp"
if [ -n "${DISPLAY:-}" ]; then
    exec "$app" "$@"
fi
shot="$root/build/dev/lasergrasp-screenshot.png"
echo "run: no DISPLAY, running under Xvfb and saving a screenshot"
"$root/tools/with-display.sh" "$app" --screenshot "$shot" "$@"
echo "screenshot: $shot"
