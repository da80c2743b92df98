#!/usr/bin/env python3
"""Figures of docs/validation.md for the 2D and 3D decks.

Usage: scripts/plot_multi.py SOD2D_RUNDIR EXACT_TXT SEDOV_RUNDIR [OUTDIR]
  SOD2D_RUNDIR  a finished run of inputs/sod2d.inp (its last dump s.03, t = 1.5 µs)
  EXACT_TXT     the exact 1D profile at 1.5 µs (`shock_exact DUMP --profile OUT`
                on any 1D shock-tube dump at 1.5 µs; scripts/validation_table.sh
                leaves one in WORKDIR/fig/exact.txt)
  SEDOV_RUNDIR  a finished run of inputs/sedov3d.inp (dumps s.01, s.02)
OUTDIR defaults to docs/img. Writes sod2d.png and sedov3d.png.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# Sedov-Taylor constant for gamma = 5/3, spherical (docs/validation.md)
XI0 = 1.1517


def read_cdat(path):
    """Columns and metadata of a CDAT table."""
    meta = {}
    with open(path) as f:
        names = f.readline().split()
        rows = []
        for line in f:
            if line.startswith("#"):
                if "=" in line:
                    k, v = line[1:].split("=", 1)
                    meta[k.strip()] = v.strip()
            elif line.strip():
                rows.append(line.split())
    data = np.array(rows, dtype=float)
    return {n: data[:, k] for k, n in enumerate(names)}, meta


def sod2d(run, exact, out):
    d, meta = read_cdat(os.path.join(run, "s.03"))
    ex, _ = read_cdat(exact)
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6.5), gridspec_kw={"height_ratios": [1, 2]})
    sc = a.scatter(d["x"], d["y"], c=d["density"], s=4, cmap="viridis")
    a.set_aspect("equal")
    a.set_ylabel("y (cm)")
    a.set_title(f"2D shock tube, N = {len(d['x'])}, t = {float(meta['time']):.3g} s (reflecting walls on all sides)")
    fig.colorbar(sc, ax=a, label="density (g/cm³)", orientation="vertical", fraction=0.02)
    b.plot(d["x"], d["density"], ".", ms=2, label="sphc, every particle")
    b.plot(ex[list(ex)[0]], ex["rho"], "k-", lw=1, label="exact (1D Riemann)")
    b.set_xlabel("x (cm)")
    b.set_ylabel("density (g/cm³)")
    b.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=90)


def sedov(run, out):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    d0, _ = read_cdat(os.path.join(run, "s.00"))
    rho0 = float(np.median(d0["density"]))
    for k, col in ((1, "tab:blue"), (2, "tab:red")):
        d, meta = read_cdat(os.path.join(run, f"s.{k:02d}"))
        t = float(meta["time"])
        r = np.sqrt(d["x"] ** 2 + d["y"] ** 2 + d["z"] ** 2)
        # blast energy: the hot particles' excess energy, all 8 octants
        hot = d0["region"] == 1
        e_cold = np.median(d0["energy"][~hot])
        energy = 8 * np.sum(d0["mass"][hot] * (d0["energy"][hot] - e_cold))
        rs = XI0 * (energy * t**2 / rho0) ** 0.2
        ax.plot(r, d["density"], ".", ms=2, color=col, label=f"t = {t:.2g} s")
        ax.axvline(rs, color=col, ls="--", lw=1)
    ax.axhline(4 * rho0, color="k", ls=":", lw=1, label="strong-shock limit 4ρ₀")
    ax.set_xlabel("r (cm)")
    ax.set_ylabel("density (g/cm³)")
    ax.set_title("3D Sedov blast (one octant, 7232 particles); dashed: Sedov–Taylor radius")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=90)


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    here = os.path.dirname(os.path.abspath(__file__))
    outdir = sys.argv[4] if len(sys.argv) == 5 else os.path.join(here, "..", "docs", "img")
    sod2d(sys.argv[1], sys.argv[2], os.path.join(outdir, "sod2d.png"))
    sedov(sys.argv[3], os.path.join(outdir, "sedov3d.png"))


if __name__ == "__main__":
    main()
