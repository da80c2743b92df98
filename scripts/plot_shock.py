#!/usr/bin/env python3
"""Figure of docs/validation.md: the §4.1 shock tube at N = 500, err_tol 1e-4,
t = 1.5 µs; density, velocity, pressure and specific energy of every particle
against the exact Riemann solution.

Usage: scripts/plot_shock.py RUNDIR [OUT.png]
RUNDIR holds s.15 (the run's last dump) and exact.txt (written by
`shock_exact RUNDIR/s.15 --profile RUNDIR/exact.txt`); scripts/validation_table.sh
leaves both in WORKDIR/fig. OUT defaults to docs/img/shock_tube_n500.png.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_cdat(path):
    """Columns of a CDAT table (header line, '#' metadata, whitespace rows)."""
    with open(path) as f:
        names = f.readline().split()
        rows = [l.split() for l in f if l.strip() and not l.startswith("#")]
    data = np.array(rows, dtype=float)
    return {n: data[:, k] for k, n in enumerate(names)}


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    run = sys.argv[1]
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[2] if len(sys.argv) == 3 else os.path.join(here, "..", "docs", "img", "shock_tube_n500.png")
    sph = read_cdat(os.path.join(run, "s.15"))
    ex = read_cdat(os.path.join(run, "exact.txt"))
    panels = [
        ("density", "rho", "density (g/cm³)", 1.0),
        ("vx", "u", "velocity (km/s)", 1e-5),
        ("pressure", "p", "pressure (GPa)", 1e-10),
        ("energy", "e", "specific energy (kJ/g)", 1e-10),
    ]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, (col, ecol, label, scale) in zip(axes.flat, panels):
        ax.plot(ex["x"], ex[ecol] * scale, "k-", lw=1.2, label="exact (Riemann)")
        ax.plot(sph["x"], sph[col] * scale, "o", ms=2.2, mfc="none", mec="tab:red", mew=0.6, label="sphc, N = 500")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("x (cm)")
    axes[0, 0].legend(loc="upper right", fontsize=9)
    fig.suptitle("Shock tube (manual §4.1), t = 1.5 µs, err_tol = 1e-4")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
