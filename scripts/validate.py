#!/usr/bin/python3
"""Regenerate every figure and number of docs/validation.md: the paper's three validation cases
(free-floating wells, I-shaped clamp, pillar mold) and the density -> Delta calibration, run with
the real `condor` binary at full size, serially.

usage: /usr/bin/python3 scripts/validate.py [--condor BIN] [--work DIR] [--docs DIR] [--threads N]
                                            [--only PREFIX,...] [--quick]

  --condor   the condor binary (default: build/rel/condor, else build/release/condor)
  --work     where the runs go (default: build/validation); a run whose summary.json exists is
             not repeated (delete the folder to start over)
  --docs     where the figures and numbers.json go (default: docs/validation)
  --quick    a coarse smoke test of this script (every l0 x 3, three deltas): NOT the doc's numbers
  --only     run only the runs whose id starts with one of these prefixes (figures still drawn
             from whatever runs exist)

Needs /usr/bin/python3 with numpy, meshio and matplotlib (Debian: python3-numpy python3-meshio
python3-matplotlib; scripts/install-deps.sh installs them). Prints each run's wall and CPU time
and the total.
"""

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "validation"))
import validation_metrics as vm  # noqa: E402

DESIGNS = os.path.join(ROOT, "share", "designs")

# The paper's Delta range for the free-floating curve (Fig. contractvsdelta: 0.05 .. 0.95), all ten
# points at full size (the multilevel `fast` start makes a 30k-cell run well under a minute).
WELL_DELTAS = [0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.95]
# Sec. III B, Fig. soishape (a)-(d).
ISHAPE_DELTAS = [0.05, 0.1, 0.3, 0.44]
# The paper gives no lattice size for the wells. 96-well at the design's l0 = 100 µm (30,789
# cells). 24-well: 850,000 cells at 100 µm is ~28x the 96-well run, too big for a curve on 2
# shared cores; l0 = 300 µm keeps the geometry (15.6 mm, h/d = 0.2) with 31,787 cells, as many as
# the 96-well run, so both curves use the same solver path (the multilevel start of `fast` needs
# >= 20,000 cells: at l0 = 400 µm, 13,109 cells, it would not apply).
WELL24_L0 = 300.0
# The paper's density fits (Sec. III A): rho0' and its 95% interval, cells/ml.
# Top of the part of the 96-well curve the calibration table uses: the curve rises up to here and
# falls above it (Delta = 0.95), which docs/validation.md does not count as a converged value.
CAL_MAX_DELTA = 0.85
RHO0 = {"C6": (0.889e6, 0.464e6, 1.313e6), "astrocytes": (2.151e6, 1.677e6, 2.624e6)}


def runs(quick):
    """(id, design, delta, l0 or None, seed, preset), most important first (an interrupted run
    of the script keeps what it finished; a rerun skips it)."""
    k = 3.0 if quick else 1.0
    wd = [0.25, 0.65, 0.95] if quick else WELL_DELTAS
    r = [(f"well96-d{d:g}", "well-96", d, 100 * k, 1, "fast") for d in wd]
    r += [("pillar-s1", "pillar", 0.8, 100 * k, 1, "fast")]
    r += [(f"well24-d{d:g}", "well-24", d, WELL24_L0 * k, 1, "fast") for d in wd]
    r += [(f"ishape-d{d:g}", "i-shape", d, 100 * k, 1, "fast") for d in ISHAPE_DELTAS]
    # Checks, most telling first: the seed spread at full size at the top of the curve; `fast`
    # against `thorough` and the paper's pure Monte Carlo preset at Delta = 0.95 and 0.45 on the
    # 96-well gel at l0 = 200 µm (4,279 cells, where the slower presets are affordable); the
    # 24-well lattice (l0 = 400 µm); the pillar's seed, lattice and presets.
    r += [("well96-d0.95-s2", "well-96", 0.95, 100 * k, 2, "fast")]
    r += [(f"well96-l200-d0.95{s}", "well-96", 0.95, 200 * k, n, "fast")
          for s, n in (("", 1), ("-s2", 2), ("-s3", 3))]
    r += [("well96-l200-d0.95-thorough", "well-96", 0.95, 200 * k, 1, "thorough"),
          ("pillar-s2", "pillar", 0.8, 100 * k, 2, "fast"),
          ("well24-l400-d0.45", "well-24", 0.45, 400 * k, 1, "fast"),
          ("well24-l400-d0.95", "well-24", 0.95, 400 * k, 1, "fast"),
          ("well96-l200-d0.45", "well-96", 0.45, 200 * k, 1, "fast"),
          ("well96-l200-d0.45-thorough", "well-96", 0.45, 200 * k, 1, "thorough"),
          ("well96-l200-d0.95-paper", "well-96", 0.95, 200 * k, 1, "paper"),
          ("well96-l200-d0.85", "well-96", 0.85, 200 * k, 1, "fast"),
          ("well96-l200-d0.85-thorough", "well-96", 0.85, 200 * k, 1, "thorough"),
          ("pillar-l200", "pillar", 0.8, 200 * k, 1, "fast"),
          ("pillar-l200-thorough", "pillar", 0.8, 200 * k, 1, "thorough"),
          ("pillar-l200-paper", "pillar", 0.8, 200 * k, 1, "paper"),
          ("well96-l200-d0.45-paper", "well-96", 0.45, 200 * k, 1, "paper")]
    return r


