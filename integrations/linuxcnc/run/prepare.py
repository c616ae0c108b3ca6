#!/usr/bin/python3
"""Prepares `run`'s copy of a LinuxCNC configuration for a headless run.

    prepare.py COPY.ini DRIVER

edits the copied INI in place:
* `[DISPLAY] DISPLAY = DRIVER` (the headless driver instead of the GUI);
* `[KINS] KINEMATICS ... robot=FILE`: an absolute FILE outside the copy is
  copied into the copy's folder and named by its new absolute path, so that
  rtapi_app (which runs as an unprivileged user) can read it; a relative
  FILE (or a preset name) is left alone (`linuxcnc` starts rtapi_app in the
  INI's folder, which holds the copy's own file);
and prints the servo period, the kinematics module and the robot file (one
`name=value` a line) for `run`. Exit 2 with a message on a configuration
that it cannot run.
"""

import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lcncini import Ini, IniError, kinematics_args  # noqa: E402


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    path, driver = sys.argv[1], sys.argv[2]
    try:
        ini = Ini.read(path)
        ini.set("DISPLAY", "DISPLAY", driver)
        module, args = kinematics_args(ini)
        robot = args.get("robot", "")
        folder = os.path.dirname(os.path.abspath(path))
        if os.path.isabs(robot) and os.path.isfile(robot):
            if not os.path.abspath(robot).startswith(folder + os.sep):
                copy = os.path.join(folder, "run-robot-" + os.path.basename(robot))
                shutil.copyfile(robot, copy)
                os.chmod(copy, 0o644)
                line = ini.require("KINS", "KINEMATICS").replace(f"robot={robot}", f"robot={copy}")
                ini.set("KINS", "KINEMATICS", line)
                robot = copy
        elif robot and os.path.isfile(os.path.join(folder, robot)):
            robot = os.path.join(folder, robot)
        period = ini.require("EMCMOT", "SERVO_PERIOD")
        ini.write(path)
    except (OSError, IniError) as e:
        print(f"run: {e}", file=sys.stderr)
        return 2
    print(f"module={module}")
    print(f"robot={robot}")
    print(f"servo_period={period}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
