#!/usr/bin/env python3
"""Regression tests of the paper's validation claims (docs/validation.md) at reduced size: the
real `condor` binary on the sample designs at a coarse lattice spacing, its cells.vtu and
summary.json read independently (meshio, json) by tests/validation/validation_metrics.py.

usage:
  check_validation.py well CONDOR DESIGN.toml L0_UM WORKDIR D1,D2,...   contraction rises with Delta
  check_validation.py pillar CONDOR DESIGN.toml L0_UM WORKDIR SEED      bow tie, alignment, tension
  check_validation.py report CONDOR DESIGN.toml L0_UM WORKDIR SEED...   print the pillar metrics
                                                                        (how the thresholds were measured)
"""

import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import validation_metrics as vm  # noqa: E402


class CheckFailed(Exception):
    pass


def require(cond, msg):
    if not cond:
        raise CheckFailed(msg)


def run(condor, design, l0, out, *extra):
    cmd = [condor, "run", design, "--l0", str(l0), "--out", out, "--preset", "fast", *extra]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if p.returncode != 0:
        raise CheckFailed(f"{' '.join(cmd)} exited {p.returncode}\nstderr: {p.stderr}")
    return vm.read_run(out)


# Thresholds of the pillar check at l0 = 300 µm (2,499 cells), fast preset, measured with
# `check_validation.py report CONDOR share/designs/pillar/pillar.toml 300 DIR 1 2 3 4 5`
# (seeds 1-5; re-measured with main ca4b475, multilevel `fast`: identical to 3 digits except the
# seed-1 bow tie, 0.346 -> 0.348, since at 2,499 cells, below the 20,000-cell threshold, `fast` runs
# without the multilevel start); the full-size values are in docs/validation.md.
#
# bow_tie_ratio (centre width / width at the pillar line x = +-4 mm): 0.348, 0.355, 0.352, 0.346,
# 0.363 (mean 0.353, sd 0.007). An un-narrowed rectangle gives ~1 (cast: 5 mm / ~5 mm); the bound
# 0.6 is ~35 sd above the measured values and still far below 1, so it fails only if the waist
# goes away.
BOW_TIE_MAX = 0.6
# centre_order_x (<P2(s.x)> of the cells with cast |x| < 1 mm): 0.938, 0.930, 0.933, 0.937, 0.928
# (mean 0.933, sd 0.004). Isotropic orientations give 0, cells across the axis -0.5, and the
# between-pillar cells (aligned along y) give ~-0.05 about x. 0.8 is ~30 sd below the measured
# values: it fails when the centre is no longer clearly aligned along the long axis.
CENTRE_ORDER_MIN = 0.8
# between_order_y (<P2(s.y)> of the cells in the gap between the two pillars of one end): 0.432,
# 0.435, 0.440, 0.436, 0.442 (sd 0.004); about x the same cells give ~-0.05. Require > 0.2: the
# short-axis alignment the paper reports there, with a wide margin.
BETWEEN_ORDER_Y_MIN = 0.2
# Tension. The cells held by a pillar and the free shell within 300 µm of its surface carry the
# largest T_bar of all (an effect of holding cells fixed; docs/validation.md), so the between-pillar
# claim is checked on the gap's core, its cells more than 300 µm from a pillar surface, against
# the mean over the free cells. tension_between_core_over_free_mean: 1.845, 1.926, 1.874, 1.883,
# 1.892 (sd 0.03; full size, seed 1: 1.75); the triangular band inward of the gap gives 1.46, 1.49,
# 1.48, 1.48, 1.52 and the centre 0.30-0.38. Require > 1.3 (clearly above the mean, ~18 sd below
# the measured values) and above the triangular band (the next-highest region away from the pillars).
TENSION_RATIO_MIN = 1.3
# Well check (well-96 at l0 = 400 µm, 637 cells, Delta 0.15, 0.5, 0.9), contraction.radial over
# seeds 1, 2, 3: 0.088/0.089/0.086, 0.302/0.296/0.310, 0.553/0.518/0.539 (main ca4b475; 637 cells,
# no multilevel start; the same as before it): neighbouring Deltas are
# 0.2 and more apart against a seed spread of ~0.02, so a fall is a regression, not noise.


