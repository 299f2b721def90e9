#!/usr/bin/env bash
# `pip install --no-build-isolation .` as a user runs it, into a fresh virtual environment that
# sees Debian's numpy, setuptools and wheel, then the swing-up example from that environment
# alone (no PYTHONPATH, no IDMPC_MODEL_DIR, another working directory). To keep the suite's
# time, setup.py packages this build tree (IDMPC_PIP_BUILD_DIR) instead of compiling the library
# a second time; everything else is pip's real path.
#   pip_install.sh SOURCE_DIR BUILD_DIR PYTHON
set -euo pipefail
src=$1 build=$2 python=$3
work=$build/pip-check
rm -rf "$work"
mkdir -p "$work"
"$python" -m venv --system-site-packages "$work/venv"
IDMPC_PIP_BUILD_DIR=$build "$work/venv/bin/pip" install --no-build-isolation --no-index --quiet "$src"
cd "$work"
check='import idmpc, os, sys
model_dir = idmpc.model_directory()
assert model_dir.startswith(sys.prefix), f"models not from the installed package: {model_dir}"
assert os.path.dirname(idmpc.__file__).startswith(sys.prefix), idmpc.__file__
print("idmpc", idmpc.__version__, "from", os.path.dirname(idmpc.__file__), "models", model_dir)
idmpc.load_model("anymal")
libraries = [line.split()[-1] for line in open("/proc/self/maps") if "libidmpc_rbd" in line]
assert libraries and all(p.startswith(sys.prefix) for p in libraries), f"libraries not from the package: {libraries}"'
env -u PYTHONPATH -u IDMPC_MODEL_DIR "$work/venv/bin/python" -c "$check"
env -u PYTHONPATH -u IDMPC_MODEL_DIR "$work/venv/bin/python" "$src/examples/python/swingup.py" "$work/swingup.png"
