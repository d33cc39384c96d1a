"""channel: plane Poiseuille flow between two walls, periodic in x, no free
surface (examples/channel; doc/theory.md, "where the wall is").

  tools/validate channel                  rows = 20 particles across H = 0.01 m
  tools/validate channel --set rows=40    a finer lattice

The wall line is halfway between the last fluid row and the first wall row,
y = 0 and y = H; the analytic profile is u(y) = 4 U y (H - y) / H^2.

Metrics (at t_end, the steady state: the slowest transient decays as
exp(-pi^2 nu t / H^2), by e^-10 at t = 1 s):
  slip_velocity    the least-squares parabola through the row means of u,
                   evaluated on the two wall lines, mean of the two, over U
  wall_offset      where that parabola is zero, beyond the wall line, in l0
                   (mean of both walls; positive: the flow sees the wall farther out)
  u_first_row      the mean u of the fluid row next to a wall over the largest
                   row mean (analytic: 4 (1/2)(rows - 1/2)/rows^2 ~ 2/rows)
  profile_l2       the relative L2 error of the row means against u(y)
  centre_speed     the largest row mean over U (analytic 1 - 1/rows^2 for an
                   even number of rows)
  max_surface      the most particles flagged free surface in any step (an
                   enclosed flow has none)
"""

import mpsdem_run as R
from square_patch import log_dt

H = 0.01
U = 0.01


def variables(quick):
    # quick: a coarser lattice, and half the time (the transient has decayed
    # by e^-5 = 0.7 %)
    return {"rows": 10 if quick else 20, "t_end": 0.5 if quick else 1.0,
            "default_scheme": "MPS"}


def row_means(ys, us, l0):
    rows = {}
    for y, u in zip(ys, us):
        rows.setdefault(int(round(y / l0 - 0.5)), []).append(u)
    keys = sorted(k for k in rows if 0 <= k < round(H / l0))
    return [(k + 0.5) * l0 for k in keys], [sum(rows[k]) / len(rows[k]) for k in keys]


def metrics(rundir, variables, log):
    import numpy as np
    rows = int(variables["rows"])
    l0 = H / rows
    m = {"rows": rows, "l0": l0, "dt": log_dt(log, variables), "scheme": variables.get("scheme")}
    cols = R.final_snapshot(rundir, log, m, variables["t_end"])
    if cols is None:
        return m
    y, u = row_means(cols["y"], cols["vx"], l0)
    y, u = np.array(y), np.array(u)
    exact = 4.0 * U * y * (H - y) / H ** 2
    c2, c1, c0 = np.polyfit(y, u, 2)
    fit = np.poly1d([c2, c1, c0])
    m["slip_velocity"] = float(0.5 * (abs(fit(0.0)) + abs(fit(H))) / U)
    roots = sorted(np.roots([c2, c1, c0]).real)
    m["wall_offset"] = float(0.5 * ((0.0 - roots[0]) + (roots[-1] - H)) / l0)
    m["u_first_row"] = float(0.5 * (u[0] + u[-1]) / u.max())
    m["profile_l2"] = float(np.sqrt(np.sum((u - exact) ** 2) / np.sum(exact ** 2)))
    m["centre_speed"] = float(u.max() / U)
    return m


def accept(m, quick):
    """No error, no particle flagged free surface, and the wall where the
    theory puts it: slip velocity below 2 % of U, profile within 3 %
    (quick, 10 rows: 4 % and 6 %)."""
    if m.get("error") or "slip_velocity" not in m:
        return False
    slip, prof = (0.04, 0.06) if quick else (0.02, 0.03)
    return m.get("max_surface", 1) == 0 and m["slip_velocity"] < slip and m["profile_l2"] < prof


CASES = {"channel": ("in.channel", variables, metrics, accept)}
