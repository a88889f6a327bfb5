"""The run's page in a real browser: headless Chromium opens DIR/index.html from file://, with the
network cut, and its 3D replay is checked against the run's own trajectory.csv.

  replay_test.py FINDPATH_EXE SCENARIO WORKDIR --simulate|--validate|--render [--screenshot=PNG]
                 [FINDPATH ARGS...]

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
contacts, each is in the replay, marked and named while it lasts, and none after; each object's
|u| is the trajectory's, in its pick and its row; where the run has limits, the object nearest its
top speed and the one nearest its acceleration limit are ringed and said to be there (within 1%),
or not (short of it). With --screenshot=PNG, the replay section at 15% of the run (the iso
camera zoomed in by 22 turns of the wheel, an object at a limit picked) is saved there (the
README's picture) and checked: the canvas's drawing, not blank, each object in colour at its
projected centre."""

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
    """{time: [[x, y, z, speed, |u|] of each object]} in the file's order."""
    samples = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            samples.setdefault(float(row["t"]), []).append(
                [float(row["x"]), float(row["y"]), float(row["z"]),
                 math.hypot(float(row["vx"]), float(row["vy"]), float(row["vz"])),
                 math.hypot(float(row["ux"]), float(row["uy"]), float(row["uz"]))])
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
    # No pick's ring over an object, the poster's camera, and the frames drawn so far, in one
    # call: the frame after it is the first that shows both (waiting for any frame read a canvas
    # still at the camera before, with the ring, on a loaded machine).
    frames = b.evaluate("(%s.select(-1), %s.usePreset('poster'), %s.frames)" % (r, r, r))
    t = b.evaluate(r + ".time")
    check(abs(t - poster["t"]) < 1e-9, "the poster preset shows the poster's time (%g)" % t)
    run = samples[min(samples, key=lambda s: abs(s - poster["t"]))]
    vp, w, h = poster["viewProjection"], poster["width"], poster["height"]
    png_w, png_h, png = read_png(os.path.join(out, name + ".png"))
    check((png_w, png_h) == (w, h), "the poster is %dx%d" % (png_w, png_h))
    b.wait_for(r + ".preset === 'poster' && " + r + ".frames > %d" % frames)
    shot = b.evaluate(CANVAS_PIXELS)
    worst, hues = 0.0, []
    # A grey object (Tableau's eighth) cannot be told from the background or an obstacle by its
    # colour: its centre is checked, not its colour.
    for i, p in enumerate(run):
        # render's projection (lib/render/src/camera.cpp) by its own column-major matrix.
        clip = [sum(vp[4 * k + row] * v for k, v in enumerate(p[:3] + [1.0])) for row in range(4)]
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


def wait_pick(b, i, t):
    """The pick's text once it names object i at time t."""
    said = "%s at t = %.2f s" % (b.evaluate("findpathReplay.names[%d]" % i), t)
    return b.wait_for("(p => p.startsWith(%s) && p)(document.getElementById('replay-pick')"
                      ".textContent)" % json.dumps(said), timeout=10)


def check_controls(b, samples, last):
    """Each object's |u| on the page is the trajectory's, within the step the data holds."""
    r = "findpathReplay"
    b.evaluate(r + ".setTime(%r)" % last)
    step = b.evaluate("findpathReplayData.meta.controlStep")
    shown = b.evaluate("Array.from({length: %s.objects}, (_, i) => %s.describe(i).control)" % (r, r))
    err = max(abs(c - p[4]) for c, p in zip(shown, samples[last]))
    check(err <= 0.5 * step * (1 + 1e-6) + 1e-12,
          "t = %g: each |u| within half its step (%g) of trajectory.csv's (largest error %.3g)"
          % (last, step, err))
    b.evaluate(r + ".select(0)")
    pick = wait_pick(b, 0, last)
    check(("|u| %.3f" % shown[0]) in pick, "the pick says |u|: " + pick[:160])
    row = b.evaluate("document.querySelector('#replay-table tr[data-index=\"0\"]').cells[3]"
                     ".textContent")
    check(row == "%.3f" % shown[0], "its row says |u| (%s)" % row)


