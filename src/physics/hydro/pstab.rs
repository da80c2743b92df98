//! Pressure stabilisation and pressure offset (manual §1.3, "Pressure
//! Stabilization" `pstab` and "Pressure Offset" `p_offset`): two additive
//! corrections of the pressure term of the momentum equation, one family,
//! in the fused loop only when a deck turns one of them on.
//!
//! **pstab** — Monaghan's artificial pressure against the tensile
//! instability (Monaghan 2000, J. Comput. Phys. 159, 290; Gray, Monaghan &
//! Swift 2001, Comput. Methods Appl. Mech. Eng. 190, 6641), which "modifies
//! the pressure terms according to the signs of the particle i and particle
//! j contributions":
//!
//!   R_i = ε |P_i|/ρ_i² if P_i < 0 (ε = 0.2), else 0;  R_ij = R_i + R_j,
//!   and when both pressures are positive R_ij = 0.01 (P_i/ρ_i² + P_j/ρ_j²);
//!   f_ij = W(r_ij, h̄) / W(Δp, h̄),  Δp = h̄ / h_inp (the setup spacing),
//!   dv_i/dt += −Σ_j m_j R_ij f_ij⁴ ∇_i W_ij,
//!   de_i/dt += ½ Σ_j m_j R_ij f_ij⁴ v_ij·∇_i W_ij
//!
//! (the energy split half and half as the viscosity's, so total energy is
//! conserved exactly; the force is central, equal and opposite).
//!
//! **p_offset** — the equation is lost; the text says the option lets "the
//! symmetry [be] slightly broken, so that a relaxation is possible", larger
//! values smoothing initial noise faster. sphc reads it as a blend, with
//! weight δ = `p_offset`, of the symmetric (conservative) pressure term
//! with the difference form −Σ_j m_j (P_j − P_i)/ρ_j² ∇W, which is exactly
//! zero in uniform pressure whatever the particle disorder: in i's
//! equation P_i/ρ_i² becomes (1 − 2δ) P_i/ρ_i² (alt form: P_i/(ρ_i ρ_j)),
//!
//!   dv_i/dt += 2δ Σ_j m_j P_i/ρ_i² ∇_i W_ij.
//!
//! At δ = ½ the pressure term is the one-sided −Σ_j m_j P_j/ρ_j² ∇W. The
//! energy equation is unchanged, so momentum and energy are conserved only
//! to O(δ × the zeroth-order SPH error) — the broken symmetry the manual
//! describes. An inference: confirm on the water-drop case of §1.3 before
//! relying on it.

use crate::kernel::{Kernel, KernelChoice};
use crate::particles::Vec3;

use super::super::family::{Ctx, Family, Row};
use super::super::PairGeom;

/// Monaghan's ε of the tensile correction.
pub const PSTAB_EPS: f64 = 0.2;
/// Gray, Monaghan & Swift's coefficient for two positive pressures.
pub const PSTAB_EPS_POS: f64 = 0.01;
/// The exponent n of f_ij.
pub const PSTAB_N: i32 = 4;

/// The pressure-correction family of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureFix {
    /// Monaghan's artificial pressure (`pstab`).
    pub pstab: bool,
    /// δ = `p_offset` (0: off).
    pub offset: f64,
    /// The (P_i + P_j)/(ρ_i ρ_j) pressure form of the hydro family.
    pub alt_pressure: bool,
    /// Setup spacing = h / h_inp.
    pub h_inp: f64,
    pub kernel: KernelChoice,
}

impl PressureFix {
    /// The family, or None when neither correction is on.
    pub fn new(
        pstab: bool,
        offset: f64,
        alt_pressure: bool,
        h_inp: f64,
        kernel: &KernelChoice,
    ) -> Option<PressureFix> {
        (pstab || offset != 0.0).then(|| PressureFix {
            pstab,
            offset,
            alt_pressure,
            h_inp,
            kernel: kernel.clone(),
        })
    }
}

/// What one entry brings to a pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    pub m: f64,
    pub rho: f64,
    pub p: f64,
    pub v: Vec3,
}

/// A particle's sums.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sum {
    pub dv: Vec3,
    pub de: f64,
}

/// Monaghan's R_ij for the pair (0 for a pair of mixed signs with the
/// negative side absent, i.e. only tension is corrected beyond the 1% term).
#[inline]
pub fn pstab_r(a: &Side, b: &Side) -> f64 {
    let (qa, qb) = (a.p / (a.rho * a.rho), b.p / (b.rho * b.rho));
    if a.p > 0.0 && b.p > 0.0 {
        PSTAB_EPS_POS * (qa + qb)
    } else {
        let r = |p: f64, q: f64| if p < 0.0 { PSTAB_EPS * q.abs() } else { 0.0 };
        r(a.p, qa) + r(b.p, qb)
    }
}

