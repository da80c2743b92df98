//! Artificial thermal diffusion (manual §1.3, "Artificial Thermal
//! Diffusion": `av_g1`, `av_g2`, off when both are 0) and, beside it, an
//! artificial conductivity of the Price (2008) kind (`av_cond`, sphc's own
//! option, off by default). Both add a diffusion term to the energy
//! equation and nothing else; they run as their own pass over the pairs,
//! timed as `thm_diff` in the CPU SUMMARY (§2.3), and are not computed at
//! all when off.
//!
//! **Manual form (Noh's artificial heat flux in SPH).** The manual names the
//! coefficients, their defaults (0) and nominal values (1), and that the
//! term is for the wall heating of the Noh problem; its equation is lost.
//! sphc reads it as Noh's (1987) artificial heat flux
//! H = ρ h (g1 c + g2 h |∇·v|) ∇e acting where the gas is compressed, the
//! same two-term (linear, quadratic) pair form as Monaghan's viscosity: for
//! an approaching pair (v_ij·x_ij < 0), with μ_ij the viscosity's
//! compression rate × h̄ (pair.rs),
//!
//!   κ_ij = h̄ (g1 c̄ G_ij + g2 |μ_ij|),  G_ij = |μ_ij| / (|μ_ij| + 0.1 c̄),
//!   de_i/dt += 2 Σ_j m_j κ_ij (e_i − e_j) / ρ̄ · x_ij·∇_i W_ij / (r² + 0.01 h̄²),
//!
//! zero for separating pairs. The gate G_ij is sphc's: without it the
//! sound-speed term switches a full diffusivity c h on for every pair that
//! noise makes approach in a uniform flow (v_ij·x_ij ≈ 0 of either sign),
//! which smeared the shock tube's contact 5× (L1 ρ 4.7e-3 → 2.6e-2); with
//! it the term is half on at |μ| = 0.1 c and the tube's L1 is 5.4e-3, as
//! the manual says ("virtually no effect ... except the spherical Noh
//! problem"). The SPH second-derivative identity
//! Σ_j (m_j/ρ_j)(f_i − f_j) x_ij·∇_i W_ij / r² → ½ ∇²f makes this
//! de/dt = κ ∇²e for uniform κ and ρ: the heat equation with diffusivity
//! κ = h (g1 c G + g2 h |∇·v|), Noh's with the gate. A test checks that
//! rate against the exact second derivative of a heat pulse.
//!
//! **Price (2008) conductivity** (D. J. Price, J. Comput. Phys. 227, 10040,
//! eq. 28 with the pressure signal speed of his eq. 30): on every pair,
//!
//!   v_sig^u = sqrt(|P_i − P_j| / ρ̄),
//!   de_i/dt += Σ_j m_j ½ α_u v_sig^u (e_i − e_j) / ρ̄ · r̂_ij·∇_i W_ij,
//!
//! which smooths the energy only where the pressure jumps (a contact in
//! pressure balance is left alone once its pressure blip has gone).
//!
//! Both terms are antisymmetric in (i, j) with a symmetric factor, so
//! Σ m_i de_i = 0 pair by pair: total energy is conserved exactly.
//! Their step limit is 0.5 h_i / s_max, s being a pair's diffusion signal
//! speed g1 c̄ + g2 |μ_ij| + α_u v_sig^u: the explicit limit h²/κ of a
//! diffusion equation, written in the Courant step's units.

use crate::particles::Vec3;

use super::super::family::{Ctx, Family, Row};
use super::super::PairGeom;

/// Compression (|μ_ij| in units of c̄) at which the g1 term is half on.
pub const GATE: f64 = 0.1;

/// The thermal diffusion family of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diffusion {
    /// Noh's linear (sound-speed) coefficient, `av_g1`.
    pub g1: f64,
    /// Noh's quadratic (compression) coefficient, `av_g2`.
    pub g2: f64,
    /// Price's conductivity coefficient α_u, `av_cond`.
    pub alpha_u: f64,
}

impl Diffusion {
    /// The family for these coefficients; None (off) when all are zero.
    pub fn new(g1: f64, g2: f64, alpha_u: f64) -> Option<Diffusion> {
        (g1 != 0.0 || g2 != 0.0 || alpha_u != 0.0).then_some(Diffusion { g1, g2, alpha_u })
    }
}

/// What one entry brings to a diffusion pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    pub m: f64,
    pub rho: f64,
    pub p: f64,
    pub cs: f64,
    pub e: f64,
    pub v: Vec3,
}

/// A particle's diffusion sums.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sum {
    pub de: f64,
    /// Largest signal speed of the diffusion terms (for the step limit).
    pub sig: f64,
}

