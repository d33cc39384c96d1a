"""pour: grains that the host inserts above a tank of still water during the
run (issue "Grains that the host pours in"; examples/pour), DEM-MPS Model 3.
LIGGGHTS inserts with fix insert/pack (--host liggghts), LAMMPS with fix
pour (--host lammps, validate's default).  After the wet run, the same
pour runs dry on the host's own executable (liggghts / lmp: no package
style) with the same insertion: the reference.

  tools/validate pour --host liggghts [--quick] [--np N]

Metrics, from the last snapshot of grains.dump (wet) and of the dry run's:
  n_grains, n_grains_dry       grains at the end
  n_inserted, n_inserted_dry   grains the host reports inserted (LIGGGHTS;
                               insert/pack shares each batch between the
                               ranks' parts of its region, and on 2 ranks
                               a batch came out one short)
  n_in_tank                    grains inside the tank at the end (wet)
  bed_height, bed_height_dry   twice the mean height of the grains' centres
                               (a layer of uniform density from the floor to
                               H has its mean centre at H/2), m
  bed_porosity, bed_porosity_dry
                               1 - N V_grain / (W^2 H), W the tank width
  bed_height_rel_diff, bed_porosity_rel_diff
                               wet / dry - 1
  speed_max_end, speed_max_end_dry
                               the fastest grain at the end (m/s)
  exchange_max_rel             largest |J_water + J_grains| over the run,
                               relative to the largest impulse
The quick variant: l0 = 5 mm (d = 2.4 l0), 2 batches of 10, 0.15 s apart,
0.4 s of settling; the full one: l0 = 3 mm (d = 4 l0), 5 batches of 10
0.15 s apart, 0.7 s of settling (in.pour's defaults).
Acceptance: every grain inserted (at least 90 % of batches x per_batch)
is in the tank at the end in both runs, both beds
at rest (fastest grain under 0.05 m/s), the exchange conserving momentum
to 1e-12, and the wet bed's height within 25 % of the dry one's.
"""
import math
import os
import re
import shutil
import subprocess

import mpsdem_run as R

TANK = 0.06
D = 0.012


def variables(quick):
    if quick:
        return {"l0": 0.005, "every": 20, "batches": 2, "per_batch": 10, "t_batch": 0.15,
                "t_settle": 0.4, "default_scheme": "MPS-HS-HL-ECS-GC-DS"}
    return {"l0": 0.003, "every": 12, "batches": 5, "per_batch": 10, "t_batch": 0.15,
            "t_settle": 0.7, "default_scheme": "MPS-HS-HL-ECS-GC-DS"}


def bed(path):
    """(grains, grains in the tank, bed height, porosity, fastest speed) of
    the last snapshot of a grains.dump."""
    step, cols = R.read_last_dump(path)
    if not cols:
        return None
    n = len(cols["id"])
    inside = sum(1 for x, y, z in zip(cols["x"], cols["y"], cols["z"])
                 if 0.0 < x < TANK and 0.0 < y < TANK and 0.0 < z < 0.1)
    height = 2.0 * sum(cols["z"]) / n if n else 0.0
    solid = sum(4.0 / 3.0 * math.pi * r ** 3 for r in cols["radius"])
    porosity = 1.0 - solid / (TANK * TANK * height) if height > 0 else None
    speed = max(math.sqrt(a * a + b * b + c * c) for a, b, c in zip(cols["vx"], cols["vy"], cols["vz"]))
    return n, inside, height, porosity, speed


def run_dry(rundir, variables_, host):
    """The same pour without water on the host's own executable; returns its folder."""
    dry = os.path.join(rundir, "dry")
    os.makedirs(dry, exist_ok=True)
    for name in os.listdir(rundir):
        if name.startswith("in."):
            shutil.copy(os.path.join(rundir, name), dry)
    values = {k: v for k, v in variables_.items() if k in (
        "l0", "every", "batches", "per_batch", "t_batch", "t_settle", "inserter")}
    values.update(mode="dry", host=host, potentials=os.path.join(R.ROOT, "potentials"))
    cmd = [R.launcher(host, plain=True), "-in", "in.pour", "-log", "log.dry", "-echo", "none",
           "-screen", R.screen_target(host)]
    for key, value in values.items():
        cmd += ["-var", key, str(value)]
    subprocess.run(cmd, cwd=dry, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=1800)
    return dry


def inserted(log):
    """Grains the host reports inserted (LIGGGHTS's insert/* fixes), None if it does not."""
    found = re.findall(r"a total of (\d+) particle templates", log)
    return int(found[-1]) if found else None


def metrics(rundir, variables_, log):
    host = "liggghts" if "LIGGGHTS" in log[:2000] else "lammps"
    m = {"l0": float(variables_["l0"]), "grains_expected": int(variables_["batches"]) *
         int(variables_["per_batch"]), "n_inserted": inserted(log)}
    wet = bed(os.path.join(rundir, "grains.dump"))
    if wet is None:
        return m
    m["n_grains"], m["n_in_tank"], m["bed_height"], m["bed_porosity"], m["speed_max_end"] = wet
    rows = R.read_ave_time(os.path.join(rundir, "series.dat"))
    jscale = max(abs(r[c]) for r in rows for c in range(5, 11))
    if jscale > 0:
        m["exchange_max_rel"] = max(abs(r[5 + c] + r[8 + c]) for r in rows for c in range(3)) / jscale
    dry_dir = run_dry(rundir, variables_, host)
    with open(os.path.join(dry_dir, "log.dry"), errors="replace") as f:
        m["n_inserted_dry"] = inserted(f.read())
    dry = bed(os.path.join(dry_dir, "grains.dump"))
    if dry is None:
        return m
    (m["n_grains_dry"], m["n_in_tank_dry"], m["bed_height_dry"], m["bed_porosity_dry"],
     m["speed_max_end_dry"]) = dry
    m["bed_height_rel_diff"] = m["bed_height"] / m["bed_height_dry"] - 1.0
    if m["bed_porosity"] is not None and m["bed_porosity_dry"]:
        m["bed_porosity_rel_diff"] = m["bed_porosity"] / m["bed_porosity_dry"] - 1.0
    return m


def accept(m, quick):
    need = ("n_grains", "n_grains_dry", "bed_height_rel_diff", "exchange_max_rel")
    if any(m.get(k) is None for k in need):
        return False
    # insert/pack fills its region up to per_batch grains, shared between
    # the ranks' parts of it: a batch may come out short
    n = m["grains_expected"]
    wet = m["n_inserted"] if m["n_inserted"] is not None else n
    dry = m["n_inserted_dry"] if m["n_inserted_dry"] is not None else n
    return (m["n_grains"] == wet and m["n_in_tank"] == wet and m["n_grains_dry"] == dry
            and m["n_in_tank_dry"] == dry and min(wet, dry) >= 0.9 * n
            and m["speed_max_end"] < 0.05
            and m["speed_max_end_dry"] < 0.05 and m["exchange_max_rel"] <= 1e-12
            and abs(m["bed_height_rel_diff"]) < 0.25)


CASES = {"pour": ("in.pour", variables, metrics, accept)}
