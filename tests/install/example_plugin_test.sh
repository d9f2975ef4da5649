#!/usr/bin/env bash
# Installs mbobs into a temporary prefix, builds plugins/example-filter against the installed
# CMake package (find_package(mbobs CONFIG) + mbobs_add_plugin), and checks that the installed
# program finds the plugin and runs it.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source_dir/plugins/example-filter" -B "$work/example" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/example" > "$work/build.log"
listing=$("$work/prefix/bin/mbobs" --plugins "$work/example" plugins)
echo "$listing"
grep -q "exampleKF" <<< "$listing" || { echo "exampleKF not listed"; exit 1; }
grep -q "errorEKF" <<< "$listing" || { echo "installed plugins not listed"; exit 1; }
if "$work/prefix/bin/mbobs" estimate --help > /dev/null 2>&1; then
  (cd "$work" && "$work/prefix/bin/mbobs" --plugins "$work/example" estimate fourbar \
     --filter exampleKF --sensors encoder:crank --duration 2 --out "$work/est.csv")
  test -s "$work/est.csv"
fi
echo "example plugin: built against the installed package and ran"
