"""dkt: drafting, kissing and tumbling of two disks settling in water
(dissertation 4.5.3.1, DEM-MPS Model 3; BENCHMARKS.md "dkt").  Compare the
repulsion-based model (--scheme CMPS-HS-HL-ECS) with DS (the default
MPS-HS-HL-ECS-GC-DS); --set model=2 runs Model 2 on the same scene.  The classic case of Glowinski
et al. (2001) runs with the --set values listed in examples/dkt/README.md.

Metrics:
  t_kiss         first time the gap between the disks' surfaces is below
                 l0/2, so that no water particle fits between them (s); None
                 if it never is
  t_contact      first time the disks touch (gap <= 0, the host's contact), s
  gap_min, t_gap_min
                 the smallest gap over the run (in l0) and when
  settled        1 when both disks are within d of the floor (bottom below d)
                 at t_end, else 0
  v_noise        high-pass RMS of B's vertical velocity while drafting (from
                 0.05 s to t_kiss, or to the end): the velocity minus its
                 centred running mean over 0.05 s (m/s)
  stab_ratio     the occupation-weighted sum over the run of the stabilising
                 accelerations of the water the disks displace over the sum of
                 its consistent pressure accelerations (fix mps
                 stabiliser_stats; figs. 4.5.4, 4.5.7)
  speed_late_A, speed_late_B
                 mean speed of each disk over the last 0.5 s (m/s): a disk held
                 still in the water above the floor (the dissertation's
                 "freeze") has a small speed without having settled
  y_end_A, y_end_B
                 heights of the disks' centres at t_end (m)
"""
import math
import os

import mpsdem_run as R
from cylinders_dam_break import timing

D_DISKS = 0.02


def variables(quick):
    # the quick variant: a coarser spacing (d = 5 l0) and the first 0.3 s
    l0 = 0.004 if quick else 0.0025
    every = 6
    dt_mps = 0.2 * l0 / 1.7
    return {"l0": l0, "t_end": 0.3 if quick else 1.5, "every": every, "dt_mps": dt_mps,
            "dt": dt_mps / every, "default_scheme": "MPS-HS-HL-ECS-GC-DS"}


def metrics(rundir, variables_, log):
    l0 = float(variables_["l0"])
    D = float(variables_.get("d", D_DISKS))
    dt = float(variables_["dt"])
    m = {"l0": l0, "model": int(float(variables_.get("model", 3)))}
    # series.dat: step, A x y vx vy, B x y vx vy, sum |a_p|, sum |a_stab|, PPE iterations
    rows = R.read_ave_time(os.path.join(rundir, "series.dat"))
    if not rows:
        return m
    t = [r[0] * dt for r in rows]
    gap = [math.hypot(r[1] - r[5], r[2] - r[6]) - D for r in rows]
    m["t_kiss"] = next((ti for ti, g in zip(t, gap) if g < 0.5 * l0), None)
    m["t_contact"] = next((ti for ti, g in zip(t, gap) if g <= 0.0), None)
    k_min = min(range(len(gap)), key=lambda k: gap[k])
    m["gap_min"], m["t_gap_min"] = gap[k_min] / l0, t[k_min]
    t_end = t[-1]
    m["t_last"] = t_end
    m["y_end_A"], m["y_end_B"] = rows[-1][2], rows[-1][6]
    bottom_limit = D + 0.5 * D   # centre height: bottom within d of the floor
    m["settled"] = int(rows[-1][2] < bottom_limit and rows[-1][6] < bottom_limit)
    # B's vertical velocity while drafting
    out_dt = t[1] - t[0] if len(t) > 1 else 0.0
    stop = m["t_kiss"] if m["t_kiss"] is not None else t_end
    pick = [k for k, ti in enumerate(t) if 0.05 <= ti <= stop]
    if len(pick) > 4 and out_dt > 0:
        width = max(3, int(round(0.05 / out_dt)) | 1)
        m["v_noise"] = R.high_pass_rms([rows[k][8] for k in pick], width)
    pressure = sum(r[9] for r in rows)
    m["stab_ratio"] = sum(r[10] for r in rows) / pressure if pressure > 0 else None
    late = [r for ti, r in zip(t, rows) if ti >= t_end - 0.5]
    if late:
        m["speed_late_A"] = sum(math.hypot(r[3], r[4]) for r in late) / len(late)
        m["speed_late_B"] = sum(math.hypot(r[7], r[8]) for r in late) / len(late)
    m["drop_A"] = rows[0][2] - rows[-1][2]
    m["drop_B"] = rows[0][6] - rows[-1][6]
    m.update(timing(log))
    return m


def accept(m, quick):
    if m.get("drop_A") is None:
        return False
    if quick:   # both disks sink, the upper one faster (drafting)
        return min(m["drop_A"], m["drop_B"]) > D_DISKS and m["drop_A"] > m["drop_B"]
    return m.get("settled") == 1 and m.get("t_kiss") is not None


CASES = {"dkt": ("in.dkt", variables, metrics, accept)}
