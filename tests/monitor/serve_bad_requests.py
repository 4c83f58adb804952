#!/usr/bin/python3
"""Bad requests against a running `tdswitch-monitor serve --token TOKEN --runs DIR --max-streams CAP`
on 127.0.0.1:PORT (tests/deploy/monitor_serve_requests_test.sh starts it). Raw sockets, so that
nothing normalises the request on the way. Each is answered 4xx (or dropped, for a request cut off
midway) and the server keeps serving; 200 clients at once on the live stream get CAP streams and
503 for the rest while those streams go on. Prints a table of request -> status.

Usage: serve_bad_requests.py PORT TOKEN CAP RUN_PATH
"""
import socket
import sys
import threading
import time

PORT, TOKEN, CAP, RUN_PATH = int(sys.argv[1]), sys.argv[2], int(sys.argv[3]), sys.argv[4]
TABLE = []
FAILED = []


def exchange(raw, timeout=10.0, read_all=True):
    """Sends raw bytes, returns the status code (0: no answer) and what came back."""
    s = socket.create_connection(("127.0.0.1", PORT), timeout=timeout)
    try:
        s.sendall(raw)
        data = b""
        while read_all or b"\r\n\r\n" not in data:
            chunk = s.recv(65536)
            if not chunk:
                break
            data += chunk
    except (ConnectionResetError, BrokenPipeError):
        data = b""
    finally:
        s.close()
    line = data.split(b"\r\n", 1)[0].decode("latin-1")
    return (int(line.split()[1]) if line.startswith("HTTP/1.") else 0), data


def get(path, token=TOKEN, extra=b""):
    auth = b"Authorization: Bearer " + token.encode() + b"\r\n" if token is not None else b""
    return b"GET " + path.encode() + b" HTTP/1.1\r\nHost: 127.0.0.1\r\n" + auth + extra + b"Connection: close\r\n\r\n"


def check(name, raw, want):
    status, _ = exchange(raw)
    ok = status in want
    TABLE.append((name, status, "ok" if ok else "WRONG (want %s)" % "/".join(map(str, want))))
    if not ok:
        FAILED.append(name)
    alive, _ = exchange(get("/"))  # the server still serves
    if alive != 200:
        FAILED.append(name + ": server stopped serving")
        TABLE.append(("  ... then GET / ", alive, "WRONG: not serving"))


check("GET / (token)", get("/"), {200})
_, page = exchange(get("/"))
for script in (b'src="app.js?token=', b'src="dygraph.min.js?token=', b'href="dygraph.min.css?token='):
    ok = script + TOKEN.encode() + b'"' in page
    TABLE.append(("  the page's " + script.decode().split('"')[1].split("?")[0] + " carries the token", "yes" if ok else "no", "ok" if ok else "WRONG"))
    if not ok:
        FAILED.append("the page's scripts without the token")
