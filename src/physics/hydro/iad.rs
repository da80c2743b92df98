//! Linearly exact gradients in the pair forces (`gradient_kind = corrected`
//! or `iad`; sphc extension to manual §1.3, eqs 4, 5 and 7).
//!
//! The kernel gradient ∇_i W_ij of the momentum and energy equations is
//! replaced by a vector G_i = C_i (x_j − x_i) φ(r_ij) with a per-particle
//! matrix C_i = τ_i⁻¹, τ_i = Σ_j V_j φ(r_ij) (x_j − x_i) ⊗ (x_j − x_i),
//! V_j = m_j/ρ_j. Then Σ_j V_j (f_j − f_i) G_i is the exact gradient of any
//! linear field f on any particle arrangement (the kernel gradient is exact
//! only on a regular lattice: its error is SPH's zeroth-order "E0" term,
//! which does not fall with the spacing). Two weights:
//!
//! * `corrected`: φ = −W'(r)/r, so G_i = C_i ∇_i W_ij — the kernel gradient
//!   renormalised (Randles & Libersky 1996, CMAME 139, 375; Bonet & Lok
//!   1999, CMAME 180, 97); on a regular lattice C = I and the kernel form
//!   is recovered;
//! * `iad`: φ = W(r), the integral approach (García-Senz, Cabezón &
//!   Escartín 2012, A&A 538, A9; Rosswog 2015, MNRAS 448, 3628, "IA0"),
//!   whose gradient kernel is wider than ∇W.
//!
//! The pair terms for i are
//!
//! * dv_i/dt = −Σ_j m_j (P_i/ρ_i² G_i + P_j/ρ_j² G̃_j + Π_ij Ḡ),
//! * de_i/dt = Σ_j m_j (P_i/ρ_i² G_i + ½ Π_ij Ḡ)·v_ij,
//!
//! with G̃_j = C_j (x_j − x_i) φ (j's matrix, i's direction) and
//! Ḡ = (G_i + G̃_j)/2; `alt_pressure_term` puts P/(ρ_i ρ_j) in place of
//! P/ρ² as the kernel form does. G_i and G̃_j are both odd in x_i − x_j,
//! so the two one-sided calls of a pair give equal and opposite momentum
//! and an energy exchange that cancels: linear momentum and total energy
//! are conserved as with the kernel gradient. Angular momentum is not
//! conserved to round-off (the pair force is no longer along the line of
//! centres), only to the accuracy of the run.
//!
//! φ is taken at the pair's h̄ = (h_i + h_j)/2 (as the kernel form's ∇W),
//! so τ is summed over the same pairs as the forces. A ghost brings its
//! source's C mapped by its boundaries' linear velocity map L (L C Lᵀ: a
//! mirror's ghost has the mirrored matrix). Where τ is near singular
//! (fewer neighbours than dimensions, all on a line) C is the isotropic
//! d/tr(τ) I, which equals τ⁻¹ for an isotropic τ.
//!
//! Code names → symbols: `IadSide::c` C_j, `tau` τ_i, `ga` G_i, `gb` G̃_j.

use nalgebra::Matrix3;
use rayon::prelude::*;

use super::pair::{pressure_coefficients, visc_strength, viscosity, PairParams, PairTerms, Side};
use super::{Acc, Hydro};
use crate::fields::MIN_CHUNK;
use crate::kernel::{Kernel, KernelChoice};
use crate::particles::Vec3;
use crate::physics::family::{Ctx, Family, Row};
use crate::physics::PairGeom;

/// det(τ)/(tr τ/d)^d below which τ is treated as singular: the neighbours
/// span fewer than d directions (exactly 0 on a line) or nearly so; 1e-3
/// is far below any particle arrangement SPH runs on (a half neighbourhood
/// at a free surface gives about 0.2).
const MIN_REL_DET: f64 = 1e-3;

/// The weight φ of the matrix sums and the pair vectors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Weight {
    /// φ = −W'(r)/r: the renormalised kernel gradient (`corrected`).
    Corrected,
    /// φ = W(r): the integral approach (`iad`).
    Integral,
}

