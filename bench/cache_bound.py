#!/usr/bin/env python3
"""The adaptation cache's bound against the server's memory: sends REQUESTS sequence requests with
the stored tic-tac-toe library ("library": "tictactoe"), each with its stone and field moved by a
random +-5 mm (a continuous scene: every adaptation is new), and prints every 200 requests the
cache's own count from /metrics next to the server's RSS growth.

Usage: bench/cache_bound.py PORT PID [REQUESTS=1000]
against `mpseq serve --preload examples/tictactoe --port PORT` running as PID, on 127.0.0.1."""
import json
import random
import sys
import urllib.error
import urllib.request


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    port, pid = int(sys.argv[1]), int(sys.argv[2])
    requests = int(sys.argv[3]) if len(sys.argv) > 3 else 1000
    base = f"http://127.0.0.1:{port}"

    def get(path):
        return json.load(urllib.request.urlopen(base + path))

    def post(path, body):
        req = urllib.request.Request(base + path, data=json.dumps(body).encode(),
                                     headers={"Content-Type": "application/json"})
        try:
            return json.load(urllib.request.urlopen(req))
        except urllib.error.HTTPError as e:
            return json.load(e)

    def rss_kib():
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS"):
                    return int(line.split()[1])
        return 0

    def metric(name):
        for line in urllib.request.urlopen(base + "/metrics").read().decode().split("\n"):
            if line.startswith(name + " "):
                return float(line.split()[1])
        return -1.0

    layout = get("/v1/tictactoe/layout")
    field, stone = layout["fields"][4]["point"], layout["stones"][0]["point"]
    rng = random.Random(1)
    start = rss_kib()
    solved = 0
    for i in range(requests):
        f = dict(field, x=field["x"] + rng.uniform(-0.005, 0.005), y=field["y"] + rng.uniform(-0.005, 0.005))
        s = dict(stone, x=stone["x"] + rng.uniform(-0.005, 0.005))
        answer = post("/v1/sequences", {"grammar": "tictactoe", "library": "tictactoe",
                                        "transition": layout["home"], "mode": "sample", "seed": i,
                                        "targets": {"stone": [{"point": s}], "field": [{"point": f}]}})
        solved += answer.get("status") == "solved"
        if i % 200 == 199:
            print("%5d requests, %d solved: cache %.1f MiB counted, %d entries, %d evictions; RSS +%.1f MiB"
                  % (i + 1, solved, metric("mpseq_adaptation_cache_bytes") / 2**20,
                     metric("mpseq_adaptation_cache_entries"), metric("mpseq_adaptation_cache_evictions_total"),
                     (rss_kib() - start) / 1024))
    return 0


if __name__ == "__main__":
    sys.exit(main())
