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
echo "run: no DISPLAY, running under xvfb-run and saving a screenshot"
xvfb-run -a -s "-screen 0 1280x1024x24" "$app" --screenshot "$shot" "$@"
echo "screenshot: $shot"
