"""Fan a batch of inverse kinematics out over a Dask cluster.

    python examples/dask_batch.py [N]

Starts a local cluster (two worker processes), cuts N poses (default
200,000) into blocks of a multiple of ``axisym.CHUNK`` rows, solves each
block on a worker with ``Manipulator.ik`` (which itself uses every core of
its worker, with the GIL released) and checks that the gathered result is
bit for bit the result of one local call: a batch is solved in fixed chunks
of ``axisym.CHUNK`` rows, so blocks that are whole chunks change nothing.

The manipulator travels to the workers pickled (as its robot file). Without
Dask installed (``pip install "dask[distributed]"``) the script prints
"skipped" and exits 0, so CI can run it either way.
"""

from __future__ import annotations

import sys

import numpy as np

try:
    import axisym
except ImportError:  # pragma: no cover
    print("dask_batch: skipped (axisym is not installed: pip install ./crates/axisym-py)")
    sys.exit(0)

try:
    from dask.distributed import Client, LocalCluster
except ImportError:
    print('dask_batch: skipped (dask is not installed: pip install "dask[distributed]")')
    sys.exit(0)


def solve_block(m: axisym.Manipulator, xyz: np.ndarray) -> axisym.IkResult:
    """Runs on a worker: one batch call."""
    return m.ik(xyz)


def main() -> int:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 200_000
    m = axisym.Manipulator.preset("tau-triangular")
    rng = np.random.default_rng(1)
    r = rng.uniform(0.3, 2.3, n)
    azimuth = rng.uniform(-np.pi, np.pi, n)
    xyz = np.column_stack([r * np.cos(azimuth), r * np.sin(azimuth), rng.uniform(-0.4, 0.4, n)])

    block = 64 * axisym.CHUNK  # whole chunks: the blocks give the same numbers as one call
    blocks = [xyz[i : i + block] for i in range(0, n, block)]
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster, Client(cluster) as client:
        robot = client.scatter(m, broadcast=True)  # send the manipulator once
        futures = client.map(solve_block, [robot] * len(blocks), blocks)
        parts = client.gather(futures)

    q = np.vstack([p.q for p in parts])
    status = np.concatenate([p.status for p in parts])
    local = m.ik(xyz)
    same = np.array_equal(q, local.q, equal_nan=True) and np.array_equal(status, local.status)
    counts = {k: int(v) for k, v in zip(axisym.STATUS, np.bincount(status, minlength=len(axisym.STATUS))) if v}
    print(f"dask_batch: {n} poses in {len(blocks)} blocks on 2 workers: {counts}; equal to one local call: {same}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
