#!/usr/bin/env python3
"""Opens a report.html in headless Chromium and checks it as a user's browser sees it.

Drives Chromium over the DevTools protocol on a pipe (--remote-debugging-pipe: commands on
fd 3, events and replies on fd 4, each a JSON message ended by NUL), so it needs nothing
beyond the Python standard library (and numpy for --joints). Fails (exit 1, naming the
check) on:
  - any console error or warning, uncaught exception, failed request, or request for
    anything but the page itself;
  - a player that does not advance: with the first player paused at frame 0 a screenshot A, after
    playing a screenshot B != A, after seeking back to 0 a screenshot C == A;
  - --joints I K FILE.npy: figure K of sample I, read back through window.mgReport,
    differing from the .npy by more than the page's stated quantization error;
  - --caption-file F: no sample caption equal to F's text as plain text, or any sign that the
    text ran (window.__mg_xss set, an <img> element, a script element beyond the page's);
  - --max-bytes N: a file larger than N bytes.
"""
import argparse
import json
import os
import select
import shutil
import subprocess
import sys
import tempfile
import time


class Browser:
    def __init__(self, exe):
        self.profile = tempfile.mkdtemp(prefix="mg-chromium-")
        cmd_r, cmd_w = os.pipe()   # we write commands, Chromium reads fd 3
        ev_r, ev_w = os.pipe()     # Chromium writes fd 4, we read

        def child():  # whatever numbers the pipes got, they become fds 3 and 4
            r, w = os.dup(cmd_r), os.dup(ev_w)
            os.dup2(r, 3)
            os.dup2(w, 4)

        args = [exe, "--headless=new", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe",
                "--user-data-dir=" + self.profile, "--no-first-run", "--no-default-browser-check",
                "--disable-extensions", "--disable-background-networking", "--disable-sync",
                "--disable-component-update", "--disable-dev-shm-usage", "--window-size=1400,1000",
                "--force-device-scale-factor=1", "--hide-scrollbars", "about:blank"]
        self.proc = subprocess.Popen(args, pass_fds=(3, 4), preexec_fn=child,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        os.close(cmd_r)
        os.close(ev_w)
        self.wfd, self.rfd = cmd_w, ev_r
        self.buf = b""
        self.next_id = 0
        self.events = []
        self.session = None

    def close(self):
        try:
            self.send("Browser.close", session=False, wait=False)
        except OSError:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        shutil.rmtree(self.profile, ignore_errors=True)

    def _read(self, timeout):
        end = time.time() + timeout
        while b"\0" not in self.buf:
            left = end - time.time()
            if left <= 0:
                raise TimeoutError("no message from Chromium within %.0f s" % timeout)
            ready, _, _ = select.select([self.rfd], [], [], left)
            if ready:
                chunk = os.read(self.rfd, 1 << 20)
                if not chunk:
                    err = self.proc.stderr.read().decode(errors="replace")[-2000:]
                    raise RuntimeError("Chromium closed the pipe:\n" + err)
                self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def send(self, method, params=None, session=True, wait=True, timeout=60):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session and self.session:
            msg["sessionId"] = self.session
        os.write(self.wfd, json.dumps(msg).encode() + b"\0")
        if not wait:
            return None
        while True:
            m = self._read(timeout)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError("%s: %s" % (method, m["error"]))
                return m.get("result", {})
            self.events.append(m)

    def wait_event(self, method, timeout=60):
        for i, e in enumerate(self.events):
            if e.get("method") == method:
                return self.events.pop(i)
        end = time.time() + timeout
        while True:
            m = self._read(max(0.1, end - time.time()))
            if m.get("method") == method:
                return m
            self.events.append(m)

    def pump(self, seconds):
        end = time.time() + seconds
        while time.time() < end:
            try:
                self.events.append(self._read(end - time.time()))
            except TimeoutError:
                break

    def eval(self, expr):
        r = self.send("Runtime.evaluate", {"expression": expr, "returnByValue": True, "awaitPromise": True})
        if "exceptionDetails" in r:
            raise RuntimeError("evaluating %s: %s" % (expr, r["exceptionDetails"]))
        return r["result"].get("value")

    def shot(self, selector):
        rect = self.eval("(() => { const e = document.querySelector(%s); e.scrollIntoView(); "
                         "const r = e.getBoundingClientRect(); return [r.x + scrollX, r.y + scrollY, r.width, r.height]; })()"
                         % json.dumps(selector))
        clip = {"x": rect[0], "y": rect[1], "width": rect[2], "height": rect[3], "scale": 1}
        return self.send("Page.captureScreenshot", {"format": "png", "clip": clip, "captureBeyondViewport": True})["data"]


def problems_of(events, page_url):
    out = []
    for e in events:
        m, p = e.get("method"), e.get("params", {})
        if m == "Runtime.exceptionThrown":
            out.append("uncaught exception: %s" % json.dumps(p.get("exceptionDetails", {}))[:500])
        elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "warning", "assert"):
            out.append("console %s: %s" % (p["type"], json.dumps(p.get("args"))[:500]))
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") in ("error", "warning"):
            out.append("log %s: %s" % (p["entry"]["level"], p["entry"].get("text", "")[:500]))
        elif m == "Network.loadingFailed":
            out.append("failed request: %s" % json.dumps(p)[:500])
        elif m == "Network.requestWillBeSent":
            url = p.get("request", {}).get("url", "")
            if url != page_url and not url.startswith("data:"):
                out.append("request for something beyond the page: %s" % url[:200])
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("report")
    ap.add_argument("--joints", nargs=3, metavar=("SAMPLE", "FIGURE", "NPY"))
    ap.add_argument("--caption-file")
    ap.add_argument("--max-bytes", type=int)
    ap.add_argument("--screenshot", help="also save the whole page as this PNG")
    ap.add_argument("--chromium", default=os.environ.get("MOTIONGPT_CHROMIUM", "chromium"))
    a = ap.parse_args()
    failures = []
    path = os.path.abspath(a.report)
    if a.max_bytes is not None and os.path.getsize(path) > a.max_bytes:
        failures.append("%s is %d bytes, more than %d" % (path, os.path.getsize(path), a.max_bytes))
    exe = shutil.which(a.chromium)
    if not exe:
        print("FAIL: no Chromium (%s); .ci/install-deps.sh installs Debian's chromium" % a.chromium)
        return 1
    url = "file://" + path
    b = Browser(exe)
    try:
        b.send("Target.setDiscoverTargets", {"discover": True}, session=False)
        targets = b.send("Target.getTargets", session=False)["targetInfos"]
        page = next(t for t in targets if t["type"] == "page")
        b.session = b.send("Target.attachToTarget", {"targetId": page["targetId"], "flatten": True},
                           session=False)["sessionId"]
        for domain in ("Runtime", "Log", "Network", "Page"):
            b.send(domain + ".enable")
        b.send("Page.navigate", {"url": url})
        b.wait_event("Page.loadEventFired")
        b.pump(0.5)
        if not b.eval("typeof window.mgReport === 'object'"):
            failures.append("the page did not set window.mgReport (its script did not run to the end)")
        elif b.eval("mgReport.players().length") > 0:
            p = b.eval("mgReport.players()[0]")
            box = ".card[data-sample='%d'] .player" % p
            b.eval("mgReport.pause(%d); mgReport.seek(%d, 0); true" % (p, p))
            first = b.shot(box)
            b.eval("mgReport.play(%d); true" % p)
            moved, end = 0, time.time() + 3
            while moved == 0 and time.time() < end:  # a short motion loops: catch a frame past 0
                b.pump(0.02)
                moved = b.eval("mgReport.frame(%d)" % p)
            b.eval("mgReport.pause(%d); true" % p)
            moved = b.eval("mgReport.frame(%d)" % p)
            second = b.shot(box)
            b.eval("mgReport.seek(%d, 0); true" % p)
            back = b.shot(box)
            if moved <= 0:
                failures.append("the player of sample %d did not advance while playing (frame %s)" % (p, moved))
            if second == first:
                failures.append("the player of sample %d looks the same at frame 0 and at frame %s" % (p, moved))
            if back != first:
                failures.append("the player of sample %d seeked back to frame 0 does not look as it did" % p)
        if a.joints:
            import numpy as np
            i, k, npy = int(a.joints[0]), int(a.joints[1]), a.joints[2]
            want = np.load(npy).astype(np.float64)
            got = np.array(b.eval("mgReport.joints(%d, %d)" % (i, k)), dtype=np.float64)
            bound = b.eval("mgReport.maxError") + 1e-7
            if got.shape != want.shape:
                failures.append("joints of sample %d figure %d: shape %s, %s has %s" % (i, k, got.shape, npy, want.shape))
            elif np.abs(got - want).max() > bound:
                failures.append("joints of sample %d figure %d differ from %s by %.3g > %.3g"
                                % (i, k, npy, np.abs(got - want).max(), bound))
            else:
                print("joints of sample %d figure %d match %s within %.3g m (largest difference %.3g)"
                      % (i, k, npy, bound, np.abs(got - want).max()))
        if a.caption_file is not None:
            with open(a.caption_file, encoding="utf-8") as f:
                caption = f.read()
            captions = b.eval("Array.from(document.querySelectorAll('.caption'), e => e.textContent)")
            if caption not in captions:
                failures.append("no sample caption reads %r as text (captions: %r)" % (caption, captions[:5]))
            if b.eval("window.__mg_xss !== undefined"):
                failures.append("a caption's markup ran (window.__mg_xss = %r)" % b.eval("window.__mg_xss"))
            if b.eval("document.querySelectorAll('img').length"):
                failures.append("a caption became an <img> element")
            if b.eval("document.querySelectorAll('script').length") != 2:
                failures.append("the page holds scripts beyond its own two")
        if a.screenshot:
            import base64
            shot = b.send("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True})["data"]
            with open(a.screenshot, "wb") as f:
                f.write(base64.b64decode(shot))
        b.pump(0.2)
        failures += problems_of(b.events, url)
    finally:
        b.close()
    for f in failures:
        print("FAIL:", f)
    if not failures:
        print("report.html checks passed:", path)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
