"""Shared fixtures of the Python tests (run by ctest: tests/CMakeLists.txt sets PYTHONPATH to the
build tree's package and IDMPC_CPP_REFERENCE to the C++ reference program)."""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cpp_reference():
    """The C++ results of tests/python/cpp_reference.cpp, as a dict."""
    program = os.environ.get("IDMPC_CPP_REFERENCE")
    if not program:
        pytest.fail("IDMPC_CPP_REFERENCE is not set (run the Python tests through ctest)")
    out = subprocess.run([program], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


@pytest.fixture(scope="session")
def root():
    return ROOT
