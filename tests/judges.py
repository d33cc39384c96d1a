"""Verdicts shared by the host tests of one body in a tank (tests/coupling
and tests/spheres): their series.dat rows are step, x, y, vx, vy, spin,
Fx, Fy, ...  Each prints what it measured and returns pass or fail."""


def substeps(speeds, final, l0, windows):
    """speeds[n] = (first window, second window, both), final[n] = the last
    height, for N = 1 and 10 DEM steps per MPS step: both steady to 5 %,
    sinking faster than 0.05 m/s, and N = 10 within 3 % in speed and 0.5 l0
    in height of N = 1."""
    ok = True
    for n in (1, 10):
        steady = abs(speeds[n][1] / speeds[n][0] - 1.0)
        print(f"every {n:2d}: sinking speed {speeds[n][0]:.4f} m/s over {windows[0]} s, "
              f"{speeds[n][1]:.4f} over {windows[1]} s, steady to {steady:.3%} (limit 5 %); "
              f"final height {final[n]:.5f} m")
        ok &= speeds[n][0] > 0.05 and steady < 0.05
    sub = abs(speeds[10][2] / speeds[1][2] - 1.0)
    gap = abs(final[10] - final[1]) / l0
    print(f"every 10 against every 1: speed {sub:.3%} apart (limit 3 %), final height {gap:.3f} l0 "
          "apart (limit 0.5 l0)")
    return ok and sub < 0.03 and gap < 0.5


def parity(one, two, l0):
    """Rows {step: row} of a 1-rank and a 2-rank run: positions, velocities
    and forces agree to 1e-6 of their largest values over 100 steps or more."""
    steps = sorted(set(one) & set(two))
    assert len(steps) >= 100, len(steps)
    one, two = [one[k] for k in steps], [two[k] for k in steps]
    vscale = max(max(abs(r[3]), abs(r[4])) for r in one)
    fscale = max(abs(r[7]) for r in one)
    dx = max(max(abs(a[1] - b[1]), abs(a[2] - b[2])) for a, b in zip(one, two)) / l0
    dv = max(max(abs(a[3] - b[3]), abs(a[4] - b[4])) for a, b in zip(one, two)) / vscale
    df = max(max(abs(a[6] - b[6]), abs(a[7] - b[7])) for a, b in zip(one, two)) / fscale
    print(f"1 vs 2 ranks over {len(steps)} samples: position {dx:.2e} l0, velocity {dv:.2e}, "
          f"force {df:.2e} (relative to their largest values; limit 1e-6)")
    return vscale > 0.0 and max(dx, dv, df) < 1e-6


def main(tests, hosts, usage, options=lambda args: {}):
    """check.py TEST HOST [more]: runs tests[TEST] on HOST in a scratch folder
    with the keyword arguments options(args) gives, prints PASS or FAIL and
    returns the exit code."""
    import sys
    import tempfile
    args = sys.argv[1:]
    if len(args) < 2 or args[0] not in tests or args[1] not in hosts:
        sys.exit(usage)
    with tempfile.TemporaryDirectory() as work:
        ok = tests[args[0]](args[1], work, **options(args))
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1
