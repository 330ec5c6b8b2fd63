#!/usr/bin/env python3
"""A design that names the mold body (geometry.mold) instead of its cavity: `condor voxelize`
lists the cavity and tethers it derived and writes them as STL, `condor run` holds the gel on the
derived posts, bad fill levels and choices exit 2 with one line naming the file, and a mold given
as a cavity gets a warning.

usage: check_mold_body.py CONDOR MOLD.step SOLID_CAVITY.stl L0_UM WORKDIR
"""

import json
import os
import shutil
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import condor_outputs as co  # noqa: E402

DESIGN = """name = "mold-body-test"
units = "mm"
[geometry]
{geometry}
capture_distance_um = 150
[tissue]
delta = 0.5
[lattice]
l0_um = {l0}
"""


def stl_volume_mm3(path):
    """Enclosed volume of a binary STL (divergence theorem), in the file's units cubed."""
    with open(path, "rb") as f:
        data = f.read()
    n = struct.unpack_from("<I", data, 80)[0]
    co.require(len(data) == 84 + 50 * n, f"{path}: size does not match {n} triangles")
    v = 0.0
    for t in range(n):
        a = struct.unpack_from("<9f", data, 84 + 50 * t + 12)
        x0, y0, z0, x1, y1, z1, x2, y2, z2 = a
        v += (x0 * (y1 * z2 - z1 * y2) - y0 * (x1 * z2 - z1 * x2) + z0 * (x1 * y2 - y1 * x2)) / 6.0
    return v


def write(work, name, geometry, l0):
    return co.write_design(work, name, DESIGN, geometry=geometry, l0=l0)


run = co.run_captured


def main():
    condor, mold, solid, l0 = sys.argv[1:5]
    work = sys.argv[5]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    good = write(work, "good", f'mold = "{mold}"\nfill_height = 1.0', l0)

    # voxelize: the derived cavity is listed and written; the gel is 1 mm deep in the 4 x 2 mm
    # pocket, round two posts of radius 0.3 mm. At l0 = 400 µm the voxel is 100 µm, and the box's
    # edges and corners are rounded by up to a voxel: measured 7.77 mm^3, so 5%.
    out = os.path.join(work, "vox")
    p = run([condor, "voxelize", good, "--out", out])
    co.require(p.returncode == 0, f"voxelize failed: {p.stderr}")
    co.require("cavity 1 (chosen)" in p.stdout and "tether 2:" in p.stdout, p.stdout)
    cavity_stl = os.path.join(out, "mold_cavity.stl")
    tethers_stl = os.path.join(out, "mold_tethers.stl")
    co.require(os.path.exists(cavity_stl) and os.path.exists(tethers_stl), os.listdir(out))
    v = stl_volume_mm3(cavity_stl)
    co.require(abs(v - 8.0) < 0.4, f"derived cavity encloses {v} mm^3, expected 8 (within 5%)")
    co.require(stl_volume_mm3(tethers_stl) > 0.5, "the tethers enclose no volume")

    # run: cells next to the posts are held.
    out = os.path.join(work, "run")
    p = run([condor, "run", good, "--out", out])
    co.require(p.returncode == 0, f"run failed: {p.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    co.require(s["fixed_cells"] > 0, f"no cell is held by the derived posts: {s['fixed_cells']}")
    co.require(os.path.exists(os.path.join(out, "mold_cavity.stl")), "run did not write mold_cavity.stl")

    # Bad input: one stderr line naming the file and the problem, exit 2.
    bad = [
        (f'mold = "{mold}"\nfill_height = 5.0', ["post_mold.step", "above the rim"]),
        (f'mold = "{mold}"\nfill_height = 1.0\ncavity_point = [0.5, 0.5, 2.0]',
         ["post_mold.step", "lies in no cavity"]),
        (f'mold = "{mold}"\nfill_height = 1.0\ncavity_index = 2', ["post_mold.step", "has 1 cavities"]),
        (f'mold = "{solid}"\nfill_height = 1.0', ["holds no open cavity"]),
        (f'mold = "{mold}"', ["geometry.mold", "fill level"]),
        (f'mold = "{mold}"\ngel_volume_ul = 100', ["does not fit"]),
        (f'cavity = "{solid}"\nfill_height = 1.0', ["geometry.fill_height", "geometry.mold"]),
    ]
    for i, (geometry, words) in enumerate(bad):
        path = write(work, f"bad{i}", geometry, l0)
        p = run([condor, "voxelize", path, "--out", os.path.join(work, f"bad{i}")])
        lines = p.stderr.strip().splitlines()
        co.require(p.returncode == 2, f"{geometry!r}: exit {p.returncode}, stderr {p.stderr}")
        co.require(len(lines) == 1, f"{geometry!r}: {len(lines)} stderr lines: {p.stderr}")
        for w in words:
            co.require(w in lines[0], f"{geometry!r}: {w!r} not in {lines[0]!r}")

    # The mold body given as a cavity: a warning that says so.
    path = write(work, "as-cavity", f'cavity = "{mold}"', l0)
    p = run([condor, "voxelize", path, "--out", os.path.join(work, "as-cavity")])
    co.require(p.returncode == 0, f"voxelize of the mold as a cavity failed: {p.stderr}")
    co.require("looks like a mold body" in p.stderr and "mold =" in p.stderr, p.stderr)
    print("mold body: derived, run, 7 bad inputs refused, mold-as-cavity warned")


if __name__ == "__main__":
    try:
        main()
    except co.CheckFailed as e:
        print(f"FAILED: {e}", file=sys.stderr)
        sys.exit(1)