impl Weight {
    /// The weight of `gradient_kind`, None for the kernel gradient.
    pub fn of(kind: &str) -> Option<Weight> {
        match kind {
            "corrected" => Some(Weight::Corrected),
            "iad" => Some(Weight::Integral),
            _ => None,
        }
    }
}

/// The hydro family with linearly exact gradients.
pub struct HydroIad<'a> {
    pub base: Hydro,
    pub weight: Weight,
    pub kernel: &'a KernelChoice,
}

/// An entry's hydro side and its matrix C.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IadSide {
    pub base: Side,
    pub c: Matrix3<f64>,
}

/// The pair's terms for particle `a` interacting with `b`, with `ga` = G_i
/// and `gb` = G̃_j (both C (x_j − x_i) W_ij, with a's and b's C).
#[inline]
pub fn iad_pair(
    a: &Side,
    b: &Side,
    g: &PairGeom,
    ga: Vec3,
    gb: Vec3,
    pp: &PairParams,
) -> PairTerms {
    let (pi, mu) = viscosity(a, b, g, pp);
    let (pa, pb) = pressure_coefficients(a, b, pp);
    let gbar = 0.5 * (ga + gb);
    let vab = a.v - b.v;
    PairTerms {
        dv: -b.m * (pa * ga + pb * gb + pi * gbar),
        de: b.m * (pa * vab.dot(&ga) + 0.5 * pi * vab.dot(&gbar)),
        drho: b.m * vab.dot(&ga),
        mu: mu.abs(),
        visc: visc_strength(a, b, pi),
    }
}

/// C = τ⁻¹ in `dim` dimensions (zero outside them), or d/tr(τ) I where τ is
/// near singular, or zero without neighbours.
pub fn invert(tau: &Matrix3<f64>, dim: usize) -> Matrix3<f64> {
    let tr: f64 = (0..dim).map(|k| tau[(k, k)]).sum();
    if tr <= 0.0 {
        return Matrix3::zeros();
    }
    let mut m = *tau;
    for k in dim..3 {
        for l in 0..3 {
            m[(k, l)] = 0.0;
            m[(l, k)] = 0.0;
        }
        m[(k, k)] = 1.0;
    }
    let scale = tr / dim as f64;
    let isotropic = || {
        let mut c = Matrix3::zeros();
        for k in 0..dim {
            c[(k, k)] = 1.0 / scale;
        }
        c
    };
    if m.determinant() <= MIN_REL_DET * scale.powi(dim as i32) {
        return isotropic();
    }
    match m.try_inverse() {
        Some(mut c) => {
            for k in dim..3 {
                c[(k, k)] = 0.0;
            }
            c
        }
        None => isotropic(),
    }
}

impl HydroIad<'_> {
    /// φ(r_ij) at the pair's h̄; −W'/r from the pair's ∇W = dx W'/r.
    #[inline]
    fn phi(&self, g: &PairGeom) -> f64 {
        match self.weight {
            Weight::Corrected => -g.grad.dot(&g.dx) / (g.r * g.r),
            Weight::Integral => self.kernel.w(g.r, g.h),
        }
    }

    /// C of every entry: each real particle's from its sums, each ghost's
    /// its source's mapped by the ghost's boundaries.
    fn matrices(&self, ctx: &Ctx, sides: &[Side]) -> Vec<Matrix3<f64>> {
        let (nb, dim) = (&ctx.nb, ctx.geometry.dim());
        // each MPI rank its share, gathered (family::per_real)
        let mut c: Vec<Matrix3<f64>> = crate::physics::family::per_real(nb, |i| {
            let mut tau = Matrix3::zeros();
            nb.for_each_grad_pair(i, |j, g| {
                let vol = sides[j].m / sides[j].rho;
                tau += (vol * self.phi(g)) * g.dx * g.dx.transpose();
            });
            invert(&tau, dim)
        });
        let ghosts = (nb.n..nb.len())
            .into_par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|j| {
                let (k, q) = (j - nb.n, nb.source(j));
                let x = ctx.s.x[q];
                let map = |e: Vec3| ctx.boundaries.ghost_vector(nb.ghosts, k, x, e);
                let l = Matrix3::from_columns(&[map(Vec3::x()), map(Vec3::y()), map(Vec3::z())]);
                l * c[q] * l.transpose()
            })
            .collect::<Vec<_>>();
        c.extend(ghosts);
        c
    }
}

