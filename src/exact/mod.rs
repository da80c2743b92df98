//! Exact solutions: what `sphc plot` draws beside a run, and the truths the
//! regression runs (`cargo run --release --bin regress`) compare with.
pub mod hugoniot;
pub mod riemann;
pub mod sedov;

/// Mean density in spherical (or, in 2D, circular) shells of width `bin`
/// about the origin, the first `n_bins` of them: how a blast front is read
/// from a dump for comparison with [`sedov::Sedov`] or Noh. Empty shells are
/// left out; `r` is each shell's mid-radius.
#[derive(Debug, Clone, PartialEq)]
pub struct Shells {
    pub r: Vec<f64>,
    pub rho: Vec<f64>,
}

impl Shells {
    /// The shells of the particles' (distance from the origin, density).
    pub fn of(radius_rho: impl IntoIterator<Item = (f64, f64)>, bin: f64, n_bins: usize) -> Shells {
        let mut sum = vec![(0.0f64, 0usize); n_bins];
        for (r, rho) in radius_rho {
            let b = (r / bin) as usize;
            if b < n_bins {
                sum[b].0 += rho;
                sum[b].1 += 1;
            }
        }
        let (r, rho) = sum
            .iter()
            .enumerate()
            .filter(|(_, s)| s.1 > 0)
            .map(|(b, s)| ((b as f64 + 0.5) * bin, s.0 / s.1 as f64))
            .unzip();
        Shells { r, rho }
    }

    /// The index and density of the densest shell (the first of equals).
    pub fn peak(&self) -> (usize, f64) {
        self.rho
            .iter()
            .enumerate()
            .fold((0, 0.0), |a, (i, &v)| if v > a.1 { (i, v) } else { a })
    }
}

#[cfg(test)]
mod tests {
    use super::Shells;

    #[test]
    fn shells_are_the_mean_density_of_each_occupied_shell() {
        // shells of 0.5: [0, 0.5) holds 1 and 3, [0.5, 1) none, [1, 1.5) 5;
        // r = 2 is beyond the 3 shells
        let s = Shells::of([(0.1, 1.0), (0.4, 3.0), (1.2, 5.0), (2.0, 9.0)], 0.5, 3);
        assert_eq!(s.r, vec![0.25, 1.25]);
        assert_eq!(s.rho, vec![2.0, 5.0]);
        assert_eq!(s.peak(), (1, 5.0));
    }
}
