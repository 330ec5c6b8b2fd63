#!/usr/bin/env python3
"""End-to-end timings of `condor run`: wall, CPU, peak memory and time per stage.

Runs each case N times; with two binaries (--old and --new) their runs alternate (old, new, new,
old, ...) so that a change in the machine's load hits both alike. Prints medians per binary and
case, the stages' times, the machine (CPU model, instruction sets, the sweep kernel forced or
not) and the load average before and after every run.

    scripts/bench_run.py --new build/release/condor [--old /tmp/condor-old] [-n 5]
        [--case pillar] [--case pillar-l0-200] [--case well-24] [--isa native --isa avx2]
        [--threads 1 --threads 2] [--json results.json]
    scripts/bench_run.py --growth [--threads 1 --threads 2] [-n 1]

Cases: pillar (the sample pillar design, 59,871 cells), pillar-l0-200 (the same at --l0 200,
8,001 cells: the coarse preview), pillar-10k and pillar-100k (the pillar at --l0 181 and 84:
10,011 and 100,219 cells), well-24 (859,423 cells: minutes per run), well-24-l0-200 (109,823
cells). Default: pillar and pillar-l0-200. --growth runs pillar-10k, pillar-100k and well-24 at
--threads 1 and 2 (unless --threads is given) and prints, per stage, the time per 1,000 cells
and the speed-up from 1 to 2 threads: how each stage's cost grows with the cells and whether it
uses both cores. --isa native lets the binary pick its sweep kernel; avx2 / sse2 / avx512 force
it through CONDOR_SWEEP_ISA. --threads N passes `--threads N` to condor (default: its own, all
cores).

Stage times come from the `--progress` lines (each stamped when it arrives on stderr: a stage
lasts from its first line to the first line of the next stage), and also from summary.json's
`timings` object when the binary writes one. A stage that repeats (several anneal runs) is summed.
A binary with libcondor_core.so beside it (a copy of an old build: its executable and its
libcondor_*.so files in one folder) runs with LD_LIBRARY_PATH set to that folder, so that it
uses its own libraries, not those of the build folder its RUNPATH names.
CPU time is user + sys of the child (wait4), peak RSS its maxrss. The peak RSS per stage is the
rise of the process's high-water mark (VmHWM in /proc/<pid>/status, read as each stage's first
line arrives) while that stage ran: the stage that set the run's peak shows it as its "peak"
column; the others show the high-water mark reached by their end.
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent
CASES = {
    "pillar": ["share/designs/pillar/pillar.toml"],
    "pillar-l0-200": ["share/designs/pillar/pillar.toml", "--l0", "200"],
    "pillar-10k": ["share/designs/pillar/pillar.toml", "--l0", "181"],
    "pillar-100k": ["share/designs/pillar/pillar.toml", "--l0", "84"],
    "well-24": ["share/designs/well-24/well-24.toml"],
    "well-24-l0-200": ["share/designs/well-24/well-24.toml", "--l0", "200"],
}
GROWTH_CASES = ["pillar-10k", "pillar-100k", "well-24"]
STAGE_RE = re.compile(r"^condor: (.*?)(?:\s{2}|\s+\d+(?:\.\d+)?%|$)")


def load_average():
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def machine():
    model, flags = "?", set()
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name") and model == "?":
            model = line.split(":", 1)[1].strip()
        if line.startswith("flags") and not flags:
            flags = set(line.split(":", 1)[1].split())
    isas = [name for name, flag in (("avx512", "avx512f"), ("avx2", "avx2"), ("sse2", "sse2"))
            if flag in flags]
    mem = 0
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal"):
            mem = int(line.split()[1]) / 1048576
    return f"{model}, {os.cpu_count()} cores, {mem:.1f} GiB; CPU has: {', '.join(isas)}"


def stage_of(line):
    """The stage a progress line names: 'anneal, coarse level 1 (2 l0)', 'relax', ..."""
    m = STAGE_RE.match(line)
    if not m:
        return None
    stage = m.group(1).strip()
    if stage.startswith("tissue mesh:") or stage.startswith("warning"):
        return None  # the mesh's done line and warnings are not stages
    return stage


def high_water_mib(pid):
    """The process's peak resident memory so far (VmHWM), MiB; None once it has gone."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


