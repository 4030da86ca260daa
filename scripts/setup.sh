#!/usr/bin/env bash
# Installs the Debian packages the project needs (as root directly, through sudo otherwise).
set -euo pipefail
pkgs=(build-essential cmake pkg-config libsystemc-dev libopencv-dev opencv-doc libgtest-dev
      libbenchmark-dev libboost-dev nlohmann-json3-dev gtkwave tshark python3-matplotlib python3-numpy python3-opencv
      parallel slurm-wlm munge openssh-server openssh-client libjpeg62-turbo-dev libpng-dev xvfb x11-apps x11-utils
      clang libclang-rt-14-dev libtbb-dev libhwy-dev time verilator yosys
      libopenblas0-pthread debootstrap iproute2 chromium)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq "${missing[@]}"
fi
