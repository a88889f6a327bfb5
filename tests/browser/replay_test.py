"""The run's page in a real browser: headless Chromium opens DIR/index.html from file://, with the
network cut, and its 3D replay is checked against the run's own trajectory.csv.

  replay_test.py FINDPATH_EXE SCENARIO WORKDIR --simulate|--validate|--render [FINDPATH ARGS...]

Runs `findpath simulate SCENARIO --out WORKDIR/NAME...` (or validate, or render, whose page has
the poster's camera), opens the page, and fails (exit 1, naming what) unless: no console error or exception;
a first frame drawn, not blank; the replay at its first and last samples within the quantization
step the page states of the trajectory's positions; the slider moves the objects; a click at an
object's projected centre names it; no request left file:// (the network is cut as well); and
under --render, the page's poster preset puts each object within 2 pixels of where render's
poster projects it, and both pictures show the object's colour there (nearest in chromaticity
among the palette's: a scene where something covers an object at the poster's time, or where
render's highlights wash a red into pink, as cube-swap's, cannot be checked so; Example 1 can);
where Bullet reported
contacts, each is in the replay, marked and named while it lasts, and none after."""

import csv
import json
import math
import os
import re
import subprocess
import struct
import sys
import zlib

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


def read_png(path):
    """An 8-bit RGB or RGBA PNG, not interlaced (what findpath and Chromium write): (w, h, rows
    of (r, g, b))."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    at, idat, width = 8, b"", 0
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6) and body[12] == 0, "an 8-bit RGB(A) PNG"
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    raw, stride, rows, prev = zlib.decompress(idat), width * channels, [], bytearray(width * channels)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b, c = prev[i], prev[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        prev = line
    return width, height, rows


def chroma(rgb):
    total = sum(rgb) or 1.0
    return rgb[0] / total, rgb[1] / total


def nearest_colour(pixel, colours):
    """The index of the colour (0..1 RGB) whose chromaticity (shading aside) is nearest the
    pixel's; None for a grey pixel (the background, an obstacle)."""
    if max(pixel) - min(pixel) < 0.12 * 255:
        return None
    r, g = chroma(pixel)
    return min(range(len(colours)),
               key=lambda k: math.hypot(chroma(colours[k])[0] - r, chroma(colours[k])[1] - g))


def check_poster(b, out, name, samples):
    """The page's poster preset shows each object where render's poster has it."""
    r = "findpathReplay"
    meta = b.evaluate("findpathReplayData.meta")
    poster = meta.get("poster")
    check(poster is not None, "render's poster camera is in the data")
    if poster is None:
        return
    b.evaluate(r + ".select(-1)")  # no pick's ring over an object
    b.evaluate(r + ".usePreset('poster')")
    t = b.evaluate(r + ".time")
    check(abs(t - poster["t"]) < 1e-9, "the poster preset shows the poster's time (%g)" % t)
    run = samples[min(samples, key=lambda s: abs(s - poster["t"]))]
    vp, w, h = poster["viewProjection"], poster["width"], poster["height"]
    png_w, png_h, png = read_png(os.path.join(out, name + ".png"))
    check((png_w, png_h) == (w, h), "the poster is %dx%d" % (png_w, png_h))
    b.wait_for(r + ".preset === 'poster' && " + r + ".frames > 0")
    shot = b.evaluate(CANVAS_PIXELS)
    worst, hues = 0.0, []
    # A grey object (Tableau's eighth) cannot be told from the background or an obstacle by its
    # colour: its centre is checked, not its colour.
    for i, p in enumerate(run):
        # render's projection (lib/render/src/camera.cpp) by its own column-major matrix.
        clip = [sum(vp[4 * k + row] * v for k, v in enumerate(p + [1.0])) for row in range(4)]
        rx, ry = (clip[0] / clip[3] * 0.5 + 0.5) * w, (0.5 - clip[1] / clip[3] * 0.5) * h
        at = b.evaluate(r + ".project(%d)" % i)
        scale = w / shot["width"]
        px, py = at["canvasX"] * scale, at["canvasY"] * scale
        worst = max(worst, math.hypot(px - rx, py - ry))
        colour = meta["colours"][i % len(meta["colours"])]
        if max(colour) - min(colour) < 0.12:
            continue
        k, seen = i % len(meta["colours"]), shot_pixel(shot, at["canvasX"], at["canvasY"])
        hues.append((nearest_colour(png[int(ry)][int(rx)], meta["colours"]) == k,
                     nearest_colour(seen, meta["colours"]) == k,
                     (meta["names"][i], png[int(ry)][int(rx)], seen)))
    check(worst <= 2.0, "at the poster's camera each centre is within 2 pixels of render's "
          "(largest %.3f)" % worst)
    check(all(a for a, _, _ in hues), "render's poster shows each object in its colour there" +
          "".join(" (not %s: %s)" % (n, p) for (a, _, (n, p, _)) in hues if not a))
    check(all(c for _, c, _ in hues), "the replay shows each object in its colour there" +
          "".join(" (not %s: %s)" % (n, q) for (_, c, (n, _, q)) in hues if not c))


