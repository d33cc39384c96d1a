"""block_dump_3d: 150 blocks (d = 1 cm, rho_s = 1318) dumped from a hopper into
water (dissertation 3.2.6, DEM-MPS Model 4, 3D; BENCHMARKS.md
"block_dump_3d").  z is up (the dissertation's Y).  Run it on 2 ranks
(--np 2).

Metrics (from bodies.dat, every block every out_dt):
  deposited_fraction  at t_end, the blocks resting on the floor: centre below
                      3 d and slower than 0.05 m/s
  t_hopper_empty      when the last block has left the hopper (centre below
                      its gate, z < 0.19 m)
  front_spread        the block cloud's lateral spread where its front passes
                      z = 0.15, 0.10, 0.05 m: the RMS horizontal distance
                      from the tank's axis of the lowest fifth of the blocks
                      (m), one value per height
  drag_mean_A, drag_mean_B, drag_mean_C
                      mean hydrodynamic force on a block in the height bands
                      of fig. 3.2.16 (A: 0.18 >= z > 0.15 m, B: 0.15-0.10,
                      C: 0.10-0.05), over the blocks in the half x >= 0.07 m
                      and the whole run, [horizontal (x), vertical (z)], in
                      units of a block's weight in air M g
  n_blocks            blocks in the run
  front_z             the lowest block centre at t_end (m)
"""
import math
import os

from cylinders_dam_break import snapshots, timing

AXIS = 0.07
HOP_Z0 = 0.19
D = 0.01
M_BLOCK = 1318.0 * 4.0 / 3.0 * math.pi * 0.005 ** 3
BANDS = (("A", 0.15, 0.18), ("B", 0.10, 0.15), ("C", 0.05, 0.10))


def variables(quick):
    # the quick variant: l0 = 5 mm, one layer of blocks (25), 0.25 s; the
    # full one at l0 = d/3, which runs in about half an hour on 2 ranks
    l0 = 0.005 if quick else 0.01 / 3.0
    dt_mps = 0.2 * l0 / math.sqrt(2.0 * 9.81 * 0.07)
    # DEM steps below t_c / 20 = 1.3e-4 s of the blocks' contacts
    every = 7 if quick else 5
    return {"l0": l0, "t_end": 0.25 if quick else 1.5, "layers": 1 if quick else 6, "every": every,
            "dt_mps": dt_mps, "dt": dt_mps / every, "default_scheme": "MPS-HS-HL-ECS-GC-DS"}


def metrics(rundir, variables_, log):
    dt = float(variables_["dt"])
    snaps = snapshots(os.path.join(rundir, "bodies.dat"))
    m = {"l0": float(variables_["l0"])}
    if not snaps:
        return m
    steps = sorted(snaps)
    # rows: x y z vx vy vz Fx Fy Fz
    m["n_blocks"] = len(snaps[steps[0]])
    final = snaps[steps[-1]]
    m["t_last_snapshot"] = steps[-1] * dt
    m["front_z"] = min(r[2] for r in final)
    m["deposited_fraction"] = sum(1 for r in final if r[2] < 3 * D and
                                  math.sqrt(r[3] ** 2 + r[4] ** 2 + r[5] ** 2) < 0.05) / len(final)
    empty = next((s for s in steps if all(r[2] < HOP_Z0 for r in snaps[s])), None)
    m["t_hopper_empty"] = empty * dt if empty is not None else None
    spread = {}
    for s in steps:
        rows = snaps[s]
        front = min(r[2] for r in rows)
        low = sorted(rows, key=lambda r: r[2])[:max(1, len(rows) // 5)]
        rms = math.sqrt(sum((r[0] - AXIS) ** 2 + (r[1] - AXIS) ** 2 for r in low) / len(low))
        for h in (0.15, 0.10, 0.05):
            if h not in spread and front <= h:
                spread[h] = rms
    m["front_spread"] = [spread.get(h) for h in (0.15, 0.10, 0.05)]
    for name, lo, hi in BANDS:
        fx, fz, n = 0.0, 0.0, 0
        for s in steps:
            for r in snaps[s]:
                if lo < r[2] <= hi and r[0] >= AXIS:
                    fx, fz, n = fx + r[6], fz + r[8], n + 1
        # the forces of bodies.dat are in the host's mass units: 3D, kg
        m["drag_mean_" + name] = [fx / n / (M_BLOCK * 9.81), fz / n / (M_BLOCK * 9.81)] if n else None
    m.update(timing(log))
    return m


def accept(m, quick):
    if quick:   # the hopper emptied and the blocks went into the water (a diameter deep)
        return m.get("t_hopper_empty") is not None and (m.get("front_z") or 1.0) < 0.18 - D
    return (m.get("deposited_fraction") or 0.0) >= 0.9


CASES = {"block_dump_3d": ("in.block_dump_3d", variables, metrics, accept)}
