//! A viscosity switch that tells a shock from a smooth flow (sphc option
//! `visc_switch`, off by default so SPHC decks give SPHC answers): the
//! time-dependent per-particle α of Morris & Monaghan (1997, J. Comput.
//! Phys. 136, 41), with the source of Rosswog et al. (2000, A&A 360, 171)
//! and Balsara's factor as the limiter when `balsara` is on:
//!
//!   dα_i/dt = −(α_i − α_min) ℓ c_i / h_i + f_i max(−∇·v_i, 0) (α_max − α_i),
//!
//! α_max = `av_alpha`, α_min = `visc_alpha_min` (0.1), ℓ = `visc_decay`
//! (0.1: α relaxes over about 1/ℓ = 10 smoothing lengths behind a shock),
//! f_i the Balsara factor |∇·v| / (|∇·v| + |∇×v| + 1e-4 c/h) computed
//! here from the fused loop's pairs (1 when `balsara` is off), and ∇·v_i =
//! −Σ_j m_j v_ij·∇_i W_ij / ρ_i the hydro family's continuity sum. The
//! viscosity of pair (i, j) is scaled by ½(α_i + α_j)/α_max (both its
//! linear and quadratic terms, as Morris & Monaghan's β = 2α keeps β ∝ α),
//! with α clamped to [α_min, α_max] where it is used.
//!
//! α_i is evolved state: the optional `visc_switch` group of the particle
//! store (dump column `visc_alpha`), so it is in every restart dump and a
//! restart continues bit for bit. It starts at α_max (a shock at t = 0 is
//! fully viscous).
//!
//! With `visc_switch_kind = cd` the source is Cullen & Dehnen's (2010,
//! MNRAS 408, 669): α_loc,i of cd.rs, from the time derivative of the
//! velocity divergence. Their α rises at once to α_loc and decays towards
//! it over τ = h/(ℓ v_sig) (CD eq. 15 with ℓ = `visc_decay`); as an ODE of
//! the state (what the Runge–Kutta stages need):
//!
//!   dα_i/dt = (α̂_i − α_i) v_sig,i / h_i         if α_i < α̂_i (rise in one signal time),
//!   dα_i/dt = −(α_i − α̂_i) ℓ v_sig,i / h_i      otherwise (decay),
//!
//! α̂ = max(α_loc, α_min), and the viscosity uses max(α_i, α_loc,i) clamped
//! to [α_min, α_max], so the rise is instantaneous where it acts, as in
//! Cullen & Dehnen. α starts at α_min (the indicator sees a shock at
//! t = 0 at once). At rest α_loc = 0 and v_sig = c: α decays as
//! α_min + (α0 − α_min) exp(−ℓ c t/h), the Morris–Monaghan decay.

use crate::particles::Vec3;

use super::super::family::{Ctx, Family, Row};
use super::super::PairGeom;
use super::cd;

/// Whose source drives α.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Morris & Monaghan (1997): max(−∇·v, 0).
    MorrisMonaghan,
    /// Cullen & Dehnen (2010): α_loc from d(∇·v)/dt (cd.rs).
    CullenDehnen,
}

/// The switch of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViscSwitch {
    pub alpha_min: f64,
    pub alpha_max: f64,
    /// ℓ of the decay term.
    pub decay: f64,
    /// Balsara's factor limits the source (Morris–Monaghan only).
    pub limiter: bool,
    pub kind: Kind,
}

impl ViscSwitch {
    /// α clamped to the switch's range.
    #[inline]
    pub fn clamp(&self, a: f64) -> f64 {
        a.clamp(self.alpha_min, self.alpha_max)
    }

    /// α where a run starts: α_max for Morris–Monaghan (a shock at t = 0
    /// is fully viscous), α_min for Cullen–Dehnen (α_loc acts at once).
    pub fn alpha0(&self) -> f64 {
        match self.kind {
            Kind::MorrisMonaghan => self.alpha_max,
            Kind::CullenDehnen => self.alpha_min,
        }
    }

    /// The α the viscosity uses: the evolved α, or with Cullen–Dehnen the
    /// larger of it and α_loc, clamped.
    #[inline]
    pub fn used(&self, alpha: f64, local: Option<&cd::Local>) -> f64 {
        match local {
            Some(l) => self.clamp(alpha.max(l.alpha_loc)),
            None => self.clamp(alpha),
        }
    }

    /// Cullen & Dehnen's dα/dt (module documentation) for α, α_loc, v_sig, h.
    #[inline]
    pub fn cd_rate(&self, alpha: f64, local: &cd::Local, h: f64) -> f64 {
        let a = alpha.min(self.alpha_max);
        let target = local.alpha_loc.clamp(self.alpha_min, self.alpha_max);
        if a < target {
            (target - a) * local.vsig / h
        } else {
            -(a - target) * self.decay * local.vsig / h
        }
    }