def check_well(condor, design, l0, work, deltas):
    shutil.rmtree(work, ignore_errors=True)
    values = []
    for d in deltas:
        s, c = run(condor, design, l0, os.path.join(work, f"d{d:g}"), "--delta", repr(d), "--seed", "1")
        values.append((d, s["contraction"]["radial"], vm.rms_radius_contraction(c)))
    print("delta, contraction.radial, rms-radius contraction:", values)
    for (d0, r0, q0), (d1, r1, q1) in zip(values, values[1:]):
        # Free-floating gel (paper, Sec. III A, Fig. contractvsdelta): dr/r0 increases
        # monotonically with Delta. Both the footprint radius of summary.json and the RMS radius
        # computed here from cells.vtu must rise.
        require(r1 > r0, f"contraction.radial fell from {r0:.4f} at Delta {d0} to {r1:.4f} at {d1}")
        require(q1 > q0, f"RMS-radius contraction fell from {q0:.4f} at Delta {d0} to {q1:.4f} at {d1}")
    # Not far above the paper's ~50% saturation even at the top (sanity against a collapsed lattice:
    # seeds 1-3 give 0.52-0.55 at Delta 0.9).
    require(values[-1][1] < 0.7, f"contraction {values[-1][1]:.3f} at Delta {values[-1][0]}: too large")


def check_pillar(condor, design, l0, work, seed):
    shutil.rmtree(work, ignore_errors=True)
    s, c = run(condor, design, l0, os.path.join(work, "run"), "--seed", str(seed))
    m = vm.pillar_metrics(c, float(l0))
    print(json.dumps({k: v for k, v in m.items()}, indent=1))
    require(m["bow_tie_ratio"] < BOW_TIE_MAX,
            f"no bow tie: centre width / pillar-line width = {m['bow_tie_ratio']:.3f} >= {BOW_TIE_MAX}")
    require(m["width_centre_um"] < m["width_pillars_um"], "tissue not narrower at the centre than at the pillars")
    require(m["centre_order_x"] > CENTRE_ORDER_MIN,
            f"centre cells not along the long axis: order about x {m['centre_order_x']:.3f} <= {CENTRE_ORDER_MIN}")
    require(m["between_order_y"] > BETWEEN_ORDER_Y_MIN,
            f"between-pillar cells not along the short axis: order about y {m['between_order_y']:.3f} "
            f"<= {BETWEEN_ORDER_Y_MIN}")
    require(m["tension_between_core_over_free_mean"] > TENSION_RATIO_MIN,
            f"tension between the pillars / mean of the free cells = "
            f"{m['tension_between_core_over_free_mean']:.3f} <= {TENSION_RATIO_MIN}")
    require(m["tension_between_core"] > m["tension_triangle"],
            f"tension between the pillars {m['tension_between_core']:.3f} not above the triangular band's "
            f"{m['tension_triangle']:.3f}")


def report(condor, design, l0, work, seeds):
    rows = []
    for seed in seeds:
        s, c = run(condor, design, l0, os.path.join(work, f"s{seed}"), "--seed", str(seed))
        m = vm.pillar_metrics(c, float(l0))
        rows.append(m)
        print(f"seed {seed}: cells {s['cells']}, bow tie {m['bow_tie_ratio']:.4f}, centre order x "
              f"{m['centre_order_x']:.4f}, between order y {m['between_order_y']:.4f}, tension between/mean "
              f"{m['tension_between_over_mean']:.4f}, between core / free mean {m['tension_between_core_over_free_mean']:.4f}, "
              f"triangle / free mean {m['tension_triangle_over_free_mean']:.4f}, triangle S {m['triangle_S']:.4f}, runtime "
              f"{s['runtime_seconds']:.1f} s", flush=True)


def main():
    mode, condor, design, l0, work = sys.argv[1:6]
    rest = sys.argv[6:]
    try:
        if mode == "well":
            check_well(condor, design, l0, work, [float(d) for d in rest[0].split(",")])
        elif mode == "pillar":
            check_pillar(condor, design, l0, work, int(rest[0]))
        elif mode == "report":
            report(condor, design, l0, work, [int(s) for s in rest])
        else:
            raise SystemExit(f"unknown mode {mode}")
    except CheckFailed as e:
        print(f"FAILED: {e}", file=sys.stderr)
        sys.exit(1)
    print("ok")


if __name__ == "__main__":
    main()
