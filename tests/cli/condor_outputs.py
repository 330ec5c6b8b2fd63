"""Independent readers of what `condor run` writes, for the integration tests (tests/cli).

Nothing here uses condor's code: cells.vtu is read by meshio, PNGs and STLs by the standard
library, and the energy is recomputed from the file's fields with the paper's equation for E:

    E = sum_springs k_ij/2 (|l_ij| - l0_ij (1 - d_ij/2 (2 - (l^.s_i)^2 - (l^.s_j)^2)))^2 + P * outside
"""

import json
import os
import subprocess
import struct
import zlib

SUMMARY_KEYS = ["design", "cells", "springs", "delta", "seed", "energy", "penalty_energy_per_cell",
                "cells_outside", "runtime_seconds", "trial_moves", "contraction", "scores"]
SCORE_KEYS = ["alignment", "aligned_fraction", "uniformity", "tether_misalignment", "score"]
POINT_DATA = {"orientation": 3, "reference_position": 3, "displacement": 3, "tension": 1, "fixed": 1,
              "outside": 1}
CELL_DATA = ["stiffness", "rest_length", "delta", "spring_tension"]


class CheckFailed(Exception):
    pass


def require(cond, msg):
    if not cond:
        raise CheckFailed(msg)


def read_summary(path):
    with open(path) as f:
        s = json.load(f)
    for k in SUMMARY_KEYS:
        require(k in s, f"{path}: missing key {k}")
    for k in SCORE_KEYS:
        require(k in s["scores"], f"{path}: missing key scores.{k}")
    require("radial" in s["contraction"] and "width_center" in s["contraction"],
            f"{path}: contraction needs radial and width_center")
    return s


def field_text(m, name):
    """A FieldData text of a cells.vtu (UTF-8 bytes as a UInt8 array)."""
    require(name in m.field_data, f"field data {name} missing")
    return bytes(m.field_data[name].astype("uint8").reshape(-1)).decode()


def read_vtu_um(path):
    """cells.vtu through meshio with its lengths (points, reference_position, displacement,
    rest_length) scaled to µm by its FieldData um_per_length_unit, after checking the unit fields
    and that displacement = points - reference_position."""
    import meshio
    import numpy as np

    m = meshio.read(path)
    unit = field_text(m, "length_unit")
    require("um_per_length_unit" in m.field_data, f"{path}: no um_per_length_unit")
    scale = float(np.asarray(m.field_data["um_per_length_unit"]).reshape(-1)[0])
    known = {"um": 1.0, "µm": 1.0, "mm": 1000.0, "cm": 1e4, "m": 1e6, "inch": 25400.0}
    require(unit not in known or known[unit] == scale, f"{path}: {unit} with um_per_length_unit {scale}")
    require(field_text(m, "tension_unit") == "kappa_NN um", f"{path}: tension_unit")
    x = np.asarray(m.points, dtype=np.float64)
    u = np.asarray(m.point_data["displacement"], dtype=np.float64)
    x0 = np.asarray(m.point_data["reference_position"], dtype=np.float64)
    span = max(1.0, float(np.max(np.abs(x))))
    require(np.max(np.abs(x - x0 - u)) <= 1e-12 * span, f"{path}: displacement != points - reference_position")
    m.points = x * scale
    m.point_data["reference_position"] = x0 * scale
    m.point_data["displacement"] = u * scale
    m.cell_data["rest_length"] = [np.asarray(b, dtype=np.float64) * scale for b in m.cell_data["rest_length"]]
    m.length_unit, m.um_per_length_unit = unit, scale
    return m


