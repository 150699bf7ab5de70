#!/usr/bin/env bash
# Installs missing packages, configures with a CMake preset (default: dev) and builds.
# Usage: tools/build.sh [PRESET] [cmake --build args...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset="${1:-dev}"
shift || true
"$root/tools/deps.sh"
cd "$root"
# CI builds with warnings as errors; a developer's build only shows them.
werror=OFF
if [ -n "${CI:-}" ]; then werror=ON; fi
cmake --preset "$preset" -DLASERGRASP_WERROR="$werror" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)" "$@"
