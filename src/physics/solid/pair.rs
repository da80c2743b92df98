//! The pair terms of the tensor strength form as a small pure function, and
//! the symmetric tensor algebra it uses (Voigt order xx, yy, zz, xy, xz, yz).
//!
//! For the pair (i, j) with ∇_i W_ij = W'(r, h̄) (x_i − x_j)/r and the pair
//! weight w_j (m_j in Cartesian runs; φ_ij μ_j with φ_ij = (R̃_i + R̃_j)/(2R̃_i)
//! and the planar mass μ in RZ, as the RZ hydro, hydro/rz.rs):
//!
//! * momentum (Gray, Monaghan & Swift 2001, eq. 13, with σ = −pI + S; the
//!   pressure part is the hydro family's):
//!   dv_i/dt += w_j (S_i/ρ_i² + S_j/ρ_j²)·∇_i W_ij;
//! * energy: de_i/dt += −w_j (v_i − v_j)·(S_i/ρ_i²)·∇_i W_ij, which is
//!   (1/ρ_i) S_i : ∇v_i with the density-weighted gradient: with the
//!   momentum term the pair's work is exactly the internal energy it makes;
//! * velocity gradient (Libersky & Petschek 1991):
//!   (∇v)_i += (m_j/ρ_j)(v_j − v_i) ⊗ ∇_i W_ij (μ_j in RZ), and its
//!   correction matrix K_i += (m_j/ρ_j)(x_j − x_i) ⊗ ∇_i W_ij (Randles &
//!   Libersky 1996; Bonet & Lok 1999): L = (∇v) K⁻¹ is exact for a linear
//!   velocity field, at a free surface too;
//! * RZ hoop sum: Σ_j μ_j (R̃_j − R̃_i) ∂_r W_ij (as hydro/rz.rs).
//!
//! The test checks that the two one-sided calls conserve momentum and
//! energy to round-off.

use nalgebra::Matrix3;

use crate::fields::Sym3;
use crate::particles::Vec3;
use crate::physics::PairGeom;

/// The full matrix of a Voigt-ordered symmetric tensor.
#[inline]
pub fn mat(s: &Sym3) -> Matrix3<f64> {
    Matrix3::new(s[0], s[3], s[4], s[3], s[1], s[5], s[4], s[5], s[2])
}

/// The Voigt form of the symmetric part of a matrix.
#[inline]
pub fn sym(m: &Matrix3<f64>) -> Sym3 {
    Sym3::new(
        m[(0, 0)],
        m[(1, 1)],
        m[(2, 2)],
        0.5 * (m[(0, 1)] + m[(1, 0)]),
        0.5 * (m[(0, 2)] + m[(2, 0)]),
        0.5 * (m[(1, 2)] + m[(2, 1)]),
    )
}

/// S : S of a Voigt-ordered symmetric tensor.
#[inline]
pub fn contract(s: &Sym3) -> f64 {
    s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])
}

/// The von Mises stress √(3/2 S:S) of a deviator.
#[inline]
pub fn von_mises(s: &Sym3) -> f64 {
    (1.5 * contract(s)).sqrt()
}

/// What one entry (real or ghost) brings to its pairs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    /// Mass (Cartesian) or planar mass μ (RZ), g (g/cm in RZ).
    pub m: f64,
    pub rho: f64,
    pub v: Vec3,
    /// S/ρ², the deviatoric stress over the density squared.
    pub s_rho2: Matrix3<f64>,
    /// R̃ of the entry's source in RZ; 1 in Cartesian runs.
    pub r: f64,
}

/// The pair's terms for particle `a`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairTerms {
    pub dv: Vec3,
    pub de: f64,
    /// (m_b/ρ_b)(v_b − v_a) ⊗ ∇_a W.
    pub grad_v: Matrix3<f64>,
    /// (m_b/ρ_b)(x_b − x_a) ⊗ ∇_a W: the pair's share of the correction
    /// matrix K (Σ = I for a full, regular neighbourhood).
    pub grad_x: Matrix3<f64>,
    /// m_b (R̃_b − R̃_a) ∂_r W (RZ hoop sum; unused in Cartesian runs).
    pub hoop: f64,
}

