#!/usr/bin/env bash
# Installs mbobs into a temporary prefix, builds plugins/example-filter against the installed
# CMake package (find_package(mbobs CONFIG) + mbobs_add_plugin), and checks that the installed
# program finds the plugin and runs it. Configured without a build type, as a plugin author would,
# mbobs_add_plugin must compile it with the Release flags; with -DCMAKE_BUILD_TYPE=Debug it must not.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source_dir/plugins/example-filter" -B "$work/example" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
release_flags=$(cmake -LA -N "$work/example" | sed -n 's/^CMAKE_CXX_FLAGS_RELEASE:STRING=//p')
[ -n "$release_flags" ] || { echo "no CMAKE_CXX_FLAGS_RELEASE in the plugin's cache"; exit 1; }
grep -qF -- "$release_flags" "$work/example/compile_commands.json" ||
  { echo "plugin configured without a build type is not compiled with '$release_flags'"; exit 1; }
cmake -S "$source_dir/plugins/example-filter" -B "$work/example-debug" -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure-debug.log"
if grep -qF -- "$release_flags" "$work/example-debug/compile_commands.json"; then
  echo "plugin configured with CMAKE_BUILD_TYPE=Debug is compiled with the Release flags"; exit 1
fi
cmake --build "$work/example" > "$work/build.log"
listing=$("$work/prefix/bin/mbobs" --plugins "$work/example" plugins)
echo "$listing"
grep -q "exampleKF" <<< "$listing" || { echo "exampleKF not listed"; exit 1; }
grep -q "errorEKF" <<< "$listing" || { echo "installed plugins not listed"; exit 1; }
if "$work/prefix/bin/mbobs" estimate --help > /dev/null 2>&1; then
  estimated=$(cd "$work" && "$work/prefix/bin/mbobs" --plugins "$work/example" estimate fourbar \
     --filter exampleKF --sensors encoder:crank --duration 2 --out "$work/est.csv")
  echo "$estimated"
  test -s "$work/est.csv"
  # It reports its health: one update per step with a reading (400 steps of 5 ms), none skipped.
  grep -q "health       updates 400, non-finite readings skipped 0, covariance not PD 0" <<< "$estimated" ||
    { echo "exampleKF does not report its health"; exit 1; }
  # Its parameters are declared: described, and a typo names the valid keys.
  described=$("$work/prefix/bin/mbobs" --plugins "$work/example" plugins --describe exampleKF)
  echo "$described"
  grep -q "acceleration_psd .*1.0 .*a number > 0" <<< "$described" || { echo "exampleKF not described"; exit 1; }
  echo '{"acceleration_psf": 1}' > "$work/typo.json"
  if (cd "$work" && "$work/prefix/bin/mbobs" --plugins "$work/example" estimate fourbar --filter exampleKF \
        --sensors encoder:crank --duration 0.1 --filter-params typo.json --out "$work/typo.csv") 2> "$work/typo.err"; then
    echo "a parameter typo was accepted"; exit 1
  fi
  grep -q "did you mean 'acceleration_psd'? (valid keys: acceleration_psd, initial_variance)" "$work/typo.err" ||
    { cat "$work/typo.err"; echo "the typo's message names no valid key"; exit 1; }
fi
echo "example plugin: built against the installed package and ran"
