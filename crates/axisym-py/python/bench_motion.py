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

    python crates/axisym-py/python/bench_motion.py [--repeat 30] [--only TEXT] [--dump DIR]

The tasks: the curved sweep and the pick and place (14 and 5 waypoints) on
two presets, and the long tasks (100–200 waypoints: a random curve, a
spiral, a wavy sweep) on four.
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


# The long tasks: 100–200 waypoints, 0.8–1.5 m of path (about the curved
# sweep's length and duration, so about as many samples), from a fixed
# seed, around (1.2, 0, 0) in every one of LONG_ROBOTS' workspaces (each
# plans).
LONG_ROBOTS = ["tau-parallel", "triangular-411-b", "symmetric-parallel", "tau-quadrilateral"]
SEED = 20261222


def long_tasks():
    rng = np.random.default_rng(SEED)
    # random: a smooth random curve (five harmonics of random amplitude and
    # phase in each axis) through 150 waypoints, each moved by up to
    # 0.1 mm (measured or CAM points are never exactly on a curve)
    u = np.linspace(0.0, 1.0, 150)
    k = np.arange(1, 6)
    amplitude = rng.uniform(-1.0, 1.0, (3, 5)) / k * np.array([[0.12], [0.2], [0.04]])
    phase = rng.uniform(0.0, 2 * np.pi, (3, 5))
    curve = np.array([(amplitude[i] * np.sin(2 * np.pi * np.outer(u, k) * 0.5 + phase[i])).sum(axis=1) for i in range(3)]).T
    random = np.array([1.2, 0.0, 0.0]) + curve - curve[0] + np.array([[-0.3, 0.0, 0.0]]) * (1 - 2 * u[:, None])
    random += rng.uniform(-1e-4, 1e-4, random.shape)
    # a spiral: two turns out from 4 cm to 20 cm around (1.2, 0, 0), rising
    # 0.1 m, 170 waypoints
    a = np.linspace(0.0, 4 * np.pi, 170)
    r = 0.04 + 0.16 * a / a[-1]
    spiral = np.column_stack([1.2 + r * np.cos(a), r * np.sin(a), -0.05 + 0.1 * a / a[-1]])
    # a wavy sweep: 0.8 m in x with three waves of 7 cm in y and two of
    # 3 cm in z, 190 waypoints
    u = np.linspace(0.0, 1.0, 190)
    wavy = np.column_stack([0.8 + 0.8 * u, 0.07 * np.sin(6 * np.pi * u), 0.03 * np.sin(4 * np.pi * u)])
    return [("random 150", random), ("spiral 170", spiral), ("wavy 190", wavy)]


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
    parser.add_argument("--only", help="only the tasks whose 'robot task' contains this")
    parser.add_argument("--dump", help="write the long tasks' waypoints (CSV) into this folder")
    args = parser.parse_args()
    import toppra

    toppra.setup_logging("WARNING")
    print(
        f"{'robot':<20} {'task':<16} {'waypoints':>9} {'axisym ms':>10} {'toppra ms':>10} {'speed-up':>9}"
        f" {'paired':>8} {'duration ratio':>15}"
    )
    runs = [(name, task) for name in ["tau-triangular", "symmetric-parallel"] for task in tasks()]
    runs += [(name, task) for name in LONG_ROBOTS for task in long_tasks()]
    if args.dump:
        # the waypoints as CSV, for the Rust profile of a long task
        # (crates/axisym/examples/motion_profile.rs)
        os.makedirs(args.dump, exist_ok=True)
        for task, w in long_tasks():
            np.savetxt(os.path.join(args.dump, task.replace(" ", "-") + ".csv"), w, delimiter=",")
    for name, (task, w) in runs:
        if args.only and args.only not in f"{name} {task}":
            continue
        m = axisym.Manipulator.preset(name)
        ours = axisym.trajectory(m, w, velocity=VELOCITY, acceleration=ACCELERATION)
        ss, qs = joint_samples(m, w)
        theirs = toppra_part(ss, qs, VELOCITY, ACCELERATION)
        a, b, pairs = paired_ms(
            lambda: axisym.trajectory(m, w, velocity=VELOCITY, acceleration=ACCELERATION),
            lambda: toppra_part(ss, qs, VELOCITY, ACCELERATION),
            args.repeat,
        )
        ratio = ours["summary"]["duration"] / theirs[0]
        print(
            f"{name:<20} {task:<16} {len(w):>9} {a:>10.2f} {b:>10.2f} {b / a:>8.1f}x {pairs:>7.1f}x {ratio:>15.5f}",
            flush=True,
        )


if __name__ == "__main__":
    main()
