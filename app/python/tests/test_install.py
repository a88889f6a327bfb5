"""The package installs: `cmake --install` into a prefix's site-packages, and `pip install .`
offline into a virtual environment with Debian's setuptools, pybind11 and NumPy (reusing this
build tree, FINDPATH_BUILD_DIR, so that nothing is compiled twice)."""

import os
import subprocess
import sys

from conftest import ROOT, SCENARIOS

PROBE = ("import findpath, sys; run = findpath.simulate(sys.argv[1]); "
         "print(findpath.__file__); print(run.verdict, run.x.shape)")


def clean_env(**extra):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env.update(extra)
    return env


def test_cmake_install_puts_the_package_in_the_prefix(tmp_path):
    build = os.environ["FINDPATH_BUILD_DIR"]
    subprocess.run(["cmake", "--install", build, "--prefix", str(tmp_path / "p")], check=True,
                   capture_output=True)
    minor = f"python{sys.version_info.major}.{sys.version_info.minor}"
    site = tmp_path / "p" / "lib" / minor / "site-packages"
    done = subprocess.run([sys.executable, "-c", PROBE, str(SCENARIOS / "example1.json")],
                          cwd=tmp_path, env=clean_env(PYTHONPATH=str(site)),
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    where, result = done.stdout.splitlines()
    assert where.startswith(str(site)) and result == "ok (4001, 3, 3)"
    for f in ("__init__.pyi", "generate.py", "py.typed"):
        assert (site / "findpath" / f).is_file()


def test_pip_installs_offline_into_a_venv(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)],
                   check=True)
    pip = subprocess.run([str(venv / "bin" / "pip"), "install", "--no-build-isolation",
                          "--no-index", "--no-deps", str(ROOT)],
                         env=clean_env(PIP_NO_CACHE_DIR="1"), capture_output=True, text=True)
    assert pip.returncode == 0, pip.stdout + pip.stderr
    done = subprocess.run([str(venv / "bin" / "python"), "-c", PROBE,
                           str(SCENARIOS / "example1.json")], cwd=tmp_path, env=clean_env(),
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    where, result = done.stdout.splitlines()
    assert where.startswith(str(venv)) and result == "ok (4001, 3, 3)"
