//! A sum whose rounding does not depend on how the terms were shared among
//! ranks or threads (issue 17, docs/mpi.md "Reductions"): the correctly
//! rounded sum of all the terms, from Shewchuk's non-overlapping partials
//! (Shewchuk 1997, "Adaptive precision floating-point arithmetic and fast
//! robust geometric predicates", Discrete Comput. Geom. 18, 305, the
//! grow-expansion; the final rounding as in Python's `math.fsum`).
//!
//! Each rank adds its own terms into an [`ExactSum`], the partial sums
//! cross ranks ([`Exchange`], bit for bit) and are merged; since the result
//! is the exactly rounded value of the whole sum, it is the same for any
//! split of the terms and any merge order, and it is the same as one
//! rank's sum of every term. The run's totals (`state::Totals`: the
//! energies Echeck is made of, mass, momentum, the centre of mass and the
//! angular momentum) are summed with it ([`ExactSums`]): each rank its
//! share, its threads in any chunks, merged over the ranks — the serial
//! build's bits too, so a distributed store will give the same history
//! whatever its split (docs/mpi.md).

use super::Exchange;

/// The most partials a finite f64 sum can hold: they do not overlap, so at
/// most one per 53 bits of the 2098-bit range of doubles (plus one).
pub const MAX_PARTIALS: usize = 41;

/// An exact running sum of f64 terms: non-overlapping partials in
/// increasing magnitude, plus the naive sum of any non-finite terms.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ExactSum {
    partials: Vec<f64>,
    special: f64,
}

impl ExactSum {
    /// The empty sum.
    pub fn new() -> ExactSum {
        ExactSum::default()
    }

    /// Add one term exactly (a non-finite term makes the sum that term:
    /// infinities and NaN propagate as in a naive sum).
    pub fn add(&mut self, x: f64) {
        if !x.is_finite() {
            self.special += x;
            return;
        }
        let mut x = x;
        let mut k = 0;
        for j in 0..self.partials.len() {
            let mut y = self.partials[j];
            if x.abs() < y.abs() {
                std::mem::swap(&mut x, &mut y);
            }
            let hi = x + y;
            let lo = y - (hi - x);
            if lo != 0.0 {
                self.partials[k] = lo;
                k += 1;
            }
            x = hi;
        }
        self.partials.truncate(k);
        self.partials.push(x);
    }

    /// Add every term of another sum (another rank's, another chunk's).
    pub fn merge(mut self, other: ExactSum) -> ExactSum {
        for x in other.partials {
            self.add(x);
        }
        self.special += other.special;
        self
    }

    /// The sum of all terms, correctly rounded (round half to even).
    pub fn value(&self) -> f64 {
        if self.special != 0.0 || self.special.is_nan() {
            return self.special;
        }
        let p = &self.partials;
        let mut n = p.len();
        if n == 0 {
            return 0.0;
        }
        n -= 1;
        let mut hi = p[n];
        let mut lo = 0.0;
        while n > 0 {
            let x = hi;
            n -= 1;
            let y = p[n];
            hi = x + y;
            let yr = hi - x;
            lo = y - yr;
            if lo != 0.0 {
                break;
            }
        }
        // half-way cases: the partials below decide the rounding direction
        if n > 0 && ((lo < 0.0 && p[n - 1] < 0.0) || (lo > 0.0 && p[n - 1] > 0.0)) {
            let y = lo * 2.0;
            let x = hi + y;
            if y == x - hi {
                hi = x;
            }
        }
        hi
    }
}

// count, the special sum, then the partials, padded with zeros
impl Exchange for ExactSum {
    const WORDS: usize = 2 + MAX_PARTIALS;
    fn pack(&self, out: &mut Vec<u64>) {
        debug_assert!(self.partials.len() <= MAX_PARTIALS);
        out.push(self.partials.len() as u64);
        out.push(self.special.to_bits());
        out.extend(self.partials.iter().map(|x| x.to_bits()));
        out.extend(std::iter::repeat_n(0, MAX_PARTIALS - self.partials.len()));
    }
    fn unpack(w: &[u64]) -> Self {
        let n = (w[0] as usize).min(MAX_PARTIALS);
        ExactSum {
            partials: w[2..2 + n].iter().map(|&b| f64::from_bits(b)).collect(),
            special: f64::from_bits(w[1]),
        }
    }
}

/// Several exact sums side by side (the columns of the run's totals),
/// crossing ranks in one all-gather.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ExactSums(Vec<ExactSum>);

impl ExactSums {
    /// `k` empty sums.
    pub fn new(k: usize) -> ExactSums {
        ExactSums(vec![ExactSum::new(); k])
    }

    /// Add the term `x` to sum `k`.
    #[inline]
    pub fn add(&mut self, k: usize, x: f64) {
        self.0[k].add(x);
    }

    /// Add every term of other sums of the same columns, column by column.
    pub fn merge(mut self, other: ExactSums) -> ExactSums {
        debug_assert_eq!(self.0.len(), other.0.len());
        for (a, b) in self.0.iter_mut().zip(other.0) {
            *a = std::mem::take(a).merge(b);
        }
        self
    }

