//! The shear limiter on the artificial viscosity (sphc option
//! `visc_shear_limiter`, off by default so SPHC decks give SPHC answers;
//! docs/physics.md "The viscosity's shear limiter").
//!
//! Monaghan's pair viscosity (manual §1.3, pair.rs) acts on every
//! approaching pair, so in a smooth isochoric flow it is a shear viscosity
//! ν = α h c/(2(d + 2)) (Murray 1996; Lodato & Price 2010, MNRAS 405,
//! 1212): in the plastic flow of a Taylor foot a deviatoric stress
//! ρ α h c ε̇/5 comparable with the metal's flow stress. A hydrocode's
//! artificial viscosity is a bulk viscosity for shocks. The limiter of
//! Cullen & Dehnen (2010, MNRAS 408, 669, eq. 18, with their R = 0)
//! measures how much of a particle's velocity gradient is compression:
//!
//!   ξ_i = (2 ∇·v_i)² / ((2 ∇·v_i)² + S_i:S_i + (ε c_i/h_i)²),   ε = 1e-4,
//!
//! S the traceless symmetric part of the velocity gradient (in d
//! dimensions; in 2D cylindrical the 3D one of the ring, with the hoop
//! rate v_r/r), and every pair's Π_ij is scaled by ½(ξ_i + ξ_j), as
//! Balsara's factor scales it. A planar shock in d dimensions has
//! S:S = (1 − 1/d)(∇·v)², so ξ = 1 in 1D, 0.89 in 2D, 0.86 in 3D; an
//! isochoric flow (∇·v = 0) has ξ = 0 whatever its rate; a uniform state
//! (no gradient) keeps ξ ≈ 0 as well, and the lattice noise of a body at
//! rest keeps its own (noise has a divergence).
//!
//! The velocity gradient is the corrected SPH estimate (Randles &
//! Libersky 1996, Bonet & Lok 1999): G_i = A_i M_i⁻¹ with
//! A_i = Σ_j V_j (v_j − v_i) ⊗ ∇_i W_ij and M_i = Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij,
//! V_j = m_j/ρ_j (the planar mass μ_j = m_j/(2π R̃_j) in RZ), exact for a
//! linear velocity field wherever M is invertible (next to a free surface
//! too, where the plain estimate sees a spurious divergence of an
//! isochoric flow); M is used only when its determinant is above
//! [`MIN_DET`] (else G = A, the plain estimate).

use nalgebra::Matrix3;

use crate::particles::Vec3;
use crate::physics::family::Ctx;
use crate::physics::geometry::axis_radius;
use crate::physics::PairGeom;

/// Cullen & Dehnen's regulariser: ξ → 0 where the gradient is below
/// 1e-4 c/h (a body at rest), as Balsara's factor.
const EPS: f64 = 1e-4;

/// The smallest det(M) (M ≈ I in a full neighbourhood, so det ≈ 1)
/// for which the correction is used: below it (a particle with a few
/// neighbours on one side) the plain estimate is safer than an inverse.
const MIN_DET: f64 = 0.05;

/// ξ from the divergence, the double contraction S:S, c and h.
#[inline]
pub fn limiter(div: f64, s2: f64, cs: f64, h: f64) -> f64 {
    let d2 = 4.0 * div * div;
    let e = EPS * cs / h;
    d2 / (d2 + s2 + e * e)
}

/// The divergence and S:S of a velocity gradient G (∂v_a/∂x_b = G[(a, b)])
/// whose first `dim` rows and columns are used; `hoop` (v_r/r in RZ) is the
/// θθ component of the ring's 3D gradient.
pub fn div_and_shear(g: &Matrix3<f64>, dim: usize, hoop: Option<f64>) -> (f64, f64) {
    let mut e = 0.5 * (g + g.transpose());
    let n = match hoop {
        Some(h) => {
            e[(2, 2)] = h;
            3
        }
        None => dim,
    };
    let div: f64 = (0..n).map(|a| e[(a, a)]).sum();
    for a in 0..n {
        e[(a, a)] -= div / n as f64;
    }
    let s2 = (0..n)
        .flat_map(|a| (0..n).map(move |b| (a, b)))
        .map(|(a, b)| e[(a, b)] * e[(a, b)])
        .sum();
    (div, s2)
}

/// The two sums of the corrected gradient of one particle.
#[derive(Debug, Clone, Copy, Default)]
pub struct GradientSums {
    /// A = Σ V_j (v_j − v_i) ⊗ ∇_i W_ij.
    a: Matrix3<f64>,
    /// M = Σ V_j (x_j − x_i) ⊗ ∇_i W_ij.
    m: Matrix3<f64>,
}

impl GradientSums {
    /// Adds neighbour j of volume `vol` and relative velocity v_j − v_i.
    #[inline]
    pub fn add(&mut self, vol: f64, dv: Vec3, g: &PairGeom) {
        self.a += vol * dv * g.grad.transpose();
        self.m += vol * (-g.dx) * g.grad.transpose();
    }

