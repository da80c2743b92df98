//! The ranks of a run (issue 17; docs/mpi.md): which particles this process
//! evaluates, and how the ranks' results become every rank's.
//!
//! Stage (a) of the decomposition: every rank holds the whole particle
//! store and builds the same neighbour lists; the two costly per-particle
//! passes — the density sum (eq. 2) and the families' fused pair loop
//! (eqs. 3–5 and their options) — are split into contiguous ranges of the
//! particle index, balanced by the length of the neighbour lists, and their
//! results are all-gathered in index order ([`Split::gather`]). A
//! particle's result is the same closure over the same data on every rank
//! count, so the gathered arrays are bit for bit the serial ones, and the
//! stepper, the events, the reductions (time step, energies, error norm)
//! and the dumps then run identically on every rank.
//!
//! Without the cargo feature `mpi` there is one rank: [`Split::of`] is the
//! whole range and [`Split::gather`] returns its input, so the serial build
//! computes exactly what it did before.

use std::ops::Range;

pub mod decomp;
#[cfg(feature = "mpi")]
pub mod ranks;
pub mod sum;

/// This process's rank (0 without MPI).
#[inline]
pub fn rank() -> usize {
    #[cfg(feature = "mpi")]
    {
        ranks::world().rank
    }
    #[cfg(not(feature = "mpi"))]
    {
        0
    }
}

/// The number of ranks of the run (1 without MPI).
#[inline]
pub fn size() -> usize {
    #[cfg(feature = "mpi")]
    {
        ranks::world().size
    }
    #[cfg(not(feature = "mpi"))]
    {
        1
    }
}

/// Whether this process writes files and the screen: rank 0 (the only
/// rank without MPI). The file-system helpers (`fsutil`, `lock`) ask it.
#[inline]
pub fn is_root() -> bool {
    rank() == 0
}

/// A value that crosses ranks as a fixed number of 64-bit words, bit for
/// bit (`f64::to_bits`, so every value, NaN payloads included, arrives as
/// it left).
pub trait Exchange: Sized {
    /// Words per value.
    const WORDS: usize;
    /// Append the value's `WORDS` words to `out`.
    fn pack(&self, out: &mut Vec<u64>);
    /// The value from its `WORDS` words.
    fn unpack(w: &[u64]) -> Self;
}

impl Exchange for f64 {
    const WORDS: usize = 1;
    fn pack(&self, out: &mut Vec<u64>) {
        out.push(self.to_bits());
    }
    fn unpack(w: &[u64]) -> Self {
        f64::from_bits(w[0])
    }
}

impl Exchange for nalgebra::Vector3<f64> {
    const WORDS: usize = 3;
    fn pack(&self, out: &mut Vec<u64>) {
        out.extend(self.iter().map(|c| c.to_bits()));
    }
    fn unpack(w: &[u64]) -> Self {
        nalgebra::Vector3::new(
            f64::from_bits(w[0]),
            f64::from_bits(w[1]),
            f64::from_bits(w[2]),
        )
    }
}

impl Exchange for i32 {
    const WORDS: usize = 1;
    fn pack(&self, out: &mut Vec<u64>) {
        out.push(*self as u32 as u64);
    }
    fn unpack(w: &[u64]) -> Self {
        w[0] as u32 as i32
    }
}

impl Exchange for bool {
    const WORDS: usize = 1;
    fn pack(&self, out: &mut Vec<u64>) {
        out.push(*self as u64);
    }
    fn unpack(w: &[u64]) -> Self {
        w[0] != 0
    }
}

impl Exchange for usize {
    const WORDS: usize = 1;
    fn pack(&self, out: &mut Vec<u64>) {
        out.push(*self as u64);
    }
    fn unpack(w: &[u64]) -> Self {
        w[0] as usize
    }
}

impl Exchange for nalgebra::Matrix3<f64> {
    const WORDS: usize = 9;
    fn pack(&self, out: &mut Vec<u64>) {
        out.extend(self.iter().map(|c| c.to_bits()));
    }
    fn unpack(w: &[u64]) -> Self {
        nalgebra::Matrix3::from_iterator(w[..9].iter().map(|&b| f64::from_bits(b)))
    }
}

