#!/usr/bin/python3
"""fix mps/balance in the coupled example on 2 ranks: examples/cylinders_dam_break
(Model 4: cylinders of solid atoms moved by the host's rigid fix, granular
contacts) with -var balance 20, 0.02 s of settling and 0.02 s after the gate.
It must run all its steps (LAMMPS stops at init when the balancer comes before
the rigid fix), and the balancer must move the cut towards the water: on the
host's even grid one rank holds the water and the cylinders, about three
times the other's atoms; balanced, the counts come within 1.5 of each other
(walls and dummies weigh less than fluid, so they are not equal).

  check.py HOST
"""
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import mpsdem_run as R  # noqa: E402


def nlocal(log):
    """(max, min) atoms per rank from the host's summary."""
    m = re.search(r"Nlocal:\s+\S+ ave\s+(\S+) max\s+(\S+) min", log)
    return float(m.group(1)), float(m.group(2))


def main():
    host = sys.argv[1]
    spread = {}
    for balance in (0, 20):
        rundir = R.prepare_rundir("cylinders_dam_break", f"ctest-balance-{host}-{balance}")
        rc, _, log = R.run_lammps(host, 2, "in.cylinders_dam_break",
                                  {"balance": balance, "t_settle": 0.02, "t_end": 0.02,
                                   "dump_dt": 0.02, "thermo_dt": 0.01}, rundir)
        if rc != 0:
            print(log[-3000:])
            sys.exit(f"FAIL: {host}, balance {balance}: {R.first_error(log)}")
        steps = re.findall(r"Loop time of \S+ on 2 procs for (\d+) steps", log)
        if not steps or int(steps[-1]) == 0:
            sys.exit(f"FAIL: {host}, balance {balance}: no steps run")
        hi, lo = nlocal(log)
        spread[balance] = hi / lo
        print(f"{host}, balance {balance}: {steps[-1]} steps, atoms per rank max {hi:.0f} min {lo:.0f}")
    if not spread[0] > 2.0:
        sys.exit(f"FAIL: the even grid should be unbalanced here (max/min {spread[0]:.2f})")
    if not spread[20] < 1.5:
        sys.exit(f"FAIL: the balancer left max/min {spread[20]:.2f} (even grid {spread[0]:.2f})")
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