impl Family for HydroIad<'_> {
    type Side = IadSide;
    type Sum = Acc;
    type Scratch = ();

    fn sides(&self, ctx: &Ctx) -> Vec<IadSide> {
        let base = self.base.sides(ctx);
        let c = self.matrices(ctx, &base);
        base.into_iter()
            .zip(c)
            .map(|(base, c)| IadSide { base, c })
            .collect()
    }

    #[inline]
    fn pair(&self, a: &IadSide, b: &IadSide, g: &PairGeom, j: usize, out: &mut Acc) {
        // C (x_j − x_i) φ with x_j − x_i = −dx
        let (ga, gb) = match self.weight {
            Weight::Corrected => (a.c * g.grad, b.c * g.grad),
            Weight::Integral => {
                let w = self.kernel.w(g.r, g.h);
                (-(a.c * g.dx) * w, -(b.c * g.dx) * w)
            }
        };
        out.add(&iad_pair(&a.base, &b.base, g, ga, gb, &self.base.pair), j);
    }

    fn finish(&self, i: usize, o: &Acc, ctx: &Ctx, row: &mut Row) {
        self.base.finish(i, o, ctx, row);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off allowance for sums of a handful of products.
    const ROUNDOFF: f64 = 1e-12;

    /// The kernel form's pair, with different, non-isotropic matrices on
    /// its two sides.
    fn pair_setup() -> (Side, Side, PairGeom, Matrix3<f64>, Matrix3<f64>, f64) {
        let (a, b, g) = super::super::pair::tests::sides();
        let ca = Matrix3::new(2.0, 0.3, 0.1, 0.3, 1.5, -0.2, 0.1, -0.2, 1.8);
        let cb = Matrix3::new(1.2, -0.1, 0.0, -0.1, 2.5, 0.4, 0.0, 0.4, 0.9);
        (a, b, g, ca, cb, 0.8)
    }

    fn one_sided(
        a: &Side,
        b: &Side,
        g: &PairGeom,
        ca: &Matrix3<f64>,
        cb: &Matrix3<f64>,
        w: f64,
        pp: &PairParams,
    ) -> PairTerms {
        iad_pair(a, b, g, -(ca * g.dx) * w, -(cb * g.dx) * w, pp)
    }

    #[test]
    fn the_pair_conserves_momentum_and_energy() {
        let (a, b, g, ca, cb, w) = pair_setup();
        for alt in [false, true] {
            let pp = PairParams {
                av_alpha: 1.0,
                av_beta: 2.0,
                alt_pressure: alt,
            };
            // the symmetric form is the two one-sided calls, b's with the
            // reversed geometry and the roles of the matrices swapped
            let ta = one_sided(&a, &b, &g, &ca, &cb, w, &pp);
            let tb = one_sided(&b, &a, &g.reversed(), &cb, &ca, w, &pp);
            let dp = a.m * ta.dv + b.m * tb.dv;
            assert!(dp.norm() < ROUNDOFF * a.m * ta.dv.norm(), "momentum {dp}");
            let de = a.m * (a.v.dot(&ta.dv) + ta.de) + b.m * (b.v.dot(&tb.dv) + tb.de);
            let scale = a.m * ta.de.abs() + b.m * tb.de.abs();
            assert!(de.abs() < ROUNDOFF * scale, "energy {de} vs {scale}");
        }
    }

    #[test]
    fn with_the_kernels_own_gradient_it_is_the_kernel_form() {
        // G_i = G̃_j = ∇_i W turns the pair into eqs 4 and 7
        let (a, b, g, ..) = pair_setup();
        let pp = PairParams {
            av_alpha: 1.0,
            av_beta: 1.0,
            alt_pressure: false,
        };
        let iad = iad_pair(&a, &b, &g, g.grad, g.grad, &pp);
        let kernel = super::super::pair::hydro_pair(&a, &b, &g, &pp);
        assert!((iad.dv - kernel.dv).norm() < ROUNDOFF * kernel.dv.norm());
        assert!((iad.de - kernel.de).abs() < ROUNDOFF * kernel.de.abs());
        assert!((iad.drho - kernel.drho).abs() < ROUNDOFF * kernel.drho.abs());
    }

    /// A perturbed 3D lattice: the gradient Σ V_j (f_j − f_i) G_i of a
    /// linear field is exact (to round-off) at every particle, interior or
    /// at a free surface, where the kernel gradient is not.
    #[test]
    fn the_gradient_of_a_linear_field_is_exact_on_a_disordered_set() {
        let kernel = KernelChoice::analytic(3).expect("3D kernel");
        let (n, dx, h) = (7usize, 1.0, 1.3);
        let mut pos = Vec::new();
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let jitter = Vec3::new(rnd(), rnd(), rnd()) * 0.3 * dx;
                    pos.push(Vec3::new(i as f64, j as f64, k as f64) * dx + jitter);
                }
            }
        }
        let vol = dx * dx * dx;
        let grad_f = Vec3::new(0.7, -1.3, 2.1);
        let f = |x: &Vec3| 3.0 + grad_f.dot(x);
        let support = 2.0 * h;
        let (mut worst_iad, mut worst_kernel) = (0.0f64, 0.0f64);
        let weights: [&dyn Fn(f64) -> f64; 2] = [&|r| kernel.w(r, h), &|r| -kernel.dw(r, h) / r];
        for (i, xi) in pos.iter().enumerate() {
            for phi in weights {
                let mut tau = Matrix3::zeros();
                for (j, xj) in pos.iter().enumerate() {
                    let r = (xj - xi).norm();
                    if j != i && r < support {
                        let d = xj - xi;
                        tau += vol * phi(r) * d * d.transpose();
                    }
                }
                let c = invert(&tau, 3);
                let mut est = Vec3::zeros();
                for (j, xj) in pos.iter().enumerate() {
                    let r = (xj - xi).norm();
                    if j != i && r < support {
                        est += vol * (f(xj) - f(xi)) * (c * (xj - xi)) * phi(r);
                    }
                }
                worst_iad = worst_iad.max((est - grad_f).norm() / grad_f.norm());
            }
            let mut est_kernel = Vec3::zeros();
            for (j, xj) in pos.iter().enumerate() {
                let r = (xj - xi).norm();
                if j != i && r < support {
                    // ∇_i W_ij = W'(r) (x_i − x_j)/r; the estimate is Σ V f_ij ∇_i W
                    est_kernel += vol * (f(xj) - f(xi)) * (-(xj - xi) / r) * kernel.dw(r, h);
                }
            }
            worst_kernel = worst_kernel.max((est_kernel - grad_f).norm() / grad_f.norm());
        }
        assert!(
            worst_iad < 1e-10,
            "corrected / IAD gradient error {worst_iad}"
        );
        // the check can fail: the kernel gradient is off on this set
        assert!(worst_kernel > 0.05, "kernel gradient error {worst_kernel}");
    }

    #[test]
    fn a_singular_tau_gives_the_isotropic_matrix() {
        // neighbours on a line in 2D: τ has rank 1
        let tau = Matrix3::new(2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let c = invert(&tau, 2);
        assert_eq!(c, Matrix3::from_diagonal(&Vec3::new(1.0, 1.0, 0.0)));
        assert_eq!(invert(&Matrix3::zeros(), 3), Matrix3::zeros());
        // a regular τ is inverted in its dimensions only
        let tau = Matrix3::new(2.0, 0.5, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0);
        let c = invert(&tau, 2);
        let prod = c * tau;
        assert!((prod[(0, 0)] - 1.0).abs() < ROUNDOFF && (prod[(1, 1)] - 1.0).abs() < ROUNDOFF);
        assert!(prod[(0, 1)].abs() < ROUNDOFF && c[(2, 2)] == 0.0);
    }
}
