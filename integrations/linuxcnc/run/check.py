#!/usr/bin/python3
"""Checks a LinuxCNC servo-cycle log (run's samples.txt) against axisym, offline.

    check.py --samples S --robot ROBOT.toml --ini CONFIG.ini --axisym BIN
             [--units mm|inch|m] [--expect-within-limits | --expect-overspeed FACTOR]
             [--json OUT.json]

(a) IK: the logged joints against `axisym ik --robot ROBOT --degrees
    --independent` of the logged axis positions (machine units to metres).
    Motion computes a joint command from the pose of two servo cycles earlier
    through its cubic interpolator, so joint.N.pos-cmd[i] is compared with
    (ik[i-3] + 4 ik[i-2] + ik[i-1]) / 6; the plain delays ik[i-d], d = 0..3,
    are reported too, to show that this alignment is the one that fits.
(b) lost samples: gaps in the servo-cycle counter column
    (axisym-run-cycles.out), the sampler's overrun count (run's trailer
    `# overruns N`), gaps in halsampler's numbers and `overrun` lines
    (halsampler numbers only the samples that reached its FIFO, so its
    numbers alone never show a loss);
(c) per joint: peak |vel-cmd| / [JOINT_n] MAX_VELOCITY, and peak
    acceleration (a 5-sample moving average of the vel-cmd differences over
    the servo period) / MAX_ACCELERATION; the joint's range against
    MIN_LIMIT/MAX_LIMIT;
(d) the motion's duration: first to last sample where a joint moves.

Checks cover the program's samples: those whose axisym-run.phase column
(set by run's driver) is 1 (running) or 2 (ended); in a log without it,
every sample after the last one whose pose the IK does not solve. Everything about
the machine comes from the INI: the joints' count and limits
([KINS] JOINTS, [JOINT_n]), the servo period ([EMCMOT] SERVO_PERIOD), the
units ([KINS] KINEMATICS units=, else [TRAJ] LINEAR_UNITS).

Exit 0 when (a) is within --ik-tolerance (1e-5 degrees), (b) finds no gap,
and the expectation holds: --expect-within-limits, every joint's peak
velocity within --vel-tolerance (1 %) and acceleration within
--acc-tolerance (5 %) of its limits and inside its position range;
--expect-overspeed F, some joint's peak velocity at least F times its
MAX_VELOCITY. Exit 1 otherwise, 2 on bad input. Needs numpy only (any
python3).
"""

import argparse
import json
import os
import subprocess
import sys

try:
    import numpy as np
except ImportError:
    print("check: needs numpy (apt-get install python3-numpy, or pip install numpy)", file=sys.stderr)
    sys.exit(2)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lcncini import Ini, IniError, kinematics_args  # noqa: E402

METRES_PER_UNIT = {"mm": 1e-3, "m": 1.0, "inch": 0.0254, "in": 0.0254}


class Bad(Exception):
    """Input that check.py cannot use (exit 2)."""


def read_samples(path):
    """(header columns, sample numbers, data rows, overrun lines, trailer
    {key: int}: `# overruns N`, the samples the full FIFO lost)."""
    columns, rows, overruns, meta = None, [], 0, {}
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                words = line[1:].split()
                if words and words[0] == "sample":
                    columns = words
                elif len(words) == 2 and words[1].lstrip("-").isdigit():
                    meta[words[0]] = int(words[1])
                continue
            if line.strip() == "overrun":
                overruns += 1
                continue
            words = line.split()
            if columns is not None and len(words) != len(columns):
                continue  # a line cut short at the end of the log
            rows.append(words)
    if columns is None:
        raise Bad(f"{path}: no '# sample ...' header naming the columns (not written by run?)")
    if not rows:
        raise Bad(f"{path}: no samples")
    data = np.array(rows, dtype=float)
    return columns, data[:, 0].astype(np.int64), data, overruns, meta


def column(columns, data, name):
    if name not in columns:
        raise Bad(f"the samples have no column {name}")
    return data[:, columns.index(name)]