/// The pair's terms for `a` interacting with `b`; `rz`: the φ weight.
#[inline]
pub fn solid_pair(a: &Side, b: &Side, g: &PairGeom, rz: bool) -> PairTerms {
    let w = if rz {
        0.5 * (a.r + b.r) / a.r * b.m
    } else {
        b.m
    };
    let f = (a.s_rho2 + b.s_rho2) * g.grad;
    PairTerms {
        dv: w * f,
        de: -w * (a.v - b.v).dot(&(a.s_rho2 * g.grad)),
        grad_v: (b.m / b.rho) * (b.v - a.v) * g.grad.transpose(),
        grad_x: -(b.m / b.rho) * g.dx * g.grad.transpose(),
        hoop: b.m * (b.r - a.r) * g.grad.x,
    }
}

/// Both sides of a pair at once: (terms for a, terms for b).
#[inline]
pub fn solid_pair_sym(a: &Side, b: &Side, g: &PairGeom, rz: bool) -> (PairTerms, PairTerms) {
    (solid_pair(a, b, g, rz), solid_pair(b, a, &g.reversed(), rz))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off allowance for sums of a handful of products.
    const ROUNDOFF: f64 = 1e-12;

    fn side(m: f64, rho: f64, v: Vec3, s: Sym3, r: f64) -> Side {
        Side {
            m,
            rho,
            v,
            s_rho2: mat(&s) / (rho * rho),
            r,
        }
    }

    fn geom() -> PairGeom {
        let dx = Vec3::new(0.3, -0.2, 0.15);
        let r = dx.norm();
        PairGeom {
            dx,
            r,
            h: 0.5,
            grad: -2.0 * dx / r,
        }
    }

    /// The symmetric form is two one-sided calls, and with the ring masses
    /// m = 2π R̃ μ (RZ) or the masses (Cartesian) it conserves momentum and
    /// makes exactly the internal energy its forces take.
    #[test]
    fn symmetric_pair_is_two_one_sided_calls_and_conserves() {
        let sa = Sym3::new(2.0, -0.5, -1.5, 0.7, -0.3, 0.2);
        let sb = Sym3::new(-1.0, 0.4, 0.6, -0.2, 0.5, -0.9);
        for rz in [false, true] {
            let (ra, rb) = if rz { (0.7, 1.1) } else { (1.0, 1.0) };
            let a = side(0.3, 2.0, Vec3::new(1.0, -0.5, 0.2), sa, ra);
            let b = side(0.9, 1.1, Vec3::new(-0.4, 0.3, 0.1), sb, rb);
            let g = geom();
            let (ta, tb) = solid_pair_sym(&a, &b, &g, rz);
            assert_eq!(ta, solid_pair(&a, &b, &g, rz));
            assert_eq!(tb, solid_pair(&b, &a, &g.reversed(), rz));
            let (ma, mb) = (a.m * a.r, b.m * b.r);
            let dp = ma * ta.dv + mb * tb.dv;
            assert!(dp.norm() < ROUNDOFF * ma * ta.dv.norm(), "momentum {dp}");
            let de = ma * (a.v.dot(&ta.dv) + ta.de) + mb * (b.v.dot(&tb.dv) + tb.de);
            assert!(de.abs() < ROUNDOFF * ma * ta.de.abs(), "energy {de}");
        }
    }

    /// Voigt round trip and the von Mises stress of uniaxial stress.
    #[test]
    fn voigt_algebra() {
        let s = Sym3::new(1.0, 2.0, -3.0, 0.5, -0.25, 0.125);
        assert_eq!(sym(&mat(&s)), s);
        // the deviator of uniaxial stress σ: (2σ/3, −σ/3, −σ/3), σ_vm = σ
        let u = Sym3::new(2.0, -1.0, -1.0, 0.0, 0.0, 0.0) / 3.0 * 5.0;
        assert!((von_mises(&u) - 5.0).abs() < ROUNDOFF * 5.0);
        // pure shear τ: σ_vm = √3 τ
        let t = Sym3::new(0.0, 0.0, 0.0, 2.0, 0.0, 0.0);
        assert!((von_mises(&t) - 3f64.sqrt() * 2.0).abs() < ROUNDOFF);
    }
}
