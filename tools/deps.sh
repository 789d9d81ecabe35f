#!/usr/bin/env bash
# Installs the Debian packages lbdem needs, only those that are missing (zlib1g-dev: compressed
# VTK output; python3-vtk9: the tests that load the VTK files with VTK's own readers). Extra
# packages a caller needs are its arguments (tools/main.sh: the figures' python3-matplotlib).
set -euo pipefail
need=()
# libclang-rt-14-dev: clang's sanitizer and libFuzzer runtimes (only recommended by clang-14, so
# a minimal install lacks it); clang-format, clang-tidy: the format and lint checks.
for p in cmake ninja-build g++ clang libclang-rt-14-dev clang-format clang-tidy libomp-dev \
         libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev zlib1g-dev python3-vtk9 "$@"; do
  dpkg -s "$p" >/dev/null 2>&1 || need+=("$p")
done
if ((${#need[@]})); then
  echo "lbdem: installing missing packages: ${need[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}"
fi