def limit_ratios(report, samples):
    """{kind: (ratio, t, object)}: the object and sample nearest its top speed ("speed") and its
    largest acceleration ("acceleration"), of those that have such a limit."""
    limits, worst = [o["limits"] for o in report["objects"]], {}
    for t, objects in samples.items():
        for i, p in enumerate(objects):
            for kind, key, value in (("speed", "max_speed", p[3]),
                                     ("acceleration", "max_acceleration", p[4])):
                if limits[i][key] and value / limits[i][key] > worst.get(kind, (0,))[0]:
                    worst[kind] = (value / limits[i][key], t, i)
    return worst


def check_limits(b, report, samples, worst):
    """An object at its top speed or its acceleration limit (within 1%) is ringed and said so;
    one short of it is not."""
    r = "findpathReplay"
    check(bool(worst), "report.json gives the objects limits")
    facts = b.evaluate("document.getElementById('replay-limits').textContent")
    said = ", ".join("no " + key if report["limits"][key] is None else
                     key + " per object" if report["limits"][key] == "per object" else
                     "%s %.3f" % (key, report["limits"][key])
                     for key in ("max_speed", "max_acceleration"))
    check(said in facts, "the replay says the limits as report.json does (%s): %s"
          % (said, facts[:100]))
    limits = [o["limits"] for o in report["objects"]]
    for kind, (ratio, t, i) in sorted(worst.items()):
        name = report["objects"][i]["name"]
        if ratio >= 0.99:
            check_ringed(b, kind, i, t, "%s at %.4g of its %s limit" % (name, ratio, kind))
            continue
        b.evaluate(r + ".setTime(%r); %s.select(%d)" % (t, r, i))
        pick = wait_pick(b, i, t)
        check(i not in b.evaluate(r + ".atLimits()")[kind] and LIMIT_WORDS[kind] not in pick,
              "%s, at %.4g of its %s limit at most, is never said to be %s"
              % (name, ratio, kind, LIMIT_WORDS[kind]))
        # An object short of both limits there is not ringed.
        below = [j for j, p in enumerate(samples[t]) if all(
            not limits[j][key] or value / limits[j][key] < 0.98
            for key, value in (("max_speed", p[3]), ("max_acceleration", p[4])))]
        marked = b.evaluate(r + ".atLimits()")
        check(not set(below) & set(marked["speed"] + marked["acceleration"]),
              "none of the %d objects short of their limits at t = %g is ringed" % (len(below), t))


LIMIT_WORDS = {"speed": "at its top speed", "acceleration": "at its acceleration limit"}


