#!/usr/bin/env bash
# The API reference from the public headers' `///` comments, with Doxygen (installs Debian's
# doxygen when missing): build/release/docs/html/index.html.
#   bash scripts/build_docs.sh
set -euo pipefail
cd "$(dirname "$0")/.."
[ "${CTP_SKIP_APT:-0}" = "1" ] || bash scripts/apt_install.sh doxygen
[ -f build/release/CMakeCache.txt ] || cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake -S . -B build/release >/dev/null  # finds doxygen if it was just installed
cmake --build build/release --target docs
echo "API reference: build/release/docs/html/index.html"
