#!/usr/bin/python3
"""compute mps/force on a hydrostatic tank (in.tank: water 0.2 m x 0.1 m, l0 =
5 mm, 800 particles, walls on three sides; doc/compute_mps_force.rst).

  check.py tank HOST [SCHEME]  the bottom carries the water's weight, the sides
                               push apart equally
  check.py ranks HOST          1 and 2 ranks give the same force
  check.py errors              a wrong fix ID, an unknown keyword: a message and
                               a non-zero exit

tank: over the second half of the run (steps 750-1500, the water at rest up to
the pressure noise), the mean vertical force on the bottom's wall and dummy
particles is -W, W = N rho l0^2 g the weight per unit depth of the N fluid
particles (m_i = rho l0^dim), within 5 %; the mean x-forces on the two side
walls cancel to 5 % of the hydrostatic side load rho g h^2 / 2, and each is that
load within 10 %; the bottom's moment about its centroid is small (the tank is
symmetric): |Mz| < 1 % of W times the half width.
ranks: the run is deterministic up to the summation order of the PPE's
parallel solve; over the first 200 steps (before the pressure noise grows
chaotic) the bottom's Fy on 1 and 2 ranks agree to 1e-4 W at every sample
(a compute that counted a pair once per rank that sees it, or missed the pairs
whose wall particle is a ghost, is off by the share of the pairs across the
subdomain face, about 5 % of W here).
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import mpsdem_run as R  # noqa: E402

RHO, G, L0, LENGTH, DEPTH = 998.2, 9.81, 0.005, 0.2, 0.1
COLLISION = "collision 0.5 0.2"   # as examples/hydrostatic: standard MPS needs it at rest


def rho_water():
    for line in open(os.path.join(HERE, "..", "..", "potentials", "water_20C.mps")):
        parts = line.split()
        if len(parts) >= 4 and parts[0] == "variable" and parts[1] == "mps_rho":
            return float(parts[3])
    return RHO


def run(host, np, work, variables):
    folder = os.path.join(work, f"{host}-np{np}")
    os.makedirs(folder, exist_ok=True)
    cmd = R.mpirun_prefix(np) + [R.launcher(host), "-in", os.path.join(HERE, "in.tank"),
                                 "-log", "log.run", "-echo", "none", "-screen", "none",
                                 "-var", "potentials", os.path.join(HERE, "..", "..", "potentials")]
    for key, value in variables.items():
        cmd += ["-var", key, str(value)]
    proc = subprocess.run(cmd, cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, errors="replace", timeout=600)
    log_path = os.path.join(folder, "log.run")
    log = open(log_path, errors="replace").read() if os.path.exists(log_path) else ""
    return proc.returncode, log + proc.stdout, folder


def rows_of(folder):
    # step, N, bottom Fx Fy Mz, left Fx Fy, right Fx Fy, bottom viscous Fy
    return R.read_ave_time(os.path.join(folder, "force.dat"))


def check_tank(host, scheme):
    rho = rho_water()
    with tempfile.TemporaryDirectory() as work:
        rc, log, folder = run(host, 1, work, {"scheme": scheme, "extra": COLLISION})
        if rc != 0 or R.first_error(log):
            print(f"FAIL: the run stopped: {R.first_error(log) or rc}")
            return False
        rows = [r for r in rows_of(folder) if r[0] >= 750]
    n = rows[-1][1]
    weight = n * rho * L0 ** 2 * G
    side = 0.5 * rho * G * (n * L0 ** 2 / LENGTH) ** 2
    mean = [sum(r[k] for r in rows) / len(rows) for k in range(len(rows[0]))]
    fy, mz, fl, fr = mean[3], mean[4], mean[5], mean[7]
    ok = True
    err = (-fy - weight) / weight
    print(f"{host} {scheme}: bottom Fy = {fy:.3f} N/m, weight {weight:.3f} N/m ({100 * err:+.2f} %)")
    ok &= abs(err) < 0.05
    print(f"  sides: left Fx = {fl:.3f}, right Fx = {fr:.3f} N/m, hydrostatic load {side:.3f}; "
          f"sum {fl + fr:+.3f} ({100 * (fl + fr) / side:+.2f} % of the load)")
    ok &= abs(fl + fr) < 0.05 * side
    ok &= abs(-fl / side - 1.0) < 0.10 and abs(fr / side - 1.0) < 0.10
    print(f"  bottom Mz about its centroid {mz:.4f} N m/m (bound {0.01 * weight * LENGTH / 2:.4f})")
    ok &= abs(mz) < 0.01 * weight * LENGTH / 2
    return ok


def check_ranks(host):
    rho = rho_water()
    with tempfile.TemporaryDirectory() as work:
        series = []
        for np in (1, 2):
            rc, log, folder = run(host, np, work, {"steps": 200, "extra": COLLISION})
            if rc != 0 or R.first_error(log):
                print(f"FAIL: np {np}: {R.first_error(log) or rc}")
                return False
            series.append(rows_of(folder))
    weight = series[0][-1][1] * rho * L0 ** 2 * G
    worst = max(abs(a[3] - b[3]) for a, b in zip(*series))
    worst_side = max(max(abs(a[5] - b[5]), abs(a[7] - b[7])) for a, b in zip(*series))
    print(f"{host}: bottom Fy, 1 vs 2 ranks: largest difference {worst:.3e} N/m "
          f"({worst / weight:.2e} W); sides {worst_side:.3e} N/m; samples {len(series[0])}")
    return len(series[0]) == len(series[1]) and worst < 1e-4 * weight and worst_side < 1e-4 * weight


ERRORS = [
    ("compute fb bottom mps/force nowater", "'nowater' is not the ID of a fix mps"),
    ("compute fb bottom mps/force water centre 0 0 0", "unknown keyword 'centre'"),
    ("compute fb bottom mps/force water origin 0 0", "origin needs three coordinates"),
]


def check_errors():
    base = open(os.path.join(HERE, "in.tank")).read()
    ok = True
    with tempfile.TemporaryDirectory() as work:
        for host in ("lammps", "liggghts"):
            for line, expect in ERRORS:
                text = base.replace("compute     fb bottom mps/force water", line, 1)
                path = os.path.join(work, "in.bad")
                open(path, "w").write(text)
                proc = subprocess.run([R.launcher(host), "-in", path, "-echo", "none", "-log", "none",
                                       "-var", "steps", "10", "-var", "potentials",
                                       os.path.join(HERE, "..", "..", "potentials")],
                                      cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                      text=True, errors="replace", timeout=120)
                good = proc.returncode != 0 and expect in proc.stdout and "Segmentation" not in proc.stdout
                print(f"{host}: '{line}': exit {proc.returncode}, "
                      f"{'message found' if expect in proc.stdout else 'message missing'}")
                ok &= good
    return ok


def main():
    what = sys.argv[1] if len(sys.argv) > 1 else ""
    if what == "tank":
        ok = check_tank(sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else "MPS")
    elif what == "ranks":
        ok = check_ranks(sys.argv[2])
    elif what == "errors":
        ok = check_errors()
    else:
        sys.exit(__doc__)
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
