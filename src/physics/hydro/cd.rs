//! The shock indicator of Cullen & Dehnen (2010, MNRAS 408, 669, "Inviscid
//! SPH", §3) for the viscosity switch (`visc_switch = true` with
//! `visc_switch_kind = cd`; sphc extension, docs/physics.md "Viscosity
//! switch"). Morris & Monaghan's source responds to ∇·v < 0, so the
//! converging inflow ahead of a Noh shock (and any smooth compression) is
//! viscous; Cullen & Dehnen respond to a compression that steepens,
//! the time derivative of the divergence:
//!
//!   Ḋ_i = d(∇·v_i)/dt = ∇·a_i − tr(G_i²)              (CD eq. 10 and after),
//!   A_i = ξ_i max(−Ḋ_i, 0),
//!   α_loc,i = α_max H_i² A_i / (v_sig,i² + H_i² A_i)  (CD eq. 14),
//!   ξ_i = (2(1 − R_i)⁴ ∇·v_i)² / ((2(1 − R_i)⁴ ∇·v_i)² + S_i:S_i)   (CD eq. 18),
//!   R_i = (1/ρ_i) Σ_j sign(∇·v_j) m_j W_ij               (CD eq. 17),
//!
//! G the velocity gradient, S its traceless symmetric part, both from the
//! linearly exact (corrected) estimate of shear.rs, [`GradientSums`], as is
//! ∇·a; H = 2h the kernel's support radius (CD's h);
//! v_sig,i = max_j [½(c_i + c_j) − min(0, v_ij·x̂_ij)]. The limiter's
//! (ε c/h)² regulariser is shear.rs's (a body at rest has ξ = 0).
//!
//! One departure, because sphc's stepper evaluates the rates at Runge–Kutta
//! stages and the rates must be a function of the state (restarts bit for
//! bit, the step's error estimate): Cullen & Dehnen take ∇·a from the
//! accelerations of the previous step; here a is the pressure acceleration
//! −Σ_j m_j (P_i/ρ_i² + P_j/ρ_j²) ∇_i W_ij of the same state (eq. 4), from
//! a first pass — the viscous force, which α scales, is left out, so the
//! indicator does not feed on itself. In a ballistic (pressure-free)
//! homologous collapse v = −k x this gives Ḋ = −d k², exactly the
//! continuum value.
//!
//! Two neighbour passes, only when the option is on: (1) G, ∇·v, a, v_sig;
//! (2) ∇·a (a of the ghosts imaged by their boundaries) and R.

use nalgebra::Matrix3;

use crate::parallel::Exchange;
use crate::particles::Vec3;
use crate::physics::family::{per_real, Ctx};

use super::shear::{div_and_shear, limiter, GradientSums};

/// What the switch needs of one particle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Local {
    /// α_loc of CD eq. 14.
    pub alpha_loc: f64,
    /// v_sig,i, cm/s.
    pub vsig: f64,
}

/// α_loc = α_max H² A / (v_sig² + H² A) (CD eq. 14), H the support radius.
#[inline]
pub fn alpha_loc(alpha_max: f64, support_h: f64, a: f64, vsig: f64) -> f64 {
    let x = support_h * support_h * a;
    if x > 0.0 {
        alpha_max * x / (vsig * vsig + x)
    } else {
        0.0
    }
}

/// tr(G²) = Σ_ab G_ab G_ba over the first `dim` rows and columns.
#[inline]
pub fn trace_square(g: &Matrix3<f64>, dim: usize) -> f64 {
    (0..dim)
        .flat_map(|a| (0..dim).map(move |b| (a, b)))
        .map(|(a, b)| g[(a, b)] * g[(b, a)])
        .sum()
}

/// The indicator A = ξ max(−Ḋ, 0) from the velocity gradient G, ∇·a, R,
/// and the particle's c and h (for the regulariser).
pub fn indicator(g: &Matrix3<f64>, dim: usize, div_a: f64, r: f64, cs: f64, h: f64) -> f64 {
    let (div, s2) = div_and_shear(g, dim, None);
    let xi = limiter((1.0 - r).powi(4) * div, s2, cs, h);
    let ddiv = div_a - trace_square(g, dim);
    xi * (-ddiv).max(0.0)
}

/// Pass 1 of one particle.
#[derive(Clone, Copy)]
struct First {
    grad: Matrix3<f64>,
    div: f64,
    acc: Vec3,
    vsig: f64,
}

// Pass 1 crosses ranks as its 14 words, bit for bit (every field named).
impl Exchange for First {
    const WORDS: usize = 14;
    fn pack(&self, out: &mut Vec<u64>) {
        let First {
            grad,
            div,
            acc,
            vsig,
        } = *self;
        grad.pack(out);
        div.pack(out);
        acc.pack(out);
        vsig.pack(out);
    }
    fn unpack(w: &[u64]) -> Self {
        First {
            grad: Exchange::unpack(&w[0..9]),
            div: f64::from_bits(w[9]),
            acc: Exchange::unpack(&w[10..13]),
            vsig: f64::from_bits(w[13]),
        }
    }
}

