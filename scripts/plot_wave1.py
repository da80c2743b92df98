#!/usr/bin/env python3
"""Figure of docs/validation.md: the §4.6 breaking wave (inputs/wave1.inp)
at 0, 1, 1.5 and 2 s, every particle coloured by pressure (red = 5 psi, as
in the manual's figure); the frozen nylon beach in grey.

Usage: scripts/plot_wave1.py RUNDIR [OUT.png]
RUNDIR holds s.00, s.02, s.03 and s.04 of `sphc i inputs/wave1.inp RUNDIR`
(restart_dumps = 4 over 2 s: dumps at 0, 1, 1.5 and 2 s). OUT defaults to
docs/img/wave1.png.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PSI = 6.894757e4  # dyn/cm² per psi
BEACH = 3  # the deck's region number of the beach


def read_cdat(path):
    """Columns and metadata of a CDAT table (header line, '#' metadata, rows)."""
    meta = {}
    rows = []
    with open(path) as f:
        names = f.readline().split()
        for line in f:
            if line.startswith("#"):
                if "=" in line:
                    k, v = line[1:].split("=", 1)
                    meta[k.strip()] = v.strip()
            elif line.strip():
                rows.append(line.split())
    data = np.array(rows, dtype=float)
    return {n: data[:, k] for k, n in enumerate(names)}, meta


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    run = sys.argv[1]
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[2] if len(sys.argv) == 3 else os.path.join(here, "..", "docs", "img", "wave1.png")
    fig, axes = plt.subplots(4, 1, figsize=(11, 9), sharex=True)
    for ax, k in zip(axes, [0, 2, 3, 4]):
        d, meta = read_cdat(os.path.join(run, f"s.{k:02}"))
        x, y = d["x"] / 100.0, d["y"] / 100.0
        beach = d["region"] == BEACH
        ax.scatter(x[beach], y[beach], s=2, c="0.6", lw=0)
        sc = ax.scatter(
            x[~beach], y[~beach], s=2, c=d["pressure"][~beach] / PSI, cmap="jet", vmin=0.0, vmax=5.0, lw=0
        )
        ax.set_aspect("equal")
        ax.set_ylim(0, 9)
        ax.set_ylabel("y (m)")
        ax.text(0.99, 0.9, f"t = {float(meta['time']):.2f} s", transform=ax.transAxes, ha="right", va="top")
    axes[-1].set_xlabel("x (m)")
    fig.colorbar(sc, ax=axes, shrink=0.6, label="pressure (psi)")
    fig.suptitle("Breaking wave (manual §4.6, inputs/wave1.inp): water on a frozen nylon beach")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
