#!/usr/bin/env bash
# idmpc quick start on a fresh Debian 12 machine (run as root):
#   bash tools/quickstart.sh main   installs what is missing, builds, runs the main job
#   bash tools/quickstart.sh test   installs what is missing, builds, runs the whole test suite,
#                                   then again under ASan + UBSan, then the fuzzers briefly
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-main}
case "$mode" in
  main | test) ;;
  *)
    echo "usage: bash tools/quickstart.sh main|test" >&2
    exit 2
    ;;
esac

# The Debian packages idmpc builds, tests and plots with.
packages=(
  build-essential cmake pkg-config
  libeigen3-dev liburdfdom-dev libtinyxml-dev libconsole-bridge-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libmujoco-dev libqhull-dev coinor-libipopt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib
  python3-dev python3-numpy python3-pytest pybind11-dev
  python3-venv python3-pip python3-setuptools python3-wheel
  libosmesa6-dev libstb-dev
  clang libclang-rt-14-dev
  ffmpeg
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "quickstart: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then
    echo "quickstart: run as root (apt-get install needed)" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build=${IDMPC_BUILD_DIR:-build}
jobs=$(nproc)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$jobs"

if [ "$mode" = test ]; then
  ctest --test-dir "$build" --output-on-failure -j"$jobs"

  # The same suite built with AddressSanitizer and UndefinedBehaviorSanitizer (-O1, with
  # assertions), without the Python module (an interpreter would have to preload the sanitizer
  # runtimes; docs/python.md), and without MuJoCo and Ipopt: this is also the configuration
  # without the optional dependencies, whose tests must pass or skip (the MuJoCo plant, its
  # closed loops and the Ipopt baseline are not built in it; the normal build above tests
  # them). Any report aborts its test. Without -march=native: with it, GCC takes five times as
  # long over the instrumented sources. The long closed loops that remain are left out here,
  # each of which would take longer instrumented than the rest of the sanitized suite: the
  # Newton swing-ups and the relaxed-barrier torque-limit swing-up (C/GMRES's swing-up and the
  # Newton solver's shorter closed loops still run); the names of the MuJoCo and Ipopt loops
  # stay in the list for a sanitized build configured with them. Also left out: the test that
  # measures the stages' memory with glibc's mallinfo2 under RLIMIT_AS, since ASan's allocator
  # reports nothing to mallinfo2 and reserves its own shadow memory (the normal build runs it).
  asan=${IDMPC_ASAN_BUILD_DIR:-build-asan}
  cmake -S . -B "$asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DIDMPC_SANITIZE=ON -DIDMPC_NATIVE=OFF -DIDMPC_BUILD_BENCHMARKS=OFF -DIDMPC_BUILD_PYTHON=OFF \
    -DIDMPC_WITH_MUJOCO=OFF -DIDMPC_WITH_IPOPT=OFF >/dev/null
  cmake --build "$asan" -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:check_initialization_order=1:strict_init_order=1 \
    LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0" \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$asan" --output-on-failure -j"$jobs" \
    -E '^(Twist\.ShortTwistStaysUpAndFollowsTheYaw|Twist\.NewtonShortTwistWithConesStaysInsideThem|TwistPerturbed\..*|IpoptSwingUp\..*|NewtonFd\.SwingsUpWithin6s|SwingUp\.NewtonSwingsUpWithin6s|SwingUp\.NewtonSwingsUpWithinATorqueLimit|SwingUp\.CGmresHoldsATorqueLimitByTheRelaxedBarrier|Walk\.ShortTrotStaysUp|Memory\.StagesBeyondWhatTheProcessCanGetAreRefusedBeforeTheyAreAllocated)$'

  # The libFuzzer harnesses of the URDF loader and the YAML settings reader (tests/fuzz/),
  # built with clang, each run for 30 s from its seed corpus.
  fuzz=${IDMPC_FUZZ_BUILD_DIR:-build-fuzz}
  cmake -S . -B "$fuzz" -DCMAKE_CXX_COMPILER=clang++ -DIDMPC_FUZZ=ON -DIDMPC_BUILD_TESTS=OFF \
    -DIDMPC_BUILD_BENCHMARKS=OFF -DIDMPC_BUILD_APPS=OFF -DIDMPC_BUILD_EXAMPLES=OFF -DIDMPC_BUILD_PYTHON=OFF >/dev/null
  cmake --build "$fuzz" -j"$jobs" --target idmpc_fuzzers
  ctest --test-dir "$fuzz" --output-on-failure -j"$jobs" -L fuzz
  exit 0
fi

# The main job: the swing-up of the four-link arm by C/GMRES (ID), C/GMRES (FD) and Ipopt,
# written to out/swingup-*/, ending with a comparison table.
"$build/idmpc" main --out "${IDMPC_OUT_DIR:-out}"