def run_ik(axisym, robot, xyz_m):
    """axisym ik --degrees --independent of each pose: (q [n, 3], ok [n])."""
    text = "x,y,z\n" + "\n".join(f"{x!r},{y!r},{z!r}" for x, y, z in xyz_m) + "\n"
    out = subprocess.run([axisym, "ik", "--robot", robot, "--degrees", "--independent"],
                         input=text, capture_output=True, text=True)
    if out.returncode not in (0, 1):
        raise Bad(f"axisym ik failed ({out.returncode}): {out.stderr.strip()}")
    lines = out.stdout.splitlines()
    head = lines[0].split(",")
    iq = [head.index(c) for c in ("q1", "q2", "q3")]
    ist = head.index("status")
    q = np.full((len(xyz_m), 3), np.nan)
    ok = np.zeros(len(xyz_m), dtype=bool)
    for k, line in enumerate(lines[1:]):
        w = line.split(",")
        ok[k] = w[ist] == "ok"
        if ok[k]:
            q[k] = [float(w[j]) for j in iq]
    if len(lines) - 1 != len(xyz_m):
        raise Bad(f"axisym ik gave {len(lines) - 1} rows for {len(xyz_m)} poses")
    return q, ok


def machine(ini_path, units):
    ini = Ini.read(ini_path)
    n = int(ini.require("KINS", "JOINTS"))
    if units is None:
        _, args = kinematics_args(ini)
        units = args.get("units") or ini.get("TRAJ", "LINEAR_UNITS", "mm")
    units = {"inches": "inch", "metre": "m", "meter": "m"}.get(units, units)
    if units not in METRES_PER_UNIT:
        raise Bad(f"unknown machine units {units!r} (mm, inch or m)")
    joints = []
    for j in range(n):
        sec = f"JOINT_{j}"
        joints.append({k: ini.require_float(sec, k)
                       for k in ("MIN_LIMIT", "MAX_LIMIT", "MAX_VELOCITY", "MAX_ACCELERATION")})
    period = ini.require_float("EMCMOT", "SERVO_PERIOD") * 1e-9
    return n, units, joints, period


def moving_average(x, k):
    """Means of k consecutive rows of x (len(x) - k + 1 of them)."""
    c = np.cumsum(np.vstack([np.zeros((1, x.shape[1])), x]), axis=0)
    return (c[k:] - c[:-k]) / k