def check_ringed(b, kind, i, t, who):
    """At time t object i is ringed in its limit's colour, and its pick and row say so."""
    r = "findpathReplay"
    words = LIMIT_WORDS[kind]
    b.evaluate(r + ".setTime(%r); %s.select(%d)" % (t, r, i))
    check(i in b.evaluate(r + ".atLimits()")[kind], "at t = %g %s is ringed" % (t, who))
    pick = wait_pick(b, i, t)
    check(words in pick, "its pick says it is %s: %s" % (words, pick[:200]))
    row = b.evaluate("document.querySelector('#replay-table tr[data-index=\"%d\"]').cells[7]"
                     ".textContent" % i)
    check(words in row, "its row says so (%s)" % row)
    # The ring in its colour round the object (something nearer may hide part of it), with no
    # pick's ring over it.
    frames = b.evaluate(r + ".frames")
    b.evaluate(r + ".select(-1)")
    b.wait_for(r + ".frames > %d" % frames)
    shot = b.evaluate(CANVAS_PIXELS)
    at, ring = b.evaluate(r + ".project(%d)" % i), b.evaluate(r + ".ringRadius(%d)" % i)
    want = [round(255 * c) for c in b.evaluate(r + ".limitColours")[kind]]
    seen = []
    for k in range(16):
        a = 2 * math.pi * k / 16
        x, y = at["canvasX"] + (ring - 1) * math.cos(a), at["canvasY"] + (ring - 1) * math.sin(a)
        if 0 <= x < shot["width"] and 0 <= y < shot["height"]:
            seen.append(shot_pixel(shot, x, y))
    other = [round(255 * c) for c in b.evaluate(r + ".limitColours")[
        "acceleration" if kind == "speed" else "speed"]]
    near = lambda p, q: max(abs(p[c] - q[c]) for c in range(3)) <= 40  # noqa: E731
    close = [p for p in seen if near(p, want)]
    check(len(close) >= 4, "its ring is drawn in %s (%d of 16 points round it: %s)"
          % (want, len(close), seen[:4]))
    # At one limit, with no other ring near on the page: none of it in the other's colour.
    rung = b.evaluate(r + ".atLimits()")
    others = [j for j in set(rung["speed"] + rung["acceleration"]) if j != i]
    ats = b.evaluate("[%s].map(j => [%s.project(j), %s.ringRadius(j)])" % (
        ",".join(map(str, others)), r, r)) if others else []
    alone = all(math.hypot(q["canvasX"] - at["canvasX"], q["canvasY"] - at["canvasY"]) > ring + rr
                for q, rr in ats)
    if i not in rung["acceleration" if kind == "speed" else "speed"] and alone:
        check(not any(near(p, other) for p in seen), "and not in %s (%s)" % (other, seen))


# Where the replay's parts are on the page (page pixels): the whole section, and its canvas's
# drawing inside its border.
LAYOUT = """(() => {
  const box = e => { const r = e.getBoundingClientRect();
    return {x: r.left + scrollX, y: r.top + scrollY, width: r.width, height: r.height}; };
  const c = document.getElementById('replay-canvas'), at = box(c);
  at.x += c.clientLeft; at.y += c.clientTop; at.width = c.clientWidth; at.height = c.clientHeight;
  return {replay: box(document.getElementById('replay')), canvas: at};
})()"""


