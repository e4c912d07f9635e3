#!/usr/bin/env bash
# Installs ocslam's build and test dependencies from Debian 12 packages.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake \
  libeigen3-dev libceres-dev libsuitesparse-dev \
  libboost-program-options-dev libspdlog-dev nlohmann-json3-dev \
  libgtest-dev libgmock-dev libbenchmark-dev \
  python3 python3-matplotlib python3-pytest python3-scipy \
  clang-14 libclang-rt-14-dev clang-format clang-tidy >/dev/null
echo "ocslam dependencies installed"
