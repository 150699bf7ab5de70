#!/usr/bin/env bash
# Builds the ThreadSanitizer preset and runs the tests of the threaded code: the Worker (capture,
# processing and watchdog threads), the lockstep gate, recording playback (pause, step, interrupt from
# other threads), the recorder's writer thread, and the GUI's bridge. Fails on any report.
# Usage: tools/tsan.sh   (about 25 minutes from scratch on 2 cores)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Suppressions name the uninstrumented libraries whose own synchronisation TSan cannot see.
export TSAN_OPTIONS="suppressions=$root/tests/support/tsan.supp halt_on_error=0 exitcode=66"
"$root/tools/build.sh" tsan --target unit_runtime unit_io gui_tests
cd "$root/build/tsan/tests"
./unit_runtime --gtest_filter='Worker*:LockstepGate*:SafetyWatchdog*'
./unit_io --gtest_filter='Playback*'
"$root/tools/with-display.sh" ./gui/gui_tests --gtest_filter='WorkerBridge*:RecordingPlayback*'
echo "tsan: worker and bridge tests clean"
