"""Reads and edits LinuxCNC INI files, as LinuxCNC's own inifile reader does.

A LinuxCNC INI file has `[SECTION]` headers and `KEY = VALUE` lines; a key
may repeat (`[HAL] HALFILE`, one per file, in order); `#` and `;` start a
comment line. Python's configparser would reject the repeats and drop the
comments, so this module keeps the file as lines:

    ini = Ini.read("machine.ini")
    ini.get("JOINT_0", "MAX_VELOCITY")        # the first value, or None
    ini.get_all("HAL", "HALFILE")              # every value, in order
    ini.set("DISPLAY", "DISPLAY", "/tmp/driver.py")
    ini.add("HAL", "HALFILE", "extra.hal")     # after the section's last HALFILE
    ini.write("copy.ini")

Used by `run` (to prepare the copy of a configuration that it runs) and by
`check.py` (to read the joints' limits). Plain Python, no dependency.
"""

import re

_SECTION = re.compile(r"^\s*\[([^\]]+)\]\s*$")
_ENTRY = re.compile(r"^\s*([^=#;\s][^=]*?)\s*=\s*(.*?)\s*$")


class IniError(Exception):
    """A missing or malformed entry that the caller needs."""


class Ini:
    """The lines of an INI file, with the section and key of each entry."""

    def __init__(self, lines, path="<ini>"):
        self.path = path
        self.lines = list(lines)

    @classmethod
    def read(cls, path):
        with open(path, encoding="utf-8") as f:
            return cls(f.read().splitlines(), path)

    def write(self, path):
        with open(path, "w", encoding="utf-8") as f:
            f.write("\n".join(self.lines) + "\n")

    def _entries(self):
        """(line index, section, key, value) of every entry."""
        section = None
        for i, line in enumerate(self.lines):
            m = _SECTION.match(line)
            if m:
                section = m.group(1).strip()
                continue
            m = _ENTRY.match(line)
            if m and section is not None:
                yield i, section, m.group(1), m.group(2)

    def sections(self):
        out = []
        for line in self.lines:
            m = _SECTION.match(line)
            if m and m.group(1).strip() not in out:
                out.append(m.group(1).strip())
        return out

    def get_all(self, section, key):
        return [v for _, s, k, v in self._entries() if s == section and k == key]

    def get(self, section, key, default=None):
        values = self.get_all(section, key)
        return values[0] if values else default

    def require(self, section, key):
        value = self.get(section, key)
        if value is None or value == "":
            raise IniError(f"{self.path}: [{section}] {key} is missing")
        return value

    def require_float(self, section, key):
        value = self.require(section, key)
        try:
            return float(value)
        except ValueError:
            raise IniError(f"{self.path}: [{section}] {key} = {value!r} is not a number") from None

    def set(self, section, key, value):
        """Replaces the first entry's value (drops later repeats); adds it if absent."""
        found = [i for i, s, k, _ in self._entries() if s == section and k == key]
        if not found:
            self.add(section, key, value)
            return
        self.lines[found[0]] = f"{key} = {value}"
        for i in reversed(found[1:]):
            del self.lines[i]

    def add(self, section, key, value):
        """Adds an entry after the section's last entry of that key (or at the
        section's end); creates the section at the file's end if absent."""
        entries = list(self._entries())
        same = [i for i, s, k, _ in entries if s == section and k == key]
        if same:
            self.lines.insert(same[-1] + 1, f"{key} = {value}")
            return
        start = None
        for i, line in enumerate(self.lines):
            m = _SECTION.match(line)
            if m:
                if start is not None:
                    break
                if m.group(1).strip() == section:
                    start = i
        if start is None:
            self.lines += ["", f"[{section}]", f"{key} = {value}"]
            return
        in_section = [i for i, s, _, _ in entries if s == section]
        at = (in_section[-1] if in_section else start) + 1
        self.lines.insert(at, f"{key} = {value}")


def kinematics_args(ini):
    """The `[KINS] KINEMATICS` line as (module, {name: value})."""
    words = ini.require("KINS", "KINEMATICS").split()
    args = {}
    for w in words[1:]:
        if "=" in w:
            name, value = w.split("=", 1)
            args[name] = value
    return words[0], args