def run_once(binary, args, isa, threads=None):
    """One `condor run`: wall, cpu, maxrss (MiB), per-stage seconds and peak RSS, energy."""
    out = tempfile.mkdtemp(prefix="condor-bench-")
    env = dict(os.environ)
    env.pop("CONDOR_SWEEP_ISA", None)
    if isa != "native":
        env["CONDOR_SWEEP_ISA"] = isa
    # A copied binary (an old build kept for comparison) finds its own libcondor_*.so beside it.
    if (Path(binary).parent / "libcondor_core.so").exists():
        env["LD_LIBRARY_PATH"] = str(Path(binary).parent)
    else:
        env.pop("LD_LIBRARY_PATH", None)
    cmd = [str(binary), "run", *args, "--out", out, "--progress"]
    if threads is not None:
        cmd += ["--threads", str(threads)]
    load_before = load_average()
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, cwd=HERE, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, bufsize=1)
    marks = []  # (seconds since start, stage)
    hwm = []  # the high-water mark (MiB) when each mark's stage began
    for line in proc.stderr:
        t = time.monotonic() - t0
        s = stage_of(line.rstrip("\n"))
        if s is not None and (not marks or marks[-1][1] != s):
            marks.append((t, s))
            hwm.append(high_water_mib(proc.pid))
    stdout = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.monotonic() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} exited {proc.returncode}:\n{stdout}")
    stages = {}
    stage_rss = {}  # the high-water mark at the end of each stage (its last occurrence)
    # Time before the first progress line (design and mesh loading) counts as "start".
    bounds = [(0.0, "start")] + marks + [(wall, None)]
    ends = hwm + [usage.ru_maxrss / 1024.0]
    for ((t, s), (t_next, _)), end_rss in zip(zip(bounds, bounds[1:]), ends):
        stages[s] = stages.get(s, 0.0) + (t_next - t)
        if end_rss is not None:
            stage_rss[s] = max(stage_rss.get(s, 0.0), end_rss)
    summary = json.loads((Path(out) / "summary.json").read_text())
    subprocess.run(["rm", "-rf", out], check=True)
    return {
        "wall": wall,
        "cpu": usage.ru_utime + usage.ru_stime,
        "rss_mib": usage.ru_maxrss / 1024.0,
        "stages": stages,
        "stage_rss_mib": stage_rss,
        "threads": threads,
        "timings": summary.get("timings", {}),
        "energy": summary.get("energy"),
        "score": summary.get("scores", {}).get("score"),
        "cells": summary.get("cells"),
        "load_before": load_before,
        "load_after": load_average(),
    }


def median(xs):
    return statistics.median(xs) if xs else float("nan")


def print_medians(case, isa, threads, label, rs):
    energies = sorted({r["energy"] for r in rs})
    scores = sorted({r["score"] for r in rs if r["score"] is not None})
    print(f"{case} isa={isa} threads={threads or 'all'} {label}: {rs[0]['cells']} cells, "
          f"median of {len(rs)}: "
          f"wall {median([r['wall'] for r in rs]):.2f} s, "
          f"cpu {median([r['cpu'] for r in rs]):.2f} s, "
          f"peak RSS {median([r['rss_mib'] for r in rs]):.0f} MiB, "
          f"energy {', '.join(repr(e) for e in energies)}, "
          f"score {', '.join(f'{x:.5f}' for x in scores)}")
    names = []
    for r in rs:
        names += [s for s in r["stages"] if s not in names]
    print(f"    {'stage':42s} {'wall':>9s} {'RSS at end':>11s}")
    for s in names:
        rss = [r["stage_rss_mib"][s] for r in rs if s in r.get("stage_rss_mib", {})]
        rss_text = f"{median(rss):7.0f} MiB" if rss else ""
        print(f"    {s:42s} {median([r['stages'].get(s, 0.0) for r in rs]):7.2f} s {rss_text}")
    timing_names = []
    for r in rs:
        timing_names += [s for s in r["timings"] if s not in timing_names]
    for s in timing_names:
        vals = [r["timings"][s] for r in rs if isinstance(r["timings"].get(s), (int, float))]
        if vals:
            print(f"    summary.json timings.{s:28s} {median(vals):7.2f} s")


