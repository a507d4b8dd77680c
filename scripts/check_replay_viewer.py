#!/usr/bin/env python3
"""The replay viewer in a real browser: Debian's headless Chromium, driven over its own DevTools
protocol through a pipe (--remote-debugging-pipe; Python's standard library only, no npm).

    /usr/bin/python3 scripts/check_replay_viewer.py EPISODE_DIR...   (each holding replay.html and steps.csv)

For each page: it loads from disk with no console error, no uncaught exception and no request for
anything outside the file; moving the time slider puts the ego and every vehicle where steps.csv
has them at that step, and draws the ego's footprint there; the play button moves time on and pause
stops it, the speed control sets the rate; a screenshot (EPISODE_DIR/replay.png) is not blank. Exit status 0 when every check passes,
77 (skipped) when there is no chromium.
"""
import base64
import csv
import fcntl
import json
import os
import pathlib
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

CHROMIUM = os.environ.get("CTP_CHROMIUM", "/usr/bin/chromium")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--no-default-browser-check",
         "--disable-background-networking", "--disable-component-update", "--disable-sync", "--disable-extensions",
         "--hide-scrollbars", "--mute-audio", "--remote-debugging-pipe"]
SKIP = 77


class Browser:
    """Chromium with the DevTools protocol on fds 3 (commands in) and 4 (replies and events out),
    each message a JSON text ended by a NUL byte."""

    def __init__(self):
        self.profile = tempfile.mkdtemp(prefix="ctp-replay-chromium-")
        to_child_r, self.to_child = os.pipe()
        self.from_child, from_child_w = os.pipe()

        def wire():
            # Out of the way first: the pipes' own numbers may be 3 or 4 (and dup2 onto the same
            # number would keep them close-on-exec).
            r, w = fcntl.fcntl(to_child_r, fcntl.F_DUPFD, 10), fcntl.fcntl(from_child_w, fcntl.F_DUPFD, 10)
            os.dup2(r, 3)
            os.dup2(w, 4)
            os.close(r)
            os.close(w)

        self.proc = subprocess.Popen([CHROMIUM, *FLAGS, f"--user-data-dir={self.profile}", "about:blank"], preexec_fn=wire,
                                     close_fds=False, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        os.close(to_child_r)
        os.close(from_child_w)
        self.buf = b""
        self.next_id = 0
        self.events = []

    def _read_message(self, deadline):
        while b"\0" not in self.buf:
            if time.monotonic() > deadline:
                raise TimeoutError("chromium did not answer")
            chunk = os.read(self.from_child, 1 << 20)
            if not chunk:
                raise RuntimeError(f"chromium closed the pipe (exit status {self.proc.poll()})")
            self.buf += chunk
        text, self.buf = self.buf.split(b"\0", 1)
        return json.loads(text)

    def send(self, method, params=None, session=None, timeout_s=30.0):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        data = json.dumps(msg).encode() + b"\0"
        while data:
            data = data[os.write(self.to_child, data):]
        deadline = time.monotonic() + timeout_s
        while True:
            m = self._read_message(deadline)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_event(self, method, session, timeout_s=30.0):
        deadline = time.monotonic() + timeout_s
        while True:
            for i, e in enumerate(self.events):
                if e.get("method") == method and e.get("sessionId") == session:
                    return self.events.pop(i)
            self.events.append(self._read_message(deadline))

    def close(self):
        try:
            self.send("Browser.close", timeout_s=5.0)
        except Exception:  # noqa: BLE001  (it may be gone already)
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self.to_child)
        os.close(self.from_child)
        shutil.rmtree(self.profile, ignore_errors=True)


