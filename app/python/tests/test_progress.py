"""progress=True shows the CLI's progress line on a terminal for every verb, sweep and tune
included, fitted to the terminal's width, and nothing else (tune printed the CLI's summary on
standard output, naming a temporary folder already gone); progress=False (the default) shows
none."""

import fcntl
import os
import struct
import subprocess
import sys
import termios
import textwrap

from conftest import SCENARIOS

COLUMNS = 60

CHILD = textwrap.dedent("""
    import sys, tempfile
    import findpath
    sc = findpath.load({example!r})
    def mark(text):
        sys.stderr.write("\\n<<" + text + ">>\\n")
        sys.stderr.flush()
    for progress in (True, False):
        with tempfile.TemporaryDirectory() as out:
            mark(f"simulate {{progress}}")
            findpath.simulate(sc, progress=progress)
            mark(f"sweep {{progress}}")
            findpath.sweep(sc, {{"alpha": [4, 6, 8]}}, jobs=1, out=out + "/s", progress=progress)
            mark(f"tune {{progress}}")
            findpath.tune(sc, {{"alpha": (4, 8)}}, budget=3, jobs=1, out=out + "/t",
                          progress=progress)
    mark("end")
""")


def sections():
    """The child's standard error, a terminal COLUMNS wide, cut at its marks: {mark: text}."""
    master, slave = os.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, COLUMNS, 0, 0))
    attrs = termios.tcgetattr(slave)
    attrs[1] &= ~termios.ONLCR  # lines end in "\n": a redraw starts with "\r"
    termios.tcsetattr(slave, termios.TCSANOW, attrs)
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD.format(example=str(SCENARIOS / "example1.json"))],
        stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=slave)
    os.close(slave)
    text = b""
    while True:
        try:
            got = os.read(master, 4096)
        except OSError:  # EIO: the child's side closed
            break
        if not got:
            break
        text += got
    os.close(master)
    out, _ = child.communicate(timeout=120)
    assert child.returncode == 0, text.decode(errors="replace")
    # As simulate() does, progress=True shows the progress line, not the CLI's summary.
    assert out == b"", out.decode(errors="replace")
    parts = text.decode().split("\n<<")
    return {p.split(">>\n", 1)[0]: p.split(">>\n", 1)[1] if ">>\n" in p else "" for p in parts[1:]}


def redraws(text):
    """What each "\\r" starts, up to the next "\\r", when no line ends first."""
    return [piece for piece in text.split("\r")[1:] if "\n" not in piece]


def test_every_verb_shows_its_progress_only_when_asked():
    got = sections()
    for verb in ("simulate", "sweep", "tune"):
        shown = [d for d in redraws(got[f"{verb} True"]) if d.strip()]
        assert any("%" in d and " left" in d for d in shown), (verb, got[f"{verb} True"])
        assert all(len(d) < COLUMNS for d in redraws(got[f"{verb} True"])), verb
        assert got[f"{verb} False"].strip() == "", (verb, got[f"{verb} False"])
