#!/usr/bin/python3
"""LinuxCNC end to end: configurations from `axisym linuxcnc config`, programs
from `axisym linuxcnc post`, run in real LinuxCNC and checked cycle by cycle.

    endtoend.py --axisym BIN --out DIR ROBOT.toml...

For each robot file (each with [drives] velocity, acceleration, position):
* `axisym linuxcnc config --robot ROBOT -o DIR/NAME/config` (--volume from
  VOLUME below: the programs' box about home);
* every program of PROGRAMS (programs/, written about home at 1200 0 0 mm),
  post-processed with `axisym linuxcnc post`, runs in LinuxCNC (run): it
  must complete with no error, its logged joints equal axisym's IK of its
  logged poses within 1e-5 deg, no sample lost, every joint within 1 % of
  its velocity limit and 5 % of its acceleration limit on every sample and
  inside its position range (check.py --expect-within-limits); its motion's
  duration is printed beside what `axisym trajectory --gcode` gives for the
  program as written under the same joint limits, and for overspeed.ngc
  (TIMED) it must be at most 1.5 times that;
* overspeed.ngc as written runs too, and some joint must run at 1.5 times
  its MAX_VELOCITY or more (check.py --expect-overspeed 1.5): LinuxCNC does
  not hold the joints' limits in world mode;
and on the first robot, on a copy of its configuration whose [JOINT_0]
MAX_LIMIT is -61 deg: softlimit.ngc (an arc that passes the limit mid-way,
both ends inside) is refused by `post` with exit 1 naming its line, and as
written LinuxCNC stops it with a soft-limit error.

Prints a table per run; writes DIR/summary.json. Exit 0 when everything held.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from lcncini import Ini  # noqa: E402

PROGRAMS = ["lines", "arcs", "helix", "rapids", "incremental", "inches", "overspeed"]
# the box the programs stay in (m, robot frame), with room to spare
VOLUME = "0.98,-0.22,-0.11,1.42,0.22,0.11"
TIME_FACTOR = 1.5
# the programs held to TIME_FACTOR: the overspeed program, which LinuxCNC
# runs at the joints' velocity limits; the others are printed (LinuxCNC's
# one acceleration limit per axis, for the whole volume, makes the short
# moves of the others slower than the joint-space optimum)
TIMED = {"overspeed"}


def sh(cmd, **kw):
    """Runs a command; its CompletedProcess (text)."""
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


class EndToEnd:
    def __init__(self, axisym, out):
        self.axisym, self.out = axisym, out
        self.failures, self.rows = [], []

    def fail(self, what):
        print(f"FAIL: {what}", flush=True)
        self.failures.append(what)

    def config(self, robot, folder):
        r = sh([self.axisym, "linuxcnc", "config", "--robot", robot, "-o", folder, "--volume", VOLUME])
        if r.returncode != 0:
            self.fail(f"linuxcnc config {robot}: exit {r.returncode}: {r.stderr.strip()}")
            return None
        print(r.stderr.strip(), flush=True)
        inis = [f for f in os.listdir(folder) if f.endswith(".ini")]
        return os.path.join(folder, inis[0])

    def post(self, ini, program, dest):
        r = sh([self.axisym, "linuxcnc", "post", "--config", ini, program, "-o", dest,
                "--report", dest + ".json"])
        return r

    def duration(self, robot, program):
        """`axisym trajectory --gcode` of the program as written (s)."""
        report = os.path.join(self.out, "trajectory-report.json")
        r = sh([self.axisym, "trajectory", "--robot", robot, "--gcode", program,
                "-o", os.devnull, "--report", report])
        if r.returncode != 0:
            self.fail(f"trajectory --gcode {program}: exit {r.returncode}: {r.stderr.strip()}")
            return None
        with open(report) as f:
            return json.load(f)["duration"]

    def run(self, ini, program, dest, robot, expect):
        """run + check.py; (run exit, result, check) or None."""
        rc = sh([os.path.join(HERE, "run"), ini, program, dest]).returncode
        samples = os.path.join(dest, "samples.txt")
        if not os.path.isfile(samples):
            self.fail(f"{dest}: run exited {rc} and logged nothing")
            return None
        check = sh(["/usr/bin/python3", os.path.join(HERE, "check.py"), "--samples", samples,
                    "--robot", robot, "--ini", ini, "--axisym", self.axisym,
                    "--json", os.path.join(dest, "check.json")] + expect)
        with open(os.path.join(dest, "result.json")) as f:
            result = json.load(f)
        with open(os.path.join(dest, "check.json")) as f:
            checked = json.load(f)
        return rc, check.returncode, check.stdout, result, checked

    def robot(self, robot_file, first):
        name = os.path.splitext(os.path.basename(robot_file))[0]
        base = os.path.join(self.out, name)
        shutil.rmtree(base, ignore_errors=True)
        os.makedirs(base)
        print(f"\n=== {name}", flush=True)
        ini = self.config(robot_file, os.path.join(base, "config"))
        if ini is None:
            return
        robot = os.path.join(base, "config", "robot.toml")
        for p in PROGRAMS:
            source = os.path.join(HERE, "programs", p + ".ngc")
            posted = os.path.join(base, "post", p + ".ngc")
            os.makedirs(os.path.dirname(posted), exist_ok=True)
            r = self.post(ini, source, posted)
            if r.returncode != 0:
                self.fail(f"{name}/{p}: post exited {r.returncode}: {r.stderr.strip()}")
                continue
            with open(posted + ".json") as f:
                estimated = json.load(f)["estimated_seconds"]
            ran = self.run(ini, posted, os.path.join(base, "run", p), robot, ["--expect-within-limits"])
            if ran is None:
                continue
            rc, crc, text, result, checked = ran
            optimal = self.duration(robot, source)
            self.row(name, p, "post", result, checked, optimal, estimated)
            if rc != 0 or not result["completed"] or result["errors"]:
                self.fail(f"{name}/{p}: did not complete cleanly: {result['errors']}")
            if crc != 0:
                self.fail(f"{name}/{p}: check.py exited {crc}:\n{text}")
            if p in TIMED and optimal is not None and checked["motion"]["seconds"] > TIME_FACTOR * optimal:
                self.fail(f"{name}/{p}: LinuxCNC took {checked['motion']['seconds']:.2f} s, "
                          f"more than {TIME_FACTOR} x {optimal:.2f} s (axisym trajectory --gcode)")
        # as written: LinuxCNC runs the joints past their limits
        source = os.path.join(HERE, "programs", "overspeed.ngc")
        ran = self.run(ini, source, os.path.join(base, "run", "overspeed-as-written"), robot,
                       ["--expect-overspeed", "1.5"])
        if ran is not None:
            rc, crc, text, result, checked = ran
            self.row(name, "overspeed", "as written", result, checked, None, None)
            if rc != 0 or crc != 0:
                self.fail(f"{name}/overspeed as written: run {rc}, check {crc} "
                          f"(expected to complete at >= 1.5 x a joint's MAX_VELOCITY):\n{text}")
        if first:
            self.softlimit(name, base, ini, robot)

    def softlimit(self, name, base, ini, robot):
        folder = os.path.join(base, "narrow")
        shutil.copytree(os.path.dirname(ini), folder)
        narrow = os.path.join(folder, os.path.basename(ini))
        conf = Ini.read(narrow)
        conf.set("JOINT_0", "MAX_LIMIT", "-61.0")
        conf.write(narrow)
        source = os.path.join(HERE, "programs", "softlimit.ngc")
        posted = os.path.join(folder, "softlimit-post.ngc")
        r = self.post(narrow, source, posted)
        print(f"post softlimit.ngc (JOINT_0 MAX_LIMIT -61): exit {r.returncode}: {r.stderr.strip()}")
        arc = next(k + 1 for k, l in enumerate(open(source)) if l.startswith("G3"))
        if r.returncode != 1 or f"line {arc}" not in r.stderr or os.path.exists(posted):
            self.fail(f"{name}/softlimit: post should refuse line {arc} with exit 1 and write nothing")
        ran = self.run(narrow, source, os.path.join(base, "run", "softlimit-as-written"), robot, [])
        if ran is not None:
            rc, crc, text, result, checked = ran
            self.row(name, "softlimit", "as written", result, checked, None, None)
            errors = " | ".join(result["errors"])
            print(f"LinuxCNC, softlimit.ngc as written: exit {rc}: {errors}")
            if rc != 1 or not re.search(r"soft limit", errors):
                self.fail(f"{name}/softlimit as written: expected LinuxCNC's soft-limit error, got exit {rc}: {errors}")

    def row(self, robot, program, how, result, checked, optimal, estimated):
        v = max(j["velocity_ratio"] for j in checked["joints"])
        a = max(j["acceleration_ratio"] for j in checked["joints"])
        seconds = checked["motion"]["seconds"]
        row = {
            "robot": robot, "program": program, "how": how, "completed": result["completed"],
            "ik_max_deg": checked["ik"]["max_abs_deg"],
            "samples_lost": checked["gaps"]["servo_cycles_lost"],
            "peak_velocity_ratio": v, "peak_acceleration_ratio": a,
            "linuxcnc_seconds": seconds, "trajectory_seconds": optimal,
            "post_estimate_seconds": estimated,
            "first_error": result["errors"][0] if result["errors"] else "",
        }
        self.rows.append(row)
        ratio = f"{seconds / optimal:.2f}" if optimal else "-"
        print(f"{robot} {program} ({how}): completed {result['completed']}, IK {row['ik_max_deg']:.1e} deg, "
              f"lost {row['samples_lost']}, vel {v:.3f}, acc {a:.3f}, LinuxCNC {seconds:.2f} s, "
              f"trajectory {optimal if optimal is None else round(optimal, 2)} s (x{ratio}), "
              f"post's estimate {estimated if estimated is None else round(estimated, 2)} s", flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--axisym", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("robots", nargs="+")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    e = EndToEnd(os.path.abspath(args.axisym), os.path.abspath(args.out))
    started = time.time()
    for k, r in enumerate(args.robots):
        e.robot(os.path.abspath(r), k == 0)
    print("\n| robot | program | run | completed | IK max deg | samples lost | peak vel / limit | "
          "peak acc / limit | LinuxCNC s | trajectory --gcode s | ratio | first error |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in e.rows:
        t = r["trajectory_seconds"]
        ratio = "-" if t is None else f"{r['linuxcnc_seconds'] / t:.2f}"
        tt = "-" if t is None else f"{t:.2f}"
        print(f"| {r['robot']} | {r['program']} | {r['how']} | {'yes' if r['completed'] else 'no'} | "
              f"{r['ik_max_deg']:.1e} | {r['samples_lost']} | {r['peak_velocity_ratio']:.3f} | "
              f"{r['peak_acceleration_ratio']:.3f} | {r['linuxcnc_seconds']:.2f} | "
              f"{tt} | {ratio} | "
              f"{r['first_error']} |")
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump({"rows": e.rows, "failures": e.failures, "seconds": time.time() - started}, f, indent=2)
    print(f"\nendtoend: {len(e.rows)} runs in {time.time() - started:.0f} s; "
          + ("every expectation held" if not e.failures else f"{len(e.failures)} FAILED"))
    return 1 if e.failures else 0


if __name__ == "__main__":
    sys.exit(main())
