#!/usr/bin/env bash
# Installs the Debian 12 packages LaserGrasp needs; skips what is installed (idempotent).
# Sourced or run by tools/run.sh and tools/test.sh.
set -euo pipefail

packages=(
    cmake g++ make pkg-config ccache
    qtbase5-dev libqt5opengl5-dev libvtk9-qt-dev
    libpcl-dev libopencv-dev libassimp-dev libeigen3-dev
    nlohmann-json3-dev libcli11-dev libgtest-dev liborocos-kdl-dev
    libopenni2-dev librosbag-dev libsensor-msgs-dev libfcl-dev liboctomap-dev
    xvfb xauth libgl1-mesa-dri
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "deps: all ${#packages[@]} packages are installed"
    exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo_cmd=(sudo)
fi
echo "deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
