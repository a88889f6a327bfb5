"""The examples run as a user would run them (small sizes) and draw their figures."""

import os
import pathlib
import subprocess
import sys

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def run(script, *args, cwd):
    done = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, env=os.environ)
    assert done.returncode == 0, done.stderr
    return done.stdout


def png(path):
    return path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 10000


def test_the_parameter_study_draws_its_figure(tmp_path):
    out = run("parameter_study.py", "--values", "3", "--out", tmp_path / "study.png",
              cwd=tmp_path)
    assert out.count("rho = ") == 3 and "makespan" in out
    assert png(tmp_path / "study.png")


def test_the_npy_example_loads_the_cli_run(tmp_path, exe):
    out = run("load_npy.py", "--count", "300", "--steps", "10", "--findpath", exe, "--out",
              tmp_path / "swarm.png", cwd=tmp_path)
    assert "loaded (11, 300, 9)" in out
    assert png(tmp_path / "swarm.png")
