#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the Debian 12 packages ompl_replan needs, then the replay viewer's npm packages (npm ci from
# viewer/package-lock.json) and builds its bundle (viewer/dist). Idempotent: when everything is present and up to
# date it only checks with dpkg and file dates and returns in well under a second. Runs as root (or through sudo
# when available).
set -euo pipefail

packages=(
    build-essential cmake ccache pkg-config
    libompl-dev libfcl-dev liburdfdom-dev libeigen3-dev
    libboost-dev libboost-filesystem-dev libboost-serialization-dev libboost-system-dev
    libassimp-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libxsimd-dev
    libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
    ompl-demos sqlite3 python3 python3-matplotlib python3-numpy
    doxygen parallel
    clang libclang-rt-dev
    chromium
)
# Node.js and npm for the viewer (viewer/): Debian's, unless a node and npm are already installed (NodeSource's
# nodejs package carries its own npm and conflicts with Debian's).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

root=$(cd "$(dirname "$0")/.." && pwd)

if [ ${#missing[@]} -gt 0 ]; then
    sudo_cmd=()
    if [ "$(id -u)" -ne 0 ]; then
        if command -v sudo >/dev/null 2>&1; then
            sudo_cmd=(sudo)
        else
            echo "setup.sh: missing packages (${missing[*]}) and not root; install them or rerun as root" >&2
            exit 1
        fi
    fi
    echo "setup.sh: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    "${sudo_cmd[@]}" apt-get update -qq
    "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The viewer: its packages at the versions of the lock file (again when the lock file changed), then its bundle
# (again when a source is newer than it).
viewer=$root/viewer
if [ ! -f "$viewer/node_modules/.package-lock.json" ] ||
    [ "$viewer/package-lock.json" -nt "$viewer/node_modules/.package-lock.json" ]; then
    echo "setup.sh: npm ci in viewer/"
    (cd "$viewer" && npm ci --no-audit --no-fund --loglevel=error)
fi
if [ ! -f "$viewer/dist/viewer.js" ] ||
    [ -n "$(find "$viewer/src" "$viewer/index.html" "$viewer/style.css" "$viewer/build.mjs" \
        "$viewer/node_modules/.package-lock.json" -newer "$viewer/dist/viewer.js" -print -quit)" ]; then
    (cd "$viewer" && node build.mjs)
fi
