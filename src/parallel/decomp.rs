//! The domain decomposition's ownership and halos (issue 17 stage (b),
//! docs/mpi.md): particles ordered along a Morton (Z-order) space-filling
//! curve, each rank owning a contiguous, cost-balanced run of that order,
//! and the halo of a rank — the particles other ranks own that its owned
//! particles have as neighbours — read off the neighbour lists.
//!
//! Not wired into the run yet: the run still holds every particle on every
//! rank (the shared-compute design of docs/mpi.md). These are the pieces
//! the distributed store is built on, with the halo volume they give
//! measured for the scaling projection (docs/performance.md).

use std::ops::Range;

use nalgebra::Vector3;

/// Bits per axis of the Morton key (3 × 21 = 63 bits of a u64).
const KEY_BITS: u32 = 21;

/// Spread the low 21 bits of `v` so that bit k lands on bit 3k.
fn spread3(v: u64) -> u64 {
    let mut x = v & 0x1f_ffff;
    x = (x | x << 32) & 0x001f_0000_0000_ffff;
    x = (x | x << 16) & 0x001f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

/// The Morton key of every position in the bounding box of them all, over
/// the first `dim` coordinates (the others are zero in 1D and 2D).
pub fn morton_keys(x: &[Vector3<f64>], dim: usize) -> Vec<u64> {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for p in x {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let cells = (1u64 << KEY_BITS) as f64;
    x.iter()
        .map(|p| {
            let mut key = 0;
            for a in 0..dim.min(3) {
                let span = hi[a] - lo[a];
                let f = if span > 0.0 {
                    (p[a] - lo[a]) / span
                } else {
                    0.0
                };
                let c = ((f * cells) as u64).min((1 << KEY_BITS) - 1);
                key |= spread3(c) << a;
            }
            key
        })
        .collect()
}

/// Which particles each rank owns: `order` is the particle indices sorted
/// by (Morton key, index) — a total order, the same on every rank — and
/// rank r owns `order[bounds[r]..bounds[r + 1]]`, the bounds sharing
/// Σ (cost + 1) as evenly as contiguous runs can.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Partition {
    pub order: Vec<u32>,
    pub bounds: Vec<usize>,
}

impl Partition {
    /// The partition of the particles at `x` among `parts` ranks, balanced
    /// by `cost(i)` (e.g. the candidate-neighbour counts).
    pub fn of(x: &[Vector3<f64>], dim: usize, parts: usize, cost: impl Fn(usize) -> usize) -> Self {
        let keys = morton_keys(x, dim);
        let mut order: Vec<u32> = (0..x.len() as u32).collect();
        order.sort_unstable_by_key(|&i| (keys[i as usize], i));
        let bounds = super::balanced_bounds(order.len(), parts, |k| cost(order[k] as usize));
        Partition { order, bounds }
    }

    /// The run of `order` rank `r` owns.
    pub fn range(&self, r: usize) -> Range<usize> {
        self.bounds[r]..self.bounds[r + 1]
    }

    /// The owner of every particle.
    pub fn owners(&self) -> Vec<u32> {
        let mut owner = vec![0u32; self.order.len()];
        for r in 0..self.bounds.len() - 1 {
            for &i in &self.order[self.range(r)] {
                owner[i as usize] = r as u32;
            }
        }
        owner
    }
}

/// The halo of rank `r`: every particle another rank owns that is in the
/// neighbour list of a particle rank r owns, ascending by global index (the
/// order the serial lists use). `neighbours(i)` is i's list of particle
/// indices (a ghost entry given as its source).
pub fn halo<'a>(
    part: &Partition,
    owner: &[u32],
    r: usize,
    neighbours: impl Fn(usize) -> &'a [u32],
) -> Vec<u32> {
    let mut seen = vec![false; owner.len()];
    let mut out = Vec::new();
    for &i in &part.order[part.range(r)] {
        for &j in neighbours(i as usize) {
            let ju = j as usize;
            if owner[ju] as usize != r && !seen[ju] {
                seen[ju] = true;
                out.push(j);
            }
        }
    }
    out.sort_unstable();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kernel's support in smoothing lengths (the cubic spline's 2).
    const SUPPORT: f64 = 2.0;

    fn cloud(n: usize) -> (Vec<Vector3<f64>>, Vec<f64>) {
        // a jittered 2D lattice with varying h
        let side = (n as f64).sqrt().ceil() as usize;
        let mut x = Vec::new();
        let mut h = Vec::new();
        for k in 0..n {
            let (a, b) = ((k % side) as f64, (k / side) as f64);
            let jit = ((k as u64 * 2_654_435_761) % 1000) as f64 / 1000.0 - 0.5;
            x.push(Vector3::new(a + 0.3 * jit, b - 0.2 * jit, 0.0));
            h.push(1.2 + 0.3 * jit);
        }
        (x, h)
    }

    #[test]
    fn morton_keys_interleave_the_axes() {
        assert_eq!(spread3(0b1011), 0b001_000_001_001);
        let x = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(1.0, 1.0, 0.0),
        ];
        let k = morton_keys(&x, 2);
        // Z order: (0,0) < (1,0) < (0,1) < (1,1), x in the lower bit
        assert!(k[0] < k[1] && k[1] < k[2] && k[2] < k[3], "{k:?}");
    }

    /// Every particle is owned by exactly one rank, the runs are contiguous
    /// in the curve order and balanced by cost.
    #[test]
    fn the_partition_covers_once_and_balances() {
        let (x, _) = cloud(500);
        for parts in 1..=8 {
            let p = Partition::of(&x, 2, parts, |i| i % 5);
            let mut seen = p.order.clone();
            seen.sort_unstable();
            assert_eq!(seen, (0..500).collect::<Vec<u32>>());
            let total: usize = (0..500).map(|i| i % 5 + 1).sum();
            for r in 0..parts {
                let c: usize = p.order[p.range(r)]
                    .iter()
                    .map(|&i| i as usize % 5 + 1)
                    .sum();
                assert!(
                    c.abs_diff(total / parts) <= 5,
                    "{parts} parts, rank {r}: {c}"
                );
            }
        }
    }

    /// Against brute force: every particle within the kernel's reach of an
    /// owned particle is owned or in the halo, and every halo particle is
    /// such a neighbour (nothing is sent that is not needed); the halos of
    /// a curve partition are a thin layer, not a copy of the store.
    #[test]
    fn the_halo_holds_every_neighbour_and_no_more() {
        let (x, h) = cloud(900);
        // the neighbour lists, ascending, by the tree's pair rule
        // r < support (h_i + h_j)/2
        let lists: Vec<Vec<u32>> = (0..x.len())
            .map(|i| {
                (0..x.len() as u32)
                    .filter(|&j| {
                        let j = j as usize;
                        j != i && (x[i] - x[j]).norm() < SUPPORT * 0.5 * (h[i] + h[j])
                    })
                    .collect()
            })
            .collect();
        for parts in [2, 3, 4, 8] {
            let p = Partition::of(&x, 2, parts, |i| lists[i].len());
            let owner = p.owners();
            for r in 0..parts {
                let halo = halo(&p, &owner, r, |i| &lists[i]);
                assert!(halo.windows(2).all(|w| w[0] < w[1]));
                let mut near = vec![false; x.len()];
                for &i in &p.order[p.range(r)] {
                    let i = i as usize;
                    for j in 0..x.len() {
                        let reach = SUPPORT * 0.5 * (h[i] + h[j]);
                        if j != i && (x[i] - x[j]).norm() < reach {
                            near[j] = true;
                            assert!(
                                owner[j] as usize == r || halo.binary_search(&(j as u32)).is_ok(),
                                "{parts} parts: neighbour {j} of owned {i} missing"
                            );
                        }
                    }
                }
                for &j in &halo {
                    assert!(owner[j as usize] as usize != r);
                    assert!(
                        near[j as usize],
                        "{parts} parts: halo particle {j} not a neighbour"
                    );
                }
                assert!(
                    halo.len() < x.len() / 2,
                    "{parts} parts: halo {} of 900",
                    halo.len()
                );
            }
        }
    }
}
