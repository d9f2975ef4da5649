# Shared by scripts/run and scripts/test (sourced, not run): install what is missing, then
# configure and build mbobs in Release (or with sanitizers, or the fuzzers, for scripts/test).
#
#   MBOBS_ROOT        the repository (set from this file's location)
#   MBOBS_BUILD       the build folder, default $MBOBS_ROOT/build (override to build elsewhere)
#   MBOBS             the program, $MBOBS_BUILD/bin/mbobs
#   MBOBS_ASAN_BUILD  the sanitizer build folder (scripts/test --sanitize), default build-asan
#   MBOBS_FUZZ_BUILD  the fuzzer build folder (scripts/test --fuzz), default build-fuzz

MBOBS_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
MBOBS_BUILD="${MBOBS_BUILD:-$MBOBS_ROOT/build}"
MBOBS="$MBOBS_BUILD/bin/mbobs"
MBOBS_ASAN_BUILD="${MBOBS_ASAN_BUILD:-$MBOBS_ROOT/build-asan}"
MBOBS_FUZZ_BUILD="${MBOBS_FUZZ_BUILD:-$MBOBS_ROOT/build-fuzz}"
MBOBS_FUZZ_TARGETS=(experiment_reader csv_table sensor_spec mechanism_reader time_series results_folder)

# Debian 12 packages the build needs.
MBOBS_PACKAGES=(build-essential cmake ccache libeigen3-dev libsuitesparse-dev libboost-dev
  libboost-filesystem-dev nlohmann-json3-dev catch2 libbenchmark-dev libcli11-dev gnuplot-nox)
# And for the sanitizer suite and the fuzzers: clang, whose runtime libraries hold ASan, UBSan
# and libFuzzer.
MBOBS_FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev)
MBOBS_PACKAGES+=(libqhull-dev)  # the vehicle terrain: Delaunay triangulation of surveys (Qhull)
MBOBS_PACKAGES+=(libnlopt-cxx-dev)  # mbobs tune: derivative-free global and local search (NLopt)
# scripts/identify-tyres and its test: least squares (SciPy) on arrays (NumPy), Debian's Python 3.
MBOBS_PACKAGES+=(python3-numpy python3-scipy)
# tests/repository/schema_test.py: every shipped config against `mbobs schema` (a real JSON Schema validator).
MBOBS_PACKAGES+=(python3-jsonschema)
# And for scripts/test only (not scripts/run): the recipes of docs/cluster.md on GNU parallel and on
# a one-node Slurm (slurmctld, slurmd, munge), jq to compare the results, ss to pick free ports.
MBOBS_CLUSTER_PACKAGES=(parallel slurm-wlm munge jq iproute2)

mbobs_log() { printf '==> %s\n' "$*" >&2; }

