#!/usr/bin/python3
"""Headless LinuxCNC "display": runs one program and records what happened.

`run` puts this script in a copy of the configuration as `[DISPLAY] DISPLAY`,
so `linuxcnc` starts it (with `-ini INIFILE`) once task, motion and HAL are
up, and shuts everything down when it exits. It must be Debian's
/usr/bin/python3: the `linuxcnc` module exists only there.

It reads its job from the environment (set by `run`):
  AXISYM_RUN_PROGRAM   the G-code file (absolute path)
  AXISYM_RUN_OUT       the output folder: samples.txt, result.json
  AXISYM_RUN_TIMEOUT   seconds the program may take (default 300)
  AXISYM_RUN_DEPTH     the sampler FIFO's depth in samples (default 60000)
  AXISYM_RUN_STALL     a self-test of the gap check: halsampler is stopped
                       (SIGSTOP) for this many seconds, 0.5 s into the
                       program; with a shallow FIFO, samples are lost

and does:
1. loads HAL's `sampler` on the servo thread, logging every servo cycle the
   pins of COLUMNS (each linked to the signal it already has, if any),
   copied by `halsampler -t` (sample numbers first) into samples.txt;
2. estop reset, machine on, home all, MODE_AUTO, program_open, AUTO_RUN;
3. waits for the interpreter to go idle (or the timeout: then aborts),
   keeping every error-channel message;
4. E-stop, drains the FIFO, stops halsampler, writes result.json:
     completed        the interpreter went idle before the timeout, no error
                      message came, and the machine was still on
     errors           error-channel texts of kind NML_ERROR/OPERATOR_ERROR
     messages         every error-channel message, [kind, text]
     program_seconds  wall time from AUTO_RUN to the interpreter idle
     program_start_sample, program_end_sample
                      the first and last sample of the program (phase 1)
     motion_start_sample, motion_end_sample
                      the first and last sample from the program's start on
                      where a joint's pos-cmd differs from the previous one
     overruns         samples lost to a full FIFO (sampler.0.overruns)
     samples, columns, sampler_depth, timeline (epoch seconds), ...
"""

import json
import os
import signal
import subprocess
import sys
import time

import hal
import linuxcnc

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lcncini import Ini  # noqa: E402

# Every column of samples.txt after the sample number, in order; (pin, type).
COLUMNS = (
    [(f"joint.{n}.pos-cmd", "f") for n in range(3)]
    + [(f"axis.{a}.pos-cmd", "f") for a in "xyz"]
    + [(f"joint.{n}.vel-cmd", "f") for n in range(3)]
    + [("motion.program-line", "s"), ("motion.motion-type", "s")]
    + [("axisym-run.phase", "s"), ("axisym-run-cycles.out", "f")]
)
# axisym-run-cycles.out counts the servo thread's cycles (HAL's integ, run
# just before the sampler, adds 1 each cycle): halsampler's own sample
# numbers count only the samples that reached the FIFO, so they cannot show
# samples lost to a full FIFO; this column can.
# axisym-run.phase, set by this driver: 0 before AUTO_RUN, 1 from AUTO_RUN to
# the interpreter idle, 2 after (the samples of the program: phase >= 1)

ERROR_KINDS = {linuxcnc.NML_ERROR: "error", linuxcnc.OPERATOR_ERROR: "error",
               linuxcnc.NML_TEXT: "text", linuxcnc.OPERATOR_TEXT: "text",
               linuxcnc.NML_DISPLAY: "display", linuxcnc.OPERATOR_DISPLAY: "display"}


def log(*words):
    print("driver:", *words, file=sys.stderr, flush=True)


def halcmd(*args):
    out = subprocess.run(["halcmd", "-s", *args], capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"halcmd {' '.join(args)}: {out.stderr.strip() or out.stdout.strip()}")
    return out.stdout


def halcmd_file(lines):
    """Runs HAL commands in one halcmd (one process for them all)."""
    out = subprocess.run(["halcmd", "-s", "-f"], input="\n".join(lines) + "\n",
                         capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"halcmd: {out.stderr.strip() or out.stdout.strip()}")


def signals_of(pins):
    """{pin: the signal it is linked to, or None} (one `halcmd -s show pin`)."""
    found = {}
    for line in halcmd("show", "pin").splitlines():
        words = line.split()
        # owner type dir value name [<==|==>|<=> signal]
        if len(words) >= 5 and words[4] in pins:
            found[words[4]] = words[6] if len(words) >= 7 else None
    missing = [p for p in pins if p not in found]
    if missing:
        raise RuntimeError(f"HAL has no pin {', '.join(missing)}")
    return found


