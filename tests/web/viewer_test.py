#!/usr/bin/env python3
"""Headless-Chromium test of the browser viewer (client/web).

viewer_test.py --lipcart BIN --source DIR [--work DIR]
1. Bundles client/web/src with the esbuild that `npm ci` installed into client/web/node_modules
   (deploy/install-deps.sh), into a fresh copy of the page, so the test checks the sources.
2. `lipcart synth` (bundled default model) on tests/web/mab.lab, a sentence of open vowels
   and bilabials, to .json and .glb; a .wav of the same length.
3. Serves the page and tracks on 127.0.0.1 (a free port) and takes Chromium screenshots at the
   most open and the most closed lip aperture (found from the track's inner-lip markers),
   loading the .json with its .wav, and the .glb at the open time.
4. Asserts from the PNG pixels: enough marker-coloured pixels in every shot; the mouth region
   differs between the two times, with the inner lip contour taller when open; the .glb shot
   matches the .json shot at the same time.
5. file:// mode, over the DevTools protocol (tests/web/cdp.py): the page runs from a file, the
   file pickers load the .json and the .wav, the slider seeks, Play plays the audio and the
   frame shown follows its clock, and nothing is logged as an error.
Every Chromium run is bounded (timeout 30 s, virtual time 5 s). Exit 0 = pass, 1 = fail,
77 = skipped (Chromium or node_modules missing outside CI).
"""
import argparse
import http.server
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cdp import Chrome  # noqa: E402
from png import read_png  # noqa: E402

WIDTH, HEIGHT = 640, 480
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
                  "--disable-background-networking", "--disable-component-update",
                  "--disable-sync", "--no-first-run", "--mute-audio", "--hide-scrollbars"]

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
    return ok


def skip_or_fail(what):
    if os.environ.get("CI"):
        print("FAIL " + what)
        sys.exit(1)
    print("SKIP " + what)
    sys.exit(77)


def write_wav(path, seconds, rate=16000):
    """A quiet 220 Hz tone: the viewer only needs a decodable clock source."""
    n = int(round(seconds * rate))
    t = np.arange(n) / rate
    pcm = (3000 * np.sin(2 * np.pi * 220 * t)).astype("<i2").tobytes()
    with open(path, "wb") as f:
        f.write(b"RIFF" + struct.pack("<I", 36 + len(pcm)) + b"WAVEfmt " +
                struct.pack("<IHHIIHH", 16, 1, 1, rate, 2 * rate, 2, 16) +
                b"data" + struct.pack("<I", len(pcm)) + pcm)


def chromium(args, work, timeout=30):
    profile = tempfile.mkdtemp(dir=work, prefix="profile-")
    cmd = ["chromium"] + CHROMIUM_FLAGS + ["--user-data-dir=" + profile,
                                           "--window-size=%d,%d" % (WIDTH, HEIGHT),
                                           "--virtual-time-budget=5000"] + args
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    shutil.rmtree(profile, ignore_errors=True)
    return r


def screenshot(url, png, work):
    r = chromium(["--screenshot=" + png, url], work)
    if not os.path.exists(png):
        print(r.stderr[-2000:])
        raise RuntimeError("chromium wrote no screenshot for " + url)
    return read_png(png)


def mask(img, kind):
    """Pixels of one of the viewer's colours, allowing for antialiasing against the dark
    background (1-pixel lines are mostly blended)."""
    r, g, b = (img[:, :, i].astype(np.int32) for i in range(3))
    if kind == "marker":  # #ff2d55
        return (r > 170) & (g < 120) & (b < 150) & (r - b > 70)
    if kind == "outer":  # #4fc3f7
        return (b > 110) & (b - r > 50) & (g > 70)
    if kind == "inner":  # #ffd54f
        return (r > 110) & (g > 90) & (r - b > 50) & (g - b > 35)
    raise ValueError(kind)


def aperture_times(track):
    """Times (s) of the widest and the narrowest inner-lip aperture inside vowel/bilabial phones."""
    names = track["markers"]
    up, lo = names.index("UpperLipInnerCenter"), names.index("LowerLipInnerCenter")
    frames = np.array(track["frames"], dtype=float)
    aperture = frames[:, 3 * up + 1] - frames[:, 3 * lo + 1]
    rate = track["rate_hz"]

    def extreme(phones, pick):
        best = None
        for p in track["phones"]:
            if p["phone"] not in phones:
                continue
            f0, f1 = int(np.ceil(p["start"] * rate)), int(np.floor(p["end"] * rate))
            for f in range(f0, min(f1, len(aperture) - 1) + 1):
                if best is None or pick(aperture[f], aperture[best]):
                    best = f
        return best

    open_f = extreme({"aa", "ae"}, lambda a, b: a > b)
    closed_f = extreme({"b", "m", "p"}, lambda a, b: a < b)
    return open_f, closed_f, aperture, rate