def vtu_energy(path):
    """(energy, number of points, number of springs) recomputed from cells.vtu via meshio."""
    import numpy as np

    m = read_vtu_um(path)
    x = np.asarray(m.points, dtype=np.float64)
    lines = [c for c in m.cells if c.type == "line"]
    require(len(lines) == 1, f"{path}: expected one block of VTK_LINE cells, got {[c.type for c in m.cells]}")
    ij = np.asarray(lines[0].data)
    for name, comps in POINT_DATA.items():
        require(name in m.point_data, f"{path}: point data {name} missing")
        arr = np.asarray(m.point_data[name])
        require(arr.shape[0] == len(x), f"{path}: {name} has {arr.shape[0]} rows for {len(x)} points")
        require((arr.ndim == 1 and comps == 1) or arr.shape[1] == comps, f"{path}: {name} shape {arr.shape}")
    cd = {}
    for name in CELL_DATA:
        require(name in m.cell_data, f"{path}: cell data {name} missing")
        cd[name] = np.asarray(m.cell_data[name][0], dtype=np.float64).reshape(-1)
        require(len(cd[name]) == len(ij), f"{path}: {name} has {len(cd[name])} values for {len(ij)} springs")
    s = np.asarray(m.point_data["orientation"], dtype=np.float64)
    require(np.allclose(np.linalg.norm(s, axis=1), 1.0, atol=1e-12), f"{path}: orientations not unit")
    l = x[ij[:, 1]] - x[ij[:, 0]]
    ln = np.linalg.norm(l, axis=1)
    inv = np.where(ln > 0, 1.0 / np.where(ln > 0, ln, 1.0), 0.0)
    ci = np.einsum("ij,ij->i", l, s[ij[:, 0]]) * inv
    cj = np.einsum("ij,ij->i", l, s[ij[:, 1]]) * inv
    lu = cd["rest_length"] * (1.0 - 0.5 * cd["delta"] * (2.0 - ci * ci - cj * cj))
    r = ln - lu
    # Summed in float64 with math.fsum: exact enough to compare at 1e-9 relative.
    import math
    elastic = math.fsum(0.5 * cd["stiffness"] * r * r)
    # The file's spring tension must be k (|l| - l_u) as well.
    t = cd["stiffness"] * r
    scale = max(1.0, float(np.max(np.abs(t))))
    require(np.max(np.abs(t - cd["spring_tension"])) <= 1e-9 * scale, f"{path}: spring_tension != k(|l|-l_u)")
    outside = int(np.sum(np.asarray(m.point_data["outside"]).reshape(-1) != 0))
    return elastic, outside, len(x), len(ij)


def vtu_excluded_volume(path, threshold, stiffness):
    """(energy, least V/V0, inverted count) of the excluded-volume term (docs/model.md) from
    cells.vtu: the tetrahedra are the 4-cliques of the nearest-neighbour springs (the shortest
    rest length), oriented by the cells' reference positions; E_t = h (1 - v/t)^2 below t with
    h = stiffness * l0^2 (kappa_NN = 1)."""
    import math
    import numpy as np

    m = read_vtu_um(path)
    x = np.asarray(m.points, dtype=np.float64)
    x0 = np.asarray(m.point_data["reference_position"], dtype=np.float64)
    ij = np.asarray([c for c in m.cells if c.type == "line"][0].data)
    rest = np.asarray(m.cell_data["rest_length"][0], dtype=np.float64).reshape(-1)
    l0 = float(rest.min())
    nn = ij[np.abs(rest - l0) <= 1e-9 * l0]
    adj = [set() for _ in range(len(x))]
    for a, b in nn:
        adj[a].add(int(b))
        adj[b].add(int(a))
    tets = []
    for a in range(len(x)):
        up = sorted(n for n in adj[a] if n > a)
        for i, b in enumerate(up):
            for j, c in enumerate(up[i + 1:], i + 1):
                if c not in adj[b]:
                    continue
                for d in up[j + 1:]:
                    if d in adj[b] and d in adj[c]:
                        tets.append((a, b, c, d))
    require(tets, f"{path}: no tetrahedra of nearest neighbours")
    t = np.asarray(tets)

    def six_volume(p):
        return np.einsum("ij,ij->i", p[t[:, 1]] - p[t[:, 0]],
                         np.cross(p[t[:, 2]] - p[t[:, 0]], p[t[:, 3]] - p[t[:, 0]]))

    sign = np.sign(six_volume(x0))
    v = sign * six_volume(x) / (l0 ** 3 / math.sqrt(2.0))
    short = np.maximum(0.0, 1.0 - v / threshold)
    energy = math.fsum(stiffness * l0 * l0 * short * short)
    return energy, float(v.min()), int(np.sum(v <= 0.0))


