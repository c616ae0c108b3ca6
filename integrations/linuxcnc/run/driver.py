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
                      sampler's sample number at AUTO_RUN and at idle
     motion_start_sample, motion_end_sample
                      first and last logged sample where a joint's pos-cmd
                      differs from the previous sample's
     samples, overruns, columns, sampler_depth, servo_period_ns, ...
"""

import json
import os
import signal
import subprocess
import sys
import time

import linuxcnc

# Every column of samples.txt after the sample number, in order; (pin, type).
COLUMNS = (
    [(f"joint.{n}.pos-cmd", "f") for n in range(3)]
    + [(f"axis.{a}.pos-cmd", "f") for a in "xyz"]
    + [(f"joint.{n}.vel-cmd", "f") for n in range(3)]
    + [("motion.program-line", "s"), ("motion.motion-type", "s")]
)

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


def signal_of(pin):
    """The signal a pin is linked to, or None (`halcmd -s show pin`)."""
    for line in halcmd("show", "pin", pin).splitlines():
        words = line.split()
        # owner type dir value name [<==|==>|<=> signal]
        if len(words) >= 5 and words[4] == pin:
            return words[6] if len(words) >= 7 else None
    raise RuntimeError(f"HAL has no pin {pin}")


class Run:
    def __init__(self, ini, program, out, timeout, depth):
        self.ini_path = ini
        self.program = program
        self.out = out
        self.timeout = timeout
        self.depth = depth
        self.messages = []
        self.notes = []
        self.result = {"program": program, "completed": False, "errors": [], "messages": []}
        self.sampler = None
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
            kind, text = e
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
        cfg = "".join(t for _, t in COLUMNS)
        halcmd("loadrt", "sampler", f"depth={self.depth}", f"cfg={cfg}")
        halcmd("addf", "sampler.0", "servo-thread")
        for m, (pin, _) in enumerate(COLUMNS):
            sig = signal_of(pin) or f"axisym-run.{pin}"
            halcmd("net", sig, pin, f"sampler.0.pin.{m}")
        with open(self.samples_path, "w") as f:
            f.write("# sample " + " ".join(p for p, _ in COLUMNS) + "\n")
        self.samples_file = open(self.samples_path, "a")
        self.sampler = subprocess.Popen(["halsampler", "-t", "-c", "0"], stdout=self.samples_file)

    def sample_num(self):
        return int(halcmd("getp", "sampler.0.sample-num").split()[0])

    def stop_sampler(self):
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
        self.result["program_start_sample"] = self.sample_num()
        self.mark("program_started")
        t0 = time.monotonic()
        c.auto(linuxcnc.AUTO_RUN, 0)
        c.wait_complete()
        idle = self.wait("the interpreter to go idle",
                         lambda s: s.interp_state == linuxcnc.INTERP_IDLE, self.timeout)
        self.result["program_seconds"] = round(time.monotonic() - t0, 3)
        self.mark("program_ended")
        self.result["program_end_sample"] = self.sample_num()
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
        if os.path.exists(self.samples_path):
            # a trailer for check.py: where the program ran
            with open(self.samples_path, "a") as f:
                for key in ("program_start_sample", "program_end_sample"):
                    if self.result.get(key) is not None:
                        f.write(f"# {key} {self.result[key]}\n")
        self.result.update(motion_span(self.samples_path,
                                       self.result.get("program_start_sample"),
                                       self.result.get("program_end_sample")))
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


def motion_span(path, start, end):
    """Samples logged, gaps in their numbers, and the first/last sample from
    `start` to `end` (the program's) where a joint's pos-cmd changes."""
    n = 0
    first = last = None
    prev = None
    gaps = 0
    prev_num = None
    try:
        with open(path) as f:
            for line in f:
                if line.startswith("#"):
                    continue
                w = line.split()
                if len(w) != 1 + len(COLUMNS):
                    continue
                n += 1
                num = int(w[0])
                if prev_num is not None and num != prev_num + 1:
                    gaps += 1
                prev_num = num
                q = w[1:4]
                inside = start is not None and end is not None and start < num <= end
                if prev is not None and q != prev and inside:
                    if first is None:
                        first = num - 1
                    last = num
                prev = q
    except FileNotFoundError:
        pass
    return {"samples": n, "sample_gaps": gaps,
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