/// The pair's (dv_a, de_a) terms.
#[inline]
pub fn pressure_fix_pair(a: &Side, b: &Side, g: &PairGeom, f: &PressureFix) -> (Vec3, f64) {
    let mut coef = 0.0;
    let mut de = 0.0;
    if f.pstab {
        let w0 = f.kernel.w(g.h / f.h_inp, g.h);
        if w0 > 0.0 {
            let fij = (f.kernel.w(g.r, g.h) / w0).powi(PSTAB_N);
            let r = pstab_r(a, b) * fij;
            coef -= r;
            de += 0.5 * b.m * r * (a.v - b.v).dot(&g.grad);
        }
    }
    if f.offset != 0.0 {
        let pa = if f.alt_pressure {
            a.p / (a.rho * b.rho)
        } else {
            a.p / (a.rho * a.rho)
        };
        coef += 2.0 * f.offset * pa;
    }
    (b.m * coef * g.grad, de)
}

impl Family for PressureFix {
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
                    v: nb.velocity(s, j),
                }
            })
            .collect()
    }

    #[inline]
    fn pair(&self, a: &Side, b: &Side, g: &PairGeom, _j: usize, sum: &mut Sum) {
        let (dv, de) = pressure_fix_pair(a, b, g, self);
        sum.dv += dv;
        sum.de += de;
    }

    fn finish(&self, _i: usize, sum: &Sum, _ctx: &Ctx, row: &mut Row) {
        row.dv += sum.dv;
        row.de += sum.de;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROUNDOFF: f64 = 1e-12;

    fn setup(pa: f64, pb: f64) -> (Side, Side, PairGeom) {
        let a = Side {
            m: 0.3,
            rho: 2.0,
            p: pa,
            v: Vec3::new(1.0, -0.5, 0.2),
        };
        let b = Side {
            m: 0.7,
            rho: 1.1,
            p: pb,
            v: Vec3::new(-0.4, 0.3, 0.0),
        };
        let dx = Vec3::new(0.3, 0.1, -0.2);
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
    fn pstab_conserves_momentum_and_energy() {
        let k = KernelChoice::analytic(3).unwrap();
        let f = PressureFix::new(true, 0.0, false, 1.0, &k).unwrap();
        for (pa, pb) in [(-5.0, -1.5), (-5.0, 1.5), (5.0, 1.5)] {
            let (a, b, g) = setup(pa, pb);
            let (dva, dea) = pressure_fix_pair(&a, &b, &g, &f);
            let (dvb, deb) = pressure_fix_pair(&b, &a, &g.reversed(), &f);
            assert!(dva.norm() > 0.0);
            assert!((a.m * dva + b.m * dvb).norm() < ROUNDOFF * a.m * dva.norm());
            let de = a.m * (a.v.dot(&dva) + dea) + b.m * (b.v.dot(&dvb) + deb);
            assert!(de.abs() < ROUNDOFF * a.m * dea.abs(), "energy {de}");
        }
    }

    #[test]
    fn pstab_corrects_tension_by_the_negative_side_only() {
        let (a, b, _) = setup(-5.0, 1.5);
        assert_eq!(pstab_r(&a, &b), PSTAB_EPS * 5.0 / 4.0);
        let (a, b, _) = setup(5.0, 1.5);
        let expect = PSTAB_EPS_POS * (5.0 / 4.0 + 1.5 / (1.1 * 1.1));
        assert!((pstab_r(&a, &b) - expect).abs() < ROUNDOFF);
    }

    #[test]
    fn offset_half_leaves_the_one_sided_form() {
        // classic term −m_b (P_a/ρ_a² + P_b/ρ_b²)∇W plus the offset at δ = ½
        // must equal −m_b P_b/ρ_b² ∇W
        let k = KernelChoice::analytic(3).unwrap();
        let f = PressureFix::new(false, 0.5, false, 1.0, &k).unwrap();
        let (a, b, g) = setup(5.0, 1.5);
        let classic = -b.m * (a.p / (a.rho * a.rho) + b.p / (b.rho * b.rho)) * g.grad;
        let (dv, de) = pressure_fix_pair(&a, &b, &g, &f);
        let one_sided = -b.m * b.p / (b.rho * b.rho) * g.grad;
        assert!((classic + dv - one_sided).norm() < ROUNDOFF * classic.norm());
        assert_eq!(de, 0.0);
    }
}
