#!/usr/bin/python3
"""One large disc in a water tank that the water fills, coupled by fix
mps/solid Models 2 and 3 (COUPLING.md, issue "Solids in the water, part 2").

  check.py momentum HOST NP  over every MPS step the exchange impulse given to
                             the disc is minus the one taken from the water, to
                             round-off, and the host integrates exactly the
                             force and torque the fix reports (NP ranks)
  check.py neutral HOST M    a disc of the water's density stays put: drift below
                             0.5 l0 over 1 s (Model M)
  check.py sinking HOST      a disc of density ratio 2.65 (Model 3) sinks at a
                             steady speed, the same with 1 and with 10 DEM
                             sub-steps per MPS step
  check.py parity HOST       1 and 2 ranks agree to the solver tolerance over 100 steps
  check.py restart HOST      a run resumed from a restart file continues exactly
  check.py dkt HOST          the dkt's two disks (examples/dkt, d = 5 l0, contacts
                             on) on 1 and 2 ranks agree to the solver tolerance
                             over 100 MPS steps
  check.py periodic HOST NP  a disc across a periodic boundary (the water it
                             overlaps there seen through periodic images, on
                             NP ranks): the impulses cancel, and a disc of the
                             water's density stays put
"""
import math
import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import mpsdem_run as R  # noqa: E402
sys.path.insert(0, os.path.join(HERE, ".."))
import judges as J  # noqa: E402

L0 = 0.0025
RADIUS = 0.01
HOST_VARS = {
    "lammps": {"astyle": "sphere", "integrate": "nve/sphere disc"},
    # LIGGGHTS's nve/sphere takes a disc's inertia in 2D (HOSTS.md)
    "liggghts": {"astyle": "granular", "integrate": "nve/sphere"},
}
# a tall tank with a viscous fluid: the disc (8 l0 across) sinks at about
# 0.29 m/s (Re about 6), within 4 % steady after 0.3 s (the viscous time
# d^2 / nu is 0.4 s); nu 1e-3 keeps the explicit viscous term stable at
# this l0 and MPS step
SINKING = dict(model="3", rho_s="2650", nu="1e-3", depth="0.42", height="0.44", cy="0.34",
               t_end="0.7")


def run(host, work, variables, infile="in.sphere", np=1, name="run"):
    """Runs the disc input in its own folder; returns the folder."""
    files = ("in.sphere", "in.sphere_restart", "in.periodic", "sphere.fixes", "restart.vars", "none.in")
    return R.run_in_folder(host, HERE, files, os.path.join(work, name),
                           dict(HOST_VARS[host], **variables), infile,
                           dump_format="%d %.16g %.16g %.16g %.16g %.16g %.16g %.16g", np=np)


def series(folder):
    """Rows of series.dat: step, x, y, vx, vy, omega_z, Fx, Fy, Tz, J_water x y, J_spheres x y."""
    return R.read_ave_time(os.path.join(folder, "series.dat"))