    /// G = A M⁻¹ in `dim` dimensions (A where M is near singular).
    pub fn gradient(&self, dim: usize) -> Matrix3<f64> {
        let mut m = self.m;
        for k in dim..3 {
            m[(k, k)] = 1.0;
        }
        match m.try_inverse() {
            Some(inv) if m.determinant() > MIN_DET => self.a * inv,
            _ => self.a,
        }
    }
}

/// Balsara's switch f = |∇·v| / (|∇·v| + |∇×v| + 1e-4 c/h) from a velocity
/// gradient G (∂v_a/∂x_b = G[(a, b)]) in `dim` dimensions; `hoop` (v_r/r in
/// RZ) joins the divergence. In RZ (x = r, y = z) the curl of a flow
/// without swirl has only its θ component ∂v_r/∂z − ∂v_z/∂r, which is the
/// z component of the planar curl, so one formula serves both.
pub fn balsara(g: &Matrix3<f64>, dim: usize, hoop: Option<f64>, cs: f64, h: f64) -> f64 {
    let div = (0..dim).map(|a| g[(a, a)]).sum::<f64>() + hoop.unwrap_or(0.0);
    let curl = Vec3::new(
        g[(2, 1)] - g[(1, 2)],
        g[(0, 2)] - g[(2, 0)],
        g[(1, 0)] - g[(0, 1)],
    );
    div.abs() / (div.abs() + curl.norm() + EPS * cs / h)
}

/// ξ_i of every real particle (an extra neighbour pass, only when asked).
pub fn factors(ctx: &Ctx, cylindrical: bool) -> Vec<f64> {
    per_particle(ctx, cylindrical, |grad, dim, hoop, cs, h| {
        let (div, s2) = div_and_shear(grad, dim, hoop);
        limiter(div, s2, cs, h)
    })
}

/// Balsara's factor of every real particle from the corrected gradient
/// (the RZ hydro's `balsara`: an extra neighbour pass, only when asked).
pub fn balsara_factors(ctx: &Ctx, cylindrical: bool) -> Vec<f64> {
    per_particle(ctx, cylindrical, balsara)
}