class Page:
    def __init__(self, browser, width=1280, height=800):
        self.b = browser
        target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.send(f"{domain}.enable")
        self.send("Emulation.setDeviceMetricsOverride", {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})

    def send(self, method, params=None, timeout_s=30.0):
        return self.b.send(method, params, self.session, timeout_s)

    def goto(self, url):
        self.send("Page.navigate", {"url": url})
        self.b.wait_event("Page.loadEventFired", self.session)

    def eval(self, expression):
        r = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True, "awaitPromise": True})
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expression}: {r['exceptionDetails'].get('exception', {}).get('description', r['exceptionDetails'])}")
        return r["result"].get("value")

    def click(self, selector):
        """A real mouse click at the middle of the element."""
        x, y = self.eval(f"(() => {{ const r = document.querySelector({json.dumps(selector)}).getBoundingClientRect();"
                         " return [r.x + r.width / 2, r.y + r.height / 2]; })()")
        for kind in ("mousePressed", "mouseReleased"):
            self.send("Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y, "button": "left", "clickCount": 1})

    def problems(self):
        """Console errors, uncaught exceptions, error log entries and requests outside file: so far."""
        out = []
        for e in [e for e in self.b.events if e.get("sessionId") == self.session]:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console error: " + " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
            elif m == "Runtime.exceptionThrown":
                d = p.get("exceptionDetails", {})
                out.append("page error: " + d.get("exception", {}).get("description", d.get("text", "")))
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                out.append("log error: " + p["entry"].get("text", ""))
            elif m == "Network.requestWillBeSent" and not p.get("request", {}).get("url", "").startswith(("file:", "data:", "about:")):
                out.append("request for " + p["request"]["url"])
        return out

    def screenshot(self):
        return base64.b64decode(self.send("Page.captureScreenshot", {"format": "png"})["data"])


def decode_png(data):
    """(width, height, channels, pixels) of an 8-bit RGB or RGBA PNG, as Chromium writes them."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat = 8, []
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            if depth != 8 or colour not in (2, 6):
                raise ValueError("unexpected PNG format")
            channels = 4 if colour == 6 else 3
        elif kind == b"IDAT":
            idat.append(body)
        pos += 12 + length
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    out = bytearray(height * stride)
    prev = bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if f == 1:
                p = a
            elif f == 2:
                p = b
            elif f == 3:
                p = (a + b) >> 1
            elif f == 4:
                q = a + b - c
                pa, pb, pc = abs(q - a), abs(q - b), abs(q - c)
                p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            else:
                p = 0
            line[x] = (line[x] + p) & 255
        out[y * stride:(y + 1) * stride] = line
        prev = line
    return width, height, channels, bytes(out)


def not_blank(png):
    """Many colours, and a good share of the pixels away from the most common one."""
    width, height, ch, px = png
    counts = {}
    for i in range(0, len(px), ch):
        key = px[i:i + 3]
        counts[key] = counts.get(key, 0) + 1
    share = 1.0 - max(counts.values()) / (width * height)
    return len(counts), share, len(counts) > 50 and share > 0.05


class Checks:
    def __init__(self):
        self.passed = self.failed = 0

    def __call__(self, ok, what):
        if ok:
            self.passed += 1
        else:
            self.failed += 1
            print("FAIL: " + what)


def set_slider(page, t):
    return page.eval(f"(() => {{ const el = document.getElementById('time'); el.value = String({t});"
                     " el.dispatchEvent(new Event('input', {bubbles: true})); return window.ctpReplay.state(); })()")


def pixel_at(page, x, y):
    return page.eval(f"(() => {{ const [px, py] = window.ctpReplay.toScreen({x}, {y}); const c = document.getElementById('view');"
                     " const dpr = window.devicePixelRatio || 1;"
                     " return Array.from(c.getContext('2d').getImageData(Math.round(px * dpr), Math.round(py * dpr), 1, 1).data).slice(0, 3); })()")


def check_slider(page, where, rows, check):
    picks = {0, len(rows) // 3, (2 * len(rows)) // 3, len(rows) - 1}
    nv = sum(1 for k in rows[0] if k.startswith("o") and k.endswith("_x_m"))
    seen = next((k for k, r in enumerate(rows) if r.get("o0_present") == "1"), None)
    if seen is not None:
        picks.add(seen)
    near = lambda a, b: abs(a - float(b)) <= 2e-3  # noqa: E731
    for k in sorted(picks):
        row = rows[k]
        st = set_slider(page, float(row["t_s"]))
        check(st["step"] == k, f"{where}: slider at {row['t_s']} s shows step {st['step']}, expected {k}")
        check(near(st["ego"]["x"], row["ego_x_m"]) and near(st["ego"]["y"], row["ego_y_m"]),
              f"{where}: step {k}: ego at ({st['ego']['x']}, {st['ego']['y']}), steps.csv ({row['ego_x_m']}, {row['ego_y_m']})")
        for i in range(nv):
            v = st["vehicles"][i]
            present = row[f"o{i}_present"] == "1"
            check(v["present"] == present, f"{where}: step {k}: vehicle {i} present {v['present']}, steps.csv {present}")
            if present:
                check(near(v["x"], row[f"o{i}_x_m"]) and near(v["y"], row[f"o{i}_y_m"]),
                      f"{where}: step {k}: vehicle {i} at ({v['x']}, {v['y']}), steps.csv ({row[f'o{i}_x_m']}, {row[f'o{i}_y_m']})")
        # The ego's footprint is drawn where steps.csv puts it: its fill colour (#1f6fb4) at its centre.
        r, g, b = pixel_at(page, float(row["ego_x_m"]), float(row["ego_y_m"]))
        check(abs(r - 0x1F) < 40 and abs(g - 0x6F) < 40 and abs(b - 0xB4) < 40,
              f"{where}: step {k}: the pixel at the ego's position is rgb({r}, {g}, {b}), not the ego's colour")


def check_play(page, where, check):
    """Play moves time on, pause stops it, and the speed control sets the playback rate. No rate is
    measured: a loaded machine may render few frames."""
    set_slider(page, 0)
    page.eval("(() => { const s = document.getElementById('speed'); s.value = '4';"
              " s.dispatchEvent(new Event('change', {bubbles: true})); })()")
    speed = page.eval("window.ctpReplay.speed()")
    check(speed == 4, f"{where}: the speed control set {speed}x, not 4x")
    t0 = page.eval("window.ctpReplay.state().t")
    page.click("#play")
    moved = 0.0
    for _ in range(100):  # up to 10 s for a first frame
        time.sleep(0.1)
        moved = page.eval("window.ctpReplay.state().t") - t0
        if moved > 0.0:
            break
    page.click("#play")
    check(moved > 0.0, f"{where}: play did not move time on")
    label = page.eval("document.getElementById('play').textContent")
    check(label == "Play", f"{where}: after pause the button reads '{label}'")
    t1 = page.eval("window.ctpReplay.state().t")
    time.sleep(0.3)
    t2 = page.eval("window.ctpReplay.state().t")
    check(t2 == t1, f"{where}: time moved on after pause ({t1} to {t2} s)")


def check_page(browser, d, check):
    page = Page(browser)
    page.goto((d / "replay.html").as_uri())
    for _ in range(100):
        if page.eval("!!(window.ctpReplay && window.ctpReplay.ready)"):
            break
        time.sleep(0.1)
    else:
        check(False, f"{d}: the viewer never became ready; {'; '.join(page.problems())}")
        return
    with open(d / "steps.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    steps = page.eval("window.ctpReplay.data.steps.length")
    check(steps == len(rows), f"{d}: the page holds {steps} steps, steps.csv {len(rows)}")
    check_slider(page, d, rows, check)
    check_play(page, d, check)
    set_slider(page, float(rows[len(rows) // 2]["t_s"]))
    shot = page.screenshot()
    (d / "replay.png").write_bytes(shot)
    colours, share, ok = not_blank(decode_png(shot))
    check(ok, f"{d}: the screenshot is blank ({colours} colours, {100 * share:.1f} % off the background)")
    actions = page.eval("document.getElementById('actions').rows.length")
    check(actions > 1, f"{d}: the root action values table has {actions} rows")
    # The belief panel shows, at the slider's step, each vehicle's belief of steps.csv.
    k = next((k for k, r in enumerate(rows) if r.get("o0_present") == "1"), None)
    if k is not None:
        set_slider(page, float(rows[k]["t_s"]))
        shown = page.eval("Array.from(document.querySelectorAll('#beliefs .num')).map((e) => Number(e.textContent))")
        want = [float(rows[k][f"o0_p_{n}"]) for n in ("left", "straight", "right")]
        check(len(shown) >= 3 and all(abs(a - b) <= 1.5e-3 for a, b in zip(shown[:3], want)),
              f"{d}: step {k}: the belief panel shows {shown[:3]}, steps.csv {want}")
    problems = page.problems()
    check(not problems, f"{d}: {'; '.join(problems)}")
    print(f"{d}: {len(rows)} steps; screenshot {colours} colours, {100 * share:.0f} % off the background")


def main(argv):
    dirs = [pathlib.Path(a).resolve() for a in argv[1:]]
    if not dirs:
        print(__doc__)
        return 2
    if not os.access(CHROMIUM, os.X_OK):
        print(f"SKIPPED: no {CHROMIUM} (Debian's chromium; scripts/setup.sh installs it)")
        return SKIP
    check = Checks()
    browser = Browser()
    try:
        for d in dirs:
            check_page(browser, d, check)
    finally:
        browser.close()
    print(f"{check.passed} passed, {check.failed} failed")
    return 1 if check.failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
