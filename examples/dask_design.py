"""Fan a multi-start design out over a Dask cluster.

    python examples/dask_design.py [--scheduler ADDRESS] [--starts K] [--evaluations N] [--samples N]

Each task runs ``axisym.design`` on a worker from one seed (one start point
of the search, seeds 1..K) for the least parasitic yaw of
``symmetric-parallel`` on the radial sweep r = 0.6..1.9 m; the best result
over the seeds (the lowest yaw span, the first seed on a tie) is the
outcome, so it does not depend on how many workers there are or on the
order in which they finish. The script checks that by running the same
seeds locally. By default the cluster is a ``LocalCluster`` of two worker
processes; ``--scheduler tcp://host:8786`` uses a running one instead (a
cluster of many machines). Without Dask installed
(``pip install "dask[distributed]"``) it prints "skipped" and exits 0.
"""

from __future__ import annotations

import argparse
import sys

try:
    import axisym
except ImportError:  # pragma: no cover
    print("dask_design: skipped (axisym is not installed: pip install ./crates/axisym-py)")
    sys.exit(0)

try:
    from dask.distributed import Client, LocalCluster
except ImportError:
    print('dask_design: skipped (dask is not installed: pip install "dask[distributed]")')
    sys.exit(0)

ROBOT = "symmetric-parallel"
REGION = (0.6, 1.9)


def one_seed(seed: int, evaluations: int, samples: int) -> tuple[int, float, str]:
    """Runs on a worker: one design run; its yaw span (rad) and robot file."""
    m = axisym.Manipulator.preset(ROBOT)
    out = axisym.design(m, REGION, evaluations=evaluations, samples=samples, seed=seed, starts=1)
    return seed, float(out["after"]["yaw_span"]), out["toml"]


def best(results: list[tuple[int, float, str]]) -> tuple[int, float, str]:
    return min(results, key=lambda r: (r[1], r[0]))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--starts", type=int, default=8, help="seeds 1..K, one task each")
    ap.add_argument("--evaluations", type=int, default=500, help="evaluations per seed")
    ap.add_argument("--samples", type=int, default=151, help="poses of the sweep")
    args = ap.parse_args()
    seeds = list(range(1, args.starts + 1))

    if args.scheduler:
        client = Client(args.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True)
        client = Client(cluster)
    try:
        futures = client.map(one_seed, seeds, evaluations=args.evaluations, samples=args.samples)
        results = client.gather(futures)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

    seed, span, toml = best(results)
    local = best([one_seed(s, args.evaluations, args.samples) for s in seeds])
    start = axisym.design(axisym.Manipulator.preset(ROBOT), REGION, evaluations=1, samples=args.samples)
    print(
        f"dask_design: {len(seeds)} seeds on the cluster, best seed {seed}: yaw span "
        f"{start['before']['yaw_span'] * 57.29577951308232:.2f} deg -> {span * 57.29577951308232:.3f} deg"
    )
    if (seed, span, toml) != local:
        print("dask_design: FAILED: the cluster's best differs from the local run")
        return 1
    print("dask_design: the cluster's best equals the local run's")
    return 0


if __name__ == "__main__":
    sys.exit(main())
