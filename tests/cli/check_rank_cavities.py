#!/usr/bin/env python3
"""`condor rank` over every cavity of one mold body: a plate of three wells (an empty one, one with
two posts, one with a clamping bar across each end joined to both side walls), written here as a
binary STL, is ranked with geometry.cavity_index = "all". Each cavity is a candidate of its own,
named by its index in the ranking and run in its own folder; a second invocation reuses every run
(equal content keys); one-cavity commands refuse "all", and a cavity index out of range, a point
in no cavity and a bad cavity_index exit 2 with one line.

usage: check_rank_cavities.py CONDOR L0_UM WORKDIR
"""

import csv
import json
import os
import shutil
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import condor_outputs as co  # noqa: E402

DESIGN = """name = "plate"
units = "mm"
[geometry]
mold = "plate.stl"
fill_height = 1.0
{choice}
capture_distance_um = 150
[tissue]
delta = 0.5
[lattice]
l0_um = {l0}
[anneal]
preset = "fast"
seed = 1
"""


def box(lo, hi):
    """The 12 outward triangles of an axis-aligned box."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    c = [(x, y, z) for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = []
    for a, b, cc, d in quads:
        tris += [(c[a], c[b], c[cc]), (c[a], c[cc], c[d])]
    return tris


def plate_bodies():
    """Floor z 0..1 mm, walls to z 3 round three wells along x (y 1..3): 3, 4 and 5 mm long."""
    b = [box((0, 0, 0), (16, 4, 1))]
    for x0 in (0, 4, 9, 15):
        b.append(box((x0, 0, 0.9), (x0 + 1, 4, 3)))
    b += [box((0, 0, 0.9), (16, 1, 3)), box((0, 3, 0.9), (16, 4, 3))]
    # Well 2: two square posts standing on the floor, out of the gel.
    b += [box((6.2, 1.7, 0.9), (6.8, 2.3, 2.5)), box((7.2, 1.7, 0.9), (7.8, 2.3, 2.5))]
    # Well 3: a bar across each end, joined to both side walls, the gel under it.
    b += [box((10.6, 0.9, 1.3), (10.9, 3.1, 2.5)), box((14.1, 0.9, 1.3), (14.4, 3.1, 2.5))]
    return b


def write_stl(path, bodies):
    tris = [t for body in bodies for t in body]
    with open(path, "wb") as f:
        f.write(b"plate of three wells".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", 0, 0, 0))
            for v in t:
                f.write(struct.pack("<3f", *v))
            f.write(b"\0\0")


def write(work, name, choice, l0):
    return co.write_design(work, name, DESIGN, choice=choice, l0=l0)


run = co.run_captured


def main():
    condor, l0, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    write_stl(os.path.join(work, "plate.stl"), plate_bodies())
    plate = write(work, "plate", 'cavity_index = "all"', l0)
    out = os.path.join(work, "rank")
    args = [condor, "rank", plate, "--delta", "0.5", "--threads", "2", "--out", out]
    p = run(args)
    co.require(p.returncode == 0, f"rank failed: {p.stderr}")
    co.require("3 cavities, each ranked (plate-cavity-1 to plate-cavity-3)" in p.stderr, p.stderr)

    with open(os.path.join(out, "ranking.csv")) as f:
        rows = list(csv.DictReader(f))
    names = sorted(r["design"] for r in rows)
    co.require(names == ["plate-cavity-1", "plate-cavity-2", "plate-cavity-3"], names)
    co.require(all(r["status"] == "ok" for r in rows), [r["status"] for r in rows])
    co.require(sorted(int(r["rank"]) for r in rows) == [1, 2, 3], [r["rank"] for r in rows])
    with open(os.path.join(out, "ranking.md")) as f:
        md = f.read()
    for i in (1, 2, 3):
        co.require(f"plate-cavity-{i}" in md, f"plate-cavity-{i} not in ranking.md")

    # Each candidate ran its own cavity: the wells' gels are 6, 8 (less two posts) and 10 (less
    # two bars) mm^3, the first free, the others held by their posts or bars.
    summaries = {}
    for i in (1, 2, 3):
        path = os.path.join(out, "runs", f"plate-cavity-{i}", "delta-0.5-seed-1", "summary.json")
        co.require(os.path.exists(path), f"no {path}")
        with open(path) as f:
            summaries[i] = json.load(f)
        co.require(summaries[i]["design"] == f"plate-cavity-{i}", summaries[i]["design"])
    cells = [summaries[i]["cells"] for i in (1, 2, 3)]
    co.require(cells[0] < cells[1] < cells[2], f"cells per cavity {cells}: expected increasing")
    fixed = [summaries[i]["fixed_cells"] for i in (1, 2, 3)]
    co.require(fixed[0] == 0 and fixed[1] > 0 and fixed[2] > 0, f"fixed cells per cavity {fixed}")
    keys = {summaries[i]["provenance"]["content_key"] for i in (1, 2, 3)}
    co.require(len(keys) == 3, "two cavities share a content key")

    # Again: every run is reused.
    p = run(args)
    co.require(p.returncode == 0, f"second rank failed: {p.stderr}")
    co.require("3 runs (3 reused" in p.stdout, p.stdout)

    # Bad input: one line, exit 2.
    p = run([condor, "run", plate, "--out", os.path.join(work, "run-all")])
    co.require_one_line_exit_2(p, ["plate.toml", 'cavity_index = "all"', "condor rank"], "run with all")
    bad = [
        ("cavity_index = 4", ["plate.stl", "cavity 4", "has 3 cavities"]),
        ("cavity_point = [4.5, 2.0, 2.0]", ["plate.stl", "lies in no cavity"]),
        ('cavity_index = "every"', ["geometry.cavity_index", '"all"']),
        ('cavity_index = "all"\ncavity_point = [2.0, 2.0, 1.5]', ["geometry.cavity_point", "not both"]),
    ]
    for i, (choice, words) in enumerate(bad):
        path = write(work, f"bad{i}", choice, l0)
        p = run([condor, "voxelize", path, "--out", os.path.join(work, f"bad{i}")])
        co.require_one_line_exit_2(p, words, choice)
    p = run([condor, "rank", write(work, "bad-rank", "cavity_index = 4", l0), "--delta", "0.5",
             "--out", os.path.join(work, "bad-rank")])
    co.require(p.returncode == 2, f"rank of cavity 4: exit {p.returncode}")
    print(f"plate: 3 cavities ranked (cells {cells}, fixed {fixed}), reused on the second "
          f"invocation, {len(bad) + 1} bad inputs refused")


if __name__ == "__main__":
    try:
        main()
    except co.CheckFailed as e:
        print(f"FAILED: {e}", file=sys.stderr)
        sys.exit(1)
