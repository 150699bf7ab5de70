#!/usr/bin/env bash
# README command 2: install, build and run every test (GUI tests under Xvfb). Non-zero on failure.
# Usage: tools/test.sh [PRESET]   (dev by default; asan for the sanitizer build; tsan runs
# tools/tsan.sh: ThreadSanitizer on the tests of the threaded code only)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset="${1:-dev}"
if [ "$preset" = tsan ]; then exec "$root/tools/tsan.sh"; fi
"$root/tools/build.sh" "$preset"
cd "$root"
"$root/tools/with-display.sh" ctest --preset "$preset" -j 2