def check_contacts(b, contacts):
    """Bullet's contacts are marked while they last, and said."""
    r = "findpathReplay"
    check(len(b.evaluate(r + ".contacts")) == len(contacts),
          "every contact of report.json is in the replay (%d)" % len(contacts))
    c = contacts[0]
    b.evaluate(r + ".setTime(%r)" % (0.5 * (c["t_start"] + c["t_end"])))
    shown = b.wait_for(r + ".contactsShown", timeout=10)
    text = b.evaluate("document.getElementById('replay-closest').textContent")
    check(shown >= 1 and (c["a"] + "\u2013" + c["b"]) in text,
          "during %s-%s's contact it is marked and named: %s" % (c["a"], c["b"], text[-80:]))
    b.evaluate(r + ".setTime(%r)" % (max(x["t_end"] for x in contacts) + 1.0))
    b.wait_for(r + ".contactsShown === 0", timeout=10)
    check(b.evaluate(r + ".contactsShown") == 0, "after the last contact none is marked")


def shot_pixel(shot, x, y):
    k = 3 * (int(y) * shot["width"] + int(x))
    return tuple(shot["rgb"][k:k + 3])


def largest_error(page, run):
    return max(abs(page[3 * i + a] - run[i][a]) for i in range(len(run)) for a in range(3))


# The replay's canvas as RGB bytes.
CANVAS_PIXELS = """(() => {
  const c = document.getElementById('replay-canvas'), d = document.createElement('canvas');
  d.width = c.clientWidth; d.height = c.clientHeight;
  const g = d.getContext('2d'); g.drawImage(c, 0, 0, d.width, d.height);
  const p = g.getImageData(0, 0, d.width, d.height).data, rgb = [];
  for (let i = 0; i < p.length; i += 4) rgb.push(p[i], p[i + 1], p[i + 2]);
  return {width: d.width, height: d.height, rgb: rgb};
})()"""

# A click on the replay's camera button of this name.
BUTTON = ("Array.from(document.querySelectorAll('#replay-cameras button'))"
          ".find(b => b.textContent === '%s').click()")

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
    exe, scenario, work, mode = sys.argv[1:5]
    command, given = mode.lstrip("-"), sys.argv[5:]
    name = os.path.splitext(os.path.basename(scenario))[0]
    out = os.path.join(work, "-".join([name, command] + [a.lstrip("-") for a in given]))
    extra = ["--width", "640", "--height", "360", "--fps", "1", "--no-frames", "--no-video"] \
        if command == "render" else []
    run = subprocess.run([exe, command, scenario, "-q", "--out", out] + extra + given)
    # 1: a contact, 3: not every object arrived; the page is written all the same.
    if run.returncode not in (0, 1, 3):
        sys.exit("findpath %s %s exited %d" % (command, scenario, run.returncode))
    page = os.path.join(out, "index.html")
    html = open(page, encoding="utf-8").read()
    stated = re.search(r"positions quantized to steps of ([0-9.e+-]+) scene units", html)
    check(stated is not None, "the page states its quantization step")
    if stated is None:
        sys.exit(1)
    quantum = float(stated.group(1))
    samples = trajectory(os.path.join(out, "trajectory.csv"))
    report = json.load(open(os.path.join(out, "report.json")))
    first, last = min(samples), max(samples)

    with Browser() as b:
        b.attach()
        b.navigate("file://" + os.path.abspath(page))
        b.wait_for("window.findpathReplay && findpathReplay.frames > 0")
        r = "findpathReplay"
        check(b.evaluate(r + ".frames") > 0, "a first frame is drawn")
        painted = b.evaluate(PAINTED)
        check(painted > 500, "the canvas is not blank (%d pixels painted)" % painted)
        check(b.evaluate(r + ".objects") == len(samples[first]), "every object is in the replay")
        opened = b.evaluate("[%s.preset, %s.time]" % (r, r))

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
        at = b.evaluate("Array.from({length: %s.objects}, (_, i) => %s.project(i))" % (r, r))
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
        home = report["objects"][alone]["time_to_target"]
        said = "never arrived for good" if home is None else "for good from t = %.2f s" % home
        check(said in pick, "the pick says when it arrived, as report.json does: " + said)

        # A click on another object's row selects that one (a crowd's table has a row for each
        # object picked: the other is picked first, then this one again).
        other = (alone + 1) % len(names)
        b.evaluate(r + ".select(%d); %s.select(%d)" % (other, r, alone))
        b.evaluate("document.querySelector('#replay-table tr[data-index=\"%d\"]').click()" % other)
        check(b.evaluate(r + ".selected") == names[other], "a click on a row selects its object")

        if command == "render":
            check_poster(b, out, name, samples)
        if report.get("contacts"):
            check_contacts(b, report["contacts"])

        # Each camera button sets its preset; reset goes back to how the page opened.
        for name in b.evaluate(r + ".cameras"):
            b.evaluate(BUTTON % name)
            check(b.evaluate(r + ".preset") == name, "the %s button sets its camera" % name)
        b.evaluate(r + ".setTime(%r)" % last)
        b.evaluate(BUTTON % "reset")
        check(b.evaluate("[%s.preset, %s.time]" % (r, r)) == opened,
              "reset goes back to the camera and time the page opened with (%s at %g)" % tuple(opened))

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
