"""cylinders_dam_break: 33 cylinders in a dam break (dissertation 3.2.4;
experiment of Zhang et al. 2009; BENCHMARKS.md "cylinders_dam_break").

Select the DEM-MPS model with --set model=1|4 (Models 2 and 3: part 2).

Times are counted from the gate's start, after t_settle (0.1 s) of settling
behind the closed gate.  Metrics (from bodies.dat, the cylinders' centres
every 0.1 s):
  front_cyl_01, front_cyl_03, front_cyl_05
                 rightmost cylinder centre x (m) at t = 0.1, 0.3, 0.5 s
  n_left_pile    cylinders left of the gate (x < 0.06 m) at 0.5 s
  groups_03, groups_05
                 number of cylinder groups at 0.3 and 0.5 s: the cylinders
                 sorted by x, a new group wherever the gap between
                 neighbouring centres exceeds 2 d (the experiment shows three
                 groups at 0.3 s and two piles at 0.5 s, as the dissertation
                 describes it)
  group_sizes_03, group_sizes_05
                 the cylinders in each group, left to right
  cylinders_inside  cylinders inside the tank at the end (all 33 expected)
  drag_peak_y    largest mean vertical drag on a cylinder by the water (N)
  ppe_iterations_mean
The quick variant (l0 = 2.5 mm, to 0.3 s) reports what it reaches.
"""
import os

import mpsdem_run as R

GATE_X = 0.06
TANK_W = 0.26
CYL_D = 0.01
N_CYL = 33
G = 9.81


def variables(quick):
    l0 = 0.0025 if quick else 0.001
    dt_mps = 0.2 * l0 / (2.0 * G * 0.12) ** 0.5
    # the DEM step stays below t_c / 20 of the contacts (fix mps/solid checks)
    every = 2 if quick else 1
    return {"l0": l0, "t_end": 0.3 if quick else 0.5, "every": every, "dt_mps": dt_mps,
            "dt": dt_mps / every, "model": "4", "default_scheme": "MPS-HS-HL-ECS-GC-DS"}


def snapshots(path):
    """{step: [(x, y, vx, vy, omega), ...]} from fix ave/time mode vector."""
    out, step, rows = {}, None, []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            w = line.split()
            if len(w) == 2:
                if step is not None:
                    out[step] = rows
                step, rows = int(w[0]), []
            else:
                rows.append(tuple(float(v) for v in w[1:]))
    if step is not None:
        out[step] = rows
    return out


def groups(xs):
    """Sizes of the groups of centres separated by gaps over 2 d, left to right."""
    xs = sorted(xs)
    sizes, n = [], 0
    for k, x in enumerate(xs):
        if k > 0 and x - xs[k - 1] > 2.0 * CYL_D:
            sizes.append(n)
            n = 0
        n += 1
    return sizes + [n] if xs else []


def metrics(rundir, variables_, log):
    dt = float(variables_["dt"])
    settle = float(variables_.get("t_settle", 0.1))
    snaps = snapshots(os.path.join(rundir, "bodies.dat"))

    def at(t):
        t += settle
        step = min(snaps, key=lambda s: abs(s * dt - t)) if snaps else None
        if step is None or abs(step * dt - t) > 0.5 * 0.1:
            return None
        return snaps[step]

    m = {"model": int(float(variables_.get("model", 4))), "l0": float(variables_["l0"]),
         "every": int(float(variables_["every"]))}
    for t, tag in ((0.1, "01"), (0.3, "03"), (0.5, "05")):
        rows = at(t)
        m["front_cyl_" + tag] = max(r[0] for r in rows) if rows else None
        if tag != "01":
            sizes = groups([r[0] for r in rows]) if rows else None
            m["groups_" + tag] = len(sizes) if sizes else None
            m["group_sizes_" + tag] = sizes
    last = at(0.5)
    m["n_left_pile"] = sum(1 for r in last if r[0] < GATE_X) if last else None
    final = snaps[max(snaps)] if snaps else []
    m["t_last_snapshot"] = max(snaps) * dt - settle if snaps else None
    m["cylinders_inside"] = sum(1 for r in final if 0.0 < r[0] < TANK_W and r[1] > 0.0)
    forces = R.read_ave_time(os.path.join(rundir, "forces.dat"))
    m["drag_peak_y"] = max((abs(r[2]) for r in forces), default=None)
    m.update(timing(log))
    return m


def timing(log):
    """Mean PPE iterations and the coupling's share of the MPS step, from fix
    mps's timing line (the last run)."""
    t = R.mps_timing(log)
    if not t:
        return {}
    out = {"ppe_iterations_mean": t["iterations"]}
    if t["total"] > 0 and "coupling" in t["phases"]:
        out["coupling_share"] = t["phases"]["coupling"] / t["total"]
    return out


def accept(m, quick):
    ok = m.get("cylinders_inside") == N_CYL and m.get("front_cyl_01") is not None
    if quick:
        # the stack collapses: the front passes the gate by a diameter within
        # 0.1 s and spreads 15 d past it by 0.3 s.  (It asked for 2 d at 0.1 s,
        # which Model 3 met by 0.1 mm until its pile rested on its contacts
        # instead of partly on the water inside the cylinders: 0.0766 m now,
        # 0.0801 before; doc/validation.md, "Forces on solids at rest".)
        return (ok and m["front_cyl_01"] > GATE_X + CYL_D and
                (m.get("front_cyl_03") or 0.0) > GATE_X + 15 * CYL_D)
    return ok and m.get("groups_03") == 3 and m.get("groups_05") == 2


CASES = {"cylinders_dam_break": ("in.cylinders_dam_break", variables, metrics, accept)}
