#!/usr/bin/python3
"""Per-atom state of fix mps: it migrates with its atoms between ranks, and it
survives write_restart / read_restart.

  check.py migrate HOST     2 ranks, walls carried across the rank boundary
  check.py restart HOST     restart round trip
  check.py restart_ecs HOST a run continued 10 steps after write_restart and
                            one resumed from the file agree: the ECS state
                            (number density and its rate at level k) came back
  check.py restart_pc HOST  the same with the restart written off the pc_reuse
                            cycle (step 15 of 10) and the default AMG: the
                            writing run sets its preconditioner up afresh too
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import mpsdem_run as R  # noqa: E402


def dumps(path):
    """{step: {atom id: {column: value}}} of a dump custom file."""
    return {step: {int(a): {n: cols[n][k] for n in cols} for k, a in enumerate(cols["id"])}
            for step, cols in R.read_dump_steps(path)}


def launch(host, np, infile, work, nvalues, variables=()):
    fmt = '"' + " ".join(["%d"] + ["%.16g"] * nvalues) + '"'
    with open(os.path.join(work, "dump_format.in"), "w") as f:
        f.write(f"dump_modify d format {'line ' if host == 'lammps' else ''}{fmt}\n")
    cmd = R.mpirun_prefix(np) + [R.launcher(host), "-in", os.path.join(HERE, infile),
                                 "-log", "log." + infile, "-screen", "none"]
    for key, value in variables:
        cmd += ["-var", key, value]
    proc = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if proc.returncode != 0:
        print(proc.stdout[-3000:])
        log = os.path.join(work, "log." + infile)
        if os.path.exists(log):
            with open(log) as f:
                print(f.read()[-3000:])
        sys.exit(f"FAIL: {infile} on {host} did not run")


def migrate(host, work):
    launch(host, 2, "in.migrate", work, 2)
    d = dumps(os.path.join(work, "state.dump"))
    before, after = d[10], d[19]   # MPS step at 10; at 19 the state is still that of step 10
    # 2 ranks split the x-periodic box [0, 0.48] at 0.24: crossing 0.24 or the
    # periodic boundary means the atom changed owner (LIGGGHTS has no 'proc' to dump)
    def side(x):
        return 0 if x % 0.48 < 0.24 else 1
    crossed = [i for i in before if side(before[i]["x"]) != side(after[i]["x"])]
    pressured = [i for i in crossed if before[i]["f_water[1]"] != 0.0]
    assert len(pressured) >= 5, f"only {len(pressured)} atoms with pressure changed rank"
    moved = crossed
    bad = [i for i in before if before[i]["f_water[1]"] != after[i]["f_water[1]"]]
    print(f"{host}: {len(moved)} atoms changed rank between steps 10 and 19 "
          f"({len(pressured)} of them with pressure); {len(bad)} lost or changed their state")
    if bad:
        sys.exit("FAIL: per-atom state did not follow its atom")


def restart(host, work):
    launch(host, 1, "in.restart1", work, 5)
    launch(host, 1, "in.restart2", work, 5)
    before = dumps(os.path.join(work, "before.dump"))
    after = dumps(os.path.join(work, "after.dump"))
    b, a = before[max(before)], after[max(after)]
    assert set(a) == set(b)
    nonzero = sum(1 for i in b if b[i]["f_water[1]"] != 0.0)
    assert nonzero > 100, "no pressure to compare"
    bad = [i for i in b for k in ("f_water[1]", "f_water[2]", "f_water[3]") if b[i][k] != a[i][k]]
    print(f"{host}: restart kept pressure, density and surface flag of {len(b)} atoms "
          f"({nonzero} with pressure); {len(bad)} differ")
    if bad:
        sys.exit("FAIL: restart lost the per-atom state")


def restart_ecs(host, work):
    variables = (("extra", "scheme MPS-HS-ECS"), ("more", "10"))
    launch(host, 1, "in.restart1", work, 5, variables)
    launch(host, 1, "in.restart2", work, 5, variables)
    before = dumps(os.path.join(work, "before.dump"))
    after = dumps(os.path.join(work, "after.dump"))
    step = max(before)
    assert step == max(after) == 30, f"last steps {max(before)}, {max(after)}"
    b, a = before[step], after[step]
    scale = max(abs(b[i]["f_water[1]"]) for i in b)
    diff = max(abs(b[i]["f_water[1]"] - a[i]["f_water[1]"]) for i in b) / scale
    # with the ECS state left out of the restart (checked once by hand) the
    # same 10 steps differ by 2.65e-5, well above the tolerance
    print(f"{host}: MPS-HS-ECS continued vs resumed after 10 steps: max relative pressure "
          f"difference {diff:.2e} (tolerance 1e-8)")
    if not diff <= 1e-8:
        sys.exit("FAIL: the resumed run differs: ECS state not restored")
    # a time step other than the restart file's is named in a warning
    launch(host, 1, "in.restart2", work, 5, (("dt", "1e-4"),))
    with open(os.path.join(work, "log.in.restart2")) as f:
        warned = "differs from the 0.0005 of the restart file" in f.read()
    print(f"{host}: changed time step after read_restart {'warned' if warned else 'NOT warned'}")
    if not warned:
        sys.exit("FAIL: no warning for a time step that differs from the restart file")


def restart_pc(host, work):
    # 15 steps: the preconditioner was set up at solves 1 and 11 and would be
    # reused for 5 more solves after the restart, which the resumed run cannot
    variables = (("first", "15"), ("more", "10"), ("pc", "gamg"), ("rtol", "1e-6"))
    launch(host, 1, "in.restart1", work, 5, variables)
    launch(host, 1, "in.restart2", work, 5, variables)
    before = dumps(os.path.join(work, "before.dump"))
    after = dumps(os.path.join(work, "after.dump"))
    step = max(before)
    assert step == max(after) == 25, f"last steps {max(before)}, {max(after)}"
    b, a = before[step], after[step]
    dx = max(abs(b[i][k] - a[i][k]) for i in b for k in ("x", "y"))
    scale = max(abs(b[i]["f_water[1]"]) for i in b)
    dp = max(abs(b[i]["f_water[1]"] - a[i]["f_water[1]"]) for i in b) / scale
    # without the preconditioner reset at write_restart (checked by hand):
    # positions differ by 9.7e-11 m, pressures by 4.2e-6 (both hosts)
    print(f"{host}: restart at step 15 (pc_reuse 10), continued vs resumed after 10 steps: max "
          f"position difference {dx:.2e} m, max relative pressure difference {dp:.2e} "
          f"(tolerance 1e-14)")
    if not (dx <= 1e-14 and dp <= 1e-14):
        sys.exit("FAIL: the resumed run differs from the continued one: the writing run kept "
                 "a preconditioner the resumed run could not have")


def main():
    mode, host = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as work:
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "..", "parity", "make_data.py"),
                        "channel", os.path.join(work, "parity.data")], check=True)
        {"migrate": migrate, "restart": restart, "restart_ecs": restart_ecs,
         "restart_pc": restart_pc}[mode](host, work)
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