class Run:
    def __init__(self, ini, program, out, timeout, depth):
        self.ini_path = ini
        self.ini = Ini.read(ini)
        self.program = program
        self.out = out
        self.timeout = timeout
        self.depth = depth
        self.messages = []
        self.notes = []
        self.result = {"program": program, "completed": False, "errors": [], "messages": []}
        self.sampler = None
        self.staller = None
        self.stat = linuxcnc.stat()
        self.cmd = linuxcnc.command()
        self.err = linuxcnc.error_channel()
        self.samples_path = os.path.join(out, "samples.txt")
        self.timeline = {"driver_started": time.time()}

    def mark(self, what):
        self.timeline[what] = time.time()

    # -- error channel ------------------------------------------------------
    def drain(self):
        while True:
            e = self.err.poll()
            if not e:
                return
            kind, text = e[0], e[1].strip()
            name = ERROR_KINDS.get(kind, str(kind))
            log(f"{name}: {text}")
            self.messages.append([name, text])

    def wait(self, what, ok, timeout):
        end = time.monotonic() + timeout
        while True:
            self.stat.poll()
            self.drain()
            if ok(self.stat):
                return True
            if time.monotonic() > end:
                self.notes.append(f"timed out after {timeout} s waiting for {what}")
                log(self.notes[-1])
                return False
            time.sleep(0.01)

    # -- sampler ------------------------------------------------------------
    def start_sampler(self):
        self.comp = hal.component("axisym-run")
        self.comp.newpin("phase", hal.HAL_S32, hal.HAL_OUT)
        self.comp.ready()
        period_ns = float(self.ini.require("EMCMOT", "SERVO_PERIOD"))
        ours = ("axisym-run.", "axisym-run-cycles.")
        sigs = signals_of([p for p, _ in COLUMNS if not p.startswith(ours)])
        cfg = "".join(t for _, t in COLUMNS)
        halcmd_file(["loadrt integ names=axisym-run-cycles",
                     f"setp axisym-run-cycles.in {1e9 / period_ns!r}",
                     f"loadrt sampler depth={self.depth} cfg={cfg}"]
                    + [f"net {sigs.get(pin) or 'run-' + pin} {pin} sampler.0.pin.{m}"
                       for m, (pin, _) in enumerate(COLUMNS)])
        with open(self.samples_path, "w") as f:
            f.write("# sample " + " ".join(p for p, _ in COLUMNS) + "\n")
        self.samples_file = open(self.samples_path, "a")
        self.sampler = subprocess.Popen(["halsampler", "-t", "-c", "0"], stdout=self.samples_file)
        # sampling starts once every pin is linked and halsampler reads; the
        # counter runs first, so each sample holds its own cycle's count
        halcmd_file(["addf axisym-run-cycles servo-thread", "addf sampler.0 servo-thread"])

    def stop_sampler(self):
        if self.staller is not None:
            self.staller.wait()
        if self.sampler is None:
            return
        try:
            halcmd("setp", "sampler.0.enable", "0")
            end = time.monotonic() + 20
            while int(halcmd("getp", "sampler.0.curr-depth").split()[0]) > 0:
                if time.monotonic() > end:
                    self.notes.append("the sampler FIFO did not drain in 20 s")
                    break
                time.sleep(0.05)
            time.sleep(0.2)  # halsampler prints what it has read
            self.result["overruns"] = int(halcmd("getp", "sampler.0.overruns").split()[0])
        finally:
            self.sampler.send_signal(signal.SIGINT)
            try:
                self.sampler.wait(5)
            except subprocess.TimeoutExpired:
                self.sampler.kill()
                self.sampler.wait()
            self.samples_file.close()
            self.sampler = None
            self.comp.exit()
            if "overruns" in self.result:
                # a trailer for check.py: samples the full FIFO lost
                with open(self.samples_path, "a") as f:
                    f.write(f"# overruns {self.result['overruns']}\n")

    # -- the run ------------------------------------------------------------
    def go(self):
        s, c = self.stat, self.cmd
        self.start_sampler()
        self.mark("sampler_started")
        self.wait("task", lambda s: True, 10)
        self.result["joints"] = s.joints
        c.state(linuxcnc.STATE_ESTOP_RESET)
        c.wait_complete()
        c.state(linuxcnc.STATE_ON)
        c.wait_complete()
        if not self.wait("machine on", lambda s: s.task_state == linuxcnc.STATE_ON, 10):
            return
        self.mark("machine_on")
        c.home(-1)
        c.wait_complete()
        if not self.wait("homing", lambda s: all(s.homed[: s.joints]), 60):
            return
        self.mark("homed")
        c.mode(linuxcnc.MODE_AUTO)
        c.wait_complete()
        if not self.wait("MODE_AUTO", lambda s: s.task_mode == linuxcnc.MODE_AUTO, 10):
            return
        c.program_open(self.program)
        c.wait_complete()
        self.drain()
        if any(k == "error" for k, _ in self.messages):
            self.notes.append("program_open failed")
            return
        self.comp["phase"] = 1
        self.mark("program_started")
        t0 = time.monotonic()
        c.auto(linuxcnc.AUTO_RUN, 0)
        serial = c.serial
        stall = float(os.environ.get("AXISYM_RUN_STALL", "0"))
        if stall > 0:
            # a process of its own: the linuxcnc module may hold the GIL
            self.result["sampler_stalled_seconds"] = stall
            pid = self.sampler.pid
            self.staller = subprocess.Popen(
                ["sh", "-c", f"sleep 0.5; kill -STOP {pid}; sleep {stall}; kill -CONT {pid}"])
        # (not wait_complete: after AUTO_RUN it blocked, holding the GIL, for
        # about the whole program, and the error channel waited meanwhile)
        self.wait("task to take AUTO_RUN", lambda s: s.echo_serial_number >= serial, 10)
        idle = self.wait("the interpreter to go idle",
                         lambda s: s.interp_state == linuxcnc.INTERP_IDLE, self.timeout)
        self.result["program_seconds"] = round(time.monotonic() - t0, 3)
        self.comp["phase"] = 2
        self.mark("program_ended")
        if not idle:
            c.abort()
            c.wait_complete()
        time.sleep(0.3)  # late messages (a limit after the last line)
        self.stat.poll()
        self.drain()
        self.result["timed_out"] = not idle
        self.result["machine_on_at_end"] = s.task_state == linuxcnc.STATE_ON
        self.result["completed"] = (idle and s.task_state == linuxcnc.STATE_ON
                                    and not any(k == "error" for k, _ in self.messages))

    def finish(self):
        try:
            self.cmd.state(linuxcnc.STATE_ESTOP)
            self.cmd.wait_complete()
        except Exception as e:  # noqa: BLE001 - best effort on the way out
            self.notes.append(f"E-stop: {e}")
        self.drain()
        try:
            self.stop_sampler()
        except Exception as e:  # noqa: BLE001
            self.notes.append(f"stopping the sampler: {e}")
        self.result.update(motion_span(self.samples_path))
        self.result["columns"] = ["sample"] + [p for p, _ in COLUMNS]
        self.result["sampler_depth"] = self.depth
        self.result["messages"] = self.messages
        self.result["errors"] = [t for k, t in self.messages if k == "error"]
        self.result["notes"] = self.notes
        if self.notes:
            self.result["completed"] = False
        self.mark("driver_finished")
        self.result["timeline"] = self.timeline
        with open(os.path.join(self.out, "result.json"), "w") as f:
            json.dump(self.result, f, indent=2)
            f.write("\n")


