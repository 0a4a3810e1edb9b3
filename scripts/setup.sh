#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the Debian 12 packages ompl_replan needs. Idempotent: when everything is present it only
# checks with dpkg and returns in well under a second. Runs as root (or through sudo when available).
set -euo pipefail

packages=(
    build-essential cmake ccache pkg-config
    libompl-dev libfcl-dev liburdfdom-dev libeigen3-dev
    libboost-dev libboost-filesystem-dev libboost-serialization-dev libboost-system-dev
    libassimp-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
    libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
    ompl-demos sqlite3 python3 python3-matplotlib python3-numpy
    doxygen parallel
    clang libclang-rt-dev
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    exit 0
fi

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