def check_png(path):
    """Decode a PNG's structure (signature, chunk CRCs, IHDR, inflated IDAT size and filters)."""
    with open(path, "rb") as f:
        data = f.read()
    require(data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG signature")
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + n]
        (crc,) = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])
        require(zlib.crc32(kind + body) & 0xFFFFFFFF == crc, f"{path}: bad CRC in {kind!r}")
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
        pos += 12 + n
    require(ihdr is not None, f"{path}: no IHDR")
    w, h, depth, colour = ihdr[:4]
    require(depth == 8 and colour == 2, f"{path}: expected 8-bit RGB, got depth {depth} colour {colour}")
    raw = zlib.decompress(idat)
    stride = 1 + 3 * w
    require(len(raw) == h * stride, f"{path}: {len(raw)} bytes of pixels for {w}x{h}")
    require(all(raw[y * stride] <= 4 for y in range(h)), f"{path}: bad filter byte")
    require(w >= 100 and h >= 100, f"{path}: only {w}x{h} pixels")
    return w, h


def check_closed_stl(path):
    """A binary STL is closed and consistently oriented: after welding bit-identical vertices,
    every directed edge appears exactly once and its reverse exactly once."""
    with open(path, "rb") as f:
        data = f.read()
    require(len(data) >= 84, f"{path}: too short for binary STL")
    (n,) = struct.unpack("<I", data[80:84])
    require(len(data) == 84 + 50 * n, f"{path}: size {len(data)} != 84 + 50 * {n}")
    require(n >= 4, f"{path}: only {n} triangles")
    import numpy as np
    rec = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    tris = np.frombuffer(data, dtype=rec, count=n, offset=84)["v"].reshape(-1, 3)
    _, idx = np.unique(tris, axis=0, return_inverse=True)
    f = idx.reshape(-1, 3).astype(np.int64)
    a = np.concatenate([f[:, 0], f[:, 1], f[:, 2]])
    b = np.concatenate([f[:, 1], f[:, 2], f[:, 0]])
    nv = int(idx.max()) + 1
    directed = a * nv + b
    uniq, counts = np.unique(directed, return_counts=True)
    require(np.all(counts == 1), f"{path}: a directed edge is used twice (non-manifold or flipped face)")
    require(np.all(np.isin(b * nv + a, uniq, assume_unique=False)), f"{path}: border edge: the mesh is not closed")
    return n


def stl_bounds(path):
    """(lower corner, upper corner) of a binary STL's vertices, in the file's units."""
    import numpy as np
    with open(path, "rb") as f:
        data = f.read()
    (n,) = struct.unpack("<I", data[80:84])
    rec = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    v = np.frombuffer(data, dtype=rec, count=n, offset=84)["v"].reshape(-1, 3).astype(np.float64)
    return v.min(axis=0), v.max(axis=0)


def write_design(folder, name, template, **fields):
    """The design text `template` with `fields` filled in, written to folder/name.toml; its path."""
    path = os.path.join(folder, name + ".toml")
    with open(path, "w") as f:
        f.write(template.format(**fields))
    return path


def run_captured(args, timeout=600):
    """Run a command, its output captured as text."""
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout)


def require_one_line_exit_2(p, words, what):
    """A refused input: exit 2 and one stderr line that names every one of `words`."""
    lines = p.stderr.strip().splitlines()
    require(p.returncode == 2, f"{what}: exit {p.returncode}, stderr {p.stderr}")
    require(len(lines) == 1, f"{what}: {len(lines)} stderr lines: {p.stderr}")
    for w in words:
        require(w in lines[0], f"{what}: {w!r} not in {lines[0]!r}")


def snapshot(folder):
    """{file name: bytes} of a folder, to prove that a failed run left it untouched."""
    out = {}
    for name in sorted(os.listdir(folder)):
        p = os.path.join(folder, name)
        if os.path.isfile(p):
            with open(p, "rb") as f:
                out[name] = f.read()
    return out


# A small mold family for the optimize and report tests (strip-family.toml beside this file).
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "strip-family.toml")) as _f:
    STRIP_FAMILY = _f.read()
