#!/usr/bin/env bash
# Installs every Debian package the project needs. Idempotent, non-interactive.
# Usage: tools/setup.sh            (as root on Debian 12)
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive

PACKAGES=(
  # build
  build-essential cmake ninja-build git pkg-config
  clang libclang-rt-14-dev            # fuzz preset (libFuzzer) and sanitizers
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  # libraries
  libeigen3-dev nanopb libnanopb-dev protobuf-compiler
  libgtest-dev libgmock-dev
  libboost-dev libboost-system-dev
  libmbedtls-dev libtomlplusplus-dev libcli11-dev
  pybind11-dev python3-dev
  # interop and test tools
  tshark python3-scapy python3-protobuf python3-numpy python3-matplotlib python3-pytest
  # live view (web/): front-end build and the browser end-to-end test
  nodejs chromium                     # npm: below (nodesource's nodejs carries its own)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
  # tshark asks whether non-root users may capture; answer it up front.
  echo "wireshark-common wireshark-common/install-setuid boolean false" | debconf-set-selections
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#PACKAGES[@]} packages present"
fi

# Debian's nodejs needs the separate npm package; a nodejs from nodesource
# ships npm itself and conflicts with Debian's, so only install it if the
# command is missing.
if ! command -v npm >/dev/null 2>&1; then
  echo "setup: installing npm"
  apt-get install -y -qq --no-install-recommends npm
fi

# The live view's front end (web/) is built from the npm registry with its
# locked package-lock.json; the C++ server serves the built files.
if [[ -f "$(dirname "$0")/build-web.sh" ]]; then
  bash "$(dirname "$0")/build-web.sh"
fi
