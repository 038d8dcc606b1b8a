#!/usr/bin/env bash
# The SDK from a stranger's side: install this build (`cmake --install`), build the example
# plugin of tests/sdk/example-plugin against the installed SDK alone (find_package(fingerforge)),
# install it into the prefix's plugin folder, and have the program load it and design with it.
# usage: out_of_tree.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
bin=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/ff-sdk.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "out_of_tree: $*" >&2; exit 1; }

cmake --install "$bin" --prefix "$work/prefix" >"$work/install.log" || { cat "$work/install.log"; fail "cmake --install failed"; }
[ -f "$work/prefix/include/fingerforge/sdk/fingers.hpp" ] || fail "the SDK headers were not installed"
[ -f "$work/prefix/lib/cmake/fingerforge/fingerforgeConfig.cmake" ] || fail "no CMake package was installed"
# what is installed of the headers is the SDK: no core header ships beside it
core_headers=$(find "$work/prefix/include/fingerforge" -maxdepth 1 -type f)
[ -z "$core_headers" ] || fail "core headers were installed: $core_headers"

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S "$src/tests/sdk/example-plugin" -B "$work/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$work/configure.log" ||
  { cat "$work/configure.log"; fail "configuring the example against the installed SDK failed"; }
# built against the installed headers, not this source tree's
! grep -q -- "$src/core/include" "$work/build/compile_commands.json" || fail "the example compiled against the source tree"
cmake --build "$work/build" || fail "building the example against the installed SDK failed"
cmake --install "$work/build" --prefix "$work/prefix" >/dev/null
plugin="$work/prefix/lib/fingerforge/plugins/example-groove.so"
[ -f "$plugin" ] || fail "the example was not installed into the prefix's plugin folder"
# header-only: the plugin needs no library of fingerforge's
! ldd "$plugin" | grep -i fingerforge || fail "the example links a fingerforge library"

export FINGERFORGE_PLUGIN_PATH="$work/prefix/lib/fingerforge/plugins"
"$bin/fingerforge" plugins >"$work/plugins.txt"
grep -q "example-groove" "$work/plugins.txt" || { cat "$work/plugins.txt"; fail "the program did not load the example"; }
cube="$src/scenarios/cube/scenario.yaml"
"$bin/fingerforge" fingers "$cube" --method example-groove --param groove_depth=3 --param groove_angle=40 -o "$work/out"
[ -s "$work/out/left.stl" ] && [ -s "$work/out/right.stl" ] || fail "no finger STLs were written"
grep -q '"groove_depth"' "$work/out/fingers.json" || fail "fingers.json does not record the example's parameters"
# a design it refuses (a groove wider than the face) is refused by name, exit 2
set +e
"$bin/fingerforge" fingers "$cube" --method example-groove --param groove_depth=5 --param groove_angle=75 -o "$work/wide" 2>"$work/wide.err"
rc=$?
set -e
[ "$rc" = 2 ] || fail "the too-wide groove exited $rc, not 2"
grep -q "example-groove: a .* mm wide groove" "$work/wide.err" || { cat "$work/wide.err"; fail "the refusal does not name the reason"; }
[ ! -e "$work/wide/left.stl" ] || fail "the refused design left an STL behind"
# and grasps are simulated with it
"$bin/fingerforge" evaluate "$cube" --method example-groove --grasps 4 -o "$work/eval" >"$work/eval.txt"
cat "$work/eval.txt"
[ -s "$work/eval/evaluation.json" ] || fail "evaluate wrote no evaluation.json"
echo "out_of_tree: the example plugin built against the installed SDK, loaded, made fingers and was evaluated"