impl Exchange for nalgebra::Vector6<f64> {
    const WORDS: usize = 6;
    fn pack(&self, out: &mut Vec<u64>) {
        out.extend(self.iter().map(|c| c.to_bits()));
    }
    fn unpack(w: &[u64]) -> Self {
        nalgebra::Vector6::from_iterator(w[..6].iter().map(|&b| f64::from_bits(b)))
    }
}

/// Something with per-particle arrays (a structure of arrays: the evolved
/// state, its rates, the derived fields) that can hand each of them, in
/// turn, to a [`FieldVisitor`]; an empty (switched-off) array is visited too.
pub trait Fields {
    fn visit_fields(&mut self, v: &mut impl FieldVisitor);
}

/// What is done to each per-particle array of a [`Fields`].
pub trait FieldVisitor {
    fn visit<T: Exchange + Copy>(&mut self, field: &mut Vec<T>);
}

/// How one pass over particles 0..n is shared among the ranks: rank r
/// computes `bounds[r]..bounds[r + 1]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Split {
    bounds: Vec<usize>,
    rank: usize,
}

impl Split {
    /// The split of 0..n among this run's ranks, balanced by `cost(i)`
    /// (every rank computes the same split from the same state).
    pub fn of(n: usize, cost: impl Fn(usize) -> usize) -> Split {
        if size() == 1 {
            return Split {
                bounds: vec![0, n],
                rank: 0,
            };
        }
        Split {
            bounds: balanced_bounds(n, size(), cost),
            rank: rank(),
        }
    }

    /// The whole range 0..n on this rank alone, whatever the rank count:
    /// its gather is the identity and calls no other rank (a pass that
    /// every rank repeats over the whole store, e.g. the dump diagnostics).
    pub fn whole(n: usize) -> Split {
        Split {
            bounds: vec![0, n],
            rank: 0,
        }
    }

    /// The split of another index range that follows this one: rank r's
    /// bounds `f(b_r)..f(b_{r+1})` (`f` non-decreasing; e.g. the bonds whose
    /// lower end is in rank r's particles, consecutive in the bonds'
    /// canonical order).
    pub fn map_bounds(&self, f: impl Fn(usize) -> usize) -> Split {
        let bounds: Vec<usize> = self.bounds.iter().map(|&b| f(b)).collect();
        debug_assert!(bounds.windows(2).all(|w| w[0] <= w[1]));
        Split {
            bounds,
            rank: self.rank,
        }
    }

    /// A split with the given bounds seen from rank `rank` (tests of the
    /// shares: its gather would need that many ranks).
    #[cfg(test)]
    pub(crate) fn with_bounds(bounds: Vec<usize>, rank: usize) -> Split {
        Split { bounds, rank }
    }

    /// The number of particles shared.
    pub fn n(&self) -> usize {
        self.bounds.last().copied().unwrap_or(0)
    }

    /// The particles this rank computes.
    pub fn mine(&self) -> Range<usize> {
        self.bounds[self.rank]..self.bounds[self.rank + 1]
    }

    /// The range of rank `r`.
    pub fn range(&self, r: usize) -> Range<usize> {
        self.bounds[r]..self.bounds[r + 1]
    }

    /// Number of ranks sharing the pass.
    pub fn parts(&self) -> usize {
        self.bounds.len() - 1
    }

    /// Every rank's results in index order, from this rank's (`local`, one
    /// per particle of [`Split::mine`]).
    pub fn gather<T: Exchange>(&self, local: Vec<T>) -> Vec<T> {
        debug_assert_eq!(local.len(), self.mine().len());
        if self.parts() == 1 {
            return local;
        }
        // a mismatch would be an MPI length error or a hang: caught here
        assert_eq!(local.len(), self.mine().len(), "gather of a wrong share");
        #[cfg(feature = "mpi")]
        {
            ranks::all_gather(self, local)
        }
        #[cfg(not(feature = "mpi"))]
        {
            local
        }
    }
}

impl Split {
    /// The split of 0..n in equal counts (a pass whose cost per particle
    /// does not depend on its neighbours: the EOS, assemble, the stepper).
    pub fn even(n: usize) -> Split {
        Split::of(n, |_| 0)
    }

