#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian packages motifstream needs, only those missing. Idempotent: a no-op
# (no apt-get call at all) when everything is present. Needs root or sudo when it installs.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libboost-dev libcli11-dev nlohmann-json3-dev libspectra-dev
  libgtest-dev libgmock-dev libbenchmark-dev libhnswlib-dev
  liblo-tools clang-14 libclang-rt-14-dev
  python3
  chromium  # the browser test of `motif report` (headless)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
