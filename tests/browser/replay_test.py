"""The run's page in a real browser: headless Chromium opens DIR/index.html from file://, with the
network cut, and its 3D replay is checked against the run's own trajectory.csv.

  replay_test.py FINDPATH_EXE SCENARIO WORKDIR [--render]

Runs `findpath simulate SCENARIO --out WORKDIR/NAME` (or `render`, whose page has the poster's
camera), opens the page, and fails (exit 1, naming what) unless: no console error or exception;
a first frame drawn, not blank; the replay at its first and last samples within the quantization
step the page states of the trajectory's positions; the slider moves the objects; a click at an
object's projected centre names it; no request left file:// (the network is cut as well)."""

import csv
import json
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from devtools import Browser  # noqa: E402

failures = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def trajectory(path):
    """{time: [[x, y, z] of each object]} in the file's order."""
    samples = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            samples.setdefault(float(row["t"]), []).append(
                [float(row["x"]), float(row["y"]), float(row["z"])])
    return samples


def largest_error(page, run):
    return max(abs(page[3 * i + a] - run[i][a]) for i in range(len(run)) for a in range(3))


# The number of pixels of the replay's canvas that are not its white background.
PAINTED = """(() => {
  const c = document.getElementById('replay-canvas'), d = document.createElement('canvas');
  d.width = c.width; d.height = c.height;
  const g = d.getContext('2d'); g.drawImage(c, 0, 0);
  const p = g.getImageData(0, 0, d.width, d.height).data;
  let k = 0;
  for (let i = 0; i < p.length; i += 4) if (p[i] < 245 || p[i + 1] < 245 || p[i + 2] < 245) ++k;
  return k;
})()"""


def main():
    exe, scenario, work = sys.argv[1], sys.argv[2], sys.argv[3]
    command = "render" if "--render" in sys.argv[4:] else "simulate"  # else --simulate
    name = os.path.splitext(os.path.basename(scenario))[0]
    out = os.path.join(work, name + "-" + command)
    extra = ["--width", "640", "--height", "360", "--fps", "5", "--no-frames", "--no-video"] \
        if command == "render" else []
    run = subprocess.run([exe, command, scenario, "-q", "--out", out] + extra)
    if run.returncode not in (0, 3):
        sys.exit("findpath %s %s exited %d" % (command, scenario, run.returncode))
    page = os.path.join(out, "index.html")
    html = open(page, encoding="utf-8").read()
    stated = re.search(r"positions quantized to steps of ([0-9.e+-]+) scene units", html)
    check(stated is not None, "the page states its quantization step")
    if stated is None:
        sys.exit(1)
    quantum = float(stated.group(1))
    samples = trajectory(os.path.join(out, "trajectory.csv"))
    first, last = min(samples), max(samples)

    with Browser() as b:
        b.attach()
        b.navigate("file://" + os.path.abspath(page))
        b.wait_for("window.findpathReplay && findpathReplay.frames > 0")
        r = "findpathReplay"
        check(b.evaluate(r + ".frames") > 0, "a first frame is drawn")
        painted = b.evaluate(PAINTED)
        check(painted > 2000, "the canvas is not blank (%d pixels painted)" % painted)
        check(b.evaluate(r + ".objects") == len(samples[first]), "every object is in the replay")

        b.evaluate(r + ".setTime(%r)" % first)
        start = b.evaluate(r + ".positions()")
        err = largest_error(start, samples[first])
        check(err <= quantum, "t = %g: within %g of trajectory.csv (largest error %.3g)"
              % (first, quantum, err))
        b.evaluate(r + ".setTime(%r)" % last)
        end = b.evaluate(r + ".positions()")
        err = largest_error(end, samples[last])
        check(err <= quantum, "t = %g: within %g of trajectory.csv (largest error %.3g)"
              % (last, quantum, err))

        # The slider, moved as a user moves it, moves the objects.
        b.evaluate(r + ".setTime(%r)" % first)
        b.evaluate("(() => { const s = document.getElementById('replay-time'); s.value = 500; "
                   "s.dispatchEvent(new Event('input')); })()")
        b.wait_for(r + ".frames > 0")
        moved = b.evaluate(r + ".positions()")
        shift = max(abs(p - q) for p, q in zip(moved, start))
        t = b.evaluate(r + ".time")
        check(abs(t - (first + (last - first) / 2)) < 1e-6 * max(1.0, last) and shift > 10 * quantum,
              "the slider's middle shows t = %g, the objects moved by up to %g" % (t, shift))
        clock = b.wait_for("(c => c.includes('%.2f') && c)(document.getElementById("
                           "'replay-clock').textContent)" % t, timeout=10)
        check(("%.2f" % t) in clock, "the clock shows the time (%s)" % clock)

        # A click at the projected centre of the object farthest (on the screen) from the others.
        b.evaluate("document.getElementById('replay-canvas').scrollIntoView()")
        b.wait_for(r + ".frames > 1")
        at = [b.evaluate(r + ".project(%d)" % i) for i in range(len(moved) // 3)]
        alone = max(range(len(at)), key=lambda i: min(
            [math.hypot(at[i]["x"] - q["x"], at[i]["y"] - q["y"]) for j, q in enumerate(at) if j != i]
            or [0.0]))
        names = b.evaluate(r + ".names")
        b.click(at[alone]["x"], at[alone]["y"])
        picked = b.wait_for(r + ".selected", timeout=10)
        check(picked == names[alone], "a click on %s picks it (%s)" % (names[alone], picked))
        pick = b.wait_for("(p => p.startsWith(%s) && p)(document.getElementById("
                          "'replay-pick').textContent)" % json.dumps(names[alone] + " at t = "),
                          timeout=10)
        check(pick.startswith(names[alone] + " at t = "), "the pick names it: " + pick[:100])

        # A click on another object's row selects that one.
        other = (alone + 1) % len(names)
        b.evaluate("document.querySelector('#replay-table tr[data-index=\"%d\"]').click()" % other)
        check(b.evaluate(r + ".selected") == names[other], "a click on a row selects its object")

        errors = b.errors()
        check(not errors, "no console error or exception" + ("".join("\n  " + e for e in errors)))
        outside = [u for u in b.requests() if not u.startswith(("file:", "data:"))]
        check(not outside, "every request stays on file:// " + " ".join(outside))
        offline = b.evaluate("fetch('http://example.com/').then(() => 'reached', () => 'cut')")
        check(offline == "cut", "the network is cut (%s)" % offline)
    if failures:
        sys.exit("%d check(s) failed: %s" % (len(failures), "; ".join(failures)))


if __name__ == "__main__":
    main()
