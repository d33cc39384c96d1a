#!/usr/bin/python3
"""Parity checks: the same read_data input on 1 and 2 ranks, and on LAMMPS
and LIGGGHTS.  Pressures after 60 steps (particles crossing the rank and the
periodic boundary) must agree to the solver tolerance.

  check.py ranks HOST [channel|tank] [FIX KEYWORDS]   1 vs 2 ranks on one host
  check.py ranks4 HOST ..., check.py ranks8 HOST ...  1 vs 4 or 8 ranks (oversubscribed
                                                      on a small machine: the ranks of
                                                      a larger one, with sub-domains
                                                      thinner than the ghost cutoff)
  check.py hosts [channel|tank] [FIX KEYWORDS]        LAMMPS vs LIGGGHTS, 2 ranks
  check.py balanced HOST NP [channel|tank|column] [GRID]
                                                      1 rank vs NP ranks whose cuts fix
                                                      mps/balance moves every 10 steps:
                                                      the same pressures, and the run
                                                      starts balanced; GRID (e.g.
                                                      "4 1 1") for the processors
                                                      command, where cuts move past
                                                      more than one slab

FIX KEYWORDS (one argument) are appended to the fix (a keyword given twice
takes the later value), e.g. a scheme string, or "viscosity implicit nu 0.2
gravity 2 -9.81 0", a viscous flow along the channel where the explicit
term would be refused:
the schemes add ghost exchanges of their own (CMPS minima, DS displacements,
dummy links, ECS state), which this catches.  With HS the dummies' pressures
make the matrix nonsymmetric, so BiCGStab replaces CG.
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import mpsdem_run as R  # noqa: E402

TOL = 1e-6


# threshold 1.0: rebalance at every 10th step, so atoms keep changing ranks
BALANCE = ("fix bal all mps/balance 10 1.0 xy weight group 2 wall 0.2 dummy 0.1\n"
           "thermo_style custom step f_bal f_bal[1] f_bal[2] f_water[1]\n")


def run(host, np, workdir, tag, geometry, extra="", balance=False, grid="* * 1"):
    out = f"{tag}.dump"
    fmt = '"%d %d %.16g %.16g %.16g %.16g %.16g %.16g"'
    with open(os.path.join(workdir, "dump_format.in"), "w") as f:
        f.write(f"dump_modify d format {'line ' if host == 'lammps' else ''}{fmt}\n")
    with open(os.path.join(workdir, "balance.in"), "w") as f:
        f.write(BALANCE if balance else "")
    cmd = R.mpirun_prefix(np) + [R.launcher(host), "-in", os.path.join(HERE, "in.parity"),
                                 "-var", "out", out, "-var", "xbound", "p" if geometry == "channel" else "f", "-log", f"log.{tag}", "-screen", "none",
                                 "-var", "extra", extra, "-var", "ksp", "bcgs" if "HS" in extra else "cg",
                                 "-var", "grid", grid]
    proc = subprocess.run(cmd, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if proc.returncode != 0:
        print(proc.stdout)
        with open(os.path.join(workdir, f"log.{tag}")) as f:
            print(f.read()[-3000:])
        sys.exit(f"FAIL: {host} on {np} rank(s) did not run")
    step, cols = R.read_last_dump(os.path.join(workdir, out))
    if balance:
        check_balanced(os.path.join(workdir, f"log.{tag}"), geometry, np, grid)
    return step, cols


def check_balanced(log, geometry, np, grid):
    """The balancer ran and left the weight even: at step 0 the imbalance
    before (f_bal[1]) and after (f_bal); by the end, how often it moved."""
    with open(log) as f:
        rows = R.thermo_rows(f.read())
    # LIGGGHTS heads the columns without the f_
    def col(row, name):
        return row[name] if name in row else row[name[2:]]
    first, last = rows[0], rows[-1]
    before, after, count = col(first, "f_bal[1]"), col(first, "f_bal"), col(last, "f_bal[2]")
    print(f"fix mps/balance on {np} ranks ({geometry}): imbalance {before:.3f} -> {after:.3f} at "
          f"the start, {count:.0f} rebalancings, {col(last, 'f_bal'):.3f} at step {last['Step']:.0f}")
    # a lattice column's weight is the resolution: within 10 % of even.  On a
    # row of columns a cut moves past at most one slab per rebalancing, so
    # there only the end counts
    settled = col(last, "f_bal") if grid != "* * 1" else after
    if not settled <= 1.10:
        sys.exit(f"FAIL: fix mps/balance left an imbalance of {settled:.3f}")
    if geometry in ("tank", "column") and not before >= 1.3:
        sys.exit(f"FAIL: the tank should start unbalanced on an even grid ({before:.3f})")
    if not count >= 6:
        sys.exit(f"FAIL: fix mps/balance rebalanced {count:.0f} times in 60 steps, not 7")


def compare(a, b, label, geometry):
    (sa, ca), (sb, cb) = a, b
    assert sa == sb == 60, f"dumps at steps {sa}, {sb}"
    assert ca["id"] == cb["id"], "different atom sets"
    pa, pb = ca["f_water[1]"], cb["f_water[1]"]
    scale = max(abs(p) for p in pa)
    assert scale > 100.0, f"pressures too small to compare ({scale})"
    diff = max(abs(x - y) for x, y in zip(pa, pb)) / scale
    dx = max(abs(x - y) for x, y in zip(ca["x"], cb["x"]))
    moving = sum(1 for v in ca["vx"] if abs(v) > 0.01)
    # velocities relative to the largest speed: a viscous term that reaches
    # across ranks (viscosity implicit) shows there before the pressures
    speed = max(max(abs(v) for v in ca["vx"]), max(abs(v) for v in ca["vy"]))
    dv = max(max(abs(x - y) for x, y in zip(ca[c], cb[c])) for c in ("vx", "vy")) / speed
    print(f"{label} ({geometry}): max relative pressure difference {diff:.3e} (tolerance {TOL}), "
          f"max relative velocity difference {dv:.3e} (speed {speed:.3g} m/s), "
          f"max position difference {dx:.3e} m, {moving} moving particles")
    if not diff <= TOL or not dv <= TOL:
        sys.exit(f"FAIL: {label}")


def main():
    with tempfile.TemporaryDirectory() as work:
        many = {"ranks": 2, "ranks4": 4, "ranks8": 8}.get(sys.argv[1])
        if sys.argv[1] == "balanced":
            host, np, geometry = sys.argv[2], int(sys.argv[3]), sys.argv[4]
            grid = sys.argv[5] if len(sys.argv) > 5 else "* * 1"
            subprocess.run(["/usr/bin/python3", os.path.join(HERE, "make_data.py"), geometry,
                            os.path.join(work, "parity.data")], check=True)
            compare(run(host, 1, work, "np1", geometry),
                    run(host, np, work, f"np{np}", geometry, balance=True, grid=grid),
                    f"{host} 1 vs {np} balanced ranks, grid {grid}", geometry)
            print("1 passed, 0 failed")
            return
        if many:
            host, rest = sys.argv[2], sys.argv[3:]
        else:
            host, rest = None, sys.argv[2:]
        geometry = rest[0] if rest else "channel"
        extra = rest[1] if len(rest) > 1 else ""
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "make_data.py"), geometry,
                        os.path.join(work, "parity.data")], check=True)
        if host:
            compare(run(host, 1, work, "np1", geometry, extra),
                    run(host, many, work, f"np{many}", geometry, extra),
                    f"{host} 1 vs {many} ranks {extra}", geometry)
        else:
            compare(run("lammps", 2, work, "lmp", geometry, extra),
                    run("liggghts", 2, work, "lig", geometry, extra), f"LAMMPS vs LIGGGHTS {extra}", geometry)
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
