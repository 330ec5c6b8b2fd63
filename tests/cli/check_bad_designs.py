#!/usr/bin/env python3
"""Bad design files and options make `condor run` exit 2 with one stderr line that names the key
and the value, and leave an earlier run's results in the output folder byte for byte intact.

usage: check_bad_designs.py CONDOR CAVITY.stl L0_UM WORKDIR
"""

import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import condor_outputs as co  # noqa: E402

GOOD = """name = "bad-design-test"
units = "mm"
[geometry]
cavity = "{cavity}"
[tissue]
delta = 0.5
[lattice]
l0_um = {l0}
[scoring]
axis = [1, 0, 0]
"""

# (what to replace, replacement, words the error line must contain)
CASES = [
    ("delta = 0.5", "delta = 1.5", ["tissue.delta", "1.5"]),
    ("delta = 0.5", "delta = \"lots\"", ["tissue.delta", "lots"]),
    ("delta = 0.5", "delta = 0.5\ncolour = 3", ["tissue.colour"]),
    ("axis = [1, 0, 0]", "axis = [0, 0, 0]", ["scoring.axis", "0, 0, 0"]),
    ("l0_um = {l0}", "l0_um = -100", ["lattice.l0_um", "-100"]),
    ("cavity = \"{cavity}\"", "cavity = \"nowhere.stl\"", ["geometry.cavity", "nowhere.stl"]),
    ("[tissue]", "[tissue\n", ["line"]),
]


def main():
    condor, cavity, l0, work = sys.argv[1:5]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    good_text = GOOD.format(cavity=cavity, l0=l0)
    good = os.path.join(work, "good.toml")
    with open(good, "w") as f:
        f.write(good_text)
    out = os.path.join(work, "out")
    p = subprocess.run([condor, "run", good, "--out", out], capture_output=True, text=True, timeout=600)
    co.require(p.returncode == 0, f"good design failed: {p.stderr}")
    before = co.snapshot(out)
    co.require("summary.json" in before and "cells.vtu" in before, "good run wrote no results")

    runs = []
    for old, new, words in CASES:
        old = old.format(cavity=cavity, l0=l0)
        co.require(old in good_text, f"test bug: {old!r} not in the good design")
        path = os.path.join(work, f"bad{len(runs)}.toml")
        with open(path, "w") as f:
            f.write(good_text.replace(old, new))
        runs.append(([condor, "run", path, "--out", out], words + [os.path.basename(path)]))
    runs.append(([condor, "run", good, "--out", out, "--delta", "2"], ["--delta", "2"]))
    runs.append(([condor, "run", good, "--out", out, "--l0", "0"], ["--l0", "0"]))
    runs.append(([condor, "run", good, "--out", out, "--preset", "warp"], ["warp"]))
    runs.append(([condor, "run", good, "--out", out, "--resume", os.path.join(work, "none.vtu")],
                 ["none.vtu"]))

    for cmd, words in runs:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        lines = [l for l in p.stderr.splitlines() if l.strip()]
        co.require(p.returncode == 2, f"{' '.join(cmd[2:])}: exit {p.returncode}, expected 2; stderr {p.stderr!r}")
        co.require(len(lines) == 1, f"{' '.join(cmd[2:])}: expected one stderr line, got {lines}")
        for w in words:
            co.require(w in lines[0], f"{' '.join(cmd[2:])}: {w!r} not in {lines[0]!r}")
        co.require(co.snapshot(out) == before, f"{' '.join(cmd[2:])}: earlier results changed")
        print(f"ok: {lines[0]}")


if __name__ == "__main__":
    try:
        main()
    except co.CheckFailed as e:
        print(f"FAIL: {e}", file=sys.stderr)
        sys.exit(1)
