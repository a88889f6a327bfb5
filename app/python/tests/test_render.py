"""findpath.render writes what `findpath render` writes: the same run files, frames and poster."""

import json

import pytest

import findpath
from conftest import SCENARIOS, cli


def test_render_writes_what_the_cli_render_writes(exe, tmp_path):
    path = SCENARIOS / "example1.json"
    cli(exe, "render", path, "--out", tmp_path / "cli", "--width", "64", "--height", "48",
        "--fps", "1", "--engine", "rk4", "--no-video", "--no-plots", "-q")
    r = findpath.render(path, out=tmp_path / "py", width=64, height=48, fps=1, engine="rk4",
                        video=False, plots=False)
    assert r["exit_code"] == 0 and r["verdict"] == "ok" and r["video"] is None
    assert r["out"] == str(tmp_path / "py")
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    assert r["report"] == json.loads((cli_dir / "report.json").read_text())
    names = sorted(p.relative_to(cli_dir) for p in cli_dir.rglob("*") if p.is_file())
    assert names == sorted(p.relative_to(py_dir) for p in py_dir.rglob("*") if p.is_file())
    assert len([n for n in names if n.parts[0] == "frames"]) == 40  # 40 s at 1 frame/s
    for name in names:
        assert (cli_dir / name).read_bytes() == (py_dir / name).read_bytes(), name
    assert r["poster"] == str(py_dir / "example1.png")


def test_render_refuses_what_the_cli_refuses(tmp_path):
    path = SCENARIOS / "example1.json"
    with pytest.raises(findpath.UsageError) as e:
        findpath.render(path, out=tmp_path, camera="overhead")
    assert e.value.option == "--camera" and e.value.keyword == "camera"
    with pytest.raises(findpath.UsageError) as e:
        findpath.render(path, out=tmp_path, width=65)
    assert e.value.keyword == "width" and "even" in str(e.value)
    with pytest.raises(findpath.UsageError) as e:
        findpath.render(path, out=tmp_path, width=8)
    assert e.value.keyword == "width"
