#!/usr/bin/env python3
"""The sph README's case-key table, from `cmdsolve --help-plugin sph`.

  tools/sph-validation/case_keys_table.py build/bin/cmdsolve            prints the table
  tools/sph-validation/case_keys_table.py build/bin/cmdsolve --check README.md
      exits 1 when README.md's table (between the markers) differs from the help

The help is the one source of the keys, their types, defaults and meanings;
the README carries a copy between `<!-- case-keys: begin -->` and
`<!-- case-keys: end -->`, which this script writes and ctest checks.
"""
import re
import subprocess
import sys

BEGIN, END = "<!-- case-keys: begin -->", "<!-- case-keys: end -->"


def table(cmdsolve):
    out = subprocess.run([cmdsolve, "--help-plugin", "sph"], check=True, capture_output=True, text=True).stdout
    rows, key = [], None
    for line in out.splitlines():
        m = re.match(r"^    (\S+) <([^>]+)> \(([^)]*)\)$", line)
        if m:
            key = list(m.groups()) + [""]
            rows.append(key)
        elif key is not None and line.startswith("        "):
            key[3] = (key[3] + " " + line.strip()).strip()
    lines = ["| key | type | default | meaning |", "| --- | --- | --- | --- |"]
    for name, kind, default, meaning in rows:
        section, _, k = name.rpartition(".")
        section = section.replace(".*", ".GROUP")
        d = default[len("default "):] if default.startswith("default ") else "—"
        meaning = meaning.replace("|", "\\|")
        lines.append(f"| `[{section}] {k}` | {kind} | `{d}` | {meaning} |" if d != "—"
                     else f"| `[{section}] {k}` | {kind} | — | {meaning} |")
    return "\n".join(lines) + "\n"


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    t = table(sys.argv[1])
    if len(sys.argv) == 4 and sys.argv[2] == "--check":
        text = open(sys.argv[3], encoding="utf-8").read()
        m = re.search(re.escape(BEGIN) + r"\n(.*?)" + re.escape(END), text, re.S)
        if not m:
            sys.exit(f"{sys.argv[3]}: no {BEGIN} ... {END} section")
        if m.group(1) != t:
            sys.exit(f"{sys.argv[3]}: the case-key table differs from `cmdsolve --help-plugin sph`; "
                     f"rewrite it with {sys.argv[0]} {sys.argv[1]} --write {sys.argv[3]}")
        return
    if len(sys.argv) == 4 and sys.argv[2] == "--write":
        path = sys.argv[3]
        text = open(path, encoding="utf-8").read()
        new, n = re.subn(re.escape(BEGIN) + r"\n.*?" + re.escape(END), lambda _: BEGIN + "\n" + t + END, text, flags=re.S)
        if n != 1:
            sys.exit(f"{path}: no {BEGIN} ... {END} section")
        open(path, "w", encoding="utf-8").write(new)
        return
    sys.stdout.write(t)


if __name__ == "__main__":
    main()
