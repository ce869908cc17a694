#!/usr/bin/env python3
"""A bounded soak of mixed valid and hostile requests against a running mpseq (issue 7).

Usage: soak.py --port P --pid PID [--seconds 60] [--workers 4]

Workers send, in a shuffled mix, valid requests (health, tic-tac-toe moves, inline sequence requests,
idempotent uploads, reads) and hostile ones (malformed and deeply nested JSON, NaN and huge numbers,
oversized and chunked bodies, duplicate Content-Length, CR in a header value, client-sent
REMOTE_ADDR, Content-Encoding, wrong Content-Type, invalid UTF-8, endless grammars, absurd sizes,
long URLs and headers, raw garbage) over raw sockets on 127.0.0.1 only. Every answer must be a
well-formed HTTP response with a status below 500 (valid requests: 2xx); a hostile request may also
be answered by closing the connection. The server's RSS is sampled every second: the mean of the
last quarter must stay within 10 % (or 16 MiB) of the second quarter's. The first quarter is the
warm-up: each of the 64 connection threads and glibc's malloc arenas reach their working set in the
first ~20 s (RSS 16 → ~70 MiB here), then RSS holds within a few MiB. 16 MiB is above that noise
and below what a per-request leak or a per-thread high-water mark shows in 30 s: the long-path
stack cost fixed in request_screen.cpp grew RSS by 22 MiB in a 30 s soak and 34 MiB over the
quarters of a 120 s one. Prints RSS every 10 s, a summary and "soak: N passed, N failed"; exit
status 1 on any failure. Stops by itself after --seconds.
"""
import argparse
import json
import random
import socket
import sys
import threading
import time

HOST = "127.0.0.1"


def rss_kib(pid):
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def exchange(port, raw, timeout=10.0):
    """Sends raw bytes, reads one response; returns (status or None, body bytes)."""
    with socket.create_connection((HOST, port), timeout=timeout) as s:
        try:
            s.sendall(raw)
        except OSError:
            pass  # the server may refuse before the whole body is sent
        data = b""
        try:
            while True:
                chunk = s.recv(65536)
                if not chunk:
                    break
                data += chunk
                head, sep, rest = data.partition(b"\r\n\r\n")
                if sep:
                    length = None
                    for line in head.split(b"\r\n")[1:]:
                        k, _, v = line.partition(b":")
                        if k.strip().lower() == b"content-length":
                            length = int(v.strip())
                    if length is not None and len(rest) >= length:
                        break
        except OSError:
            pass
    if not data.startswith(b"HTTP/1."):
        return None, data
    try:
        status = int(data.split(b" ", 2)[1])
    except (IndexError, ValueError):
        return -1, data
    return status, data.partition(b"\r\n\r\n")[2]


def request(method, path, body=b"", content_type="application/json", extra=None, length=None):
    lines = ["%s %s HTTP/1.1" % (method, path), "Host: 127.0.0.1", "Connection: close"]
    if body or method in ("POST", "PUT"):
        lines.append("Content-Type: %s" % content_type)
        lines.append("Content-Length: %d" % (len(body) if length is None else length))
    lines += extra or []
    return ("\r\n".join(lines) + "\r\n\r\n").encode("latin-1") + body


def get_json(port, path):
    status, body = exchange(port, request("GET", path))
    if status != 200:
        raise RuntimeError("GET %s answered %s" % (path, status))
    return json.loads(body)


