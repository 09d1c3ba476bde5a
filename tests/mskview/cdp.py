# SPDX-License-Identifier: BSD-2-Clause
# cdp.py -- a small client of Chromium's DevTools protocol (standard library
# only), shared by the mskview tests and bench/bench_mskview.sh: it starts
# headless Chromium with --remote-debugging-port on 127.0.0.1, talks to the
# page over a WebSocket (RFC 6455, written here: Python has no client in its
# standard library) and evaluates JavaScript in it, in real time (no
# virtual-time budget).  Every wait is bounded.
import base64, json, os, shutil, socket, struct, subprocess, tempfile, time, urllib.request

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--use-gl=angle", "--use-angle=swiftshader",
         "--enable-unsafe-swiftshader", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--no-first-run", "--hide-scrollbars", "--remote-debugging-address=127.0.0.1",
         "--remote-debugging-port=0"]


class Error(Exception):
    pass


class WebSocket:
    def __init__(self, host, port, path, timeout):
        self.s = socket.create_connection((host, port), timeout=timeout)
        key = base64.b64encode(os.urandom(16)).decode()
        self.s.sendall(("GET %s HTTP/1.1\r\nHost: %s:%d\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                        "Sec-WebSocket-Key: %s\r\nSec-WebSocket-Version: 13\r\n\r\n" % (path, host, port, key)).encode())
        head = b""
        while b"\r\n\r\n" not in head:
            c = self.s.recv(4096)
            if not c:
                raise Error("WebSocket: connection closed in the handshake")
            head += c
        head, self.buf = head.split(b"\r\n\r\n", 1)
        if b" 101 " not in head.split(b"\r\n")[0]:
            raise Error("WebSocket handshake: %r" % head.split(b"\r\n")[0])

    def send(self, text):
        data = text.encode()
        n = len(data)
        hdr = bytes([0x81])
        if n < 126:
            hdr += bytes([0x80 | n])
        elif n < 65536:
            hdr += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            hdr += bytes([0x80 | 127]) + struct.pack(">Q", n)
        mask = os.urandom(4)
        m = (mask * (n // 4 + 1))[:n]
        body = (int.from_bytes(data, "little") ^ int.from_bytes(m, "little")).to_bytes(n, "little") if n else b""
        self.s.sendall(hdr + mask + body)

    def _take(self, n):
        while len(self.buf) < n:
            c = self.s.recv(1 << 16)
            if not c:
                raise Error("WebSocket: connection closed")
            self.buf += c
        out, self.buf = self.buf[:n], self.buf[n:]
        return out

    def recv(self):
        """one whole text message (fragments joined; pings answered)"""
        msg = b""
        while True:
            b0, b1 = self._take(2)
            op, n = b0 & 15, b1 & 127
            if n == 126:
                n = struct.unpack(">H", self._take(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._take(8))[0]
            mask = self._take(4) if b1 & 128 else None
            data = self._take(n)
            if mask:
                data = bytes(c ^ mask[i % 4] for i, c in enumerate(data))
            if op == 8:
                raise Error("WebSocket: closed by the browser")
            if op == 9:
                self.s.sendall(bytes([0x8a, 0x80]) + b"\0\0\0\0")
                continue
            if op in (0, 1, 2):
                msg += data
                if b0 & 0x80:
                    return msg.decode()

    def close(self):
        try:
            self.s.close()
        except OSError:
            pass


class Browser:
    """headless Chromium driven over the DevTools protocol (use as a context
    manager, or call close(): the browser is ended on every path)"""

    def __enter__(self):
        return self

    def __exit__(self, *a):
        self.close()

    def __init__(self, exe, width=800, height=600, timeout=60):
        self.dir = tempfile.mkdtemp(prefix="msk-cdp.")
        self.log = open(os.path.join(self.dir, "browser.log"), "w")
        self.p = subprocess.Popen([exe] + FLAGS + ["--user-data-dir=" + os.path.join(self.dir, "profile"),
                                                   "--window-size=%d,%d" % (width, height), "about:blank"],
                                  stdout=subprocess.DEVNULL, stderr=self.log, start_new_session=True)
        self.id = 0
        self.ws = None
        self.events = []
        port_file = os.path.join(self.dir, "profile", "DevToolsActivePort")
        t0 = time.time()
        while not (os.path.exists(port_file) and open(port_file).read().count("\n") >= 1):
            if self.p.poll() is not None or time.time() - t0 > timeout:
                self.close()
                raise Error("Chromium gave no DevTools port within %g s (exit %s)" % (timeout, self.p.returncode))
            time.sleep(0.05)
        self.port = int(open(port_file).read().split()[0])
        pages = []
        while not pages:
            if time.time() - t0 > timeout:
                self.close()
                raise Error("no page target")
            with urllib.request.urlopen("http://127.0.0.1:%d/json/list" % self.port, timeout=timeout) as r:
                pages = [t for t in json.load(r) if t.get("type") == "page"]
            if not pages:
                time.sleep(0.05)
        path = "/devtools/page/" + pages[0]["id"]
        self.ws = WebSocket("127.0.0.1", self.port, path, timeout)
        self.call("Runtime.enable")
        self.call("Page.enable")

    def call(self, method, params=None, timeout=60):
        self.id += 1
        me = self.id
        self.ws.send(json.dumps({"id": me, "method": method, "params": params or {}}))
        t0 = time.time()
        while time.time() - t0 < timeout:
            m = json.loads(self.ws.recv())
            if m.get("id") == me:
                if "error" in m:
                    raise Error("%s: %s" % (method, m["error"]))
                return m.get("result", {})
            if len(self.events) < 10000:
                self.events.append(m)
        raise Error("%s: no answer within %g s" % (method, timeout))

    def eval(self, expr, timeout=60):
        r = self.call("Runtime.evaluate", {"expression": expr, "returnByValue": True, "awaitPromise": True},
                      timeout)
        if "exceptionDetails" in r:
            raise Error("JavaScript: %s" % r["exceptionDetails"].get("exception", {}).get("description", r["exceptionDetails"]))
        return r.get("result", {}).get("value")

    def goto(self, url, timeout=60):
        self.call("Page.navigate", {"url": url}, timeout)
        self.wait("document.readyState === 'complete'", timeout)

    def wait(self, expr, timeout=30, step=0.05):
        """poll expr until it is true; its last value (bounded by timeout)"""
        t0 = time.time()
        while True:
            v = self.eval(expr)
            if v:
                return v
            if time.time() - t0 > timeout:
                raise Error("waited %g s for %s" % (timeout, expr))
            time.sleep(step)

    def status(self):
        s = self.eval("document.getElementById('status').textContent")
        return json.loads(s) if s else {}

    def console_errors(self):
        out = []
        for m in self.events:
            if m.get("method") == "Runtime.exceptionThrown":
                out.append(m["params"]["exceptionDetails"].get("text", "?"))
            elif m.get("method") == "Runtime.consoleAPICalled" and m["params"].get("type") == "error":
                out.append(" ".join(str(a.get("value", "")) for a in m["params"].get("args", [])))
        return out

    def screenshot(self, path):
        d = self.call("Page.captureScreenshot", {"format": "png"})["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(d))

    def close(self):
        if self.ws:
            try:
                self.ws.send(json.dumps({"id": 999999, "method": "Browser.close"}))
            except (OSError, Error):
                pass
            self.ws.close()
        try:
            self.p.wait(10)
        except subprocess.TimeoutExpired:
            # Debian's chromium-headless-shell is a shell script: the browser
            # is its child, in the session started for it
            try:
                os.killpg(self.p.pid, 9)
            except OSError:
                pass
            self.p.wait(10)
        self.log.close()
        shutil.rmtree(self.dir, ignore_errors=True)


def percentile(xs, p):
    """the p-th percentile (0..100) by linear interpolation between order statistics"""
    s = sorted(xs)
    if not s:
        return float("nan")
    r = (len(s) - 1) * p / 100.0
    i = int(r)
    return s[i] if i + 1 >= len(s) else s[i] + (s[i + 1] - s[i]) * (r - i)


def read_png(path):
    """(width, height, bytes per pixel, rows) of an 8-bit RGB/RGBA PNG"""
    import zlib
    d = open(path, "rb").read()
    if d[:8] != b"\x89PNG\r\n\x1a\n":
        raise Error("%s: not a PNG" % path)
    p, idat, w, h, bpp = 8, b"", 0, 0, 3
    while p < len(d):
        n, t = struct.unpack(">I4s", d[p:p + 8])
        c = d[p + 8:p + 8 + n]
        p += 12 + n
        if t == b"IHDR":
            w, h, bd, ct = struct.unpack(">IIBB", c[:10])
            bpp = {2: 3, 6: 4}[ct]
        elif t == b"IDAT":
            idat += c
    raw, rows, prev, i = zlib.decompress(idat), [], bytearray(w * bpp), 0
    for y in range(h):
        f, line = raw[i], bytearray(raw[i + 1:i + 1 + w * bpp])
        i += 1 + w * bpp
        for x in range(len(line)):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, bpp, rows


def changed(png_a, png_b, cx, cy, half=30):
    """pixels (of those within half of (cx, cy)) whose colour differs by > 30"""
    w, h, pa, A = read_png(png_a)
    _, _, pb, B = read_png(png_b)
    diff = tot = 0
    for y in range(max(0, cy - half), min(h, cy + half)):
        for x in range(max(0, cx - half), min(w, cx + half)):
            tot += 1
            if sum(abs(A[y][x * pa + k] - B[y][x * pb + k]) for k in range(3)) > 30:
                diff += 1
    return diff, tot
