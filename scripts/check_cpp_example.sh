#!/usr/bin/env bash
# Installs a build of ctp into a fresh prefix and builds and runs examples/cpp against it, as a
# project of its own would (find_package(ctp REQUIRED), ctp::planner): the test
# Interop.CppExampleAgainstInstall. Checks on the way that the package holds ctpConfig.cmake, its
# version file and the exported targets, that no test-only header is installed, and that every
# ctp header an installed header includes is installed too.
#   bash scripts/check_cpp_example.sh [BUILD_DIR]     BUILD_DIR: default build/release
# Exit status 0 when every check passes and the example's ego reaches the goal.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(realpath "${1:-build/release}")
work=$build/interop
rm -rf "$work/prefix" "$work/example-cpp"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
prefix=$work/prefix
fail() { echo "check_cpp_example: $*" >&2; exit 1; }
for f in lib/cmake/ctp/ctpConfig.cmake lib/cmake/ctp/ctpConfigVersion.cmake lib/cmake/ctp/ctpTargets.cmake \
         include/ctp/leftturn/planner.h include/ctp/geometry/path.h include/ctp/pomdp/abt.h; do
  [ -f "$prefix/$f" ] || fail "$f is not installed"
done
for t in geometry pomdp planner leftturn scene intersection eval io; do
  grep -q "add_library(ctp::$t " "$prefix/lib/cmake/ctp/ctpTargets.cmake" || fail "the package exports no ctp::$t"
done
leaked=$(find "$prefix/include" \( -path '*/testing/*' -o -name 'test_fixtures.h' -o -name '*_test.h' \) -print)
[ -z "$leaked" ] || fail "test-only headers installed: $leaked"
missing=$(grep -rhoE '#include "ctp/[^"]+"' "$prefix/include" | sed -E 's/#include "(.*)"/\1/' | sort -u |
          while read -r h; do [ -f "$prefix/include/$h" ] || echo "$h"; done)
[ -z "$missing" ] || fail "installed headers include headers that are not installed: $missing"
# Only the installed files: nothing of the source tree may be needed.
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S examples/cpp -B "$work/example-cpp" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  "${launcher[@]}" >/dev/null
cmake --build "$work/example-cpp" >/dev/null
if grep -rq -- "$PWD/src" "$work/example-cpp/CMakeFiles/left_turn.dir/flags.make"; then
  fail "the example was compiled with the source tree's include path"
fi
out=$("$work/example-cpp/left_turn")
echo "$out" | head -n 4
echo "$out" | tail -n 3
echo "$out" | grep -q '^goal reached via ctp' || fail "the example's ego did not reach its goal"