def check(args):
    n, units, joints, T = machine(args.ini, args.units)
    columns, num, data, overruns, meta = read_samples(args.samples)
    q = np.stack([column(columns, data, f"joint.{j}.pos-cmd") for j in range(n)], axis=1)
    v = np.stack([column(columns, data, f"joint.{j}.vel-cmd") for j in range(n)], axis=1)
    xyz = np.stack([column(columns, data, f"axis.{a}.pos-cmd") for a in "xyz"], axis=1)
    report = {"samples": args.samples, "robot": args.robot, "ini": args.ini, "units": units,
              "servo_period_s": T, "count": int(len(num))}

    # (b) gaps: halsampler numbers only the samples that reached its FIFO, so
    # its numbers cannot show a loss; the servo-cycle counter column can,
    # and run's trailer gives the sampler's overrun count
    steps = np.diff(num)
    gaps = [[int(num[i]), int(num[i + 1])] for i in np.nonzero(steps != 1)[0]]
    cycle_gaps, lost = [], None
    cycles = np.arange(len(num), dtype=np.int64)  # consecutive, without the counter
    if "axisym-run-cycles.out" in columns:
        cycles = np.rint(column(columns, data, "axisym-run-cycles.out")).astype(np.int64)
        for i in np.nonzero(np.diff(cycles) != 1)[0]:
            cycle_gaps.append([int(num[i]), int(num[i + 1]), int(cycles[i + 1] - cycles[i] - 1)])
        lost = int(sum(g[2] for g in cycle_gaps))
    fifo_overruns = meta.get("overruns")
    report["gaps"] = {"first_sample": int(num[0]), "last_sample": int(num[-1]),
                      "gaps": gaps, "overrun_lines": overruns,
                      "servo_cycle_gaps": cycle_gaps, "servo_cycles_lost": lost,
                      "sampler_overruns": fifo_overruns}
    gaps_ok = (not gaps and overruns == 0 and not cycle_gaps
               and (fifo_overruns or 0) == 0)

    # the program's samples
    ik, ok = run_ik(args.axisym, args.robot, xyz * METRES_PER_UNIT[units])
    if "axisym-run.phase" in columns:
        running = np.nonzero(column(columns, data, "axisym-run.phase") >= 1)[0]
        if not len(running):
            raise Bad("the program never started (no sample has axisym-run.phase >= 1)")
        lo, hi, origin = int(running[0]), int(running[-1]) + 1, "axisym-run.phase >= 1"
    else:
        bad = np.nonzero(~ok)[0]
        lo, hi, origin = (int(bad[-1] + 1) if len(bad) else 0), len(num), "first solvable pose"
    if hi - lo < 10:
        raise Bad("fewer than 10 samples in the program's window")
    report["window"] = {"first_sample": int(num[lo]), "last_sample": int(num[hi - 1]),
                        "from": origin}

    # (a) IK, aligned; rows i in [lo+3, hi) whose three IK poses solve
    idx = np.arange(max(lo, 3), hi)
    solved = ok[idx - 1] & ok[idx - 2] & ok[idx - 3]
    unsolved = int((~solved).sum())
    # rows whose three poses are the three cycles before (no loss between)
    whole = cycles[idx] - cycles[idx - 3] == 3
    across = int((solved & ~whole).sum())
    idx = idx[solved & whole]
    fits = {}
    cubic = (ik[idx - 3] + 4 * ik[idx - 2] + ik[idx - 1]) / 6
    fits["cubic, 2-cycle delay: (ik[i-3] + 4 ik[i-2] + ik[i-1]) / 6"] = float(np.max(np.abs(q[idx] - cubic)))
    for d in range(4):
        fits[f"ik[i-{d}]"] = float(np.max(np.abs(q[idx] - ik[idx - d])))
    ik_err = fits["cubic, 2-cycle delay: (ik[i-3] + 4 ik[i-2] + ik[i-1]) / 6"]
    per_joint = np.max(np.abs(q[idx] - cubic), axis=0)
    report["ik"] = {"max_abs_deg": ik_err, "per_joint_deg": per_joint.tolist(),
                    "compared": int(len(idx)), "unsolved_poses_skipped": unsolved,
                    "skipped_across_lost_samples": across,
                    "alignments_deg": fits, "tolerance_deg": args.ik_tolerance,
                    "best": min(fits, key=fits.get)}
    ik_ok = len(idx) > 0 and ik_err <= args.ik_tolerance

    # (c) limits, (d) duration
    w = slice(lo, hi)
    moving = np.nonzero(np.any(np.diff(q[w], axis=0) != 0, axis=1))[0]
    if len(moving):
        m0, m1 = lo + int(moving[0]), lo + int(moving[-1]) + 1
        report["motion"] = {"first_sample": int(num[m0]), "last_sample": int(num[m1]),
                            "seconds": float((cycles[m1] - cycles[m0]) * T)}
    else:
        report["motion"] = {"first_sample": None, "last_sample": None, "seconds": 0.0}
    # acceleration: vel-cmd differences of consecutive cycles only
    dv = np.diff(v[w], axis=0)
    consecutive = np.diff(cycles[w]) == 1
    mean = moving_average(dv, 5) if len(dv) >= 5 else np.zeros((1, n))
    whole5 = moving_average(consecutive[:, None].astype(float), 5)[:, 0] == 1 if len(dv) >= 5 else [True]
    acc = mean[np.asarray(whole5, dtype=bool)] / T
    if not len(acc):
        acc = np.zeros((1, n))
    jr = []
    for j, lim in enumerate(joints):
        peak_v = float(np.max(np.abs(v[w, j])))
        peak_a = float(np.max(np.abs(acc[:, j])))
        qmin, qmax = float(np.min(q[w, j])), float(np.max(q[w, j]))
        jr.append({"joint": j, "peak_velocity": peak_v, "max_velocity": lim["MAX_VELOCITY"],
                   "velocity_ratio": peak_v / lim["MAX_VELOCITY"],
                   "peak_acceleration": peak_a, "max_acceleration": lim["MAX_ACCELERATION"],
                   "acceleration_ratio": peak_a / lim["MAX_ACCELERATION"],
                   "min_position": qmin, "max_position": qmax,
                   "min_limit": lim["MIN_LIMIT"], "max_limit": lim["MAX_LIMIT"],
                   "beyond_limit": max(0.0, lim["MIN_LIMIT"] - qmin, qmax - lim["MAX_LIMIT"])})
    report["joints"] = jr

    # expectations
    lines = []
    flag = lambda good: "ok" if good else "FAIL"  # noqa: E731
    alt = ", ".join(f"{k} {e:.2e}" for k, e in fits.items() if k.startswith("ik["))
    lines.append(f"ik      max |q - ik| = {ik_err:.3e} deg (per joint "
                 + " ".join(f"{e:.1e}" for e in per_joint)
                 + f") over {len(idx)} samples, cubic 2-cycle alignment; plain delays: {alt}"
                 + f"  [{flag(ik_ok)} <= {args.ik_tolerance:g}]")
    counted = ("no servo-cycle counter column" if lost is None else
               f"{len(cycle_gaps)} gaps in the servo-cycle counter ({lost} cycles lost)")
    lines.append(f"gaps    {counted}, sampler overruns {fifo_overruns}, {len(gaps)} gaps in "
                 f"halsampler's numbers {num[0]}..{num[-1]}  [{flag(gaps_ok)}]")
    expect_ok = True
    for r in jr:
        j = r["joint"]
        v_ok = r["velocity_ratio"] <= 1 + args.vel_tolerance
        a_ok = r["acceleration_ratio"] <= 1 + args.acc_tolerance
        p_ok = r["beyond_limit"] == 0.0
        if args.expect_within_limits:
            expect_ok &= v_ok and a_ok and p_ok
        tag = lambda good: ("  [ok]" if good else "  [FAIL]") if args.expect_within_limits else ""  # noqa: E731
        lines.append(f"vel j{j}  peak {r['peak_velocity']:.4f} = {r['velocity_ratio']:.3f} x MAX_VELOCITY "
                     f"{r['max_velocity']:g}{tag(v_ok)}")
        lines.append(f"acc j{j}  peak {r['peak_acceleration']:.2f} = {r['acceleration_ratio']:.3f} x "
                     f"MAX_ACCELERATION {r['max_acceleration']:g} (5-sample mean){tag(a_ok)}")
        past = f", {r['beyond_limit']:.4f} past the limit" if not p_ok else ""
        lines.append(f"pos j{j}  range [{r['min_position']:.4f}, {r['max_position']:.4f}] in limits "
                     f"[{r['min_limit']:g}, {r['max_limit']:g}]{past}{tag(p_ok)}")
    if args.expect_overspeed is not None:
        worst = max(jr, key=lambda r: r["velocity_ratio"])
        over_ok = worst["velocity_ratio"] >= args.expect_overspeed
        expect_ok &= over_ok
        lines.append(f"over    joint {worst['joint']} at {worst['velocity_ratio']:.3f} x its MAX_VELOCITY"
                     f"  [{flag(over_ok)} >= {args.expect_overspeed:g}]")
    mo = report["motion"]
    lines.append(f"motion  {mo['seconds']:.3f} s (samples {mo['first_sample']}..{mo['last_sample']})")
    passed = ik_ok and gaps_ok and expect_ok
    report["expect"] = {"within_limits": args.expect_within_limits,
                        "overspeed": args.expect_overspeed, "passed": passed}
    report["summary"] = lines
    return passed, report


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--samples", required=True)
    p.add_argument("--robot", required=True)
    p.add_argument("--ini", required=True)
    p.add_argument("--axisym", required=True)
    p.add_argument("--units", choices=["mm", "inch", "m"])
    e = p.add_mutually_exclusive_group()
    e.add_argument("--expect-within-limits", action="store_true")
    e.add_argument("--expect-overspeed", type=float, metavar="FACTOR")
    p.add_argument("--ik-tolerance", type=float, default=1e-5, help="degrees (1e-5)")
    p.add_argument("--vel-tolerance", type=float, default=0.01, help="fraction (0.01)")
    p.add_argument("--acc-tolerance", type=float, default=0.05, help="fraction (0.05)")
    p.add_argument("--json")
    args = p.parse_args()
    try:
        passed, report = check(args)
    except (Bad, IniError, OSError, ValueError) as err:
        print(f"check: {err}", file=sys.stderr)
        return 2
    for line in report["summary"]:
        print(line)
    print("check: " + ("passed" if passed else "FAILED"))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=2)
            f.write("\n")
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
