"""cavity: the lid-driven cavity at Re = 100 or 1000 against the centreline
profiles of Ghia, Ghia & Shin (1982) (examples/cavity; reference data in
examples/cavity/reference/ with their provenance).

  tools/validate cavity                                Re = 100, res = 50
  tools/validate cavity --set reynolds=1000 --set res=100
  tools/plot_cavity                                    the profiles, errors and
                                                       convergence orders of the runs

Metrics (at t_end, when the flow is steady: Re = 100 by t U / L = 30):
  u_centreline_l2  relative L2 error of u / U on the vertical centreline
                   x = L/2 at Ghia's 15 interior points of Table I
  v_centreline_l2  the same for v / U on the horizontal centreline y = L/2
                   (Table II)
  The MPS velocity at a point is the average over the fluid particles within
  1.5 l0 weighted by 1 - r / 1.5 l0 (a particle field has no nodes on the
  line), and the profiles are the mean of the eleven snapshots written every
  t_avg / 10 over the last t_avg = 5 L / U (profiles.txt; an instant is noisy: at 100 across one
  snapshot's v error is 0.27 where the 50-across run's is 0.12).
  u_min            the lowest u / U on the vertical centreline (Ghia: -0.21090
                   at Re = 100, -0.38289 at Re = 1000), v_max and v_min likewise
  max_surface      particles flagged free surface (the input says free_surface
                   no: none)
"""
import os

import mpsdem_run as R
from square_patch import log_dt

HERE = os.path.dirname(os.path.abspath(__file__))
REFERENCE = os.path.join(HERE, "..", "..", "examples", "cavity", "reference")
L = 1.0
U = 1.0


def reference(name, reynolds):
    """Ghia's points of one table: [(coordinate, value)], the walls left out."""
    out = []
    with open(os.path.join(REFERENCE, name)) as f:
        header = None
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            cells = line.strip().split(",")
            if header is None:
                header = cells
                continue
            row = dict(zip(header, map(float, cells)))
            coord = row[header[0]]
            if 0.0 < coord < 1.0:
                out.append((coord, row[f"re{int(reynolds)}"]))
    return out


def sample(cols, points, l0, component):
    """Kernel averages of the velocity component at the given (x, y) points."""
    import numpy as np
    x, y = np.array(cols["x"]), np.array(cols["y"])
    u = np.array(cols[component])
    h = 1.5 * l0
    values = []
    for px, py in points:
        r = np.hypot(x - px, y - py)
        w = np.clip(1.0 - r / h, 0.0, None)
        values.append(float(np.sum(w * u) / np.sum(w)) if np.sum(w) > 0 else float("nan"))
    return values


def profiles(snapshots, reynolds, l0):
    """(y, u_mps, u_ghia) on x = L/2 and (x, v_mps, v_ghia) on y = L/2, the
    MPS values averaged over the snapshots (lists of columns)."""
    ru = reference("ghia1982_u_vertical.csv", reynolds)
    rv = reference("ghia1982_v_horizontal.csv", reynolds)
    n = len(snapshots)
    u = [sum(vals) / n for vals in zip(*(sample(c, [(0.5 * L, yy * L) for yy, _ in ru], l0, "vx")
                                         for c in snapshots))]
    v = [sum(vals) / n for vals in zip(*(sample(c, [(xx * L, 0.5 * L) for xx, _ in rv], l0, "vy")
                                         for c in snapshots))]
    return ([(yy, a / U, b) for (yy, b), a in zip(ru, u)],
            [(xx, a / U, b) for (xx, b), a in zip(rv, v)])


def l2(rows):
    num = sum((a - b) ** 2 for _, a, b in rows)
    den = sum(b * b for _, _, b in rows)
    return (num / den) ** 0.5


def averaged_snapshots(rundir, log, m, variables):
    """The snapshots of profiles.txt when the run reached t_end, else [] (m
    gets error, max_surface and t as for any closed-flow run)."""
    m["error"] = R.first_error(log)
    series = R.read_ave_time(os.path.join(rundir, "series.dat")) \
        if os.path.exists(os.path.join(rundir, "series.dat")) else []
    if series:
        m["max_surface"] = max(r[2] for r in series)
    snaps = R.read_dump_steps(os.path.join(rundir, "profiles.txt"))
    if not snaps:
        return []
    m["t"] = snaps[-1][0] * m["dt"]
    # the last snapshot falls within one interval t_avg / 10 of t_end
    if m["t"] < float(variables["t_end"]) - 0.1 * float(variables.get("t_avg", 5.0)) - m["dt"]:
        return []
    return [cols for _, cols in snaps]


def variables(quick):
    # quick: 20 across, to t U / L = 8, averaged over the last 2 (the primary
    # vortex has formed; the profiles are not yet steady, so the quick run
    # checks only that the closed flow runs and approaches Ghia's profiles)
    return {"reynolds": 100, "res": 20 if quick else 50, "t_end": 8.0 if quick else 30.0,
            "t_avg": 2.0 if quick else 5.0, "cfl": 0.2, "default_scheme": "MPS-GC-DS"}


def metrics(rundir, variables, log):
    reynolds = int(variables["reynolds"])
    res = int(variables["res"])
    l0 = L / res
    m = {"reynolds": reynolds, "res": res, "l0": l0, "dt": log_dt(log, variables),
         "scheme": variables.get("scheme")}
    snaps = averaged_snapshots(rundir, log, m, variables)
    if not snaps:
        return m
    m["snapshots_averaged"] = len(snaps)
    pu, pv = profiles(snaps, reynolds, l0)
    m["u_centreline_l2"] = l2(pu)
    m["v_centreline_l2"] = l2(pv)
    m["u_min"] = min(a for _, a, _ in pu)
    m["v_max"] = max(a for _, a, _ in pv)
    m["v_min"] = min(a for _, a, _ in pv)
    return m


def accept(m, quick):
    """Runs without an error or a flagged particle; both centreline errors
    below 0.25 (quick: 0.5).  These bounds only say the vortex is there: the
    measured errors and their convergence are reported in doc/validation.md."""
    if m.get("error") or "u_centreline_l2" not in m:
        return False
    bound = 0.5 if quick else 0.25
    return (m.get("max_surface", 1) == 0 and m["u_centreline_l2"] < bound and
            m["v_centreline_l2"] < bound)


CASES = {"cavity": ("in.cavity", variables, metrics, accept)}
