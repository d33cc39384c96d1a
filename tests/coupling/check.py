#!/usr/bin/python3
"""One rigid body in a water tank, coupled by fix mps/solid (Models 1 and 4):
the properties the coupling must keep (COUPLING.md, issue "Solids in the
water, part 1").

  check.py momentum HOST   the hydrodynamic forces summed over the body are the
                           force the host's rigid fix integrates, to round-off
  check.py neutral HOST    a body of the water's density stays put: drift below
                           0.5 l0 over 1 s (MPS-HS-HL-ECS-GC-DS, Wendland kernel);
                           check.py neutral HOST SCHEME KERNEL [blob] measures it
                           for another fluid, and with 'blob' the same disc of
                           water instead of a body (doc/coupling.md)
  check.py sinking HOST    a body of density ratio 2.65 sinks at a steady speed,
                           the same with 1 and with 10 DEM sub-steps per MPS step
  check.py parity HOST     1 and 2 ranks agree to the solver tolerance over 100 steps
  check.py restart HOST    a run resumed from a restart file continues exactly,
                           the body included
  check.py dump HOST       dump mps/h5 carries each solid atom's hydrodynamic
                           force (hydro_force); summed over the body it is the
                           body's force of the per-body table, zero elsewhere
  check.py model4 HOST     the same body with a contact sphere (Model 4): it
                           sinks like the Model 1 body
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

L0 = 0.005
HOST_VARS = {
    "lammps": {"astyle": "hybrid sphere bond", "rigid": "rigid/small molecule",
               "ghost": "comm_modify cutoff 0.06"},
    "liggghts": {"astyle": "hybrid granular molecular", "rigid": "rigid molecule", "ghost": ""},
}
# the quiet fluid of the dissertation's accurate scheme (doc/coupling.md:
# the standard kernel's pressure noise moves a neutral body as much as it
# moves the water around it)
QUIET = {"scheme": "MPS-HS-HL-ECS-GC-DS", "extra": "kernel wendland"}
# a tall tank with a viscous fluid: the disc (8 l0 across) reaches its
# terminal speed (Re about 1.5) well before the floor
SINKING = dict(QUIET, rho_s="2650", nu="5e-3", depth="0.3", height="0.32", cy="0.22", t_end="0.5")


def run(host, work, variables, infile="in.body", np=1, name="run"):
    """Runs the body input in its own folder; returns the folder."""
    return R.run_in_folder(host, HERE, ("in.body", "in.body_restart", "body.fixes", "body_blob.fixes", "body.vars", "none.in",
              "rigid_print.in", "dump_h5.in"), os.path.join(work, name),
                           dict(HOST_VARS[host], **variables), infile,
                           dump_format="%d %d %.16g %.16g %.16g %.16g", np=np)


def series(folder):
    """Rows of series.dat: step, x, y, vx, vy, omega_z, Fx, Fy, Fcontact_y[, extra...]."""
    return R.read_ave_time(os.path.join(folder, "series.dat"))


def dumps(path):
    """{step: {atom id: [the other columns]}} of a dump custom file."""
    out = {}
    for step, cols in R.read_dump_steps(path):
        names = [n for n in cols if n != "id"]
        out[step] = {int(a): [cols[n][k] for n in names] for k, a in enumerate(cols["id"])}
    return out


def momentum(host, work):
    # no weight on the body and no contact: the rigid fix integrates exactly
    # the hydrodynamic force; LAMMPS's fix rigid (not /small) reports it
    folder = run(host, work, dict(rho_s="2650", g_body="0", rigid="rigid molecule", t_end="0.03",
                                  out_every="1", rigid_print="rigid_print.in"))
    ours = {r[0]: r for r in series(folder)}
    rigid = {r[0]: r for r in R.read_ave_time(os.path.join(folder, "rigid.dat"))}
    steps = [k for k in sorted(ours) if k in rigid and k > 0]
    assert len(steps) >= 50, len(steps)
    scale = max(abs(ours[k][7]) for k in steps)
    assert scale > 0.0, "the body felt no hydrodynamic force"
    worst = max(max(abs(ours[k][6] - rigid[k][1]), abs(ours[k][7] - rigid[k][2])) for k in steps)
    print(f"max |F_hydro - F_rigid| = {worst:.3e} of max |F_hydro| = {scale:.3e}")
    return worst <= 1e-12 * scale


def neutral(host, work, fluid=QUIET, blob=False):
    what = "blob of water" if blob else "neutral body"
    extra = {"water_types": "1 4", "fixes_file": "body_blob.fixes"} if blob else {}
    rows = series(run(host, work, dict(fluid, rho_s="1000", t_end="1.0", **extra)))
    x0, y0 = rows[0][1], rows[0][2]
    drift = max(math.hypot(r[1] - x0, r[2] - y0) for r in rows)
    print(f"{what} ({fluid['scheme']} {fluid['extra'] or 'traditional kernel'}): largest drift over "
          f"1 s {drift / L0:.3f} l0 (limit 0.5 l0)")
    return drift < 0.5 * L0


def sinking(host, work):
    dt_mps = 1e-3
    speeds, final = {}, {}
    for n in (1, 10):
        rows = series(run(host, work, dict(SINKING, every=str(n), dt=str(dt_mps / n),
                                           out_every=str(10 * n)), name=f"every{n}"))
        dt = dt_mps / n
        speeds[n] = (R.mean_sinking_speed(rows, dt, 0.15, 0.30), R.mean_sinking_speed(rows, dt, 0.30, 0.45),
                     R.mean_sinking_speed(rows, dt, 0.20, 0.50))
        final[n] = rows[-1][2]
    return J.substeps(speeds, final, L0, ('0.15-0.30', '0.30-0.45'))


def parity(host, work):
    common = dict(rho_s="2650", t_end="0.05", dt="5e-4", out_every="1", extra="rtol 1e-10")
    one = {r[0]: r for r in series(run(host, work, common, np=1, name="np1"))}
    two = {r[0]: r for r in series(run(host, work, common, np=2, name="np2"))}
    return J.parity(one, two, L0)


def restart(host, work):
    # 4 DEM steps per MPS step, the file written at step 42, inside an MPS
    # step's window.  The run that writes the file goes on with a new 'run',
    # as the resumed one does: both set up at step 42 (with an exact solve, so
    # that only the state the file carries can differ)
    dt = 1.25e-4
    common = dict(rho_s="2650", every="4", dt=str(dt), dump_every="40", dump_format="format.in",
                  extra="rtol 1e-12 -mps_pc_type jacobi", out_every="1")
    first = run(host, work, dict(common, t_end=str(42 * dt), after="write_restart body.restart",
                                 more="38"), name="first")
    resumed = os.path.join(work, "resumed")
    os.makedirs(resumed)
    shutil.copy(os.path.join(first, "body.restart"), resumed)
    run(host, work, dict(common, t_end=str(38 * dt)), infile="in.body_restart", name="resumed")
    a = dumps(os.path.join(first, "body.dump"))
    b = dumps(os.path.join(resumed, "body.dump"))[80]
    a, start = a[80], a[0]
    assert a.keys() == b.keys()
    worst = max(abs(u - v) for k in a for u, v in zip(a[k][1:], b[k][1:]))
    moved = max(abs(u - v) for k in a for u, v in zip(a[k][1:3], start[k][1:3]))
    # the body itself, from series.dat: the same at every step after 42;
    # positions against l0, velocities against the largest speed (spin: per
    # l0), forces against the largest hydrodynamic force
    sa = {r[0]: r for r in series(first)}
    sb = {r[0]: r for r in series(resumed)}
    steps = range(43, 81)
    speed = max(abs(sa[k][c]) for k in steps for c in (3, 4))
    force = max(abs(sa[k][c]) for k in steps for c in (6, 7))
    scale = [1.0, L0, L0, speed, speed, speed / L0, force, force, force]
    body = max(abs(sa[k][c] - sb[k][c]) / scale[c] for k in steps for c in range(1, 9))
    # checked once by hand: with the held force left out of the file the body
    # differs by 0.58, with the window's start left out by 0.098
    print(f"restart: largest difference at step 80 {worst:.3e} in atoms (which moved up to "
          f"{moved:.3e}), {body:.3e} in the body's centre, velocity, spin and forces (relative to l0, "
          "the largest speed and force; tolerance 1e-10)")
    return moved > 0.0 and worst <= 1e-10 and body <= 1e-10


def model4(host, work):
    # the same sinking disc, its contacts on one sphere per body: to the water
    # it is the same cluster, so it sinks as Model 1's does
    speeds = {}
    for model in (1, 4):
        extra = {"solid_extra": "contact contact"} if model == 4 else {}
        rows = series(run(host, work, dict(SINKING, model=str(model), dt="1e-3", out_every="10",
                                           t_end="0.3", **extra), name=f"model{model}"))
        speeds[model] = R.mean_sinking_speed(rows, 1e-3, 0.1, 0.3)
    gap = abs(speeds[4] / speeds[1] - 1.0)
    print(f"sinking speed over 0.1-0.3 s: Model 1 {speeds[1]:.4f} m/s, Model 4 {speeds[4]:.4f} m/s "
          f"({gap:.2%} apart; limit 5 %)")
    return speeds[1] > 0.05 and gap < 0.05


def dump(host, work):
    import h5py   # Debian's python3-h5py, as tests/dump_h5_check.py
    folder = run(host, work, dict(rho_s="2650", t_end="0.02", dt="5e-4", out_every="20",
                                  dump_h5="dump_h5.in"))
    body = {r[0]: r for r in series(folder)}
    with h5py.File(os.path.join(folder, "snap.h5"), "r") as f:
        g = f["step_40"]
        force, kind = g["hydro_force"][:], g["type"][:]
    solid = kind == 4
    total = force[solid].sum(axis=0)
    scale = abs(body[40][7])
    elsewhere = abs(force[~solid]).max()
    with open(os.path.join(folder, "snap.xdmf")) as f:
        indexed = "hydro_force" in f.read()
    print(f"hydro_force summed over the body at step 40: ({total[0]:.6g}, {total[1]:.6g}), the body's "
          f"force ({body[40][6]:.6g}, {body[40][7]:.6g}); largest elsewhere {elsewhere:.3g}; "
          f"in the XDMF index: {indexed}")
    return (scale > 0 and abs(total[0] - body[40][6]) <= 1e-9 * scale and
            abs(total[1] - body[40][7]) <= 1e-9 * scale and elsewhere == 0.0 and indexed)


TESTS = {"momentum": momentum, "neutral": neutral, "sinking": sinking, "parity": parity,
         "restart": restart, "model4": model4,
         "dump": dump}


def options(args):
    """neutral HOST SCHEME KERNEL [blob]"""
    if args[0] == "neutral" and len(args) > 2:
        kernel = args[3] if len(args) > 3 else "traditional"
        return {"fluid": {"scheme": args[2], "extra": "" if kernel == "traditional" else
                          f"kernel {kernel}"}, "blob": "blob" in args[4:]}
    return {}


if __name__ == "__main__":
    sys.exit(J.main(TESTS, HOST_VARS, __doc__, options))
