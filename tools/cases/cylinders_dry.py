"""cylinders_dry: dry collapse of the 33-cylinder stack of the cylinder dam break
(dissertation 3.2.4, experiment of Zhang et al. 2009; BENCHMARKS.md
"cylinders_dam_break", COUPLING.md "Comparison with LIGGGHTS granular results").
No fluid: the host's granular DEM only, from potentials/cylinders_dem.params.

  tools/validate cylinders_dry --host liggghts --plain   plain liggghts (no package)
  tools/validate cylinders_dry --host liggghts           liggghts_mps, no fix mps
  tools/validate cylinders_dry --host lammps             lmp_mps, pair granular

Times are counted from the gate's start (the stack first settles t_settle behind
the closed gate).  Metrics:
  front_cyl_01, _03, _05   rightmost cylinder centre x at t = 0.1, 0.3, 0.5 s (m)
  n_left_pile              cylinders with centre x < 0.06 m (the gate) at 0.5 s
  profile_01, _03, _05     pile profile: in x bins of 1 cm across the tank, the
                           highest cylinder top (centre y + r) of the cylinders
                           whose centre lies in the bin, 0 for an empty bin (m)
  n_in_tank_min            fewest cylinders inside the tank (0 <= x <= 0.26 m,
                           0 <= y <= 0.26 m) over all snapshots; n_snapshots
  max_speed                largest cylinder speed, sampled every 10 steps (m/s)
The quick variant stops at 0.1 s (front_cyl_01, profile_01 only).
Acceptance: every snapshot has the 33 cylinders inside the tank, and the stack
has collapsed (front_cyl_01 beyond the gate, x > 0.06 m).
"""
import os

import mpsdem_run as R

N_CYL = 33
TANK_W = 0.26          # in.cylinders_dry.stack
TANK_H = 0.26
GATE_X = 0.06
BIN = 0.01
TIMES = (0.1, 0.3, 0.5)
DUMP = "cylinders.dump"


def variables(quick):
    return {"dt": 5.0e-5, "t_settle": 0.1, "t_end": 0.1 if quick else 0.5, "dump_dt": 0.1}


def read_snapshots(path):
    """All snapshots of a dump custom file: {step: {column: [values]}}."""
    return dict(R.read_dump_steps(path))


def at_time(snaps, t, dt, t_settle):
    """The snapshot at gate time t (None when the run has none there)."""
    return snaps.get(int(round((t_settle + t) / dt)))


def in_tank(cols):
    return sum(1 for x, y in zip(cols["x"], cols["y"]) if 0.0 <= x <= TANK_W and 0.0 <= y <= TANK_H)


def profile(cols):
    """Highest cylinder top in each 1 cm bin of x across the tank (0: empty bin)."""
    nbin = int(round(TANK_W / BIN))
    top = [0.0] * nbin
    for x, y, r in zip(cols["x"], cols["y"], cols["radius"]):
        k = min(nbin - 1, max(0, int(x // BIN)))
        top[k] = max(top[k], y + r)
    return top


def tag(t):
    return f"{int(round(10 * t)):02d}"


def dump_metrics(path, dt, t_settle, t_end):
    """The case's metrics from one dump file (also used by tools/plot_cylinders)."""
    snaps = read_snapshots(path)
    m = {"n_snapshots": len(snaps)}
    if snaps:
        m["n_in_tank_min"] = min(in_tank(c) for c in snaps.values())
        m["n_cylinders"] = min(len(c["x"]) for c in snaps.values())
    for t in TIMES:
        if t > t_end + 1e-12:
            continue
        cols = at_time(snaps, t, dt, t_settle)
        if cols is None:
            continue
        m[f"front_cyl_{tag(t)}"] = max(cols["x"])
        m[f"profile_{tag(t)}"] = profile(cols)
        if abs(t - 0.5) < 1e-12:
            m["n_left_pile"] = sum(1 for x in cols["x"] if x < GATE_X)
    return m


def metrics(rundir, variables_, log):
    dt = float(variables_["dt"])
    m = dump_metrics(os.path.join(rundir, DUMP), dt, float(variables_["t_settle"]),
                     float(variables_["t_end"]))
    m["dt"] = dt
    m["profile_bin_m"] = BIN
    speed = os.path.join(rundir, "speed.dat")
    if os.path.exists(speed):
        m["max_speed"] = max(r[1] for r in R.read_ave_time(speed))
    return m


def accept(m, quick):
    needed = ["front_cyl_01"] + ([] if quick else ["front_cyl_03", "front_cyl_05", "n_left_pile"])
    if any(m.get(k) is None for k in needed):
        return False
    return (m.get("n_in_tank_min") == N_CYL and m.get("n_cylinders") == N_CYL
            and m["front_cyl_01"] > GATE_X)


CASES = {
    "cylinders_dry": ({"liggghts": "in.cylinders_dry.liggghts", "lammps": "in.cylinders_dry.lammps"},
                      variables, metrics, accept),
}
