//! The hydro family in cylindrical geometry (manual §2.7 "cylindrical"; 1D
//! radial and 2D (r, z)). docs/physics.md "Cylindrical geometry" derives it.
//!
//! Symbols (code name → symbol): `Side::mu` μ_j = m_j/(2π R̃_j) the planar
//! mass, `Side::r` R̃_j the regularised radius (geometry.rs), `a` A = P/ρ²,
//! `phi` φ_ij = R̂_ij/R̃_i with R̂_ij = (R̃_i + R̃_j)/2, `hoop` H_i.
//!
//! * density (geometry.rs, physics::density): ρ_i = μ_i W(0, h_i) + Σ_j μ_j W_ij,
//!   the planar sum of the area-weighted form (mass per radian over r, as
//!   Spheral's SPHEvaluateDerivativesRZ), with mirror ghosts across the axis;
//! * momentum: dv_i/dt = −Σ_j φ_ij μ_j (A_i + A_j + Π_ij) ∇_i W_ij + H_i ê_r,
//!   H_i = (A_i/R̃_i) Σ_j μ_j (R̃_j − R̃_i) ∂_r W_ij  (the hoop term);
//! * energy: de_i/dt = Σ_j φ_ij μ_j (A_i + ½Π_ij) v_ij·∇_i W_ij − v_r,i H_i,
//!   ≈ −(P/ρ)(∂_r v_r + ∂_z v_z + v_r/r): the last term is the hoop work;
//! * h_vary: dh_i/dt = −(h_i/(d ρ_i)) Σ_j μ_j v_ij·∇_i W_ij (the planar
//!   divergence: h follows the spacing in the (r, z) plane).
//!
//! Why this form: m_i φ_ij μ_j = π μ_i μ_j (R̃_i + R̃_j) is symmetric, so the
//! pair forces are equal and opposite (z-momentum is conserved exactly,
//! the mirror pairs across the axis included), the pair heating is the
//! pair's work, and the hoop force's work m_i v_r,i H_i is exactly the hoop
//! heating: total energy is conserved exactly by the equations (to the
//! time integration's error in a run). The hoop term is the negative of
//! the radial force that the weights φ exert in a uniform pressure, so a
//! uniform state at rest or translating along z has no force to round-off,
//! next to the axis too. Π_ij is Monaghan's viscosity on the (r, z) pair.

use crate::particles::Vec3;

use super::pair::{viscosity, PairParams, Side as PairSide};
use crate::physics::family::{Ctx, Family, Row};
use crate::physics::geometry::axis_radius;
use crate::physics::PairGeom;

/// The hydro family of a cylindrical run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydroRz {
    pub pair: PairParams,
    /// The shear limiter of shear.rs (with the hoop rate) on the viscosity.
    pub shear_limiter: bool,
    /// Balsara's switch from the corrected gradient with the hoop rate
    /// (shear.rs `balsara`).
    pub balsara: bool,
    /// Vapour-state particles evolve h with the planar spacing.
    pub h_vary: bool,
}

impl HydroRz {
    /// The cylindrical form of the run's hydro family.
    pub fn of(h: &super::Hydro) -> HydroRz {
        HydroRz {
            pair: h.pair,
            shear_limiter: h.shear_limiter,
            balsara: h.balsara,
            h_vary: h.h_vary,
        }
    }
}

/// What one entry (real or ghost) brings to its pairs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    /// The pair side of the planar form: `m` is μ, the planar mass.
    pub s: PairSide,
    /// R̃, the regularised radius of the entry's source (a mirror ghost
    /// across the axis stands for the same ring).
    pub r: f64,
}

/// Sums of one particle's pair terms.
#[derive(Clone, Copy, Default)]
pub struct Acc {
    dv: Vec3,
    de: f64,
    /// Σ μ_j v_ij·∇W: −ρ times the planar divergence.
    drho: f64,
    /// Σ μ_j (R̃_j − R̃_i) ∂_r W_ij.
    hoop: f64,
    mu_max: f64,
    visc: f64,
    visc_j: u32,
}

/// The pair's terms for particle `a`: (dv, de, drho, hoop, μ, visc).
#[inline]
pub fn rz_pair(
    a: &Side,
    b: &Side,
    g: &PairGeom,
    pp: &PairParams,
) -> (Vec3, f64, f64, f64, f64, f64) {
    let (pi, mu) = viscosity(&a.s, &b.s, g, pp);
    let vdotg = (a.s.v - b.s.v).dot(&g.grad);
    let (aa, ab) = (a.s.pr, b.s.pr);
    let w = 0.5 * (a.r + b.r) / a.r * b.s.m;
    let c = 0.5 * (a.s.cs + b.s.cs);
    let rho = 0.5 * (a.s.rho + b.s.rho);
    (
        -w * (aa + ab + pi) * g.grad,
        w * (aa + 0.5 * pi) * vdotg,
        b.s.m * vdotg,
        b.s.m * (b.r - a.r) * g.grad.x,
        mu.abs(),
        if c > 0.0 { pi * rho / (c * c) } else { 0.0 },
    )
}