/// The switch's `Local` of every real particle (two extra neighbour passes).
pub fn locals(ctx: &Ctx, alpha_max: f64) -> Vec<Local> {
    let (nb, c, d, s) = (ctx.nb, ctx.c, ctx.d, ctx.s);
    let dim = ctx.geometry.dim();
    // both passes: each MPI rank its share, gathered (family::per_real)
    let first: Vec<First> = per_real(&nb, |i| {
        let mut sums = GradientSums::default();
        let mut acc = Vec3::zeros();
        let mut vsig = d.cs[i];
        let ai = d.p[i] / (d.rho[i] * d.rho[i]);
        nb.for_each_grad_pair(i, |j, g| {
            let st = ctx.state(j);
            let mj = c.m[nb.source(j)];
            let vij = s.v[i] - nb.velocity(s, j);
            sums.add(mj / st.rho, -vij, g);
            acc -= mj * (ai + st.p / (st.rho * st.rho)) * g.grad;
            let w = vij.dot(&g.dx) / g.r;
            vsig = vsig.max(0.5 * (d.cs[i] + st.cs) - w.min(0.0));
        });
        let grad = sums.gradient(dim);
        let div = (0..dim).map(|a| grad[(a, a)]).sum();
        First {
            grad,
            div,
            acc,
            vsig,
        }
    });
    let support = nb.support();
    per_real(&nb, |i| {
        let sign = |q: usize| if first[q].div < 0.0 { -1.0 } else { 1.0 };
        let acc = |j: usize| {
            let q = nb.source(j);
            if j < nb.n {
                first[q].acc
            } else {
                ctx.boundaries
                    .ghost_vector(nb.ghosts, j - nb.n, s.x[q], first[q].acc)
            }
        };
        let mut sums = GradientSums::default();
        nb.for_each_grad_pair(i, |j, g| {
            let mj = c.m[nb.source(j)];
            sums.add(mj / ctx.state(j).rho, acc(j) - first[i].acc, g);
        });
        let mut r = c.m[i] * nb.w_self(i) * sign(i);
        nb.for_each_pair(i, |j, dist, h| {
            let q = nb.source(j);
            r += c.m[q] * nb.w(dist, h) * sign(q);
        });
        let r = r / d.rho[i];
        let grad_a = sums.gradient(dim);
        let div_a = (0..dim).map(|a| grad_a[(a, a)]).sum();
        let a = indicator(&first[i].grad, dim, div_a, r, d.cs[i], s.h[i]);
        Local {
            alpha_loc: alpha_loc(alpha_max, support * s.h[i], a, first[i].vsig),
            vsig: first[i].vsig,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off allowance.
    const ROUNDOFF: f64 = 1e-12;
    /// The limiter's regulariser at these rates: (1e-4 c/h)²/(32 k)² ≈ 2.4e-6 in 1D.
    const REGULARISED: f64 = 1e-5;

    /// A ballistic homologous collapse v = −k x in d dimensions: G = −k I,
    /// ∇·v = −d k, no shear, every neighbour compressing (R = −1), no
    /// acceleration: Ḋ = −d k², A = d k² (ξ = 1 less the regulariser).
    #[test]
    fn homologous_collapse_indicator_is_d_k_squared() {
        let (k, cs, h) = (2e5, 1e6, 0.01);
        for dim in 1..=3 {
            let mut g = Matrix3::zeros();
            for a in 0..dim {
                g[(a, a)] = -k;
            }
            let a = indicator(&g, dim, 0.0, -1.0, cs, h);
            let want = dim as f64 * k * k;
            assert!(
                (a / want - 1.0).abs() < REGULARISED,
                "dim {dim}: {a} vs {want}"
            );
            // the same field expanding: every neighbour expands, R = 1: none
            assert_eq!(indicator(&(-g), dim, 0.0, 1.0, cs, h), 0.0);
        }
    }

    /// A steady compression (Ḋ = 0: ∇·a balances tr G²) has no indicator,
    /// whatever its rate: what Morris & Monaghan's source cannot tell.
    #[test]
    fn steady_compression_has_no_indicator() {
        let k = 3e5;
        let g = Matrix3::from_diagonal(&nalgebra::Vector3::new(-k, 0.0, 0.0));
        assert_eq!(indicator(&g, 1, k * k, -1.0, 1e6, 0.01), 0.0);
    }

    #[test]
    fn alpha_loc_is_cd_eq_14() {
        // H²A = v_sig²: half of α_max
        let (h, vsig) = (0.02, 3e5);
        let a = vsig * vsig / (h * h);
        assert!((alpha_loc(1.5, h, a, vsig) - 0.75).abs() < ROUNDOFF);
        assert_eq!(alpha_loc(1.5, h, 0.0, vsig), 0.0);
        // a strong indicator saturates at α_max
        assert!((alpha_loc(1.0, h, 1e6 * a, vsig) - 1.0).abs() < 1e-5);
    }
}
