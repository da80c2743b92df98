//! How the physics' per-particle and per-rank values cross ranks (issue 17,
//! docs/mpi.md): a family's [`Row`], the step limits of a rank's share
//! ([`StageDiag`]) and the Cullen–Dehnen pre-pass values, as 64-bit words,
//! bit for bit, so what an MPI run gathers is what the serial run computes.

use crate::parallel::Exchange;

use super::{Row, StageDiag};

// Cullen & Dehnen's switch values of a particle (every field named).
impl Exchange for super::hydro::cd::Local {
    const WORDS: usize = 2;
    fn pack(&self, out: &mut Vec<u64>) {
        let super::hydro::cd::Local { alpha_loc, vsig } = *self;
        out.extend([alpha_loc.to_bits(), vsig.to_bits()]);
    }
    fn unpack(w: &[u64]) -> Self {
        super::hydro::cd::Local {
            alpha_loc: f64::from_bits(w[0]),
            vsig: f64::from_bits(w[1]),
        }
    }
}

// Every field named (no `..`), as for `Row`.
impl Exchange for StageDiag {
    const WORDS: usize = 8;
    fn pack(&self, out: &mut Vec<u64>) {
        let StageDiag {
            dt_hy,
            i_hy,
            dt_hy2,
            dt_fl,
            i_fl,
            visc_max,
            visc_pair,
        } = *self;
        out.extend([
            dt_hy.to_bits(),
            i_hy as u64,
            dt_hy2.to_bits(),
            dt_fl.to_bits(),
            i_fl as u64,
            visc_max.to_bits(),
            visc_pair.0 as u64,
            visc_pair.1 as u64,
        ]);
    }
    fn unpack(w: &[u64]) -> Self {
        let f = |k: usize| f64::from_bits(w[k]);
        StageDiag {
            dt_hy: f(0),
            i_hy: w[1] as usize,
            dt_hy2: f(2),
            dt_fl: f(3),
            i_fl: w[4] as usize,
            visc_max: f(5),
            visc_pair: (w[6] as usize, w[7] as usize),
        }
    }
}

// The destructuring names every field (no `..`): a field added to `Row`
// does not compile until it crosses ranks too.
impl Exchange for Row {
    const WORDS: usize = 14;
    fn pack(&self, out: &mut Vec<u64>) {
        let Row {
            dv,
            de,
            drho,
            dh,
            mu_max,
            visc,
            visc_j,
            dt,
            xsph,
            dalpha,
        } = *self;
        dv.pack(out);
        for x in [de, drho, dh, mu_max, visc] {
            out.push(x.to_bits());
        }
        out.push(visc_j as u64);
        out.push(dt.to_bits());
        xsph.pack(out);
        out.push(dalpha.to_bits());
    }
    fn unpack(w: &[u64]) -> Self {
        let f = |k: usize| f64::from_bits(w[k]);
        Row {
            dv: Exchange::unpack(&w[0..3]),
            de: f(3),
            drho: f(4),
            dh: f(5),
            mu_max: f(6),
            visc: f(7),
            visc_j: w[8] as usize,
            dt: f(9),
            xsph: Exchange::unpack(&w[10..13]),
            dalpha: f(13),
        }
    }
}

// A bond's plastic state (the trial the strength family's pass 2 gives).
impl Exchange for super::strength::PairState {
    const WORDS: usize = 2;
    fn pack(&self, out: &mut Vec<u64>) {
        let super::strength::PairState { eps_p, eps_bar } = *self;
        out.extend([eps_p.to_bits(), eps_bar.to_bits()]);
    }
    fn unpack(w: &[u64]) -> Self {
        super::strength::PairState {
            eps_p: f64::from_bits(w[0]),
            eps_bar: f64::from_bits(w[1]),
        }
    }
}