impl Family for HydroRz {
    type Side = Side;
    type Sum = Acc;
    type Scratch = ();

    fn sides(&self, ctx: &Ctx) -> Vec<Side> {
        let mut xi = if self.shear_limiter {
            super::shear::factors(ctx, true)
        } else {
            Vec::new()
        };
        if self.balsara {
            let f = super::shear::balsara_factors(ctx, true);
            if xi.is_empty() {
                xi = f;
            } else {
                xi.iter_mut().zip(&f).for_each(|(x, f)| *x *= f);
            }
        }
        let (nb, c, s) = (&ctx.nb, &ctx.c, ctx.s);
        (0..nb.len())
            .map(|j| {
                let q = nb.source(j);
                let st = ctx.state(j);
                let r = axis_radius(s.x[q].x, s.h[q]);
                Side {
                    s: PairSide::new(
                        c.m[q] / (2.0 * std::f64::consts::PI * r),
                        st.rho,
                        st.p,
                        st.cs,
                        nb.velocity(s, j),
                        if xi.is_empty() { 1.0 } else { xi[q] },
                    ),
                    r,
                }
            })
            .collect()
    }

    #[inline]
    fn pair(&self, a: &Side, b: &Side, g: &PairGeom, j: usize, out: &mut Acc) {
        let (dv, de, drho, hoop, mu, visc) = rz_pair(a, b, g, &self.pair);
        out.dv += dv;
        out.de += de;
        out.drho += drho;
        out.hoop += hoop;
        if mu > out.mu_max {
            out.mu_max = mu;
        }
        if visc > out.visc {
            out.visc = visc;
            out.visc_j = j as u32;
        }
    }

    fn finish(&self, i: usize, o: &Acc, ctx: &Ctx, row: &mut Row) {
        let (d, s) = (ctx.d, ctx.s);
        let ri = axis_radius(s.x[i].x, s.h[i]);
        let hoop = d.p[i] / (d.rho[i] * d.rho[i]) * o.hoop / ri;
        row.dv = o.dv + Vec3::new(hoop, 0.0, 0.0);
        row.de = o.de - s.v[i].x * hoop;
        row.drho = o.drho;
        if self.h_vary && crate::eos::Phase::from_code(d.phase[i]).is_some_and(|p| p.is_vapor()) {
            let dim = ctx.geometry.dim() as f64;
            row.dh = -s.h[i] * o.drho / (dim * d.rho[i]);
        }
        row.mu_max = o.mu_max;
        row.visc = o.visc;
        row.visc_j = ctx.nb.source(o.visc_j as usize);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off allowance for sums of a handful of products.
    const ROUNDOFF: f64 = 1e-12;

    fn side(m_ring: f64, r: f64, rho: f64, p: f64, v: Vec3) -> (Side, f64) {
        let mu = m_ring / (2.0 * std::f64::consts::PI * r);
        (
            Side {
                s: PairSide::new(mu, rho, p, 1.5, v, 1.0),
                r,
            },
            m_ring,
        )
    }

    /// The pair forces are equal and opposite with the ring masses, and the
    /// pair heating is the pair's work: momentum and energy exact.
    #[test]
    fn rz_pair_conserves_momentum_and_energy() {
        let (a, ma) = side(0.3, 0.7, 2.0, 5.0, Vec3::new(1.0, -0.5, 0.0));
        let (b, mb) = side(0.9, 1.1, 1.1, 1.5, Vec3::new(-0.4, 0.3, 0.0));
        let dx = Vec3::new(0.7 - 1.1, 0.25, 0.0);
        let r = dx.norm();
        let g = PairGeom {
            dx,
            r,
            h: 0.5,
            grad: -2.0 * dx / r,
        };
        let pp = PairParams {
            av_alpha: 1.0,
            av_beta: 2.0,
            alt_pressure: false,
        };
        let ta = rz_pair(&a, &b, &g, &pp);
        let tb = rz_pair(&b, &a, &g.reversed(), &pp);
        let dp = ma * ta.0 + mb * tb.0;
        assert!(dp.norm() < ROUNDOFF * ma * ta.0.norm(), "momentum {dp}");
        let de = ma * (a.s.v.dot(&ta.0) + ta.1) + mb * (b.s.v.dot(&tb.0) + tb.1);
        assert!(de.abs() < ROUNDOFF * ma * ta.1.abs(), "energy {de}");
        assert!(ta.4 > 0.0, "the pair approaches: viscosity on");
    }
}