def build_cases(port):
    layout = get_json(port, "/v1/tictactoe/layout")
    grammars = get_json(port, "/v1/grammars")
    libraries = get_json(port, "/v1/libraries")
    pick = lambda page: (page.get("items") or page.get("grammars") or page.get("libraries") or page)[0]["id"]
    grammar = get_json(port, "/v1/grammars/" + pick(grammars))
    library = get_json(port, "/v1/libraries/" + pick(libraries))
    grammar.pop("id", None)
    library.pop("id", None)

    def target(entry):
        return {"point": entry["point"], "label": entry["label"]}

    def sequence(seed, **over):
        body = {"grammar": grammar, "library": library, "transition": layout["home"], "viapoints": [],
                "targets": {"stone": [target(layout["stones"][seed % len(layout["stones"])])],
                            "field": [target(layout["fields"][seed % 9])]},
                "mode": "sample", "n": 1, "seed": seed}
        body.update(over)
        return json.dumps(body).encode()

    small_grammar = json.dumps({"name": "soak", "start": ["S"], "rules": [{"lhs": "S", "rhs": ["a"], "p": 1.0}]}).encode()
    endless = {"name": "endless", "start": ["S"], "rules": [{"lhs": "S", "rhs": ["S", "S"], "p": 0.9},
                                                          {"lhs": "S", "rhs": ["home"], "p": 0.1}]}
    valid = [
        lambda r: request("GET", "/healthz"),
        lambda r: request("GET", "/readyz"),
        lambda r: request("GET", "/metrics"),
        lambda r: request("GET", "/v1/tictactoe/layout"),
        lambda r: request("POST", "/v1/tictactoe/move",
                          json.dumps({"board": r.choice(["X........", "....X....", "X.O.X...."]),
                                      "seed": r.randrange(1 << 30)}).encode()),
        lambda r: request("POST", "/v1/sequences", sequence(r.randrange(1 << 30))),
        lambda r: request("POST", "/v1/grammars", small_grammar),
        lambda r: request("GET", "/v1/grammars"),
        lambda r: request("GET", "/v1/libraries/" + pick(libraries)),
        lambda r: request("GET", "/openapi.json"),
    ]
    deep = b"[" * 100000 + b"]" * 100000
    hostile = [
        lambda r: request("POST", "/v1/sequences", b'{"grammar": {"rules": [1, 2,'),
        lambda r: request("POST", "/v1/sequences", deep),
        lambda r: request("POST", "/v1/grammars", b'{"a":' * 5000 + b"1" + b"}" * 5000),
        lambda r: request("POST", "/v1/libraries", b'{"dims": ["x"], "primitives": {"a": {"type": "promp", '
                          b'"basis": {"n": 2}, "mean": [NaN, 1e999], "cov": [[1,0],[0,1]], "noise": 0}}}'),
        lambda r: request("POST", "/v1/grammars", b"", length=9 << 20),  # announced 9 MiB, never sent
        lambda r: ("POST /v1/grammars HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: application/json\r\n"
                   "Transfer-Encoding: chunked\r\n\r\n5\r\n{\"a\":\r\n0\r\n\r\n").encode(),
        lambda r: request("POST", "/v1/grammars", small_grammar, extra=["Content-Length: 3"]),
        lambda r: request("GET", "/healthz", extra=["X-Evil: a\rb"]),
        lambda r: request("GET", "/healthz", extra=["REMOTE_ADDR: 127.0.0.9"]),
        lambda r: request("POST", "/v1/grammars", small_grammar, extra=["Content-Encoding: gzip"]),
        lambda r: request("POST", "/v1/grammars", small_grammar, content_type="text/html"),
        lambda r: request("POST", "/v1/grammars", b"S -> \xff\xfe (1.0)\n", content_type="text/plain"),
        lambda r: request("POST", "/v1/sequences", sequence(1, grammar=endless, options={"max_evaluations": 10 ** 9})),
        lambda r: request("POST", "/v1/sequences", sequence(2, n=10 ** 9, k=10 ** 9)),
        lambda r: request("POST", "/v1/sequences", sequence(3, transition={"x": "nan"}, mode="everything")),
        lambda r: request("POST", "/v1/tictactoe/move", b'{"board": "XXXXXXXXX", "seed": -1}'),
        lambda r: request("POST", "/v1/tictactoe/move", b'{"board": "' + b"X" * 100000 + b'"}'),
        lambda r: request("GET", "/v1/grammars/" + "a" * 4000),
        lambda r: request("GET", "/v1/libraries/" + "b" * 8000),  # near httplib's 8 KiB URI limit
        lambda r: request("GET", "/healthz?" + "q" * 100000),
        lambda r: request("GET", "/healthz", extra=["X-Big: " + "b" * 70000]),
        lambda r: request("GET", "/../../etc/passwd"),
        lambda r: request("DELETE", "/healthz"),
        lambda r: request("BREW", "/v1/sequences"),
        lambda r: bytes(r.randrange(256) for _ in range(r.randrange(1, 400))),
        lambda r: b"GET / HTTP/9.9\r\n\r\n",
    ]
    return valid, hostile


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--port", type=int, required=True)
    ap.add_argument("--pid", type=int, required=True)
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--workers", type=int, default=4)
    args = ap.parse_args()

    valid, hostile = build_cases(args.port)
    lock = threading.Lock()
    stats = {"valid": 0, "hostile": 0, "closed": 0, "statuses": {}, "failures": []}
    deadline = time.monotonic() + args.seconds

    def worker(index):
        r = random.Random(index)
        while time.monotonic() < deadline:
            is_valid = r.random() < 0.5
            case = r.randrange(len(valid) if is_valid else len(hostile))
            raw = (valid if is_valid else hostile)[case](r)
            try:
                status, body = exchange(args.port, raw)
            except OSError as e:
                status, body = None, str(e).encode()
            with lock:
                stats["valid" if is_valid else "hostile"] += 1
                stats["statuses"][status] = stats["statuses"].get(status, 0) + 1
                bad = None
                if status is None:
                    if is_valid:
                        bad = "no HTTP answer"
                    else:
                        stats["closed"] += 1
                elif status < 0 or status >= 500:
                    bad = "status %s" % status
                elif is_valid and not 200 <= status < 300:
                    bad = "status %s for a valid request" % status
                if bad and len(stats["failures"]) < 20:
                    stats["failures"].append("%s case %d: %s: %s" % ("valid" if is_valid else "hostile", case, bad,
                                                                      body[:200]))

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(args.workers)]
    for t in threads:
        t.start()
    samples = []
    while any(t.is_alive() for t in threads):
        samples.append(rss_kib(args.pid))
        time.sleep(1.0)
    for t in threads:
        t.join()

    passed = failed = 0

    def check(name, ok):
        nonlocal passed, failed
        print(("PASS " if ok else "FAIL ") + name)
        if ok:
            passed += 1
        else:
            failed += 1

    print("soak: %d valid and %d hostile requests in %.0f s with %d workers; statuses %s; %d closed without answer"
          % (stats["valid"], stats["hostile"], args.seconds, args.workers,
             dict(sorted(stats["statuses"].items(), key=lambda kv: str(kv[0]))), stats["closed"]))
    for f in stats["failures"]:
        print("  " + f)
    check("no 5xx, no malformed answer, every valid request 2xx", not stats["failures"])
    alive = rss_kib(args.pid) is not None
    check("the server is still running", alive)
    if alive:
        status, _ = exchange(args.port, request("GET", "/healthz"))
        check("the server still answers /healthz", status == 200)
    rss = [s for s in samples if s]
    print("soak: RSS MiB every 10 s: " + " ".join("%.0f" % (k / 1024) for k in rss[::10]))
    if len(rss) >= 8:
        q = len(rss) // 4
        second = sum(rss[q:2 * q]) / q
        last = sum(rss[-q:]) / q
        growth = last - second
        print("soak: RSS second quarter %.1f MiB, last quarter %.1f MiB, peak %.1f MiB"
              % (second / 1024, last / 1024, max(rss) / 1024))
        check("memory flat (growth %.1f MiB)" % (growth / 1024), growth <= max(0.10 * second, 16384))
    else:
        check("enough RSS samples", False)
    print("soak: %d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