    /// dα/dt for a particle of coefficient `alpha`, velocity divergence
    /// `div`, limiter `f`, sound speed `c` and smoothing length `h`.
    #[inline]
    pub fn rate(&self, alpha: f64, div: f64, f: f64, c: f64, h: f64) -> f64 {
        let a = self.clamp(alpha);
        -(a - self.alpha_min) * self.decay * c / h + f * (-div).max(0.0) * (self.alpha_max - a)
    }
}

/// What one entry brings (its velocity and mass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    pub m: f64,
    pub v: Vec3,
}

/// The curl sum of the limiter (the divergence is the hydro family's).
#[derive(Debug, Clone, Copy, Default)]
pub struct Sum {
    pub curl: Vec3,
}

impl Family for ViscSwitch {
    type Side = Side;
    type Sum = Sum;
    type Scratch = ();

    fn sides(&self, ctx: &Ctx) -> Vec<Side> {
        let (nb, c, s) = (&ctx.nb, &ctx.c, ctx.s);
        (0..nb.len())
            .map(|j| Side {
                m: c.m[nb.source(j)],
                v: nb.velocity(s, j),
            })
            .collect()
    }

    #[inline]
    fn pair(&self, a: &Side, b: &Side, g: &PairGeom, _j: usize, sum: &mut Sum) {
        if self.limiter && self.kind == Kind::MorrisMonaghan {
            sum.curl += b.m * (b.v - a.v).cross(&g.grad);
        }
    }

    fn finish(&self, i: usize, sum: &Sum, ctx: &Ctx, row: &mut Row) {
        let (d, s) = (ctx.d, ctx.s);
        if self.kind == Kind::CullenDehnen {
            row.dalpha = self.cd_rate(s.alpha[i], &ctx.cd[i], s.h[i]);
            return;
        }
        let div = -row.drho / d.rho[i];
        let f = if self.limiter {
            let curl = sum.curl.norm() / d.rho[i];
            div.abs() / (div.abs() + curl + 1e-4 * d.cs[i] / s.h[i])
        } else {
            1.0
        };
        row.dalpha = self.rate(s.alpha[i], div, f, d.cs[i], s.h[i]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SW: ViscSwitch = ViscSwitch {
        alpha_min: 0.1,
        alpha_max: 1.0,
        decay: 0.1,
        limiter: false,
        kind: Kind::MorrisMonaghan,
    };
    const CD: ViscSwitch = ViscSwitch {
        kind: Kind::CullenDehnen,
        ..SW
    };

    #[test]
    fn cullen_dehnen_rises_in_a_signal_time_and_decays_over_ten() {
        let (vsig, h) = (2.0, 0.5);
        let at = |alpha_loc| cd::Local { alpha_loc, vsig };
        // at rest (α_loc = 0): decay towards α_min at ℓ v_sig / h
        let r = CD.cd_rate(0.6, &at(0.0), h);
        assert!((r + 0.5 * 0.1 * vsig / h).abs() < 1e-15);
        // below α_loc: rise at v_sig / h
        assert!((CD.cd_rate(0.2, &at(0.7), h) - 0.5 * vsig / h).abs() < 1e-15);
        // above α_loc: decay towards it, not to α_min
        assert!((CD.cd_rate(0.9, &at(0.4), h) + 0.5 * 0.1 * vsig / h).abs() < 1e-15);
        // the viscosity sees the larger of α and α_loc, clamped
        assert_eq!(CD.used(0.3, Some(&at(0.8))), 0.8);
        assert_eq!(CD.used(0.3, Some(&at(0.0))), 0.3);
        assert_eq!(CD.used(0.0, Some(&at(0.05))), 0.1);
        assert_eq!(CD.used(0.5, Some(&at(3.0))), 1.0);
        assert_eq!((CD.alpha0(), SW.alpha0()), (0.1, 1.0));
    }

    #[test]
    fn decays_to_alpha_min_and_rises_in_compression() {
        // no compression: exponential decay at rate ℓ c / h
        let r = SW.rate(0.6, 0.0, 1.0, 2.0, 0.5);
        assert!((r + 0.5 * 0.1 * 2.0 / 0.5).abs() < 1e-15);
        // expansion does not raise it
        assert_eq!(SW.rate(0.1, 5.0, 1.0, 2.0, 0.5), 0.0);
        // compression at α_min: source |∇·v| (α_max − α_min)
        assert!((SW.rate(0.1, -3.0, 1.0, 2.0, 0.5) - 3.0 * 0.9).abs() < 1e-15);
        // at α_max in compression only the decay remains
        assert!(SW.rate(1.0, -3.0, 1.0, 2.0, 0.5) < 0.0);
        // the limiter scales the source
        assert!((SW.rate(0.1, -3.0, 0.25, 2.0, 0.5) - 0.25 * 3.0 * 0.9).abs() < 1e-15);
    }
}