def print_growth(results):
    """Per stage: seconds per 1,000 cells for each case and thread count, and the speed-up."""
    by = {}
    for res in results:
        by[(res["case"], res["threads"], res["binary"])] = res["runs"]
    for label in sorted({res["binary"] for res in results}):
        cols = [(res["case"], res["threads"]) for res in results if res["binary"] == label]
        names = []
        for c in cols:
            for r in by[(*c, label)]:
                names += [s for s in r["stages"] if s not in names]
        print(f"\ngrowth ({label}): stage wall seconds [ms per 1,000 cells]; speed-up = "
              "time at 1 thread / time at 2")
        head = "".join(f" {c[0]} t={c[1] or 'all'} ({by[(*c, label)][0]['cells']} cells)".rjust(30)
                       for c in cols)
        print(f"    {'stage':36s}{head}")
        rows = names + ["(whole run, wall)", "(whole run, CPU)", "(peak RSS, MiB)"]
        for s in rows:
            cells_text = []
            for c in cols:
                rs = by[(*c, label)]
                n = rs[0]["cells"] or 1
                if s == "(whole run, wall)":
                    v = median([r["wall"] for r in rs])
                elif s == "(whole run, CPU)":
                    v = median([r["cpu"] for r in rs])
                elif s == "(peak RSS, MiB)":
                    v = median([r["rss_mib"] for r in rs])
                    cells_text.append(f"{v:7.0f} [{1024 * 1024 * v / n:6.0f} B/cell]".rjust(30))
                    continue
                else:
                    v = median([r["stages"].get(s, 0.0) for r in rs])
                cells_text.append(f"{v:8.2f} s [{1e6 * v / n:7.2f}]".rjust(30))
            print(f"    {s[:36]:36s}{''.join(cells_text)}")
        threads = sorted({c[1] for c in cols if c[1] is not None})
        if 1 in threads and 2 in threads:
            print("    speed-up 1 -> 2 threads:")
            for case in dict.fromkeys(c[0] for c in cols):
                if (case, 1, label) not in by or (case, 2, label) not in by:
                    continue
                one, two = by[(case, 1, label)], by[(case, 2, label)]
                parts = []
                for s in names + ["(whole run)"]:
                    key = (lambda r: r["wall"]) if s == "(whole run)" else (
                        lambda r, s=s: r["stages"].get(s, 0.0))
                    t1, t2 = median([key(r) for r in one]), median([key(r) for r in two])
                    if t1 > 0 and t2 > 0:
                        parts.append(f"{s} {t1 / t2:.2f}x")
                print(f"      {case}: " + ", ".join(parts))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--new", default=str(HERE / "build/release/condor"), help="condor binary")
    ap.add_argument("--old", help="a second binary to compare against (runs alternate)")
    ap.add_argument("-n", "--runs", type=int, default=None,
                    help="runs per binary and case (default 3; 1 with --growth)")
    ap.add_argument("--case", action="append", choices=sorted(CASES), help="repeatable")
    ap.add_argument("--isa", action="append", help="native (default), avx512, avx2, sse2")
    ap.add_argument("--threads", action="append", type=int,
                    help="condor's --threads (repeatable; default: all cores)")
    ap.add_argument("--growth", action="store_true",
                    help="cost growth and thread scaling per stage: pillar-10k, pillar-100k and "
                         "well-24 at 1 and 2 threads (unless --case / --threads are given)")
    ap.add_argument("--json", help="also write every run's numbers here")
    a = ap.parse_args()
    if a.growth:
        cases = a.case or GROWTH_CASES
        thread_counts = a.threads or [1, 2]
        runs_per = a.runs or 1
    else:
        cases = a.case or ["pillar", "pillar-l0-200"]
        thread_counts = a.threads or [None]
        runs_per = a.runs or 3
    isas = a.isa or ["native"]
    binaries = [("new", Path(a.new).resolve())]
    if a.old:
        binaries.insert(0, ("old", Path(a.old).resolve()))
    print(f"machine: {machine()}")
    print(f"load average at start: {load_average()}")
    for label, b in binaries:
        print(f"{label}: {b}")
    results = []
    for case in cases:
        for isa in isas:
            for threads in thread_counts:
                runs = {label: [] for label, _ in binaries}
                for i in range(runs_per):
                    order = binaries if i % 2 == 0 else list(reversed(binaries))
                    for label, b in order:
                        r = run_once(b, CASES[case], isa, threads)
                        runs[label].append(r)
                        print(f"  {case} isa={isa} threads={threads or 'all'} {label} #{i + 1}: "
                              f"wall {r['wall']:.2f} s, cpu {r['cpu']:.2f} s, "
                              f"rss {r['rss_mib']:.0f} MiB, E {r['energy']} "
                              f"(load {r['load_before']} -> {r['load_after']})", flush=True)
                for label, _ in binaries:
                    print_medians(case, isa, threads, label, runs[label])
                    results.append({"case": case, "isa": isa, "threads": threads,
                                    "binary": label, "runs": runs[label]})
    if a.growth or len(thread_counts) > 1:
        print_growth(results)
    print(f"load average at end: {load_average()}")
    if a.json:
        Path(a.json).write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    sys.exit(main())
