#!/usr/bin/python3
"""Writes the read_data inputs of the parity tests, identical for every rank
count and both hosts.

  make_data.py channel FILE   x-periodic channel: bottom wall, dummy rows, a
                              water layer with a bump, moving at 0.8 m/s so
                              that particles cross rank and periodic boundaries
  make_data.py tank FILE      closed tank (non-periodic), water column at the
                              left wall reaching past the middle: at the
                              non-periodic edges some swaps send nothing but
                              receive ghosts (the case LIGGGHTS got wrong)
  make_data.py column FILE    the same tank with a narrow dam-break column at
                              the left wall (a quarter of the width): on a row
                              of ranks the balanced cuts lie several slabs away
"""
import sys

l0 = 0.01
mode, out = sys.argv[1], sys.argv[2]
atoms, vel = [], []


if mode == "channel":
    nx = 48                  # periodic length nx * l0
    xhi = nx * l0
    for i in range(nx):
        x = (i + 0.5) * l0
        bump = 3 if abs(x - 0.24) < 0.08 else 0
        for j in range(10 + bump):
            atoms.append((1, x, (j + 0.5) * l0))
            vel.append((0.8, 0.0))
        atoms.append((2, x, -0.5 * l0))
        vel.append((0.0, 0.0))
        for j in range(1, 4):
            atoms.append((3, x, -(j + 0.5) * l0))
            vel.append((0.0, 0.0))
    xlo = 0.0
else:
    nx, ny = 40, 24          # tank interior in l0
    water_w, water_h = (26, 16) if mode == "tank" else (10, 20)
    for i in range(-4, nx + 4):
        for j in range(-4, ny):
            inside = 0 <= i < nx and j >= 0
            if inside and not (i < water_w and j < water_h):
                continue
            ring = max(-1 - i if i < 0 else 0, i - nx if i >= nx else 0, -1 - j if j < 0 else 0)
            kind = 1 if inside else (2 if ring == 0 else 3)
            atoms.append((kind, (i + 0.5) * l0, (j + 0.5) * l0))
            vel.append((0.0, 0.0))
    xlo, xhi = -4 * l0, (nx + 4) * l0
with open(out, "w") as f:
    f.write("mpsdem parity test: periodic channel (tests/parity/make_data.py)\n\n")
    f.write(f"{len(atoms)} atoms\n3 atom types\n\n")
    f.write(f"{xlo:.6f} {xhi:.6f} xlo xhi\n{-4 * l0:.6f} {0.3:.6f} ylo yhi\n{-0.5 * l0:.6f} {0.5 * l0:.6f} zlo zhi\n\n")
    f.write("Atoms\n\n")
    for k, (t, x, y) in enumerate(atoms, 1):
        f.write(f"{k} {t} {l0:.6f} 1000.0 {x:.9f} {y:.9f} 0.0\n")
    f.write("\nVelocities\n\n")
    for k, (vx, vy) in enumerate(vel, 1):
        f.write(f"{k} {vx} {vy} 0.0 0.0 0.0 0.0\n")
