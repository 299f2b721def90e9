"""Each Python example runs as a user runs it and succeeds: the closed-loop swing-up (the arm
upright over its last 2 s), the derivatives against finite differences, the user robot."""
import os
import subprocess
import sys

import pytest


@pytest.mark.parametrize("example, args", [("swingup.py", ["{tmp}/swingup.png"]), ("dynamics_vs_fd.py", []),
                                           ("reach_target.py", [])])
def test_example_succeeds(root, tmp_path, example, args):
    path = root / "examples" / "python" / example
    argv = [sys.executable, str(path)] + [a.format(tmp=tmp_path) for a in args]
    run = subprocess.run(argv, capture_output=True, text=True, env=dict(os.environ), timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    if example == "swingup.py":
        assert "upright for the last 2 s" in run.stdout and (tmp_path / "swingup.png").stat().st_size > 10_000
    assert len(path.read_text().splitlines()) <= (40 if example == "swingup.py" else 100)
