#!/usr/bin/env bash
# Installs missing packages, configures with a CMake preset (default: dev) and builds.
# Usage: tools/build.sh [PRESET] [cmake --build args...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset="${1:-dev}"
shift || true
"$root/tools/deps.sh"
cd "$root"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)" "$@"