def cpu_children():
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def run_one(condor, work, spec, threads, log):
    rid, design, delta, l0, seed, preset = spec
    out = os.path.join(work, rid)
    if os.path.isfile(os.path.join(out, "summary.json")):
        return False
    if any(t["id"] == rid and "failed" in t for t in log):
        return False  # failed before (logged); delete its entry in timings.json to retry
    cmd = [condor, "run", os.path.join(DESIGNS, design, design + ".toml"), "--out", out,
           "--delta", repr(delta), "--seed", str(seed), "--preset", preset, "--threads", str(threads)]
    if l0 is not None:
        cmd += ["--l0", repr(l0)]
    t0, c0 = time.time(), cpu_children()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall, cpu = time.time() - t0, cpu_children() - c0
    load = os.getloadavg()[0]
    if p.returncode != 0:
        # Keep going: one failed run must not cost the rest (it is reported and logged).
        msg = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
        print(f"{rid}: FAILED (exit {p.returncode}) after {wall:.1f} s wall, {cpu:.1f} s CPU: {msg}", flush=True)
        log.append({"id": rid, "wall_s": wall, "cpu_s": cpu, "load1": load, "failed": msg})
        return True
    line = f"{rid}: {wall:.1f} s wall, {cpu:.1f} s CPU (load {load:.2f})"
    print(line, flush=True)
    log.append({"id": rid, "wall_s": wall, "cpu_s": cpu, "load1": load})
    return True


def summary(work, rid):
    p = os.path.join(work, rid, "summary.json")
    if not os.path.isfile(p):
        return None
    with open(p) as f:
        return json.load(f)


def exists(work, rid):
    return os.path.isfile(os.path.join(work, rid, "summary.json"))


# ---------------------------------------------------------------- numbers

def well_numbers(work, prefix, deltas):
    rows = []
    for d in deltas:
        rid = f"{prefix}-d{d:g}"
        if not exists(work, rid):
            continue
        s, c = vm.read_run(os.path.join(work, rid))
        rows.append({"delta": d, "radial": s["contraction"]["radial"],
                     "rms_radius": vm.rms_radius_contraction(c), "cells": s["cells"],
                     "l0_um": s["l0_um"], "energy": s["energy"],
                     "in_plane_order": vm.in_plane_order(c["s"]),
                     "order_S": vm.order_magnitude(c["s"]),
                     "runtime_s": s["runtime_seconds"]})
    return rows


def simple(work, rid, fields=("radial",)):
    s = summary(work, rid)
    if s is None:
        return None
    return {"id": rid, "delta": s["delta"], "l0_um": s["l0_um"], "cells": s["cells"],
            "seed": s["seed"], "preset": s["preset"], "energy": s["energy"],
            "radial": s["contraction"]["radial"], "width_center": s["contraction"]["width_center"],
            "trial_moves": s["trial_moves"], "runtime_s": s["runtime_seconds"]}


def pool_adjacent_violators(y):
    """Least-squares non-decreasing fit of y (equal weights), as `condor calibrate` inverts
    measurements on (docs/calibration.md)."""
    blocks = []  # [sum, count]
    for v in y:
        blocks.append([float(v), 1])
        while len(blocks) > 1 and blocks[-2][0] / blocks[-2][1] > blocks[-1][0] / blocks[-1][1]:
            s_, n_ = blocks.pop()
            blocks[-1][0] += s_
            blocks[-1][1] += n_
    out = []
    for s_, n_ in blocks:
        out += [s_ / n_] * n_
    return out


def monotone(values):
    return all(b > a for a, b in zip(values, values[1:]))