/// `f(G, dim, hoop, c, h)` of every real particle, G its corrected velocity
/// gradient and hoop v_r/r in RZ (None in Cartesian runs).
fn per_particle(
    ctx: &Ctx,
    cylindrical: bool,
    f: impl Fn(&Matrix3<f64>, usize, Option<f64>, f64, f64) -> f64 + Sync,
) -> Vec<f64> {
    let (nb, c, d, s) = (ctx.nb, ctx.c, ctx.d, ctx.s);
    let dim = ctx.geometry.dim();
    let two_pi = 2.0 * std::f64::consts::PI;
    let vol = |j: usize| {
        let q = nb.source(j);
        let m = if cylindrical {
            c.m[q] / (two_pi * axis_radius(s.x[q].x, s.h[q]))
        } else {
            c.m[q]
        };
        m / ctx.state(j).rho
    };
    // each MPI rank its share, gathered (family::per_real)
    crate::physics::family::per_real(&nb, |i| {
        let mut sums = GradientSums::default();
        nb.for_each_grad_pair(i, |j, g| {
            sums.add(vol(j), nb.velocity(s, j) - s.v[i], g);
        });
        let grad = sums.gradient(dim);
        let hoop = cylindrical.then(|| s.v[i].x / axis_radius(s.x[i].x, s.h[i]));
        f(&grad, dim, hoop, d.cs[i], s.h[i])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off allowance.
    const ROUNDOFF: f64 = 1e-12;
    /// The regulariser's share at these rates: (1e-4 c/h)²/(2∇·v)² ≈ 1.1e-5.
    const REGULARISED: f64 = 2e-5;

    fn uniaxial(rate: f64) -> Matrix3<f64> {
        Matrix3::new(rate, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    }

    /// Balsara's factor in RZ: a uniform compression v = −k(r, z) (∇·v =
    /// −3k with the hoop rate, no curl) keeps the viscosity; a shear
    /// v_z = k r (no divergence, curl k) has none; a radial expansion
    /// v_r = k r has ∇·v = 2k from the plane and the hoop together, which
    /// shows beside a shear.
    #[test]
    fn balsara_in_rz_tells_compression_from_shear() {
        let (k, cs, h) = (1e5, 4e5, 0.06);
        let reg = EPS * cs / h;
        let compress = Matrix3::from_diagonal(&nalgebra::Vector3::new(-k, -k, 0.0));
        let f = balsara(&compress, 2, Some(-k), cs, h);
        assert!((f - 3.0 * k / (3.0 * k + reg)).abs() < ROUNDOFF, "{f}");
        let mut shear = Matrix3::zeros();
        shear[(1, 0)] = k; // ∂v_z/∂r
        let f = balsara(&shear, 2, Some(0.0), cs, h);
        assert!(f < ROUNDOFF, "{f}");
        let radial = Matrix3::from_diagonal(&nalgebra::Vector3::new(k, 0.0, 0.0));
        let f = balsara(&radial, 2, Some(k), cs, h);
        assert!((f - 2.0 * k / (2.0 * k + reg)).abs() < ROUNDOFF, "{f}");
        // with a shear beside it the hoop rate counts: div 2k against curl
        // k gives 2/3 (1/2 if the hoop rate were left out)
        let mut both = radial;
        both[(1, 0)] = k;
        let f = balsara(&both, 2, Some(k), cs, h);
        assert!((f - 2.0 * k / (3.0 * k + reg)).abs() < ROUNDOFF, "{f}");
    }

    #[test]
    fn planar_compression_keeps_the_viscosity() {
        // S:S = (1 − 1/d) div², so ξ = 4/(4 + 1 − 1/d)
        for (dim, want) in [(1, 1.0), (2, 4.0 / 4.5), (3, 4.0 / (5.0 - 1.0 / 3.0))] {
            let (div, s2) = div_and_shear(&uniaxial(-1e5), dim, None);
            let xi = limiter(div, s2, 4e5, 0.06);
            assert!((xi - want).abs() < REGULARISED, "dim {dim}: {xi} vs {want}");
        }
    }

    #[test]
    fn isochoric_flow_has_no_viscosity() {
        // uniaxial stress flow v = ε̇(x/2, y/2, −z): ∇·v = 0, any rate
        let g = Matrix3::from_diagonal(&nalgebra::Vector3::new(0.5, 0.5, -1.0)) * 1e5;
        let (div, s2) = div_and_shear(&g, 3, None);
        assert!(div.abs() < ROUNDOFF * 1e5);
        assert!(limiter(div, s2, 4e5, 0.06) < ROUNDOFF);
        // simple shear
        let mut g = Matrix3::zeros();
        g[(0, 1)] = 3e4;
        let (div, s2) = div_and_shear(&g, 2, None);
        assert_eq!(limiter(div, s2, 4e5, 0.06), 0.0);
        // the same isochoric flow as a ring: v_r = ε̇ r/2, v_z = −ε̇ z
        let g = Matrix3::new(0.5e5, 0.0, 0.0, 0.0, -1e5, 0.0, 0.0, 0.0, 0.0);
        let (div, s2) = div_and_shear(&g, 2, Some(0.5e5));
        assert!(div.abs() < ROUNDOFF * 1e5 && limiter(div, s2, 4e5, 0.06) < ROUNDOFF);
    }

    /// A particle on the free surface of a cubic lattice (neighbours on one
    /// side only) in the isochoric flow v = ε̇(x/2, y/2, −z): the corrected
    /// gradient is exact, so ξ = 0, where the plain sum sees a divergence.
    #[test]
    fn the_corrected_gradient_is_exact_at_a_free_surface() {
        use crate::kernel::Kernel;
        let kernel = crate::kernel::CubicSpline::new(3);
        let (dx, h, rate) = (1.0, 1.3, 1e5);
        let flow = |x: Vec3| rate * Vec3::new(0.5 * x.x, 0.5 * x.y, -x.z);
        let mut sums = GradientSums::default();
        let mut plain_div = 0.0;
        for (i, j, k) in half_cube(3) {
            let xj = dx * Vec3::new(i as f64, j as f64, -(k as f64));
            let r = xj.norm();
            if r == 0.0 || r >= 2.0 * h {
                continue;
            }
            let dxv = -xj;
            let dw = kernel.dw(r, h);
            let g = PairGeom {
                dx: dxv,
                r,
                h,
                grad: dxv * (dw / r),
            };
            sums.add(1.0, flow(xj), &g);
            plain_div += flow(xj).dot(&g.grad);
        }
        let (div, s2) = div_and_shear(&sums.gradient(3), 3, None);
        assert!(div.abs() < ROUNDOFF * rate, "corrected div {div}");
        assert!((s2 - 1.5 * rate * rate).abs() < ROUNDOFF * rate * rate);
        assert!(limiter(div, s2, 4e5, h) < ROUNDOFF);
        assert!(
            plain_div.abs() > 0.1 * rate,
            "the plain sum's divergence {plain_div}"
        );
    }

    /// Offsets −n..=n in x, y and 0..=n below the surface in z.
    fn half_cube(n: i32) -> impl Iterator<Item = (i32, i32, i32)> {
        (-n..=n).flat_map(move |i| (-n..=n).flat_map(move |j| (0..=n).map(move |k| (i, j, k))))
    }

    #[test]
    fn a_body_at_rest_has_none_and_the_hoop_counts() {
        assert_eq!(limiter(0.0, 0.0, 4e5, 0.06), 0.0);
        // radial compression of a ring (v_r = −ε̇ r): div = −2ε̇ with the hoop
        let g = Matrix3::new(-1e5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let (div, _) = div_and_shear(&g, 2, Some(-1e5));
        assert!((div + 2e5).abs() < ROUNDOFF * 2e5);
    }
}
