#!/usr/bin/env bash
# Installs the Debian packages ctp needs (idempotent, quiet) and builds it.
#   bash scripts/setup.sh            Release build in build/release
#   bash scripts/setup.sh asan       ASan + UBSan build in build/asan (Debug with -O1)
# Environment: CI=true turns warnings into errors; CTP_SKIP_APT=1 skips the package step;
# CTP_JOBS sets the build parallelism (default: number of cores).
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config git
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libpugixml-dev libgeographiclib-dev libboost-dev libcairo2-dev fonts-dejavu-core python3
  python3-dev python3-pybind11 pybind11-dev python3-numpy python3-pytest
  doxygen chromium slurm-wlm munge clang-14 libclang-rt-14-dev
)

[ "${CTP_SKIP_APT:-0}" = "1" ] || bash scripts/apt_install.sh "${PACKAGES[@]}"

config="${1:-release}"
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
jobs="${CTP_JOBS:-$(nproc)}"
case "$config" in
  release)
    cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCTP_WERROR="$werror" >/dev/null ;;
  asan)
    cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DCTP_SANITIZE=ON \
      -DCTP_BUILD_BENCHMARKS=OFF -DCTP_WERROR="$werror" >/dev/null ;;
  *) echo "setup: unknown configuration '$config' (expected release or asan)" >&2; exit 2 ;;
esac
cmake --build "build/$config" -j "$jobs"
