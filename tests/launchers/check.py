#!/usr/bin/python3
"""The launchers: '-h' lists the package's styles, and the styles survive
'clear' (the host rebuilds its style tables there), on both hosts, under
mpirun -np 2 with the usual -in/-var/-log/-screen/-echo flags."""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import mpsdem_run as R  # noqa: E402

STYLES = ("fix mps", "compute mps/probe", "compute mps/front", "dump mps/h5")

# a small tank twice, with 'clear' in between: the second fix mps, compute
# and dump only exist if the styles were registered again
SCRIPT = """
label       again
variable    pass loop 2
units       si
dimension   2
boundary    f f p
atom_style  sphere
atom_modify map array sort 0 0.0
region      box block -0.04 0.24 -0.04 0.3 -0.005 0.005 units box
create_box  3 box
lattice     sq 0.01 origin 0.5 0.5 0.0
region      water block 0 0.2 0 0.1 -0.005 0.005 units box
region      floor block -0.01 0.21 -0.01 0.0 -0.005 0.005 units box
region      under block -0.04 0.24 -0.04 -0.01 -0.005 0.005 units box
create_atoms 1 region water
create_atoms 2 region floor
create_atoms 3 region under
set         group all diameter 0.01
group       water type 1
group       wall type 2
group       dummy type 3
neighbor    0.005 bin
neigh_modify delay 0 every 1 check yes binsize 0.02
timestep    ${dt}
fix         water water mps l0 0.01 gravity 0 -9.81 0 wall wall dummy dummy
compute     pA all mps/probe water 0.1 0.0 0.0
compute     front water mps/front 0.0 0.02
dump        h all mps/h5 5 pass${pass}.h5
thermo_style custom step c_pA c_front f_water[1]
run         5
print       "PASS ${pass} DONE"
clear
next        pass
jump        SELF again
"""


def main():
    failures = 0
    with tempfile.TemporaryDirectory() as work:
        path = os.path.join(work, "in.clear")
        with open(path, "w") as f:
            f.write(SCRIPT)
        for host in ("lammps", "liggghts"):
            out = subprocess.run([R.launcher(host), "-h"], cwd=work, stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT, text=True, errors="replace").stdout
            missing = [s for s in STYLES if s not in out]
            print(f"{'ok  ' if not missing else 'FAIL'} {host} -h lists the styles"
                  + (f" (missing {missing})" if missing else ""))
            failures += bool(missing)
            cmd = R.mpirun_prefix(2) + [R.launcher(host), "-in", path, "-var", "dt", "1e-3",
                                        "-log", f"log.{host}", "-echo", "screen"]
            proc = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  text=True, errors="replace")
            ok = proc.returncode == 0 and "PASS 2 DONE" in proc.stdout and \
                os.path.exists(os.path.join(work, "pass2.h5"))
            print(f"{'ok  ' if ok else 'FAIL'} {host}: styles usable again after 'clear' (2 ranks)")
            if not ok:
                print(proc.stdout[-2500:])
                failures += 1
    print(f"{4 - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