    /// `full` (n values of which only [`Split::mine`] were computed here)
    /// with every rank's values in place; an empty array stays empty.
    pub fn gather_in_place<T: Exchange + Copy>(&self, full: &mut Vec<T>) {
        if self.parts() == 1 || full.is_empty() {
            return;
        }
        let mine = full[self.mine()].to_vec();
        *full = self.gather(mine);
    }

    /// Every per-particle array of `f` gathered in place
    /// ([`Split::gather_in_place`]).
    pub fn gather_fields(&self, f: &mut impl Fields) {
        struct G<'a>(&'a Split);
        impl FieldVisitor for G<'_> {
            fn visit<T: Exchange + Copy>(&mut self, field: &mut Vec<T>) {
                self.0.gather_in_place(field);
            }
        }
        if self.parts() > 1 {
            f.visit_fields(&mut G(self));
        }
    }
}

/// One value from every rank, in rank order (a partial reduction each rank
/// computed over its range; folding them in rank order is a reduction in a
/// fixed order). Without MPI: `vec![local]`.
pub fn all_parts<T: Exchange>(local: T) -> Vec<T> {
    if size() == 1 {
        return vec![local];
    }
    let split = Split {
        bounds: (0..=size()).collect(),
        rank: rank(),
    };
    split.gather(vec![local])
}

/// The same number of values from every rank, in rank order (rank 0's
/// `local`, then rank 1's, …; a rank's several partial reductions). Without
/// MPI: `local`.
pub fn all_parts_each<T: Exchange>(local: Vec<T>) -> Vec<T> {
    if size() == 1 {
        return local;
    }
    let k = local.len();
    let split = Split {
        bounds: (0..=size()).map(|r| r * k).collect(),
        rank: rank(),
    };
    split.gather(local)
}

/// Bounds 0 = b_0 ≤ b_1 ≤ … ≤ b_parts = n that share Σ (cost(i) + 1) as
/// evenly as contiguous ranges can: b_r is the first index whose prefix sum
/// reaches r/parts of the total (the + 1 counts a particle's own work).
pub fn balanced_bounds(n: usize, parts: usize, cost: impl Fn(usize) -> usize) -> Vec<usize> {
    let parts = parts.max(1);
    let mut prefix = Vec::with_capacity(n + 1);
    let mut acc = 0u128;
    prefix.push(0u128);
    for i in 0..n {
        acc += cost(i) as u128 + 1;
        prefix.push(acc);
    }
    let total = acc;
    let mut bounds = Vec::with_capacity(parts + 1);
    bounds.push(0);
    for r in 1..parts {
        let target = total * r as u128 / parts as u128;
        let b = prefix.partition_point(|&p| p < target);
        bounds.push(b.min(n).max(bounds[r - 1]));
    }
    bounds.push(n);
    bounds
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_cover_in_order_and_balance() {
        // equal costs: equal shares within one particle
        let b = balanced_bounds(10, 4, |_| 0);
        assert_eq!(b.first(), Some(&0));
        assert_eq!(b.last(), Some(&10));
        assert!(b.windows(2).all(|w| w[0] <= w[1]));
        assert!(b.windows(2).all(|w| (w[1] - w[0]).abs_diff(10 / 4) <= 1));
        // one costly particle takes a rank's share alone
        let b = balanced_bounds(9, 2, |i| if i == 0 { 100 } else { 0 });
        assert_eq!(b, vec![0, 1, 9]);
        // more ranks than particles: empty ranges, still a cover
        let b = balanced_bounds(2, 4, |_| 0);
        assert_eq!(b.len(), 5);
        assert_eq!((b[0], b[4]), (0, 2));
        assert!(b.windows(2).all(|w| w[0] <= w[1]));
        assert_eq!(balanced_bounds(0, 3, |_| 0), vec![0, 0, 0, 0]);
    }

    #[test]
    fn one_rank_is_the_whole_range() {
        let s = Split::of(7, |_| 3);
        assert_eq!(s.mine(), 0..7);
        assert_eq!(s.gather(vec![1.0; 7]), vec![1.0; 7]);
    }
}
