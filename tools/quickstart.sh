#!/usr/bin/env bash
# idmpc quick start on a fresh Debian 12 machine (run as root):
#   bash tools/quickstart.sh main   installs what is missing, builds, runs the main job
#   bash tools/quickstart.sh test   installs what is missing, builds, runs the whole test suite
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
  libosmesa6-dev libstb-dev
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
  exit 0
fi

# The main job: the swing-up of the four-link arm by C/GMRES (ID), C/GMRES (FD) and Ipopt,
# written to out/swingup-*/, ending with a comparison table.
"$build/idmpc" main --out "${IDMPC_OUT_DIR:-out}"
