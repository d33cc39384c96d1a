#!/usr/bin/python3
"""Flows without a free surface (doc/theory.md, "flows without a free
surface"): the PPE has no Dirichlet row, so it is singular; before the null
space was handled these runs stopped at MPS step 1-3 with "pressure Poisson
equation did not converge".

  check.py periodic HOST   the shear wave u = U sin(ky) in a fully periodic
                           square, 1 and 2 ranks: it decays as exp(-nu k^2 t)
                           (within 3 %), its pressure stays flat, no particle
                           is flagged free surface, 1 and 2 ranks agree
  check.py enclosed HOST   a square tank filled to its lid under gravity, 1 and
                           2 ranks: the pressure gradient is rho g (within 5 %),
                           the fluid's mean pressure is zero, no particle is
                           flagged free surface
  check.py pzero HOST      examples/channel at 40 rows with wall_pressure zero
                           to t = 0.6 s: no particle is flagged free surface
                           (80 were, when negative pressures next to the P = 0
                           walls were clipped and the fluid there rarefied)
"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
sys.path.insert(0, os.path.join(HERE, ".."))
import mpsdem_run as R  # noqa: E402
from judges import main  # noqa: E402

L, U, N, RHO, NU, G = 0.1, 0.01, 24, 1000.0, 1.004e-6, 9.81
FORMAT = "%d %.16g %.16g %.16g %.16g %.16g %.16g %.16g"


def run(host, work, geometry, np, steps):
    folder = os.path.join(work, f"{geometry}-{np}")
    variables = {"geometry": geometry, "flow": "shear" if geometry == "periodic" else "none",
                 "n": N, "steps": steps, "thermo_every": 1, "dump_format": "include format.in",
                 "potentials": os.path.join(HERE, "..", "..", "potentials")}
    files = [f for f in os.listdir(HERE) if f.startswith(("in.", "box.", "walls.", "flow.", "fix."))]
    R.run_in_folder(host, HERE, files, folder, variables, "in.closed", FORMAT, np=np)
    with open(os.path.join(folder, "log.run"), errors="replace") as f:
        rows = R.thermo_rows(f.read())
    step, cols = R.read_last_dump(os.path.join(folder, "final.txt"))
    assert step == steps, f"last dump at step {step}"
    return rows, cols


def surface_free(rows, label):
    # LIGGGHTS names the column water[4], LAMMPS f_water[4]
    key = next(k for k in rows[0] if k.endswith("water[4]"))
    flagged = max(r[key] for r in rows)
    print(f"{label}: at most {flagged:.0f} particles flagged free surface over {len(rows) - 1} steps "
          "(limit 0)")
    return flagged == 0


def periodic(host, work):
    ok, amplitude = True, {}
    steps = 300
    dt = 0.2 * (L / N) / U
    k = 2.0 * math.pi / L
    exact = math.exp(-NU * k * k * steps * dt)
    for np in (1, 2):
        rows, c = run(host, work, "periodic", np, steps)
        # the wave's amplitude: twice the mean of u sin(ky) over the square
        a = 2.0 * sum(u * math.sin(k * y) for u, y in zip(c["vx"], c["y"])) / len(c["vx"]) / U
        p_span = max(c["f_water[1]"]) - min(c["f_water[1]"])
        amplitude[np] = a
        err = abs(a / exact - 1.0)
        print(f"{host} np {np}: amplitude {a:.5f} of U after {steps} steps, exp(-nu k^2 t) = "
              f"{exact:.5f}, {err:.2%} apart (limit 3 %); pressure span {p_span:.3e} Pa "
              f"(rho U^2 = {RHO * U * U:.3e}; limit that)")
        ok &= err < 0.03 and p_span < RHO * U * U and surface_free(rows, f"{host} np {np}")
    gap = abs(amplitude[2] / amplitude[1] - 1.0)
    print(f"1 vs 2 ranks: amplitudes {gap:.2e} apart (limit 1e-4)")
    return ok and gap < 1e-4


def enclosed(host, work):
    ok = True
    for np in (1, 2):
        rows, c = run(host, work, "enclosed", np, 300)
        ys, ps = c["y"], c["f_water[1]"]
        n = len(ys)
        ym, pm = sum(ys) / n, sum(ps) / n
        slope = sum((y - ym) * (p - pm) for y, p in zip(ys, ps)) / sum((y - ym) ** 2 for y in ys)
        err = abs(-slope / (RHO * G) - 1.0)
        print(f"{host} np {np}: dP/dy = {slope:.1f} Pa/m against -rho g = {-RHO * G:.1f} "
              f"({err:.2%} apart, limit 5 %); mean fluid pressure {pm:.2e} Pa "
              f"(limit 1e-6 rho g L)")
        ok &= err < 0.05 and abs(pm) < 1e-6 * RHO * G * L and surface_free(rows, f"{host} np {np}")
    return ok


def pzero(host, work):
    folder = os.path.join(work, "channel")
    source = os.path.join(HERE, "..", "..", "examples", "channel")
    variables = {"rows": 40, "t_end": 0.6, "extra": "wall_pressure zero", "thermo_every": 1000,
                 "potentials": os.path.join(HERE, "..", "..", "potentials")}
    R.run_in_folder(host, source, ["in.channel"], folder, variables, "in.channel")
    # series.dat: step, PPE iterations, free-surface count, max speed
    rows = R.read_ave_time(os.path.join(folder, "series.dat"))
    flagged = max(r[2] for r in rows)
    print(f"{host}: at most {flagged:.0f} particles flagged free surface over {len(rows)} steps "
          f"to t = {rows[-1][0] * 0.1 * (0.01 / 40) ** 2 / 1e-4:.2f} s (limit 0)")
    return len(rows) > 1000 and flagged == 0


if __name__ == "__main__":
    sys.exit(main({"periodic": periodic, "enclosed": enclosed, "pzero": pzero}, ("lammps", "liggghts"),
                  __doc__))