def file_mode(site, work, rate, open_f):
    profile = tempfile.mkdtemp(dir=work, prefix="profile-")
    chrome = Chrome(CHROMIUM_FLAGS + ["--user-data-dir=" + profile,
                                      "--window-size=%d,%d" % (WIDTH, HEIGHT),
                                      "--autoplay-policy=no-user-gesture-required"], timeout=40)
    try:
        page = chrome.open_page("file://" + os.path.join(site, "index.html"))
        check(chrome.wait_for(page, "document.body.dataset.state === 'waiting'"),
              "from file:// the script runs and waits for a track")
        chrome.set_files(page, "#track-file", [os.path.join(site, "t.json")])
        chrome.set_files(page, "#audio-file", [os.path.join(site, "t.wav")])
        state = chrome.wait_for(page, "document.body.dataset.state === 'ready' && "
                                "document.body.dataset.audio === 'loaded' && "
                                "document.body.dataset.frame")
        check(state == "0", "from file:// the pickers load the .json and the .wav (frame %s)"
              % state)
        t = open_f / rate
        shown = chrome.evaluate(page, """(() => {
            const s = document.getElementById('scrub');
            s.value = String(%.6f / document.getElementById('audio').duration);
            s.dispatchEvent(new Event('input'));
            return [Number(document.body.dataset.frame), Number(document.body.dataset.time)];
          })()""" % t)
        check(shown and shown[0] == round(shown[1] * rate) and abs(shown[1] - t) < 0.01,
              "from file:// the slider seeks to t=%.3f s (frame, time shown: %s)" % (t, shown))
        png = os.path.join(work, "file-mode.png")
        chrome.screenshot(page, png)
        n = int(mask(read_png(png), "marker").sum())
        check(n >= 58 * 8, "from file:// %d marker-coloured pixels (>= %d)" % (n, 58 * 8))
        chrome.evaluate(page, "document.getElementById('scrub').value = '0';"
                        "document.getElementById('scrub').dispatchEvent(new Event('input'));"
                        "document.getElementById('play').click(); 1")
        samples = []
        for _ in range(4):
            time.sleep(0.2)
            # Read inside an animation frame, after the viewer's own callback for that frame
            # (callbacks run in the order they were requested), so the two values agree.
            samples.append(chrome.evaluate(page, """new Promise((done) =>
                requestAnimationFrame(() => {
                  const a = document.getElementById('audio');
                  done([a.currentTime, a.paused, Number(document.body.dataset.frame)]);
                }))""", await_promise=True))
        print("     playing: [audio currentTime, paused, frame shown] " + str(samples))
        clock = [x[0] for x in samples]
        frames = [x[2] for x in samples]
        check(all(not x[1] for x in samples) and clock == sorted(clock) and clock[-1] > clock[0],
              "from file:// Play plays the .wav (its clock advances)")
        # The frame drawn is the audio clock's frame as of the viewer's callback in the same
        # animation frame: at most one frame behind the clock read just after it.
        check(frames == sorted(frames) and frames[-1] > frames[0] and
              all(0 <= round(x[0] * rate) - x[2] <= 1 for x in samples),
              "from file:// the frame shown follows the audio clock")
        errors = chrome.console_errors()
        check(not errors, "from file:// no script errors or console errors %s" % errors[:3])
    finally:
        chrome.close()
        shutil.rmtree(profile, ignore_errors=True)


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lipcart", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work")
    args = ap.parse_args()
    args.source = os.path.abspath(args.source)
    web = os.path.join(args.source, "client", "web")
    esbuild = os.path.join(web, "node_modules", ".bin", "esbuild")
    if not shutil.which("chromium"):
        skip_or_fail("chromium is not installed (deploy/install-deps.sh installs it)")
    if not os.path.exists(esbuild):
        skip_or_fail("client/web/node_modules is missing (deploy/install-deps.sh runs npm ci)")
    work = args.work or tempfile.mkdtemp(prefix="lipcart-viewer-")
    os.makedirs(work, exist_ok=True)
    site = os.path.join(work, "site")
    shutil.rmtree(site, ignore_errors=True)
    os.makedirs(os.path.join(site, "dist"))
    for f in ("index.html", "viewer.css"):
        shutil.copy(os.path.join(web, f), site)
    subprocess.run([esbuild, os.path.join(web, "src", "viewer.js"), "--bundle", "--format=iife",
                    "--target=es2020", "--log-level=warning",
                    "--outfile=" + os.path.join(site, "dist", "viewer.js")],
                   check=True, timeout=60, cwd=web)

    lab = os.path.join(args.source, "tests", "web", "mab.lab")
    for ext in ("json", "glb"):
        subprocess.run([args.lipcart, "synth", "--phones", lab, "--out",
                        os.path.join(site, "t." + ext)], check=True, timeout=60,
                       stdout=subprocess.DEVNULL)
    track = json.load(open(os.path.join(site, "t.json")))
    write_wav(os.path.join(site, "t.wav"), track["frame_count"] / track["rate_hz"])
    open_f, closed_f, aperture, rate = aperture_times(track)
    check(open_f is not None and closed_f is not None, "the track has open vowels and bilabials")
    print("     aperture %.2f mm at frame %d (open), %.2f mm at frame %d (closed)" %
          (aperture[open_f], open_f, aperture[closed_f], closed_f))
    t_open, t_closed = open_f / rate, closed_f / rate

    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), lambda *a, **k: QuietHandler(*a, directory=site, **k))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    base = "http://127.0.0.1:%d/index.html" % server.server_address[1]
    try:
        shots = {}
        for name, t, tr in (("open", t_open, "t.json"), ("closed", t_closed, "t.json"),
                            ("glb", t_open, "t.glb")):
            url = "%s?track=%s&audio=t.wav&t=%.4f&paused=1" % (base, tr, t)
            shots[name] = screenshot(url, os.path.join(work, name + ".png"), work)
        # The .wav loads on Chromium's media threads, outside virtual time, so on a busy
        # machine it can miss the budget (1 run in 8 at load average 9 on 2 cores): up to
        # five tries, ~3 s each.
        for attempt in range(5):
            dom = chromium(["--dump-dom", "%s?track=t.json&audio=t.wav&t=%.4f&paused=1" %
                            (base, t_open)], work).stdout
            if 'data-audio="loaded"' in dom:
                break
            print("     the audio was not loaded within the budget (try %d)" % (attempt + 1))
        # Bad input is shown, not swallowed: a wrong format and a missing file.
        with open(os.path.join(site, "bad.json"), "w") as f:
            f.write('{"format":"lipcart-track","version":1,"rate_hz":60,"units":"m"}')
        bad = {name: chromium(["--dump-dom", "%s?track=%s" % (base, name)], work).stdout
               for name in ("bad.json", "missing.json")}
    finally:
        server.shutdown()

    check('data-state="error"' in bad["bad.json"] and
          'track units "m", expected "mm"' in bad["bad.json"],
          "a track in metres is refused with a message naming the units")
    check('data-state="error"' in bad["missing.json"] and "missing.json: HTTP 404" in
          bad["missing.json"], "a missing track is reported (HTTP 404)")

    check('data-state="ready"' in dom, "the served page reports data-state=ready")
    check('data-audio="loaded"' in dom, "the .wav loads (its metadata is read) and drives the clock")
    check('data-frame="%d"' % open_f in dom,
          "the audio clock at t=%.3f s shows frame %d" % (t_open, open_f))
    for name, img in shots.items():
        n = int(mask(img, "marker").sum())
        check(n >= 58 * 8, "%s: %d marker-coloured pixels (>= %d)" % (name, n, 58 * 8))
    # The mouth: the bounding box of the lip contours in either shot, with a margin.
    lips = mask(shots["open"], "outer") | mask(shots["closed"], "outer")
    ys, xs = np.nonzero(lips)
    if check(len(ys) > 50, "lip contours are drawn (%d pixels)" % len(ys)):
        y0, y1, x0, x1 = ys.min() - 6, ys.max() + 6, xs.min() - 6, xs.max() + 6
        a = shots["open"][y0:y1, x0:x1].astype(np.int32)
        b = shots["closed"][y0:y1, x0:x1].astype(np.int32)
        changed = int((np.abs(a - b).sum(axis=2) > 60).sum())
        check(changed > 200, "the mouth region differs between t=%.2f and t=%.2f s (%d pixels)" %
              (t_open, t_closed, changed))

        def inner_height(img):
            yy, _ = np.nonzero(mask(img[y0:y1, x0:x1], "inner"))
            return int(yy.max() - yy.min()) if len(yy) else 0

        h_open, h_closed = inner_height(shots["open"]), inner_height(shots["closed"])
        check(h_open >= h_closed + 4,
              "the inner lip contour is taller open (%d px) than closed (%d px)" %
              (h_open, h_closed))
        glb_diff = int((np.abs(shots["glb"].astype(np.int32)[120:] -
                               shots["open"].astype(np.int32)[120:]).sum(axis=2) > 60).sum())
        check(glb_diff < 200, "the .glb track draws the same face as the .json (%d pixels differ)"
              % glb_diff)

    # file:// mode, driven over the DevTools protocol: the page must run from a file (a classic
    # script, no fetch), load the track and the .wav through the file pickers (FileReader),
    # seek with the slider, and play with the picture following the audio clock.
    file_mode(site, work, rate, open_f)
    if not args.work:
        shutil.rmtree(work, ignore_errors=True)
    print("viewer_test: %d failure(s)" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
