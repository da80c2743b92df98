#!/usr/bin/env python3
"""Figure of docs/validation.md: the §2.7 wind tunnel (inputs/tunnel.inp)
at 3e-5 s (s.03) with reflect and with soft_reflect side walls, every
particle coloured by density (the gas's 0.01 g/cc is cyan; the drop is off
the scale).

Usage: scripts/plot_tunnel.py REFLECT_RUNDIR SOFT_RUNDIR [OUT.png]
The reflect run is the deck with its two `soft_reflect` lines edited to
`reflect`. OUT defaults to docs/img/tunnel.png.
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
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[3] if len(sys.argv) == 4 else os.path.join(here, "..", "docs", "img", "tunnel.png")
    fig, axes = plt.subplots(2, 1, figsize=(8, 8.5))
    for ax, run, title in zip(axes, sys.argv[1:3], ["reflect side walls", "soft_reflect side walls"]):
        d = read_cdat(os.path.join(run, "s.03"))
        sc = ax.scatter(d["x"], d["y"], c=d["density"], s=5, vmin=0.0, vmax=0.03, cmap="jet", lw=0)
        ax.set_aspect("equal")
        ax.set_title(f"{title}, t = 3e-5 s")
        ax.set_ylabel("y (cm)")
    axes[-1].set_xlabel("x (cm)")
    fig.colorbar(sc, ax=axes, shrink=0.6, label="density (g/cm³)")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=100)
    print(out)


if __name__ == "__main__":
    main()