    /// Each sum, correctly rounded, of this rank's terms and every other
    /// rank's (every rank must call it with as many columns): the same bits
    /// whatever the split of the terms among ranks and threads.
    pub fn all_ranks(self) -> Vec<f64> {
        let k = self.0.len();
        if k == 0 {
            return Vec::new();
        }
        let parts = super::all_parts_each(self.0);
        let mut cols = vec![ExactSum::new(); k];
        // rank by rank, column j of each
        for (j, s) in parts.into_iter().enumerate() {
            let c = &mut cols[j % k];
            *c = std::mem::take(c).merge(s);
        }
        cols.iter().map(ExactSum::value).collect()
    }
}

/// The exactly rounded sum of `f(i)` over this rank's `range` merged with
/// every other rank's (MPI: one all-gather of partial sums; without MPI,
/// the one rank's sum).
pub fn all_ranks_sum(range: std::ops::Range<usize>, f: impl Fn(usize) -> f64) -> f64 {
    let mut s = ExactSum::new();
    for i in range {
        s.add(f(i));
    }
    super::all_parts(s)
        .into_iter()
        .fold(ExactSum::new(), ExactSum::merge)
        .value()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sum(xs: &[f64]) -> f64 {
        let mut s = ExactSum::new();
        xs.iter().for_each(|&x| s.add(x));
        s.value()
    }

    /// Exact truths a naive left-to-right sum gets wrong.
    #[test]
    fn the_sum_is_exactly_rounded() {
        assert_eq!(sum(&[1e100, 1.0, -1e100]), 1.0);
        assert_eq!(sum(&[0.1; 10]), 1.0);
        assert_ne!([0.1f64; 10].iter().sum::<f64>(), 1.0);
        // 2^53 + 1 + 2^-60: exactly half-way rounds up because of the tail
        let two53 = 9_007_199_254_740_992.0;
        assert_eq!(sum(&[two53, 1.0, 2f64.powi(-60)]), two53 + 2.0);
        assert_eq!(sum(&[two53, 1.0]), two53, "half-way, ties to even");
        assert_eq!(sum(&[]), 0.0);
        assert!(sum(&[1.0, f64::NAN]).is_nan());
        assert_eq!(sum(&[1.0, f64::INFINITY]), f64::INFINITY);
    }

    /// Split into 1..8 contiguous parts (the ranks' shares), each summed,
    /// crossed as words and merged in any order: bitwise the same value.
    #[test]
    fn any_split_and_merge_order_gives_the_same_bits() {
        let xs: Vec<f64> = (0..997u64)
            .map(|k| {
                let m = ((k * 2_654_435_761) % 1_000_003) as f64 / 1_000_003.0;
                let e = ((k * 40_503) % 61) as i32 - 30;
                (if k % 3 == 0 { -m } else { m }) * 10f64.powi(e)
            })
            .collect();
        let whole = sum(&xs);
        for parts in 1..=8 {
            let b = crate::parallel::balanced_bounds(xs.len(), parts, |i| i % 7);
            let partial: Vec<ExactSum> = b
                .windows(2)
                .map(|w| {
                    let mut s = ExactSum::new();
                    xs[w[0]..w[1]].iter().for_each(|&x| s.add(x));
                    let mut words = Vec::new();
                    s.pack(&mut words);
                    assert_eq!(words.len(), ExactSum::WORDS);
                    ExactSum::unpack(&words)
                })
                .collect();
            let fwd = partial
                .iter()
                .cloned()
                .fold(ExactSum::new(), ExactSum::merge);
            let back = partial
                .iter()
                .rev()
                .cloned()
                .fold(ExactSum::new(), ExactSum::merge);
            assert_eq!(fwd.value().to_bits(), whole.to_bits(), "{parts} parts");
            assert_eq!(back.value().to_bits(), whole.to_bits(), "{parts} reversed");
        }
        assert_eq!(
            all_ranks_sum(0..xs.len(), |i| xs[i]).to_bits(),
            whole.to_bits()
        );
    }

    /// Columns summed side by side: each is its own exact sum, whatever
    /// the split of the items into parts merged in any order.
    #[test]
    fn columns_are_exact_sums_of_their_own() {
        let col = |k: usize, i: usize| ((i * 7 + k * 13) % 17) as f64 * 0.1 - 0.8 * k as f64;
        let (n, k) = (300, 3);
        let whole: Vec<f64> = (0..k)
            .map(|c| sum(&(0..n).map(|i| col(c, i)).collect::<Vec<_>>()))
            .collect();
        for parts in 1..=5 {
            let b = crate::parallel::balanced_bounds(n, parts, |i| i % 3);
            let mut sums: Vec<ExactSums> = b
                .windows(2)
                .map(|w| {
                    let mut s = ExactSums::new(k);
                    (w[0]..w[1]).for_each(|i| (0..k).for_each(|c| s.add(c, col(c, i))));
                    s
                })
                .collect();
            sums.reverse();
            let merged = sums.into_iter().fold(ExactSums::new(k), ExactSums::merge);
            let got = merged.all_ranks();
            assert_eq!(
                got.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                whole.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                "{parts} parts"
            );
        }
        assert!(ExactSums::new(0).all_ranks().is_empty());
    }
}
