#!/usr/bin/env python3
"""Figures of the multi-D gas problems (docs/validation.md, "Gas options in
2D and 3D") from a finished run's last dump.

Usage: scripts/gas_multid.py KIND RUNDIR
  KIND   noh2d | noh3d | sedov3d
  noh2d  plateau rho (mean over 0.4-0.9 r_s, exact 16) and the shock radius
         (outermost radius where the binned rho is above half way between the
         plateau value 16 and the exact pre-shock rho0 (1 + u0 t/r), exact
         u0 t/3), as src/bin/regress.rs `noh2d`
  noh3d  the same for the spherical Noh octant (plateau 64, pre-shock
         rho0 (1 + u0 t/r)^2, bins of 0.01 cm)
  sedov3d  the largest density and the largest shell-binned density (shells
         of one spacing, SPACING from the run's .par `dx`)
Prints one line of `name value` pairs.
"""
import glob
import os
import sys

import numpy as np

U0 = 1.0e6


def read_cdat(path):
    meta = {}
    with open(path) as f:
        names = f.readline().split("#")[0].split()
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


def last_dump(run):
    dumps = sorted(
        p for p in glob.glob(os.path.join(run, "s.[0-9][0-9]")) if not p.endswith(".par")
    )
    return read_cdat(dumps[-1])


def noh(run, dim, plateau_exact):
    d, meta = last_dump(run)
    t = float(meta["time"])
    rs = U0 * t / 3.0
    r = np.sqrt(sum(d[c] ** 2 for c in "xyz"[:dim]))
    rho = d["density"]
    sel = (r > 0.4 * rs) & (r < 0.9 * rs)
    plateau = rho[sel].mean()
    bin_w = 0.01
    nb = int(2.0 * rs / bin_w) + 1
    b = (r / bin_w).astype(int)
    sums = np.bincount(b[b < nb], weights=rho[b < nb], minlength=nb)
    cnt = np.bincount(b[b < nb], minlength=nb)
    mean = sums / np.maximum(cnt, 1)
    mid = np.array(
        [0.5 * (plateau_exact + (1.0 + U0 * t / ((k + 0.5) * bin_w)) ** (dim - 1)) for k in range(nb)]
    )
    k = max(k for k in range(1, nb - 1) if mean[k] > mid[k])
    ra, rb = (k + 0.5) * bin_w, (k + 1.5) * bin_w
    fa, fb = mean[k] - mid[k], mean[k + 1] - mid[k + 1]
    shock = ra + (rb - ra) * fa / (fa - fb)
    centre = rho[r < 0.2 * rs].mean()
    print(
        f"plateau {plateau:.4f} ({100 * (plateau / plateau_exact - 1):+.2f} %) "
        f"shock {shock:.5f} ({100 * (shock / rs - 1):+.2f} %) centre_rho {centre:.3f} "
        f"n {len(rho)} t {t:.3e}"
    )


def sedov(run):
    d, meta = last_dump(run)
    r = np.sqrt(d["x"] ** 2 + d["y"] ** 2 + d["z"] ** 2)
    rho = d["density"]
    dx = float(os.environ.get("SPACING", "0.01"))
    b = (r / dx).astype(int)
    sums = np.bincount(b, weights=rho)
    cnt = np.bincount(b)
    shell = (sums / np.maximum(cnt, 1))[cnt > 0].max()
    print(f"peak_rho {rho.max():.4f} peak_shell_rho {shell:.4f} n {len(rho)} t {float(meta['time']):.3e}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    kind, run = sys.argv[1], sys.argv[2]
    if kind == "noh2d":
        noh(run, 2, 16.0)
    elif kind == "noh3d":
        noh(run, 3, 64.0)
    elif kind == "sedov3d":
        sedov(run)
    else:
        sys.exit(__doc__)
