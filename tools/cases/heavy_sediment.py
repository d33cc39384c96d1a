"""heavy_sediment: heavier liquid particles (group L) and solid grains (group
S), both rho = 2650, settle in water (dissertation 4.5.3.3, DEM-MPS Model 1;
BENCHMARKS.md "heavy_sediment").  Compare the repulsion-based model
(--scheme CMPS-HS-HL-ECS) with DS (the default MPS-HS-HL-ECS-GC-DS).

Metrics:
  settled_fraction_liquid, settled_fraction_solid
                 at t_end, the share of each group resting on the bed: the
                 heavy particles of both groups are counted in columns 2 l0
                 wide; a column of n of them packs to a height n l0 / 2, and a
                 particle counts as settled when its centre lies below that
                 height plus l0 (a particle held still in the water, the
                 dissertation's "unphysical standstill", does not)
  stab_ratio_liquid, stab_ratio_solid
                 sum over the run of each group's stabilising accelerations
                 over the sum of its consistent pressure accelerations (fix
                 mps stabiliser_stats: the P_hat / CMPS repulsion, DS and the
                 collision model against |<grad P>| / rho; figs. 4.5.4, 4.5.7)
  drop_liquid, drop_solid
                 how far each group's mean height fell over the run (m)
  t_breakup      as the other cases (tools/validate)
"""
import math
import os

import mpsdem_run as R
from cylinders_dam_break import timing

HEAVY_TYPE, GRAIN_TYPE = 4, 5


def variables(quick):
    # the quick variant: twice the spacing (and grains twice as large)
    l0 = 0.005 if quick else 0.0025
    dt_mps = 0.2 * l0 / math.sqrt(9.81 * 0.12)
    every = 5 if quick else 10
    return {"l0": l0, "t_end": 0.4 if quick else 1.5, "every": every, "dt_mps": dt_mps,
            "dt": dt_mps / every, "default_scheme": "MPS-HS-HL-ECS-GC-DS"}


def settled_fractions(cols, l0):
    """Share of L and of S resting on the bed (see the module's docstring)."""
    width = 2.0 * l0
    heavy = [(x, y, t) for x, y, t in zip(cols["x"], cols["y"], cols["type"])
             if t in (HEAVY_TYPE, GRAIN_TYPE)]
    bins = {}
    for x, _, _ in heavy:
        bins[int(x // width)] = bins.get(int(x // width), 0) + 1
    out = {}
    for kind, name in ((HEAVY_TYPE, "liquid"), (GRAIN_TYPE, "solid")):
        group = [(x, y) for x, y, t in heavy if t == kind]
        ok = sum(1 for x, y in group if y < bins[int(x // width)] * l0 * l0 / width + l0)
        out["settled_fraction_" + name] = ok / len(group) if group else None
    return out


def metrics(rundir, variables_, log):
    l0 = float(variables_["l0"])
    m = {"l0": l0, "every": int(float(variables_["every"]))}
    step, cols = R.read_last_dump(os.path.join(rundir, "final.txt"))
    dt = float(variables_["dt"])
    if cols:
        cols["type"] = [int(t) for t in cols["type"]]
        m.update(settled_fractions(cols, l0))
        m["t_final_snapshot"] = step * dt
    # series.dat: step, mean y of L, of S, L: sum |a_p|, sum |a_stab|, S: the same, PPE iterations
    rows = R.read_ave_time(os.path.join(rundir, "series.dat"))
    if rows:
        m["drop_liquid"] = rows[0][1] - rows[-1][1]
        m["drop_solid"] = rows[0][2] - rows[-1][2]
        for name, p, s in (("liquid", 3, 4), ("solid", 5, 6)):
            pressure = sum(r[p] for r in rows)
            m["stab_ratio_" + name] = sum(r[s] for r in rows) / pressure if pressure > 0 else None
    m.update(timing(log))
    return m


def accept(m, quick):
    drops = (m.get("drop_liquid"), m.get("drop_solid"))
    if None in drops:
        return False
    l0 = m["l0"]
    if quick:   # both groups sink
        return min(drops) > 2 * l0
    fractions = (m.get("settled_fraction_liquid"), m.get("settled_fraction_solid"))
    return None not in fractions and min(fractions) >= 0.9


CASES = {"heavy_sediment": ("in.heavy_sediment", variables, metrics, accept)}
