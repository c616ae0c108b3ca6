"""Times Python batch IK against the Rust batch path on the same poses.

    python crates/axisym-py/python/bench_batch.py [N] [PRESET] [RUNS]

Defaults: 1,000,000 poses on tau-triangular, 5 runs. The poses are the Weyl
sequence of crates/axisym-py/benches/rust_batch.rs (computed with the same
floating-point operations), over |x|, |y| <= 2.2 m, |z| <= 0.4 m, so both
sides solve exactly the same rows. The script times
``Manipulator.ik(xyz, "semi-numerical")`` (the whole call: conversion of the
input, the library's batch API ``axisym::batch::ik_path`` with the GIL
released, building the result), then runs the Rust program
(``cargo bench -p axisym-py --bench rust_batch``), and prints both medians,
their ratio and the result hashes (equal hashes: the same numbers bit for bit).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import axisym

A = (0.7548776662466927, 0.5698402909980533, 0.2451223337533073)
LO = (-2.2, -2.2, -0.4)
SPAN = (4.4, 4.4, 0.8)
REPO = Path(__file__).resolve().parents[3]


def poses(n: int) -> np.ndarray:
    i = np.arange(n, dtype=np.float64)
    return np.column_stack([LO[k] + SPAN[k] * np.modf(i * A[k])[0] for k in range(3)])


def result_hash(r: axisym.IkResult) -> str:
    h = np.bitwise_xor.reduce(r.q.view(np.uint64).ravel()) ^ np.bitwise_xor.reduce(r.phi.view(np.uint64))
    return f"{int(h):016x}"


def main() -> int:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    name = sys.argv[2] if len(sys.argv) > 2 else "tau-triangular"
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    m = axisym.Manipulator.preset(name)
    xyz = poses(n)
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        r = m.ik(xyz, "semi-numerical")
        times.append(time.perf_counter() - start)
    py_median = float(np.median(times))
    counts = [int(c) for c in np.bincount(r.status, minlength=len(axisym.STATUS))]
    print(
        f"python batch ik: {n} poses on {name}: median {py_median:.3f} s over {runs} runs "
        f"(min {min(times):.3f}, max {max(times):.3f}); hash {result_hash(r)}; status counts {counts}"
    )
    run = subprocess.run(
        ["cargo", "bench", "-q", "-p", "axisym-py", "--bench", "rust_batch", "--", str(n), name, str(runs)],
        cwd=REPO,
        capture_output=True,
        text=True,
        env=dict(os.environ),
    )
    print(run.stdout.strip())
    found = re.search(r"median ([0-9.]+) s.*hash ([0-9a-f]+)", run.stdout)
    if run.returncode != 0 or not found:
        print(run.stderr, file=sys.stderr)
        return 1
    rust_median, rust_hash = float(found.group(1)), found.group(2)
    same = rust_hash == result_hash(r)
    print(f"ratio python/rust: {py_median / rust_median:.3f}; same results bit for bit: {same}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
