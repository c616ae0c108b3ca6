"""axisym.trajectory against toppra, side by side in one interpreter.

Both solve the same problem: the natural cubic spline through the same
waypoints, the same joint velocity and acceleration limits, rest to rest,
samples at 1 ms. axisym's time counts everything (its IK along the path,
the exact derivatives, TOPP-RA, the sampling with an IK per sample);
toppra's counts its part only (the spline of the joint path through
axisym's IK solutions, TOPP-RA on 1,000 gridpoints, the sampling).

The two are called alternately, so that a slow spell of the machine (another
process, the host of a virtual machine) slows both alike. The speed-up is
the ratio of their medians; "paired" is the median of the ratio within each
pair.

    python crates/axisym-py/python/bench_motion.py [--repeat 30]
"""

from __future__ import annotations

import os

# BLAS on one thread: toppra's matrices are tiny (its time is the same
# either way), and idle OpenBLAS worker threads would spin on the cores
# that the other calls use. Set before NumPy loads OpenBLAS.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import statistics
import time

import numpy as np

import axisym
from motion_reference import joint_samples, toppra_part

VELOCITY = (2.5, 3.0, 3.5)
ACCELERATION = (25.0, 30.0, 35.0)


def tasks():
    u = np.linspace(0.0, 1.0, 14)
    sweep = np.column_stack([0.6 + 1.3 * u, 0.2 * np.sin(3 * u), 0.05 * np.cos(2 * u)])
    pick = np.array([[1.0, -0.4, -0.2], [1.0, -0.4, -0.05], [1.2, 0.0, 0.0], [1.4, 0.5, -0.05], [1.4, 0.5, -0.2]])
    return [("curved sweep", sweep), ("pick and place", pick)]


def timed(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


def paired_ms(ours, theirs, repeat):
    """The two functions called alternately, `repeat` times each: a machine
    that slows down for a while (another process, the host of a virtual
    machine) slows both alike. Their medians (ms), and the median of the
    ratio within each pair."""
    a, b = [], []
    for _ in range(repeat):
        a.append(timed(ours))
        b.append(timed(theirs))
    pairs = statistics.median(y / x for x, y in zip(a, b))
    return 1e3 * statistics.median(a), 1e3 * statistics.median(b), pairs


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=30)
    args = parser.parse_args()
    import toppra

    toppra.setup_logging("WARNING")
    print(
        f"{'robot':<20} {'task':<16} {'axisym ms':>10} {'toppra ms':>10} {'speed-up':>9}"
        f" {'paired':>8} {'duration ratio':>15}"
    )
    for name in ["tau-triangular", "symmetric-parallel"]:
        m = axisym.Manipulator.preset(name)
        for task, w in tasks():
            ours = axisym.trajectory(m, w, velocity=VELOCITY, acceleration=ACCELERATION)
            ss, qs = joint_samples(m, w)
            theirs = toppra_part(ss, qs, VELOCITY, ACCELERATION)
            a, b, pairs = paired_ms(
                lambda: axisym.trajectory(m, w, velocity=VELOCITY, acceleration=ACCELERATION),
                lambda: toppra_part(ss, qs, VELOCITY, ACCELERATION),
                args.repeat,
            )
            ratio = ours["summary"]["duration"] / theirs[0]
            print(f"{name:<20} {task:<16} {a:>10.2f} {b:>10.2f} {b / a:>8.1f}x {pairs:>7.1f}x {ratio:>15.5f}")


if __name__ == "__main__":
    main()