def motion_span(path):
    """Samples logged, servo cycles lost between them (the cycle counter),
    the program's first/last sample (phase 1), and the first/last sample from
    its start where a joint's pos-cmd changes."""
    n = lost = 0
    first = last = start = end = prev = prev_cycle = None
    try:
        with open(path) as f:
            for line in f:
                w = line.split()
                if line.startswith("#") or len(w) != 1 + len(COLUMNS):
                    continue
                n += 1
                num, q, phase, cycle = int(w[0]), w[1:4], int(w[-2]), round(float(w[-1]))
                if prev_cycle is not None and cycle != prev_cycle + 1:
                    lost += cycle - prev_cycle - 1
                prev_cycle = cycle
                if phase == 1:
                    start = num if start is None else start
                    end = num
                if phase >= 1 and prev is not None and q != prev:
                    first = num - 1 if first is None else first
                    last = num
                prev = q
    except FileNotFoundError:
        pass
    return {"samples": n, "servo_cycles_lost": lost,
            "program_start_sample": start, "program_end_sample": end,
            "motion_start_sample": first, "motion_end_sample": last}


def main():
    ini = sys.argv[sys.argv.index("-ini") + 1] if "-ini" in sys.argv else None
    run = Run(ini, os.environ["AXISYM_RUN_PROGRAM"], os.environ["AXISYM_RUN_OUT"],
              float(os.environ.get("AXISYM_RUN_TIMEOUT", "300")),
              int(os.environ.get("AXISYM_RUN_DEPTH", "60000")))
    try:
        run.go()
    except Exception as e:  # noqa: BLE001 - recorded, then the run shuts down
        run.notes.append(f"driver: {type(e).__name__}: {e}")
        log(run.notes[-1])
    finally:
        run.finish()
    return 0


if __name__ == "__main__":
    sys.exit(main())