def momentum(host, work, np=1):
    rho_s, dt, g = 2650.0, 5e-4, 9.81
    # a disc thrown sideways (and spun, where the host can set a spin) through still water
    spin = {"w0": "20"} if host == "lammps" else {}
    rows = series(run(host, work, dict(rho_s=str(rho_s), vx0="0.2", t_end="0.03", dt=str(dt),
                                       out_every="1", **spin), np=np))
    mass = rho_s * math.pi * RADIUS ** 2
    inertia = 0.5 * mass * RADIUS ** 2
    jscale = max(max(abs(r[9]), abs(r[10])) for r in rows)
    exchange = max(max(abs(r[9] + r[11]), abs(r[10] + r[12])) for r in rows)
    print(f"exchange impulse per MPS step: largest {jscale:.3e}, largest |J_water + J_disc| "
          f"{exchange:.3e} (limit 1e-12 of the largest)")
    # velocity Verlet: M (v1 - v0) / dt = (F0 + F1) / 2 + M g, I (w1 - w0) / dt = (T0 + T1) / 2
    fscale = max(max(abs(r[6]), abs(r[7])) for r in rows)
    tscale = max(abs(r[8]) for r in rows)
    force_gap = torque_gap = 0.0
    for a, b in zip(rows, rows[1:]):
        fx = mass * (b[3] - a[3]) / dt - 0.5 * (a[6] + b[6])
        fy = mass * (b[4] - a[4]) / dt + mass * g - 0.5 * (a[7] + b[7])
        tz = inertia * (b[5] - a[5]) / dt - 0.5 * (a[8] + b[8])
        force_gap = max(force_gap, abs(fx), abs(fy))
        torque_gap = max(torque_gap, abs(tz))
    print(f"host against the fix: force {force_gap:.3e} of {fscale:.3e}, torque {torque_gap:.3e} "
          f"of {tscale:.3e} (limit 1e-8 of the largest weight or torque)")
    weight = mass * g
    ok = jscale > 0.0 and exchange <= 1e-12 * jscale and force_gap <= 1e-8 * max(fscale, weight)
    if spin:
        ok &= tscale > 0.0 and torque_gap <= 1e-8 * tscale
    return ok


def neutral(host, work, model="3"):
    rows = series(run(host, work, dict(model=model, rho_s="1000", t_end="1.0")))
    x0, y0 = rows[0][1], rows[0][2]
    drift = max(math.hypot(r[1] - x0, r[2] - y0) for r in rows)
    print(f"Model {model}, disc of the water's density: largest drift over 1 s {drift / L0:.3f} l0 "
          "(limit 0.5 l0)")
    return drift < 0.5 * L0


def sinking(host, work):
    dt_mps = 1e-3
    speeds, final = {}, {}
    for n in (1, 10):
        dt = dt_mps / n
        rows = series(run(host, work, dict(SINKING, every=str(n), dt=str(dt), out_every=str(10 * n)),
                          name=f"every{n}"))
        speeds[n] = (R.mean_sinking_speed(rows, dt, 0.3, 0.5), R.mean_sinking_speed(rows, dt, 0.5, 0.7),
                     R.mean_sinking_speed(rows, dt, 0.3, 0.7))
        final[n] = rows[-1][2]
    return J.substeps(speeds, final, L0, ('0.3-0.5', '0.5-0.7'))


def parity(host, work):
    common = dict(rho_s="2650", vx0="0.1", t_end="0.05", dt="5e-4", out_every="1",
                  extra="kernel wendland rtol 1e-10")
    one = {r[0]: r for r in series(run(host, work, common, np=1, name="np1"))}
    two = {r[0]: r for r in series(run(host, work, common, np=2, name="np2"))}
    return J.parity(one, two, L0)


def restart(host, work):
    # 4 DEM steps per MPS step, the file written at step 42, inside an MPS
    # step's window; both runs set up at step 42 (see tests/coupling/check.py)
    dt = 1.25e-4
    common = dict(rho_s="2650", vx0="0.1", every="4", dt=str(dt), dump_every="40",
                  dump_format="format.in", extra="kernel wendland rtol 1e-12 -mps_pc_type jacobi",
                  out_every="1")
    first = run(host, work, dict(common, t_end=str(42 * dt), after="write_restart sphere.restart",
                                 more="38"), name="first")
    resumed = os.path.join(work, "resumed")
    os.makedirs(resumed)
    shutil.copy(os.path.join(first, "sphere.restart"), resumed)
    run(host, work, dict(common, t_end=str(38 * dt)), infile="in.sphere_restart", name="resumed")
    sa = {r[0]: r for r in series(first)}
    sb = {r[0]: r for r in series(resumed)}
    steps = range(43, 81)
    speed = max(abs(sa[k][c]) for k in steps for c in (3, 4))
    force = max(abs(sa[k][c]) for k in steps for c in (6, 7))
    scale = [1.0, L0, L0, speed, speed, speed / L0, force, force, force * L0]
    worst = max(abs(sa[k][c] - sb[k][c]) / scale[c] for k in steps for c in range(1, 9))
    moved = abs(sa[80][1] - sa[43][1]) / L0
    print(f"restart: largest difference over steps 43-80 {worst:.3e} in the disc's centre, "
          f"velocity, spin, force and torque (relative to l0, the largest speed and force), the "
          f"disc moved {moved:.3f} l0; tolerance 1e-10")
    return moved > 0.0 and worst <= 1e-10


