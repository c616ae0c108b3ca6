"""A connection flood against a real `axisym serve` (the release binary, on
127.0.0.1 only): the resident memory of the server process before and after
each flood, and the round trips of `/api/ik` on a kept-alive connection
(as the page's browser holds one) while the flood is open.

Each round opens FLOOD idle connections at once, waits until the server
has closed every one (refused beyond the cap at once, the others after the
header timeout), then reads the server's VmRSS from /proc. Prints one line
a round; BENCHMARKS.md has the figures.

    cargo build --release -p axisym-cli
    python3 crates/axisym-server/benches/flood.py [ROUNDS] [FLOOD]
"""

import http.client
import os
import pathlib
import select
import socket
import subprocess
import sys
import threading
import time

ROOT = pathlib.Path(__file__).resolve().parents[3]
BIN = os.environ.get("AXISYM_BIN", str(ROOT / "target" / "release" / "axisym"))
ROUNDS = int(sys.argv[1]) if len(sys.argv) > 1 else 3
FLOOD = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
IK = "/api/ik?x=1.2&y=0.1&z=0"


def rss_kb(pid):
    for line in open(f"/proc/{pid}/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    raise RuntimeError("no VmRSS")


def percentile(sorted_ms, p):
    return sorted_ms[min(len(sorted_ms) - 1, round((len(sorted_ms) - 1) * p))]


def main():
    proc = subprocess.Popen([BIN, "serve", "--port", "0"], stdout=subprocess.PIPE, text=True)
    try:
        url = proc.stdout.readline().strip().removeprefix("listening on http://")
        host, port = url.split(":")
        port = int(port)
        page = http.client.HTTPConnection(host, port)
        for _ in range(200):
            page.request("GET", IK)
            assert page.getresponse().read()
        time.sleep(0.3)
        start = rss_kb(proc.pid)
        print(f"server RSS at the start: {start} kB; {FLOOD} idle connections a round")
        for round_ in range(ROUNDS):
            times, flooding = [], [True]

            def ask():
                while flooding[0]:
                    t0 = time.perf_counter()
                    page.request("GET", IK)
                    r = page.getresponse()
                    r.read()
                    assert r.status == 200, r.status
                    times.append((time.perf_counter() - t0) * 1000)
                    time.sleep(0.005)

            asker = threading.Thread(target=ask)
            asker.start()
            t0 = time.monotonic()
            flood = [socket.create_connection((host, port)) for _ in range(FLOOD)]
            opened = time.monotonic() - t0
            peak = rss_kb(proc.pid)
            open_ = set(flood)
            while open_ and time.monotonic() - t0 < 30:
                ready, _, _ = select.select(list(open_), [], [], 0.05)
                for s in ready:
                    try:
                        if s.recv(512) == b"":
                            open_.discard(s)
                    except OSError:
                        open_.discard(s)
            closed = time.monotonic() - t0
            for s in flood:
                s.close()
            time.sleep(0.3)
            flooding[0] = False
            asker.join()
            end = rss_kb(proc.pid)
            times.sort()
            print(
                f"round {round_ + 1}: opened in {opened:.2f} s, all closed by the server after "
                f"{closed:.2f} s ({len(open_)} still open); /api/ik {len(times)} requests: "
                f"p50 {percentile(times, 0.5):.2f} ms, p99 {percentile(times, 0.99):.2f} ms, "
                f"max {times[-1]:.2f} ms; server RSS {peak} kB with the flood open, {end} kB after "
                f"({100 * (end - start) / start:+.1f} % of the start)"
            )
        with open("/proc/loadavg") as f:
            print(f"load average {f.read().split()[0]}")
    finally:
        proc.terminate()
        proc.wait(timeout=10)


if __name__ == "__main__":
    main()