check("GET / no token", get("/", None), {401})
check("GET / wrong token", get("/", "x" + TOKEN), {401})
check("GET /?token=wrong", get("/?token=nope", None), {401})
check("GET /app.js?token=T", get("/app.js?token=" + TOKEN, None), {200})
check("GET /api/run?path=" + RUN_PATH, get("/api/run?path=" + RUN_PATH), {200})
check("GET /no-such-page", get("/no-such-page"), {404})
check("GET /files/../../etc/passwd", get("/files/../../etc/passwd"), {404})
check("GET /files/%2e%2e/%2e%2e/etc/passwd", get("/files/%2e%2e/%2e%2e/etc/passwd"), {404})
check("GET /files//etc/passwd", get("/files//etc/passwd"), {404})
check("GET /files/outside/passwd (symlink out)", get("/files/outside/passwd"), {404})
check("GET /files/" + RUN_PATH + "/episodes.csv", get("/files/" + RUN_PATH + "/episodes.csv"), {200})
check("GET /api/run?path=../..", get("/api/run?path=../.."), {404})
check("GET /api/run?path=/etc", get("/api/run?path=/etc"), {404})
check("GET /api/run?path=X&from=abc", get("/api/run?path=" + RUN_PATH + "&from=abc"), {400})
check("POST /", b"POST / HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + TOKEN.encode() + b"\r\nContent-Length: 2\r\nConnection: close\r\n\r\nhi", {405})
check("DELETE /api/runs", get("/api/runs").replace(b"GET", b"DELETE", 1), {405})
check("PUT /files/x", get("/files/x").replace(b"GET", b"PUT", 1), {405})
check("BREW / (unknown method)", get("/").replace(b"GET", b"BREW", 1), {400, 405})
check("garbage request line", b"hello there\r\n\r\n", {400})
check("header of 1 MiB", get("/", extra=b"X-Big: " + b"a" * (1 << 20) + b"\r\n"), {400, 413, 431})
check("URI of 64 KiB", get("/" + "a" * 65536), {400, 414})

# A request cut off midway: the server gives up on it after its read timeout, and serves meanwhile.
cut = socket.create_connection(("127.0.0.1", PORT), timeout=10)
cut.sendall(b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bear")
status, _ = exchange(get("/"))
TABLE.append(("GET / while a request is cut off midway", status, "ok" if status == 200 else "WRONG"))
if status != 200:
    FAILED.append("serving during a cut-off request")
cut.settimeout(15)
try:
    t0 = time.monotonic()
    left = cut.recv(4096)
    TABLE.append(("the cut-off request itself", (left.split(b" ")[1].decode() if left else "closed"),
                  "closed after %.1f s" % (time.monotonic() - t0)))
except socket.timeout:
    FAILED.append("a cut-off request held for 15 s")
cut.close()

# 200 clients at once on the live stream: CAP streams, 503 for the others, the streams go on.
streams, statuses, lock = [], [], threading.Lock()


def client():
    try:
        s = socket.create_connection(("127.0.0.1", PORT), timeout=30)
        s.sendall(get("/api/live"))
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = s.recv(4096)
            if not chunk:
                break
            head += chunk
        line = head.split(b"\r\n", 1)[0].decode("latin-1")
        status = int(line.split()[1]) if line.startswith("HTTP/1.") else 0
        with lock:
            statuses.append(status)
            if status == 200:
                streams.append(s)
                return
        s.close()
    except OSError as e:
        with lock:
            statuses.append("error " + type(e).__name__)


threads = [threading.Thread(target=client) for _ in range(200)]
t0 = time.monotonic()
for t in threads:
    t.start()
for t in threads:
    t.join(60)
spent = time.monotonic() - t0
counts = {s: statuses.count(s) for s in sorted(set(statuses), key=str)}
TABLE.append(("200 clients at once on /api/live", ", ".join("%s x%d" % kv for kv in counts.items()), "%.1f s" % spent))
if counts.get(200, 0) != CAP or counts.get(503, 0) != 200 - CAP:
    FAILED.append("200 clients: want %d streams and %d x 503, got %s" % (CAP, 200 - CAP, counts))
status, _ = exchange(get("/"))
TABLE.append(("GET / with %d streams held" % len(streams), status, "ok" if status == 200 else "WRONG"))
if status != 200:
    FAILED.append("not serving with the streams held")
alive = 0
for s in streams:  # each stream still gets its idle comments (one a second at least)
    s.settimeout(5)
    try:
        alive += bool(s.recv(65536))
    except socket.timeout:
        pass
    s.close()
TABLE.append(("the %d streams, after the burst" % len(streams), "%d alive" % alive, "ok" if alive == len(streams) else "WRONG"))
if alive != len(streams):
    FAILED.append("streams stopped after the burst")
time.sleep(1.5)  # their slots are free again
status, _ = exchange(get("/api/live"), read_all=False)
TABLE.append(("GET /api/live after the streams closed", status, "ok" if status == 200 else "WRONG"))
if status != 200:
    FAILED.append("a stream slot not given back")

width = max(len(r[0]) for r in TABLE)
print("%-*s  %-22s %s" % (width, "request", "status", ""))
for name, status, note in TABLE:
    print("%-*s  %-22s %s" % (width, name, status, note))
if FAILED:
    sys.exit("FAIL: " + "; ".join(FAILED))
print("OK: every bad request answered 4xx, the server kept serving")