def periodic(host, work, np=1):
    # moving sideways along the boundary: the overlap is split across it all the time
    rows = series(run(host, work, dict(rho_s="1000", vx0="0.05", t_end="0.3", out_every="5"),
                      infile="in.periodic", np=np))
    jscale = max(max(abs(r[9]), abs(r[10])) for r in rows)
    exchange = max(max(abs(r[9] + r[11]), abs(r[10] + r[12])) for r in rows)
    drift = max(abs(r[2] - rows[0][2]) for r in rows)
    print(f"disc across the periodic boundary on {np} rank(s): |J_water + J_disc| {exchange:.3e} of "
          f"{jscale:.3e} (limit 1e-12 of it); vertical drift over 0.3 s {drift / L0:.3f} l0 "
          "(limit 0.5 l0)")
    return jscale > 0.0 and exchange <= 1e-12 * jscale and drift < 0.5 * L0


def dkt(host, work):
    # the example itself, coarse, every MPS step written, an exact solve
    source = os.path.join(R.ROOT, "examples", "dkt")
    files = ("in.dkt", "pre.lammps", "pre.liggghts", "dem.lammps", "dem.liggghts")
    l0, every = 0.004, 6
    dt_mps = 0.2 * l0 / 1.7
    variables = dict(potentials=os.path.join(R.ROOT, "potentials"), host=host, l0=l0, every=every,
                     dt_mps=dt_mps, dt=dt_mps / every, t_end=100 * dt_mps, out_dt=dt_mps,
                     extra="rtol 1e-10")
    rows = {}
    for np in (1, 2):
        folder = R.run_in_folder(host, source, files, os.path.join(work, f"dkt{np}"), variables,
                                 "in.dkt", np=np)
        rows[np] = {r[0]: r for r in R.read_ave_time(os.path.join(folder, "series.dat"))}
    steps = sorted(set(rows[1]) & set(rows[2]))
    assert len(steps) >= 100, len(steps)
    one, two = [rows[1][k] for k in steps], [rows[2][k] for k in steps]
    # columns: step, A x y vx vy, B x y vx vy
    vscale = max(abs(r[c]) for r in one for c in (3, 4, 7, 8))
    dx = max(abs(a[c] - b[c]) for a, b in zip(one, two) for c in (1, 2, 5, 6)) / l0
    dv = max(abs(a[c] - b[c]) for a, b in zip(one, two) for c in (3, 4, 7, 8)) / vscale
    print(f"dkt, 1 vs 2 ranks over {len(steps)} MPS steps: disks' positions {dx:.2e} l0, velocities "
          f"{dv:.2e} of the largest (limit 1e-6)")
    return vscale > 0.0 and max(dx, dv) < 1e-6


TESTS = {"momentum": momentum, "periodic": periodic, "dkt": dkt, "neutral": neutral,
         "sinking": sinking, "parity": parity, "restart": restart}


def options(args):
    """momentum and periodic HOST NP, neutral HOST MODEL"""
    if args[0] in ("momentum", "periodic") and len(args) > 2:
        return {"np": int(args[2])}
    if args[0] == "neutral" and len(args) > 2:
        return {"model": args[2]}
    return {}


if __name__ == "__main__":
    sys.exit(J.main(TESTS, HOST_VARS, __doc__, options))
