#!/usr/bin/env python3
"""The largest bodies the limits allow, end to end (issue 21): each answered in under a second.

Builds the worst shapes found for POST /v1/grammars and /v1/libraries itself (every one within the
8 MiB body limit), starts `mpseq serve` on a loopback port the kernel picks (one server per binary
given), POSTs each body with curl and prints a table of the best of --runs wall times, the status,
the load average at the time and each server's resident memory after the runs. With two binaries
(an old and a new build) the runs alternate between them, so both see the same machine.

Usage: bench/large_bodies.py [--bin PATH ...] [--runs N=3] [--only NAME ...] [--list]
                             [-- extra serve args]
The binary defaults to $MPSEQ_BIN, else build/mpseq. Every server is stopped on exit.
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MAX_BODY = 8 << 20  # api::limits::kMaxBodyBytes
MAX_DEPTH = 64  # api::limits::kMaxJsonDepth
JSON = "application/json"
TEXT = "text/plain"


def probability(n):
    return "%.17g" % (1.0 / n)


def fill(head, item, tail, first=None):
    """head item,item,... tail, as many items as fit in MAX_BODY."""
    first = item if first is None else first
    count = (MAX_BODY - len(head) - len(tail) - len(first)) // (len(item) + 1) + 1
    return head + first + ("," + item) * (count - 1) + tail


def empty_rules():
    return fill('{"rules":[', "{}", "]}")


def number_rules():
    return fill('{"rules":[', "0", "]}")


def deepest_nests():
    nest = "[" * (MAX_DEPTH - 1) + "]" * (MAX_DEPTH - 1)
    return fill("[", nest, "]")


def grammar_terminals(n, used):
    """START -> t0 | ... | t{n-1}, each terminal with a primitive; unused: only t0 in a rule."""
    rules = n if used else 1
    p = probability(rules)
    parts = ['{"rules":[']
    parts.append(",".join('{"lhs":"START","rhs":["t%d"],"p":%s}' % (i, p) for i in range(rules)))
    parts.append('],"terminals":{')
    parts.append(",".join('"t%d":{"primitive":"p%d"}' % (i, i) for i in range(n)))
    parts.append("}}")
    return "".join(parts)


def pairs(n):
    """n distinct right-hand sides x<i> y<j> over 2 * 317 terminals."""
    side = 317
    assert n <= side * side
    return [("x%d" % (i // side), "y%d" % (i % side)) for i in range(n)]


def grammar_pairs_json(n):
    """n alternatives START -> x y (the most rules a grammar may have)."""
    p = repr(1.0 / n)
    rules = ",".join('{"lhs":"START","rhs":["%s","%s"],"p":%s}' % (x, y, p) for x, y in pairs(n))
    return '{"rules":[' + rules + "]}"


def grammar_pairs_text(n):
    """The same rules in the text notation, as many alternatives to a line as 64 KiB allows."""
    p = repr(1.0 / n)
    lines, line = [], None
    for x, y in pairs(n):
        alternative = "%s %s (%s)" % (x, y, p)
        if line is None:
            line = "START -> " + alternative
        elif len(line) + len(alternative) + 3 > (64 << 10):
            lines.append(line)
            line = "  | " + alternative
        else:
            line += " | " + alternative
    lines.append(line)
    return "\n".join(lines) + "\n"


def line_breaks():
    rule = "START -> a (1)\n"
    return "\n" * (MAX_BODY - len(rule)) + rule


def identity_rows(n):
    """The rows of an n x n identity matrix, as JSON arrays."""
    rows = []
    for r in range(n):
        row = ["0"] * n
        row[r] = "1"
        rows.append("[" + ",".join(row) + "]")
    return rows


def library_covariance(weights):
    """One ProMP with a weights x weights identity covariance (10 dims)."""
    dims = ",".join('"d%d"' % i for i in range(10))
    mean = ",".join("0" for _ in range(weights))
    rows = identity_rows(weights)
    return ('{"name":"big","dims":[%s],"primitives":{"m":{"type":"promp","basis":{"n":%d},'
            '"mean":[%s],"cov":[%s]}}}' % (dims, weights // 10, mean, ",".join(rows)))


def library_many(n, weights):
    """n ProMPs of 2 dims with weights / 2 basis functions each, identity covariances."""
    mean = ",".join("0" for _ in range(weights))
    rows = identity_rows(weights)
    body = ('{"type":"promp","basis":{"n":%d},"mean":[%s],"cov":[%s],"noise":0.001}'
            % (weights // 2, mean, ",".join(rows)))
    primitives = ",".join('"m%d":%s' % (i, body) for i in range(n))
    return '{"name":"many","dims":["x","y"],"primitives":{' + primitives + "}}"


def sequence_inline_covariance():
    """POST /v1/sequences with the grammar and library inline, the library the covariance above."""
    library = library_covariance(2000)
    transition = ",".join('"d%d":0.0' % i for i in range(10))
    return ('{"grammar":{"rules":[{"lhs":"START","rhs":["m"],"p":1}],"terminals":{"m":{"primitive":"m"}}},'
            '"library":%s,"transition":{%s},"mode":"sample","seed":1,"wait":true}' % (library, transition))


# name, path, content type, expected status, what it is, the body's builder.
SHAPES = [
    ("empty-rules", "/v1/grammars", JSON, 422, '{"rules": [{}, {}, ...]}, 2.8 M empty rules',
     empty_rules),
    ("number-rules", "/v1/grammars", JSON, 422, '{"rules": [0, 0, ...]}, 4.2 M numbers',
     number_rules),
    ("deep-nests", "/v1/grammars", JSON, 422, "8 MiB of 64-deep nests", deepest_nests),
    ("terminals-used", "/v1/grammars", JSON, 201, "65 535 terminals in 65 535 rules, valid",
     lambda: grammar_terminals(65535, True)),
    ("terminals-unused", "/v1/grammars", JSON, 422, "65 535 terminals, 65 534 unused",
     lambda: grammar_terminals(65535, False)),
    ("terminals-200k", "/v1/grammars", JSON, 422, "2*10^5 terminals, one used (too many symbols)",
     lambda: grammar_terminals(200000, False)),
    ("pairs-json", "/v1/grammars", JSON, 201, "10^5 rules START -> x y, JSON",
     lambda: grammar_pairs_json(100000)),
    ("pairs-text", "/v1/grammars", TEXT, 201, "the same, text notation, 64 KiB lines",
     lambda: grammar_pairs_text(100000)),
    ("line-breaks", "/v1/grammars", TEXT, 201, "8 MiB of line breaks and one rule", line_breaks),
    ("covariance", "/v1/libraries", JSON, 201, "one ProMP, 2000 x 2000 covariance",
     lambda: library_covariance(2000)),
    ("many-promps", "/v1/libraries", JSON, 201, "1 000 ProMPs, 40 x 40 covariances",
     lambda: library_many(1000, 40)),
    ("sequence-covariance", "/v1/sequences", JSON, 201, "a sequence, that library inline",
     sequence_inline_covariance),
]


class Server:
    def __init__(self, binary, work, index, extra):
        self.binary = binary
        self.data = os.path.join(work, "data%d" % index)
        self.log = os.path.join(work, "serve%d.log" % index)
        os.makedirs(self.data)
        with open(self.log, "w") as log:
            self.process = subprocess.Popen(
                [binary, "serve", "--host", "127.0.0.1", "--port", "0", "--data-dir", self.data] + extra,
                stdout=log, stderr=subprocess.STDOUT)
        deadline = time.time() + 30
        self.port = None
        while time.time() < deadline and self.port is None:
            if self.process.poll() is not None:
                sys.exit("the server %s exited during start:\n%s" % (binary, open(self.log).read()[-2000:]))
            match = re.search(r'"msg":"ready".*?"port":(\d+)', open(self.log).read())
            if match:
                self.port = int(match.group(1))
            else:
                time.sleep(0.1)
        if self.port is None:
            self.stop()
            sys.exit("the server %s was not ready after 30 s" % binary)

    def rss_mib(self):
        try:
            with open("/proc/%d/status" % self.process.pid) as status:
                fields = dict(line.split(":", 1) for line in status if ":" in line)
            return int(fields["VmRSS"].split()[0]) / 1024, int(fields["VmHWM"].split()[0]) / 1024
        except (OSError, KeyError):
            return 0.0, 0.0

    def stop(self):
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=40)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()


def post(port, path, content_type, body_file):
    """Status and wall time of one POST (curl's time_total; no Expect: 100-continue round trip)."""
    out = subprocess.run(
        ["curl", "-s", "-o", "/dev/null", "-w", "%{http_code} %{time_total}", "--max-time", "120",
         "-H", "Content-Type: " + content_type, "-H", "Expect:", "--data-binary", "@" + body_file,
         "http://127.0.0.1:%d%s" % (port, path)],
        capture_output=True, text=True, check=False).stdout.split()
    return (int(out[0]), float(out[1])) if len(out) == 2 else (0, float("nan"))


def load_average():
    return os.getloadavg()[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bin", action="append", help="an mpseq binary (repeat to compare builds)")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--only", nargs="*", help="shape names (see --list)")
    parser.add_argument("--list", action="store_true")
    parser.add_argument("serve_args", nargs="*", help="after --: extra arguments to mpseq serve")
    args = parser.parse_args()
    if args.list:
        for name, path, _, status, what, _ in SHAPES:
            print("%-18s POST %-14s %d  %s" % (name, path, status, what))
        return
    if not shutil.which("curl"):
        sys.exit("large_bodies.py needs curl")
    binaries = args.bin or [os.environ.get("MPSEQ_BIN", os.path.join(ROOT, "build", "mpseq"))]
    for binary in binaries:
        if not os.access(binary, os.X_OK):
            sys.exit("no mpseq binary at %s: build it first (scripts/setup.sh build) or pass --bin" % binary)
    shapes = [s for s in SHAPES if not args.only or s[0] in args.only]
    work = tempfile.mkdtemp(prefix="mpseq-large-bodies.")
    servers = []
    try:
        for index, binary in enumerate(binaries):
            servers.append(Server(binary, work, index, args.serve_args))
        print("large_bodies: %d cores, %s; %s" % (os.cpu_count(), os.uname().release,
              ", ".join("%s on port %d (pid %d)" % (s.binary, s.port, s.process.pid) for s in servers)))
        print("| shape | bytes | POST | " + " | ".join(
            "%s: best of %d, first (load)" % (os.path.basename(b) if len(binaries) == 1 else "bin %d" % i, args.runs)
            for i, b in enumerate(binaries)) + " |")
        print("|---|---|---|" + "---|" * len(binaries))
        failed = False
        for name, path, content_type, status, what, build in shapes:
            body_file = os.path.join(work, name + ".body")
            with open(body_file, "w") as f:
                body = build()
                f.write(body)
            assert len(body.encode()) <= MAX_BODY, name
            times = [[] for _ in servers]
            statuses = [set() for _ in servers]
            loads = [[] for _ in servers]
            for _ in range(args.runs):
                for i, server in enumerate(servers):
                    loads[i].append(load_average())
                    code, seconds = post(server.port, path, content_type, body_file)
                    statuses[i].add(code)
                    times[i].append(seconds)
            cells = []
            for i in range(len(servers)):
                got = sorted(statuses[i])
                # A repeated valid upload answers 200 (already stored) after the first 201.
                ok = all(c == status or (status == 201 and c == 200) for c in got)
                failed = failed or not ok
                cells.append("%.2f s, first %.2f s (%.1f)%s" % (min(times[i]), times[i][0], min(loads[i]),
                                                 "" if ok else " status %s, expected %d" % (got, status)))
            print("| %s (`%s`) | %.1f M | %s %d | %s |" % (what, name, len(body) / 1e6, path, status,
                                                        " | ".join(cells)), flush=True)
            os.remove(body_file)
        for server in servers:
            rss, peak = server.rss_mib()
            print("large_bodies: %s: RSS after the runs %.0f MiB, peak %.0f MiB" % (server.binary, rss, peak))
        if failed:
            sys.exit(1)
    finally:
        for server in servers:
            server.stop()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