# Installs the packages of MBOBS_PACKAGES (and those given as arguments) that are missing
# (apt-get, non-interactive, as root). Not root and something missing: says what to install and
# exits 2.
mbobs_install_packages() {
  local missing=() package
  for package in "${MBOBS_PACKAGES[@]}" "$@"; do
    if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$package")
    fi
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    return 0
  fi
  if [ "$(id -u)" -ne 0 ]; then
    printf 'mbobs: missing Debian packages: %s\n' "${missing[*]}" >&2
    printf 'install them as root with:\n  apt-get update && apt-get install -y %s\n' "${missing[*]}" >&2
    exit 2
  fi
  mbobs_log "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# Configures (Release) and builds everything into $MBOBS_BUILD; MBOBS_UNITY_BUILD=ON (.ci/run sets
# it) compiles the libraries, plugins and programs as unity batches too (CMakeLists.txt).
mbobs_build() {
  mbobs_log "building into $MBOBS_BUILD"
  cmake -S "$MBOBS_ROOT" -B "$MBOBS_BUILD" -DCMAKE_BUILD_TYPE=Release \
    -DMBOBS_UNITY_BUILD="${MBOBS_UNITY_BUILD:-OFF}" >/dev/null
  cmake --build "$MBOBS_BUILD" -j"$(nproc)"
}

# The clang++ that builds the sanitizer suite and the fuzzers (clang-14 on Debian 12); none: says
# what to install and exits 2.
mbobs_clang() {
  local compiler
  compiler=$(command -v clang++-14 || command -v clang++ || true)
  if [ -z "$compiler" ]; then
    echo "mbobs: the sanitizer suite and the fuzzers need clang++ (Debian: apt-get install ${MBOBS_FUZZ_PACKAGES[*]})" >&2
    exit 2
  fi
  printf '%s\n' "$compiler"
}

# Configures and builds the whole suite with AddressSanitizer and UndefinedBehaviorSanitizer
# (MBOBS_SANITIZE) into $MBOBS_ASAN_BUILD with clang (it compiles these files in about half of
# gcc's time): Debug (assertions on) at -O1, which keeps the sanitized tests fast enough (the
# test sources too: at -O0 they compile in less than half the time, but the Eigen code inlined
# into them made a test 8 times slower), with line tables only (-g1: file and line in every
# report, a quarter less compile time than -g); no benchmarks; every target in unity batches
# (MBOBS_UNITY_BUILD: this build is made once, not edited). Plugins are built with the same
# flags, so what the tests load with dlopen is instrumented too.
mbobs_build_sanitized() {
  local compiler
  compiler=$(mbobs_clang)
  mbobs_log "building with sanitizers ($compiler) into $MBOBS_ASAN_BUILD"
  cmake -S "$MBOBS_ROOT" -B "$MBOBS_ASAN_BUILD" -DCMAKE_CXX_COMPILER="$compiler" -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DMBOBS_SANITIZE=ON -DMBOBS_BUILD_BENCHMARKS=OFF \
    -DMBOBS_UNITY_BUILD=ON >/dev/null
  cmake --build "$MBOBS_ASAN_BUILD" -j"$(nproc)"
}

# Sanitizer options for running tests: stop at the first report (so it fails the test), leaks
# reported at exit (LeakSanitizer works in this container; it needs ptrace-like access that some
# sandboxes deny, then set MBOBS_DETECT_LEAKS=0).
mbobs_sanitizer_environment() {
  export ASAN_OPTIONS="detect_leaks=${MBOBS_DETECT_LEAKS:-1}:halt_on_error=1:strict_string_checks=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
}

# Configures and builds the libFuzzer programs fuzz_<target> (tests/fuzz) with clang into
# $MBOBS_FUZZ_BUILD: instrumented for coverage, ASan and UBSan, -O1; only the fuzz targets and
# the reader sources they exercise (tests/fuzz/link.cmake) are built, not all of core and runner.
mbobs_build_fuzzers() {
  local compiler
  compiler=$(mbobs_clang)
  mbobs_log "building the fuzzers with $compiler into $MBOBS_FUZZ_BUILD"
  cmake -S "$MBOBS_ROOT" -B "$MBOBS_FUZZ_BUILD" -DCMAKE_CXX_COMPILER="$compiler" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DMBOBS_FUZZ=ON -DMBOBS_BUILD_BENCHMARKS=OFF >/dev/null
  local targets=() target
  for target in "${MBOBS_FUZZ_TARGETS[@]}"; do targets+=("fuzz_$target"); done
  cmake --build "$MBOBS_FUZZ_BUILD" -j"$(nproc)" --target "${targets[@]}"
}

# Runs one fuzzer, $1, for $2 seconds from its seed corpus (tests/fuzz/corpus/<target>/, plus the
# regressions), new inputs kept in $MBOBS_FUZZ_BUILD/fuzz-work/<target>/corpus (the committed
# corpus is only read); its output goes to fuzz-work/<target>/log, its exit status to
# fuzz-work/<target>/status.
mbobs_run_fuzzer() {
  local target=$1 seconds=$2 work status=0
  work="$MBOBS_FUZZ_BUILD/fuzz-work/$target"
  local dictionary=()
  [ -f "$MBOBS_ROOT/tests/fuzz/dict/$target.dict" ] && dictionary=(-dict="$MBOBS_ROOT/tests/fuzz/dict/$target.dict")
  "$MBOBS_FUZZ_BUILD/bin/fuzz_$target" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -max_len=8192 -print_final_stats=1 "${dictionary[@]}" -artifact_prefix="$work/artifacts/" \
    "$work/corpus" "$MBOBS_ROOT/tests/fuzz/corpus/$target" "$MBOBS_ROOT/tests/fuzz/regressions/$target" \
    > "$work/log" 2>&1 || status=$?
  echo "$status" > "$work/status"
}

# Runs every fuzzer for $1 seconds, as many at once as there are cores (each fuzzer is one
# process on one core: on 2 cores the four take 2 × $1 s instead of 4 × $1 s, each still with
# a core for its whole time). Prints the executions of each; fails if any finds something,
# naming the saved input and how to make it a regression test.
mbobs_run_fuzzers() {
  local seconds=$1 target work status executions failed=0 running=0 cores
  cores=$(nproc)
  mbobs_sanitizer_environment
  for target in "${MBOBS_FUZZ_TARGETS[@]}"; do
    work="$MBOBS_FUZZ_BUILD/fuzz-work/$target"
    rm -rf "$work/artifacts" "$work/status"
    mkdir -p "$work/corpus" "$work/artifacts"
    if [ "$running" -ge "$cores" ]; then
      wait -n
      running=$((running - 1))
    fi
    mbobs_log "fuzzing $target for $seconds s"
    mbobs_run_fuzzer "$target" "$seconds" &
    running=$((running + 1))
  done
  wait
  for target in "${MBOBS_FUZZ_TARGETS[@]}"; do
    work="$MBOBS_FUZZ_BUILD/fuzz-work/$target"
    status=$(cat "$work/status" 2>/dev/null || echo "no status")
    executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log" | tail -1)
    if [ "$status" != 0 ] || [ -n "$(ls -A "$work/artifacts")" ]; then
      failed=1
      tail -n 60 "$work/log" >&2
      mbobs_log "fuzz_$target: FINDING (exit $status) after ${executions:-?} executions; input(s) saved:"
      ls -1 "$work/artifacts" | sed "s|^|    $work/artifacts/|" >&2
      mbobs_log "replay one with $MBOBS_FUZZ_BUILD/bin/fuzz_$target FILE; once fixed, copy it to" \
        "tests/fuzz/regressions/$target/bad-<what>.<ext> (or ok-...) so the normal suite replays it"
    else
      mbobs_log "fuzz_$target: no finding in $seconds s, ${executions:-?} executions (log: $work/log)"
    fi
  done
  return "$failed"
}
