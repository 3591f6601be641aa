"""A minimal Chrome DevTools Protocol client over --remote-debugging-pipe (fd 3: commands in,
fd 4: events and replies out, NUL-separated JSON), for the viewer test's file:// checks: it can
pick files into <input type=file>, which --screenshot/--dump-dom cannot."""
import base64
import fcntl
import json
import os
import select
import subprocess
import time


class Chrome:
    def __init__(self, flags, timeout=30.0):
        self.deadline = time.monotonic() + timeout
        to_chrome_r, self._to_chrome = os.pipe()
        self._from_chrome, from_chrome_w = os.pipe()

        def child_fds():  # runs in the child: put the pipe ends on fds 3 and 4
            # Moved above 10 first, so neither dup2 can clobber the other end.
            r = fcntl.fcntl(to_chrome_r, fcntl.F_DUPFD, 10)
            w = fcntl.fcntl(from_chrome_w, fcntl.F_DUPFD, 10)
            os.dup2(r, 3)
            os.dup2(w, 4)

        # close_fds=False: subprocess would otherwise close fds 3 and 4 after preexec_fn.
        self.proc = subprocess.Popen(["chromium", "--remote-debugging-pipe"] + flags +
                                     ["about:blank"], close_fds=False, preexec_fn=child_fds,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self._buf = b""
        self._next_id = 0
        self.events = []

    def _read_message(self):
        while b"\0" not in self._buf:
            left = self.deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("no reply from chromium")
            ready, _, _ = select.select([self._from_chrome], [], [], left)
            if ready:
                chunk = os.read(self._from_chrome, 1 << 20)
                if not chunk:
                    raise EOFError("chromium closed the pipe")
                self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def send(self, method, params=None, session=None):
        self._next_id += 1
        msg = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._to_chrome, json.dumps(msg).encode() + b"\0")
        while True:
            reply = self._read_message()
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise RuntimeError("%s: %s" % (method, reply["error"]))
                return reply.get("result", {})
            self.events.append(reply)

    def open_page(self, url):
        target = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.send("Target.attachToTarget", {"targetId": target,
                                                      "flatten": True})["sessionId"]
        for domain in ("Runtime", "Page", "DOM"):
            self.send(domain + ".enable", session=session)
        self.send("Page.navigate", {"url": url}, session=session)
        return session

    def evaluate(self, session, expression, await_promise=False):
        r = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                           "awaitPromise": await_promise}, session=session)
        return r.get("result", {}).get("value")

    def wait_for(self, session, expression, timeout=10.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            value = self.evaluate(session, expression)
            if value:
                return value
            time.sleep(0.1)
        return None

    def set_files(self, session, selector, paths):
        root = self.send("DOM.getDocument", session=session)["root"]["nodeId"]
        node = self.send("DOM.querySelector", {"nodeId": root, "selector": selector},
                         session=session)["nodeId"]
        self.send("DOM.setFileInputFiles", {"nodeId": node, "files": paths}, session=session)

    def screenshot(self, session, path):
        data = self.send("Page.captureScreenshot", {"format": "png"}, session=session)["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))

    def console_errors(self):
        out = []
        for e in self.events:
            if e.get("method") == "Runtime.exceptionThrown":
                out.append(e["params"]["exceptionDetails"].get("text", "exception"))
            elif (e.get("method") == "Runtime.consoleAPICalled" and
                  e["params"].get("type") == "error"):
                out.append(" ".join(str(a.get("value", "")) for a in e["params"]["args"]))
        return out

    def close(self):
        try:
            self.send("Browser.close")
        except Exception:  # noqa: BLE001 - closing anyway
            pass
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self._to_chrome)
        os.close(self._from_chrome)