def numbers(work, quick):
    wd = [0.25, 0.65, 0.95] if quick else WELL_DELTAS
    N = {"quick": quick}
    w96 = well_numbers(work, "well96", wd)
    w24 = well_numbers(work, "well24", wd)
    N["well96"] = w96
    N["well24"] = w24
    for name, rows in (("well96", w96), ("well24", w24)):
        N[name + "_monotonic"] = monotone([r["radial"] for r in rows])
    if w96 and w24:
        common = {r["delta"]: r["radial"] for r in w96}
        diffs = [r["radial"] - common[r["delta"]] for r in w24 if r["delta"] in common]
        N["well24_minus_well96_max_abs"] = float(np.max(np.abs(diffs))) if diffs else None
    N["well_checks"] = [x for x in (simple(work, r[0]) for r in runs(quick)
                                    if r[1].startswith("well") and r[0] not in
                                    {f"well96-d{d:g}" for d in wd} | {f"well24-d{d:g}" for d in wd})
                        if x is not None]
    # Reference for the seed / lattice / preset checks.

    ish = []
    for d in ISHAPE_DELTAS:
        rid = f"ishape-d{d:g}"
        if not exists(work, rid):
            continue
        s, c = vm.read_run(os.path.join(work, rid))
        m = vm.ishape_metrics(c, s["l0_um"])
        m.update({"delta": d, "l0_um": s["l0_um"], "width_center_summary": s["contraction"]["width_center"],
                  "cells": s["cells"], "energy": s["energy"], "runtime_s": s["runtime_seconds"],
                  "alignment_score": s["scores"]["alignment"]})
        ish.append(m)
    N["ishape"] = ish

    pil = []
    for rid in ("pillar-s1", "pillar-s2", "pillar-l200", "pillar-l200-paper",
                "pillar-l200-thorough"):
        if not exists(work, rid):
            continue
        s, c = vm.read_run(os.path.join(work, rid))
        m = vm.pillar_metrics(c, s["l0_um"])
        m.update({"id": rid, "seed": s["seed"], "preset": s["preset"], "l0_um": s["l0_um"],
                  "cells": s["cells"], "energy": s["energy"],
                  "width_center_summary": s["contraction"]["width_center"],
                  "runtime_s": s["runtime_seconds"], "trial_moves": s["trial_moves"]})
        pil.append(m)
    N["pillar"] = pil

    # Calibration: Delta(rho) = 1 - (1/2)^(rho / rho0') (paper, eq. deltavsdens) and the radial
    # contraction the 96-well curve predicts for it: linear interpolation on the curve's monotone
    # least-squares fit, Delta = 0 -> 0, as condor calibrate does.
    cal = {"rho0_prime": RHO0, "densities": [0.25e6, 0.5e6, 1e6, 2e6, 4e6, 8e6]}
    if w96:
        # Only the rising part of the curve (Delta <= 0.85, docs/validation.md): above it the
        # curve falls.
        conv = [r for r in w96 if r["delta"] <= CAL_MAX_DELTA]
        dd = [0.0] + [r["delta"] for r in conv]
        cc = pool_adjacent_violators([0.0] + [r["radial"] for r in conv])
        cal["curve_delta"] = dd
        cal["curve_monotone"] = cc
        table = []
        for rho in cal["densities"]:
            row = {"density": rho}
            for cell, (r0, lo, hi) in RHO0.items():
                delta = 1.0 - 0.5 ** (rho / r0)
                row[cell] = {"delta": delta, "delta_ci": [1.0 - 0.5 ** (rho / hi), 1.0 - 0.5 ** (rho / lo)],
                             "radial": float(np.interp(delta, dd, cc)),
                             "beyond_curve": delta > dd[-1]}
            table.append(row)
        cal["table"] = table
        # The Delta the paper uses at 4e6 cells/ml (pillar: 0.8; I-shape without anti-CD49: 0.44)
        # against the equation's value for C6.
        cal["c6_4e6_delta_equation"] = 1.0 - 0.5 ** (4e6 / RHO0["C6"][0])
    N["calibration"] = cal
    return N


# ---------------------------------------------------------------- figures