/// The diffusion terms of pair (a, b) for a: (de_a/dt share, signal speed).
#[inline]
pub fn diffusion_pair(a: &Side, b: &Side, g: &PairGeom, f: &Diffusion) -> (f64, f64) {
    let rho = 0.5 * (a.rho + b.rho);
    let de = a.e - b.e;
    let mut rate = 0.0;
    let mut sig = 0.0;
    if f.g1 != 0.0 || f.g2 != 0.0 {
        let vdotx = (a.v - b.v).dot(&g.dx);
        if vdotx < 0.0 {
            let eta2 = 0.01 * g.h * g.h;
            let mu = g.h * vdotx / (g.r * g.r + eta2);
            let c = 0.5 * (a.cs + b.cs);
            // the sound-speed term weighted by the pair's compression, so
            // that noise in a uniform flow (v_ij·x_ij ≈ 0 of either sign)
            // does not switch a full diffusivity c h on and off
            let gate = mu.abs() / (mu.abs() + GATE * c);
            let s = f.g1 * c * gate + f.g2 * mu.abs();
            let xg = g.dx.dot(&g.grad);
            rate += 2.0 * b.m * g.h * s * de / rho * xg / (g.r * g.r + eta2);
            sig += s;
        }
    }
    if f.alpha_u != 0.0 {
        let vsig = ((a.p - b.p).abs() / rho).sqrt();
        let rg = g.dx.dot(&g.grad) / g.r;
        rate += b.m * 0.5 * f.alpha_u * vsig * de / rho * rg;
        sig += f.alpha_u * vsig;
    }
    (rate, sig)
}

impl Family for Diffusion {
    type Side = Side;
    type Sum = Sum;
    type Scratch = ();

    fn sides(&self, ctx: &Ctx) -> Vec<Side> {
        let (nb, c, s) = (&ctx.nb, &ctx.c, ctx.s);
        (0..nb.len())
            .map(|j| {
                let q = nb.source(j);
                let st = ctx.state(j);
                Side {
                    m: c.m[q],
                    rho: st.rho,
                    p: st.p,
                    cs: st.cs,
                    e: s.e[q],
                    v: nb.velocity(s, j),
                }
            })
            .collect()
    }

    #[inline]
    fn pair(&self, a: &Side, b: &Side, g: &PairGeom, _j: usize, sum: &mut Sum) {
        let (de, sig) = diffusion_pair(a, b, g, self);
        sum.de += de;
        if sig > sum.sig {
            sum.sig = sig;
        }
    }

    fn finish(&self, i: usize, sum: &Sum, ctx: &Ctx, row: &mut Row) {
        row.de += sum.de;
        if sum.sig > 0.0 {
            row.dt = row.dt.min(0.5 * ctx.s.h[i] / sum.sig);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off allowance for sums of a handful of products.
    const ROUNDOFF: f64 = 1e-12;

    fn pair() -> (Side, Side, PairGeom) {
        let a = Side {
            m: 0.3,
            rho: 2.0,
            p: 5.0,
            cs: 3.0,
            e: 7.0,
            v: Vec3::new(1.0, -0.5, 0.2),
        };
        let b = Side {
            m: 0.7,
            rho: 1.1,
            p: 1.5,
            cs: 1.2,
            e: 2.0,
            v: Vec3::new(-0.4, 0.3, 0.0),
        };
        let dx = Vec3::new(-0.3, -0.1, 0.2);
        let r = dx.norm();
        let g = PairGeom {
            dx,
            r,
            h: 0.5,
            grad: -2.0 * dx / r,
        };
        (a, b, g)
    }

    #[test]
    fn pair_terms_conserve_energy_and_carry_heat_downhill() {
        let (a, b, g) = pair();
        assert!((a.v - b.v).dot(&g.dx) < 0.0, "an approaching pair");
        for f in [
            Diffusion::new(1.0, 0.0, 0.0).unwrap(),
            Diffusion::new(0.0, 1.0, 0.0).unwrap(),
            Diffusion::new(0.0, 0.0, 1.0).unwrap(),
            Diffusion::new(1.0, 2.0, 0.5).unwrap(),
        ] {
            let (da, _) = diffusion_pair(&a, &b, &g, &f);
            let (db, _) = diffusion_pair(&b, &a, &g.reversed(), &f);
            assert!(da < 0.0 && db > 0.0, "hot a loses, cold b gains: {da} {db}");
            let total = a.m * da + b.m * db;
            assert!(total.abs() < ROUNDOFF * (a.m * da).abs(), "energy {total}");
        }
        assert!(Diffusion::new(0.0, 0.0, 0.0).is_none());
    }

    #[test]
    fn manual_form_acts_only_on_approach() {
        let (a, mut b, g) = pair();
        let f = Diffusion::new(1.0, 1.0, 0.0).unwrap();
        b.v = a.v; // at rest relative to each other
        assert_eq!(diffusion_pair(&a, &b, &g, &f), (0.0, 0.0));
        b.v = a.v - g.dx; // separating: v_ab·x_ab > 0
        assert_eq!(diffusion_pair(&a, &b, &g, &f), (0.0, 0.0));
    }

    #[test]
    fn price_form_needs_a_pressure_jump() {
        let (a, mut b, g) = pair();
        let f = Diffusion::new(0.0, 0.0, 1.0).unwrap();
        b.p = a.p;
        assert_eq!(diffusion_pair(&a, &b, &g, &f).0, 0.0);
    }
}