// A particle's yield of the bond ensemble (`yield_ensemble`).
impl Exchange for super::strength::ensemble::Yielding {
    const WORDS: usize = 2;
    fn pack(&self, out: &mut Vec<u64>) {
        let super::strength::ensemble::Yielding { f, dbar } = *self;
        out.extend([f.to_bits(), dbar.to_bits()]);
    }
    fn unpack(w: &[u64]) -> Self {
        super::strength::ensemble::Yielding {
            f: f64::from_bits(w[0]),
            dbar: f64::from_bits(w[1]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Vec3;

    #[test]
    fn rows_cross_bit_for_bit() {
        let row = Row {
            dv: Vec3::new(1.0, -0.0, f64::MIN_POSITIVE),
            de: f64::NAN,
            drho: 3.5,
            dh: -2.0,
            mu_max: 1e300,
            visc: 0.25,
            visc_j: 123_456_789,
            dt: f64::INFINITY,
            xsph: Vec3::new(7.0, 8.0, 9.0),
            dalpha: -1e-300,
        };
        let mut w = Vec::new();
        row.pack(&mut w);
        assert_eq!(w.len(), Row::WORDS);
        let back = Row::unpack(&w);
        let mut w2 = Vec::new();
        back.pack(&mut w2);
        assert_eq!(w, w2);
        assert_eq!(back.visc_j, row.visc_j);
        assert_eq!(back.dv.y.to_bits(), (-0.0f64).to_bits());
    }

    /// `assemble`'s one pass over (hydro step, flow step, viscosity) triples.
    fn one_pass(start: usize, xs: &[(f64, f64, f64)]) -> StageDiag {
        let mut d = StageDiag::none();
        for (k, &(hy, fl, visc)) in xs.iter().enumerate() {
            let i = start + k;
            if hy < d.dt_hy {
                d.dt_hy2 = d.dt_hy;
                d.dt_hy = hy;
                d.i_hy = i;
            } else if hy < d.dt_hy2 {
                d.dt_hy2 = hy;
            }
            if fl < d.dt_fl {
                d.dt_fl = fl;
                d.i_fl = i;
            }
            if visc > d.visc_max {
                d.visc_max = visc;
                d.visc_pair = (i, i + 1);
            }
        }
        d
    }

    /// The truth by brute force: the first index of the smallest step, the
    /// smallest of the others, the first index of the largest viscosity.
    fn brute(xs: &[(f64, f64, f64)]) -> (f64, usize, f64, f64, usize, f64, usize) {
        let first_min = |f: &dyn Fn(&(f64, f64, f64)) -> f64| {
            let m = xs.iter().map(f).fold(f64::INFINITY, f64::min);
            (m, xs.iter().position(|x| f(x) == m).unwrap_or(0))
        };
        let (hy, i_hy) = first_min(&|x| x.0);
        let hy2 = xs
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != i_hy)
            .map(|(_, x)| x.0)
            .fold(f64::INFINITY, f64::min);
        let (fl, i_fl) = first_min(&|x| x.1);
        let vm = xs.iter().map(|x| x.2).fold(0.0, f64::max);
        let iv = xs.iter().position(|x| x.2 == vm && vm > 0.0).unwrap_or(0);
        (hy, i_hy, hy2, fl, i_fl, vm, iv)
    }

    /// Merging the partial limits of 1..8 contiguous parts in order gives the
    /// one-pass limits, ties (repeated values) and empty parts included.
    #[test]
    fn merged_step_limits_are_the_one_pass_limits() {
        let xs: Vec<(f64, f64, f64)> = (0..40u64)
            .map(|k| {
                let q = (k * 7919) % 13;
                (1.0 + (q % 5) as f64, 2.0 + (q % 3) as f64, (q % 4) as f64)
            })
            .collect();
        let whole = one_pass(0, &xs);
        let b = brute(&xs);
        assert_eq!(
            (
                whole.dt_hy,
                whole.i_hy,
                whole.dt_hy2,
                whole.dt_fl,
                whole.i_fl
            ),
            (b.0, b.1, b.2, b.3, b.4)
        );
        assert_eq!((whole.visc_max, whole.visc_pair.0), (b.5, b.6));
        for parts in 1..=8 {
            // uneven parts (one costly particle), and an empty part first
            let bounds =
                crate::parallel::balanced_bounds(xs.len(), parts, |i| 9 * (i == 3) as usize);
            let merged = std::iter::once(one_pass(0, &[]))
                .chain(bounds.windows(2).map(|w| one_pass(w[0], &xs[w[0]..w[1]])))
                .fold(StageDiag::none(), StageDiag::merge);
            assert_eq!(merged, whole, "{parts} parts");
        }
    }

    #[test]
    fn step_limits_cross_bit_for_bit() {
        let d = StageDiag {
            dt_hy: 1.5e-9,
            i_hy: 7,
            dt_hy2: f64::INFINITY,
            dt_fl: -0.0,
            i_fl: usize::MAX >> 1,
            visc_max: 0.3,
            visc_pair: (4, 99),
        };
        let mut w = Vec::new();
        d.pack(&mut w);
        assert_eq!(w.len(), StageDiag::WORDS);
        let back = StageDiag::unpack(&w);
        assert_eq!(back, d);
        assert_eq!(back.dt_fl.to_bits(), (-0.0f64).to_bits());
    }

    /// A bond's plastic state, a broken flag and a particle's yield cross
    /// as they left: NaN, −0 and infinities, both values of the flag.
    #[test]
    fn bond_states_and_yields_cross_bit_for_bit() {
        use super::super::strength::{ensemble::Yielding, PairState};
        let st = PairState {
            eps_p: -0.0,
            eps_bar: f64::NAN,
        };
        let mut w = Vec::new();
        st.pack(&mut w);
        assert_eq!(w.len(), PairState::WORDS);
        let back = PairState::unpack(&w);
        assert_eq!(back.eps_p.to_bits(), (-0.0f64).to_bits());
        assert_eq!(back.eps_bar.to_bits(), f64::NAN.to_bits());
        for b in [false, true] {
            let mut w = Vec::new();
            b.pack(&mut w);
            assert_eq!((w.len(), bool::unpack(&w)), (bool::WORDS, b));
        }
        let y = Yielding {
            f: 0.75,
            dbar: f64::INFINITY,
        };
        let mut w = Vec::new();
        y.pack(&mut w);
        assert_eq!(w.len(), Yielding::WORDS);
        assert_eq!(Yielding::unpack(&w), y);
    }
}