def figures(work, docs, N, quick):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(docs, exist_ok=True)
    made = []

    def save(fig, name):
        p = os.path.join(docs, name)
        fig.savefig(p, dpi=110, bbox_inches="tight")
        plt.close(fig)
        made.append(name)

    # 1. dr/r0 vs Delta.
    if N["well96"] or N["well24"]:
        fig, ax = plt.subplots(figsize=(6, 4.2))
        for rows, lab, mk in ((N["well96"], "96-well (h/d 0.1)", "o-"),
                              (N["well24"], "24-well (h/d 0.2)", "s-")):
            if rows:
                lab += f", l0 = {rows[0]['l0_um']:g} µm, {rows[0]['cells']} cells"
                ax.plot([0] + [r["delta"] for r in rows], [0] + [r["radial"] for r in rows], mk, label=lab)
        extra = [c for c in N["well_checks"] if c["id"] not in
                 {f"well96-d{d:g}" for d in WELL_DELTAS} | {f"well24-d{d:g}" for d in WELL_DELTAS}]
        markers = iter([("k", "x"), ("tab:olive", "v"), ("tab:red", "D"), ("tab:purple", "P"),
                        ("tab:brown", "<"), ("tab:green", "^"), ("tab:cyan", ">"), ("tab:pink", "*")])
        styles = {}
        for c in extra:
            well = "96-well" if c["id"].startswith("well96") else "24-well"
            key = f"{well}, l0 = {c['l0_um']:g} µm, {c['preset']}"
            if key not in styles:
                styles[key] = next(markers)
            col, m = styles[key]
            ax.plot([c["delta"]], [c["radial"]], m, color=col, ms=7, mfc="none",
                    label=key + " (seeds 1-3)" if key.endswith("fast") and well == "96-well"
                    and c["l0_um"] == 200 else key + " (seed 2)" if c["l0_um"] == 100 else key)
        # One legend entry per style.
        h, lab = ax.get_legend_handles_labels()
        uniq = dict(zip(lab, h))
        ax.axhline(0.5, color="grey", lw=0.8, ls=":")
        ax.set_xlabel("Δ")
        ax.set_ylabel("Δr / r0 (top-view equivalent radius)")
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 0.6)
        ax.legend(uniq.values(), uniq.keys(), fontsize=7, loc="upper left")
        ax.set_title("Free-floating gels: contraction vs Δ (condor, fast preset)" + (" [QUICK]" if quick else ""))
        save(fig, "well_contraction.png")

    def montage(ids, labels, png, name, ncols, title, size):
        present = [(i, l) for i, l in zip(ids, labels) if os.path.isfile(os.path.join(work, i, png))]
        if not present:
            return
        nrows = (len(present) + ncols - 1) // ncols
        fig, axes = plt.subplots(nrows, ncols, figsize=(size[0] * ncols, size[1] * nrows), squeeze=False)
        for a in axes.flat:
            a.axis("off")
        for a, (i, l) in zip(axes.flat, present):
            a.imshow(plt.imread(os.path.join(work, i, png)))
            a.set_title(l, fontsize=9)
        fig.suptitle(title + (" [QUICK]" if quick else ""), fontsize=10)
        save(fig, name)

    sel = [0.25, 0.65, 0.95] if quick else [0.25, 0.45, 0.65, 0.95]

    def domain_view(prefix, name, title):
        """Top view with the full in-plane angle phi in [0, 180) on a cyclic colour map (the tool's
        orientation.png colours the angle to the x axis, 0..90 degrees, so +45 and -45 degree
        domains look the same), faded by the out-of-plane part (white: cell along z)."""
        present = [d for d in sel if exists(work, f"{prefix}-d{d:g}")]
        if not present:
            return
        fig, axes = plt.subplots(1, len(present), figsize=(3.6 * len(present), 3.8), squeeze=False)
        for a, d in zip(axes[0], present):
            _, c = vm.read_run(os.path.join(work, f"{prefix}-d{d:g}"))
            order = np.argsort(c["x"][:, 2])
            x, sv = c["x"][order] / 1000, c["s"][order]
            phi = np.mod(np.degrees(np.arctan2(sv[:, 1], sv[:, 0])), 180.0)
            rgba = plt.get_cmap("hsv")(phi / 180.0)
            inplane = np.hypot(sv[:, 0], sv[:, 1])
            rgba[:, :3] = rgba[:, :3] * inplane[:, None] + (1 - inplane[:, None])
            a.scatter(x[:, 0], x[:, 1], c=rgba, s=1.2, lw=0)
            r0 = np.max(np.hypot(c["x0"][:, 0], c["x0"][:, 1])) / 1000
            t = np.linspace(0, 2 * np.pi, 200)
            a.plot(r0 * np.cos(t), r0 * np.sin(t), "k", lw=0.6)
            a.set_aspect("equal")
            a.set_title(f"Δ = {d:g}", fontsize=9)
            a.set_xticks([])
            a.set_yticks([])
        sm = plt.cm.ScalarMappable(cmap="hsv", norm=plt.Normalize(0, 180))
        fig.colorbar(sm, ax=axes[0].tolist(), shrink=0.8, label="in-plane angle φ (deg), white = along z")
        fig.suptitle(title + (" [QUICK]" if quick else ""), fontsize=10)
        save(fig, name)

    domain_view("well96", "well96_domains.png", "96-well: in-plane orientation angle, top view (cast rim black)")
    domain_view("well24", "well24_domains.png", f"24-well (l0 = {WELL24_L0:g} µm): in-plane orientation angle, top view")
    montage([f"well96-d{d:g}" for d in sel], [f"Δ = {d:g}" for d in sel], "orientation.png",
            "well96_orientation.png", 2, "96-well: cell orientation, top view (angle to x)", (4.2, 4.2))
    montage([f"well24-d{d:g}" for d in sel], [f"Δ = {d:g}" for d in sel], "orientation.png",
            "well24_orientation.png", 2, f"24-well (l0 = {WELL24_L0:g} µm): cell orientation, top view", (4.2, 4.2))
    ids = [f"ishape-d{d:g}" for d in ISHAPE_DELTAS]
    labs = [f"Δ = {d:g}" for d in ISHAPE_DELTAS]
    montage(ids, labs, "orientation.png", "ishape_orientation.png", 2,
            "I-shaped clamp: shape and cell orientation (angle to the long axis x)", (5.0, 3.6))
    montage(ids, labs, "tension.png", "ishape_tension.png", 2, "I-shaped clamp: tension T̄", (5.0, 3.6))
    for png in ("orientation.png", "tension.png"):
        src = os.path.join(work, "pillar-s1", png)
        if os.path.isfile(src):
            shutil.copyfile(src, os.path.join(docs, "pillar_" + png))
            made.append("pillar_" + png)

    def tension_map(ax, c, title, outline, grey=None):
        """Top view of T_bar over the cells not held by a tether (held cells grey), the colour
        range the 2nd..98th percentile of the free cells: the tool's tension.png spans all cells,
        and the held shells (T_bar ~5) then wash out the rest."""
        order = np.argsort(c["x"][:, 2])
        g = c["fixed"] if grey is None else (c["fixed"] | grey)
        x, f, t = c["x"][order] / 1000, g[order], c["t"][order]
        lo, hi = np.percentile(t[~f], [2, 98])
        sc = ax.scatter(x[~f, 0], x[~f, 1], c=t[~f], s=1.5, cmap="hot", vmin=lo, vmax=hi, lw=0)
        ax.scatter(x[f, 0], x[f, 1], s=1.5, color="0.6", lw=0)
        ax.plot(*outline, color="k", lw=0.6)
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        plt.colorbar(sc, ax=ax, shrink=0.7, label="T̄ (coloured cells)")

    pillar_outline = ([-5, 5, 5, -5, -5], [-2.5, -2.5, 2.5, 2.5, -2.5])
    ishape_outline = ([-5.5, -4, -4, 4, 4, 5.5, 5.5, 4, 4, -4, -4, -5.5, -5.5],
                      [-3, -3, -1.5, -1.5, -3, -3, 3, 3, 1.5, 1.5, 3, 3, -3])
    if exists(work, "pillar-s1"):
        _, c = vm.read_run(os.path.join(work, "pillar-s1"))
        fig, ax = plt.subplots(figsize=(7, 3.6))
        tension_map(ax, c, "Pillar mold, Δ = 0.8: T̄ of the free cells (held cells grey)", pillar_outline)
        save(fig, "pillar_tension_free.png")
        fig, ax = plt.subplots(figsize=(7, 3.6))
        tension_map(ax, c, "Pillar mold, Δ = 0.8: T̄ beyond 300 µm of the pillars (nearer cells grey)",
                    pillar_outline, vm.distance_to_pillars(c["x0"]) <= 300.0)
        save(fig, "pillar_tension_beyond_shell.png")
    present = [d for d in ISHAPE_DELTAS if exists(work, f"ishape-d{d:g}")]
    if present:
        for shell, name, what in ((None, "ishape_tension_free.png", "clamped cells grey"),
                                  (300.0, "ishape_tension_beyond_shell.png",
                                   "clamped cells and the free cells within 300 µm of a clamp grey")):
            fig, axes = plt.subplots(2, 2, figsize=(11, 6), squeeze=False)
            for a in axes.flat:
                a.axis("off")
            for a, d in zip(axes.flat, present):
                a.axis("on")
                _, c = vm.read_run(os.path.join(work, f"ishape-d{d:g}"))
                grey = None if shell is None else vm.distance_to_clamps(c["x0"]) <= shell
                tension_map(a, c, f"Δ = {d:g}", ishape_outline, grey)
            fig.suptitle(f"I-shaped clamp: T̄, colour range from the coloured cells ({what})"
                         + (" [QUICK]" if quick else ""), fontsize=10)
            save(fig, name)
        # Width along the strip.
        fig, ax = plt.subplots(figsize=(6, 3.5))
        for d in present:
            s_, c = vm.read_run(os.path.join(work, f"ishape-d{d:g}"))
            xs = np.arange(-5500.0, 5501.0, s_["l0_um"])
            ax.plot(xs / 1000, vm.width_profile(c, xs, s_["l0_um"] / 2) / 1000, label=f"Δ = {d:g}")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("tissue width (mm)")
        ax.legend(fontsize=8)
        ax.set_title("I-shaped clamp: width along the long axis (cast strip 3 mm, end bars 6 mm)", fontsize=9)
        save(fig, "ishape_width_profile.png")

    # I-shape width contraction vs Delta.
    if N["ishape"]:
        fig, ax = plt.subplots(figsize=(5, 3.5))
        ax.plot([r["delta"] for r in N["ishape"]], [r["width_contraction_centre"] for r in N["ishape"]], "o-",
                label="I-shape, width at the centre")
        if N["well96"]:
            ax.plot([r["delta"] for r in N["well96"]], [r["radial"] for r in N["well96"]], "s:", color="grey",
                    label="96-well, Δr/r0 (free)")
        ax.set_xlabel("Δ")
        ax.set_ylabel("contraction 1 - w/w0")
        ax.set_xlim(0, 1)
        ax.legend(fontsize=8)
        ax.set_title("I-shaped clamp: centre width contraction" + (" [QUICK]" if quick else ""), fontsize=10)
        save(fig, "ishape_contraction.png")

    # Pillar profiles along the long axis: width and mean T_bar, with the regions.
    if exists(work, "pillar-s1"):
        s, c = vm.read_run(os.path.join(work, "pillar-s1"))
        l0 = s["l0_um"]
        xs = np.arange(-5000.0, 5000.0 + 1, l0)
        w = vm.width_profile(c, xs, l0 / 2)
        tb = [np.mean(c["t"][np.abs(c["x0"][:, 0] - x) < l0 / 2]) if np.any(np.abs(c["x0"][:, 0] - x) < l0 / 2)
              else np.nan for x in xs]
        sx = [vm.nematic_order(c["s"][(np.abs(c["x0"][:, 0] - x) < l0 / 2) & (np.abs(c["x0"][:, 1]) < 1000)],
                               [1, 0, 0]) for x in xs]
        fig, axes = plt.subplots(3, 1, figsize=(6, 7), sharex=True)
        axes[0].plot(xs / 1000, w / 1000)
        axes[0].axhline(5.0, color="grey", ls=":", lw=0.8)
        axes[0].set_ylabel("width (mm)")
        axes[1].plot(xs / 1000, tb)
        axes[1].axhline(np.mean(c["t"]), color="grey", ls=":", lw=0.8, label="mean over all cells")
        axes[1].set_ylabel("mean T̄ in slab (cast x)")
        axes[1].legend(fontsize=8)
        axes[2].plot(xs / 1000, sx)
        axes[2].axhline(0, color="grey", lw=0.8)
        axes[2].set_ylabel("order about x, |y| < 1 mm")
        axes[2].set_xlabel("x (mm)")
        for a in axes:
            for xp in (-4, 4):
                a.axvspan(xp - 0.565, xp + 0.565, color="0.85", zorder=0)
        fig.suptitle("Pillar mold, Δ = 0.8, seed 1: profiles along the long axis (pillars shaded)"
                     + (" [QUICK]" if quick else ""), fontsize=10)
        save(fig, "pillar_profiles.png")

        # Region map.
        r = vm.pillar_regions(c["x0"])
        fig, ax = plt.subplots(figsize=(6, 3.3))
        top = c["x0"][:, 2] >= np.max(c["x0"][:, 2]) - 1e-6
        ax.scatter(c["x0"][top, 0] / 1000, c["x0"][top, 1] / 1000, s=1, color="0.8")
        for k, col in (("centre", "tab:blue"), ("between", "tab:orange"), ("triangle", "tab:green")):
            m = r[k] & top
            ax.scatter(c["x0"][m, 0] / 1000, c["x0"][m, 1] / 1000, s=1, color=col, label=k)
        ax.set_aspect("equal")
        ax.legend(fontsize=7, markerscale=6, loc="upper center", ncol=3)
        ax.set_title("Pillar mold: measurement regions (cast positions, top layer)", fontsize=9)
        save(fig, "pillar_regions.png")

    # Calibration: Delta(rho) and the predicted contraction.
    cal = N["calibration"]
    if "table" in cal:
        rho = np.linspace(0, 8e6, 200)
        dd, cc = cal["curve_delta"], cal["curve_monotone"]
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
        for (cell, (r0, lo, hi)), col in zip(RHO0.items(), ("tab:blue", "tab:red")):
            d = 1 - 0.5 ** (rho / r0)
            axes[0].plot(rho / 1e6, d, "--", color=col, label=f"{cell}: ρ0' = {r0 / 1e6:.3g}e6")
            axes[0].fill_between(rho / 1e6, 1 - 0.5 ** (rho / hi), 1 - 0.5 ** (rho / lo), color=col, alpha=0.15)
            axes[1].plot(rho / 1e6, np.interp(d, dd, cc), "-", color=col, label=cell)
            axes[1].fill_between(rho / 1e6, np.interp(1 - 0.5 ** (rho / hi), dd, cc),
                                 np.interp(1 - 0.5 ** (rho / lo), dd, cc), color=col, alpha=0.15)
        axes[0].axhline(0.8, color="grey", ls=":", lw=0.8)
        axes[0].axhline(0.44, color="grey", ls=":", lw=0.8)
        axes[0].text(0.1, 0.81, "pillar run Δ = 0.8", fontsize=7)
        axes[0].text(0.1, 0.45, "I-shape Δ = 0.44", fontsize=7)
        axes[0].axvline(4, color="grey", lw=0.8)
        axes[0].set_xlabel("density ρ (1e6 cells/ml)")
        axes[0].set_ylabel("Δ = 1 - (1/2)^(ρ/ρ0')")
        axes[0].legend(fontsize=8)
        axes[0].set_title("paper's fits (band: 95% interval)", fontsize=9)
        axes[1].set_xlabel("density ρ (1e6 cells/ml)")
        axes[1].set_ylabel("predicted Δr/r0 (96-well)")
        axes[1].legend(fontsize=8)
        axes[1].set_title(f"from condor's 96-well curve, Δ ≤ {CAL_MAX_DELTA:g} (flat beyond: not computed)",
                          fontsize=9)
        if quick:
            fig.suptitle("[QUICK]")
        save(fig, "calibration.png")
    return made


