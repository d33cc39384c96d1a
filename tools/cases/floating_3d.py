"""floating_3d: examples/floating in 3D, a sphere or a box d x d x d/2
(--set shape=sphere|box), DEM-MPS Models 1-4 (--set model=1..4), density
ratio --set density_ratio=R (0 < R < 1), d / l0 = --set d_over_l0=N.
examples/floating_3d/README.md.

Metrics (as floating's): draft_archimedes (from the body's own cells, the
cubes of side l0 around its lattice points, or the exact sphere of Models 2
and 3), draft (the water level minus the body's bottom, mean over the second
half of the run; the level is the mean, over the lattice columns farther than
d from the body's axis, of the highest water particle plus l0/2),
draft_rel_err, drift_l0 (the largest horizontal excursion, in l0).
"""
import math
import os

import mpsdem_run as R
import floating
from floating import archimedes_draft

D, DEPTH = 0.04, 0.06
SPHERES = (2, 3)


def variables(quick):
    # the quick variant: 0.8 s at d = 8 l0, on the ranks given
    return {"t_end": 0.8 if quick else 1.5, "d_over_l0": 8, "default_scheme": "MPS-HS-HL-ECS-GC-DS",
            "default_kernel": "wendland"}


def check(variables_):
    return floating.check(variables_, round_shape="sphere", resting=False)


def cap_volume(radius, h):
    h = min(max(h, 0.0), 2.0 * radius)
    return math.pi * h * h * (3.0 * radius - h) / 3.0


def metrics(rundir, variables_, log):
    ratio = float(variables_.get("density_ratio", 0.5))
    model = int(float(variables_.get("model", 1)))
    l0 = D / float(variables_["d_over_l0"])
    dt = float(variables_.get("dt", 0.1 * l0 / 0.5))
    t_end = float(variables_["t_end"])
    m = {"model": model, "shape": variables_.get("shape", "sphere"), "density_ratio": ratio,
         "d_over_l0": D / l0}
    rows = R.read_ave_time(os.path.join(rundir, "series.dat"))
    if not rows or rows[-1][0] * dt < t_end - 0.02:
        return m
    x0, y0, z0 = rows[0][1], rows[0][2], rows[0][3]
    body = R.read_dump_steps(os.path.join(rundir, "body.dump"))[0][1]
    if model in SPHERES:
        radius = 0.5 * D
        bottom0 = z0 - radius
        draft_a = archimedes_draft(lambda h: cap_volume(radius, h), ratio * 4.0 / 3.0 * math.pi * radius ** 3,
                                   2.0 * radius)
    else:
        cells = [z for z, t in zip(body["z"], body["type"]) if int(t) == 4]
        bottom0 = min(cells) - 0.5 * l0
        below = lambda h: sum(l0 * l0 * min(max(bottom0 + h - (z - 0.5 * l0), 0.0), l0) for z in cells)
        draft_a = archimedes_draft(below, ratio * len(cells) * l0 ** 3, max(cells) + 0.5 * l0 - bottom0)
    above_bottom = z0 - bottom0
    level = {}
    for step, cols in R.read_dump_steps(os.path.join(rundir, "water.dump")):
        top = {}
        for x, y, z in zip(cols["x"], cols["y"], cols["z"]):
            k = (int(math.floor(x / l0)), int(math.floor(y / l0)))
            if math.hypot((k[0] + 0.5) * l0 - x0, (k[1] + 0.5) * l0 - y0) > D:
                top[k] = max(top.get(k, -1e9), z)
        if top:
            level[step] = sum(top.values()) / len(top) + 0.5 * l0
    by_step = {int(r[0]): r for r in rows}
    drafts = [level[s] - (by_step[s][3] - above_bottom) for s in sorted(level)
              if s in by_step and s * dt >= 0.5 * t_end]
    if not drafts:
        return m
    m["draft_archimedes"] = draft_a
    m["draft"] = sum(drafts) / len(drafts)
    m["draft_rel_err"] = m["draft"] / draft_a - 1.0
    m["drift_l0"] = max(math.hypot(r[1] - x0, r[2] - y0) for r in rows) / l0
    return m


def accept(m, quick):
    if m.get("draft_rel_err") is None:
        return False
    return abs(m["draft_rel_err"]) <= 0.02


CASES = {"floating_3d": ("in.floating_3d", variables, metrics, accept)}
CHECKS = {"floating_3d": check}