def save_screenshot(b, path, when, zoom):
    """The replay section at `when` of the run (a share of it), the iso camera zoomed in by `zoom`
    turns of the mouse wheel, an object picked (one at a limit where any is), saved through
    DevTools' Page.captureScreenshot at path; checked: the picture is of the section's size, its
    canvas is the canvas's own drawing, not blank, and every object's projected centre shows an
    object's colour (not the background, not grey)."""
    r = "findpathReplay"
    times = b.evaluate(r + ".times")
    t = times[0] + when * (times[-1] - times[0])
    b.evaluate("document.getElementById('replay').scrollIntoView()")
    b.evaluate(r + ".usePreset('iso'); %s.setTime(%r)" % (r, t))
    middle = b.evaluate("(c => { const r = c.getBoundingClientRect(); "
                        "return [r.left + r.width / 2, r.top + r.height / 2]; })"
                        "(document.getElementById('replay-canvas'))")
    for _ in range(zoom):
        b.wheel(middle[0], middle[1], -100)
    limited = b.evaluate(r + ".atLimits()")
    at = b.evaluate("Array.from({length: %s.objects}, (_, i) => %s.project(i))" % (r, r))
    picked = (limited["acceleration"] + limited["speed"] + [len(at) // 2])[0]
    frames = b.evaluate(r + ".frames")
    b.evaluate(r + ".select(%d)" % picked)
    b.wait_for(r + ".frames > %d" % frames)
    layout = b.evaluate(LAYOUT)
    # The clip in whole pixels, as Chromium takes it.
    box = {k: math.floor(v) for k, v in layout["replay"].items()}
    box["width"], box["height"] = (math.ceil(layout["replay"][k]) for k in ("width", "height"))
    b.screenshot(box, path)
    width, height, png = read_png(path)
    canvas = layout["canvas"]
    check((width, height) == (box["width"], box["height"]),
          "the screenshot %s is the replay's %dx%d" % (path, box["width"], box["height"]))
    if (width, height) != (box["width"], box["height"]):
        return
    drawn = b.evaluate(CANVAS_PIXELS)

    # The mean difference between the canvas's drawing and the screenshot where the canvas's
    # corner is at (ox, oy), over every `every`-th pixel.
    def difference(ox, oy, every):
        diff, count = 0, 0
        for y in range(0, drawn["height"], every):
            for x in range(0, drawn["width"], every):
                p, q = png[oy + y][ox + x], shot_pixel(drawn, x, y)
                diff, count = diff + sum(abs(p[c] - q[c]) for c in range(3)), count + 3
        return diff / count

    # Chromium snaps the canvas, at half pixels on the page, to whole ones: which way is its own.
    ox, oy = min(((int(canvas["x"] - box["x"]) + dx, int(canvas["y"] - box["y"]) + dy)
                  for dx in (-1, 0, 1) for dy in (-1, 0, 1)
                  if 0 <= int(canvas["x"] - box["x"]) + dx <= width - drawn["width"] and
                  0 <= int(canvas["y"] - box["y"]) + dy <= height - drawn["height"]),
                 key=lambda o: difference(o[0], o[1], 4))
    mean = difference(ox, oy, 1)
    check(mean < 0.5, "the screenshot's canvas is the replay's drawing (mean difference %.3g of "
          "255)" % mean)
    painted = sum(min(png[oy + y][ox + x]) < 245
                  for y in range(drawn["height"]) for x in range(drawn["width"]))
    check(painted > 5000, "the screenshot is not blank (%d pixels painted)" % painted)
    # A crowd's tails, pale where they start, may cross a disc's centre: the pixel or one of its
    # eight neighbours.
    inside = [(i, p) for i, p in enumerate(at)
              if 1 <= p["canvasX"] < drawn["width"] - 1 and 1 <= p["canvasY"] < drawn["height"] - 1]

    def coloured(x, y):
        return any(max(png[oy + y + dy][ox + x + dx]) - min(png[oy + y + dy][ox + x + dx]) >=
                   0.12 * 255 for dx in (-1, 0, 1) for dy in (-1, 0, 1))
    bare = [i for i, p in inside if not coloured(int(p["canvasX"]), int(p["canvasY"]))]
    check(inside and not bare, "each of the %d objects in view shows in colour at its projected "
          "centre (%d do not: %s)" % (len(inside), len(bare), bare[:8]))
    # Back to how the page opened, for the checks after this.
    b.evaluate(r + ".select(-1); %s.reset()" % r)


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
    screenshot = next((a.split("=", 1)[1] for a in given if a.startswith("--screenshot=")), None)
    given = [a for a in given if not a.startswith("--screenshot=")]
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
        if screenshot:
            save_screenshot(b, screenshot, 0.15, 22)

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
        said = re.search(r"for good from t = ([0-9.]+) s", pick)
        check("never arrived for good" in pick if home is None else
              said is not None and abs(float(said.group(1)) - home) <= 0.005 + 1e-9,
              "the pick says when it arrived, as report.json does (%s): %s" % (home, pick[-60:]))

        # A click on another object's row selects that one (a crowd's table has a row for each
        # object picked: the other is picked first, then this one again).
        other = (alone + 1) % len(names)
        b.evaluate(r + ".select(%d); %s.select(%d)" % (other, r, alone))
        b.evaluate("document.querySelector('#replay-table tr[data-index=\"%d\"]').click()" % other)
        check(b.evaluate(r + ".selected") == names[other], "a click on a row selects its object")

        check_controls(b, samples, last)
        worst = limit_ratios(report, samples)
        if report["limits"]["max_speed"] is not None or report["limits"]["max_acceleration"] is not None:
            check_limits(b, report, samples, worst)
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