def markdown(N):
    """The doc's tables, from the numbers (docs/validation/numbers.md)."""
    L = ["# Numbers of docs/validation.md (written by scripts/validate.py)", ""]
    if N["quick"]:
        L += ["**QUICK smoke run: coarse lattices, not the doc's numbers.**", ""]
    for name, title in (("well96", "96-well"), ("well24", "24-well")):
        rows = N[name]
        if not rows:
            continue
        L += [f"## {title}: l0 = {rows[0]['l0_um']:g} µm, {rows[0]['cells']} cells, fast preset, seed 1", "",
              "| Δ | Δr/r0 (summary.json) | 1 - r_rms/r0_rms (cells.vtu) | in-plane order | E (κ µm²) | run (s) |",
              "| --- | --- | --- | --- | --- | --- |"]
        L += [f"| {r['delta']:g} | {r['radial']:.4f} | {r['rms_radius']:.4f} | {r['in_plane_order']:.3f} | "
              f"{r['energy']:.6g} | {r['runtime_s']:.0f} |" for r in rows]
        L += ["", f"monotonic: {N[name + '_monotonic']}", ""]
    if N.get("well24_minus_well96_max_abs") is not None:
        L += [f"max |24-well - 96-well| over the common Δ: {N['well24_minus_well96_max_abs']:.4f}", ""]
    if N["well_checks"]:
        L += ["## Well checks: seed, lattice, preset", "",
              "| run | Δ | l0 (µm) | cells | seed | preset | Δr/r0 | E (κ µm²) | trial moves | run (s) |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        L += [f"| {c['id']} | {c['delta']:g} | {c['l0_um']:g} | {c['cells']} | {c['seed']} | {c['preset']} | "
              f"{c['radial']:.4f} | {c['energy']:.6g} | {c['trial_moves']:.3g} | {c['runtime_s']:.0f} |"
              for c in sorted(N["well_checks"], key=lambda c: (c["delta"], c["id"]))]
        L += [""]
    if N["ishape"]:
        L += [f"## I-shaped clamp, l0 = {N['ishape'][0]['l0_um']:g} µm, fast preset, seed 1", "",
              "| Δ | cells | width contraction at x = 0 | at x = ±2 mm | at x = ±3.5 mm | order about x, abs(x) < 4/3 mm | "
              "T̄ ends / strip (all) | (free cells) | (beyond 300 µm of clamps) | run (s) |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        L += [f"| {r['delta']:g} | {r['cells']} | {r['width_contraction_centre']:.4f} | {r['width_contraction_x2mm']:.4f} | "
              f"{r['width_contraction_x3.5mm']:.4f} | {r['centre_order_x']:.4f} | "
              f"{r['tension_ends_over_strip']:.2f} | {r['tension_ends_free_over_strip']:.2f} | "
              f"{r['tension_ends_beyond_shell_over_strip']:.2f} | {r['runtime_s']:.0f} |"
              for r in N["ishape"]]
        L += [""]
    if N["pillar"]:
        keys = [("cells", "cells", "{}"), ("energy", "E (κ µm²)", "{:.6g}"),
                ("width_centre_um", "width at centre (µm)", "{:.0f}"),
                ("width_pillars_um", "width at pillar line (µm)", "{:.0f}"),
                ("bow_tie_ratio", "bow tie: centre / pillar-line width", "{:.3f}"),
                ("width_center_summary", "summary width contraction", "{:.3f}"),
                ("centre_order_x", "centre: order about x", "{:.3f}"),
                ("between_order_y", "between pillars: order about y", "{:.3f}"),
                ("between_order_x", "between pillars: order about x", "{:.3f}"),
                ("centre_S", "centre: order magnitude S", "{:.3f}"),
                ("triangle_S", "triangle: order magnitude S", "{:.3f}"),
                ("centre_in_plane_order", "centre: in-plane order", "{:.3f}"),
                ("triangle_in_plane_order", "triangle: in-plane order", "{:.3f}"),
                ("tension_mean", "T̄ mean, all cells", "{:.3f}"),
                ("tension_fixed", "T̄ mean, held cells", "{:.3f}"),
                ("tension_free_mean", "T̄ mean, free cells", "{:.3f}"),
                ("tension_free_shell_300um", "T̄ free cells within 300 µm of a pillar", "{:.3f}"),
                ("tension_between_over_mean", "T̄ between / mean (all cells)", "{:.3f}"),
                ("tension_between_free_over_free_mean", "T̄ between / mean (free cells)", "{:.3f}"),
                ("tension_between_core_over_free_mean", "T̄ between, > 300 µm from pillars / free mean", "{:.3f}"),
                ("tension_triangle_over_free_mean", "T̄ triangle / free mean", "{:.3f}"),
                ("tension_centre_over_free_mean", "T̄ centre / free mean", "{:.3f}"),
                ("runtime_s", "run (s)", "{:.0f}")]
        L += ["## Pillar mold, Δ = 0.8", "",
              "| | " + " | ".join(f"{p['id']} ({p['preset']}, l0 {p['l0_um']:g})" for p in N["pillar"]) + " |",
              "| --- |" + " --- |" * len(N["pillar"])]
        for k, lab, fmt in keys:
            L.append(f"| {lab} | " + " | ".join(fmt.format(p[k]) for p in N["pillar"]) + " |")
        L += [""]
    cal = N["calibration"]
    if "table" in cal:
        L += ["## Calibration: Δ(ρ) = 1 - (1/2)^(ρ/ρ0') with the paper's ρ0', and the 96-well curve's Δr/r0", "",
              "| ρ (cells/ml) | C6 Δ [95% CI] | C6 Δr/r0 | astrocytes Δ [95% CI] | astrocytes Δr/r0 |",
              "| --- | --- | --- | --- | --- |"]
        for row in cal["table"]:
            c6, a = row["C6"], row["astrocytes"]
            L.append(f"| {row['density']:.3g} | {c6['delta']:.3f} [{c6['delta_ci'][0]:.3f}, {c6['delta_ci'][1]:.3f}] | "
                     f"{c6['radial']:.3f}{' (beyond curve)' if c6['beyond_curve'] else ''} | "
                     f"{a['delta']:.3f} [{a['delta_ci'][0]:.3f}, {a['delta_ci'][1]:.3f}] | "
                     f"{a['radial']:.3f}{' (beyond curve)' if a['beyond_curve'] else ''} |")
        L += ["", f"C6 at 4e6 cells/ml by the equation: Δ = {cal['c6_4e6_delta_equation']:.4f}", ""]
    if N.get("timings"):
        L += ["## Run times", "", "| run | wall (s) | CPU (s) | load (1 min) |", "| --- | --- | --- | --- |"]
        L += [f"| {t['id']}{' (FAILED)' if 'failed' in t else ''} | {t['wall_s']:.0f} | {t['cpu_s']:.0f} | "
              f"{t['load1']:.2f} |" for t in N["timings"]]
        L += ["", f"total: {sum(t['wall_s'] for t in N['timings']):.0f} s wall, "
              f"{sum(t['cpu_s'] for t in N['timings']):.0f} s CPU", ""]
    return "\n".join(L) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--condor")
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "validation"))
    ap.add_argument("--docs", default=os.path.join(ROOT, "docs", "validation"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--only", default="")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    condor = a.condor
    if not condor:
        for c in ("build/rel/condor", "build/release/condor"):
            if os.path.isfile(os.path.join(ROOT, c)):
                condor = os.path.join(ROOT, c)
                break
    if not condor or not os.path.isfile(condor):
        raise SystemExit("validate.py: no condor binary; build it or pass --condor")
    os.makedirs(a.work, exist_ok=True)
    t0, c0 = time.time(), cpu_children()
    log_path = os.path.join(a.work, "timings.json")
    log = []
    if os.path.isfile(log_path):
        with open(log_path) as f:
            log = json.load(f)
    prefixes = [p for p in a.only.split(",") if p]
    for spec in runs(a.quick):
        if prefixes and not any(spec[0].startswith(p) for p in prefixes):
            continue
        if run_one(condor, a.work, spec, a.threads, log):
            with open(log_path, "w") as f:
                json.dump(log, f, indent=1)
    wall, cpu = time.time() - t0, cpu_children() - c0
    N = numbers(a.work, a.quick)
    N["timings"] = log
    N["this_invocation"] = {"wall_s": wall, "cpu_s": cpu, "load1_at_end": os.getloadavg()[0],
                            "condor": condor, "threads": a.threads}
    made = figures(a.work, a.docs, N, a.quick)
    with open(os.path.join(a.docs, "numbers.json"), "w") as f:
        json.dump(N, f, indent=1)
    with open(os.path.join(a.docs, "numbers.md"), "w") as f:
        f.write(markdown(N))
    print(f"figures: {', '.join(made)}; numbers: {os.path.join(a.docs, 'numbers.json')}, numbers.md")
    print(f"validate.py: runs took {wall:.0f} s wall, {cpu:.0f} s CPU (children); "
          f"total of all logged runs {sum(r['wall_s'] for r in log):.0f} s wall, "
          f"{sum(r['cpu_s'] for r in log):.0f} s CPU; load now {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
