//! XSPH (manual §1.3, "XSPH": `x_sph`, coefficient `eps_xsph`, default
//! 0.10): Monaghan's (1989, J. Comput. Phys. 82, 1) mean-flow velocity
//!
//!   v̂_i = v_i + ε Σ_j (2 m_j / (ρ_i + ρ_j)) (v_j − v_i) W_ij,
//!
//! with which the particles move (dx_i/dt = v̂_i). The manual's "fully
//! self-consistent version", in which "the mean flow velocity is used in
//! certain terms instead of the particle velocity", is read as: every term
//! that follows the particle motion uses v̂ — the positions, the continuity
//! rate Σ_j m_j v̂_ij·∇_i W_ij (which is what the summed density does when
//! the particles move with v̂) and the pressure work of the energy equation
//! (P_i/ρ_i²) Σ_j m_j v̂_ij·∇_i W_ij, so that de = (P/ρ²) dρ holds along the
//! motion. The momentum equation and the viscosity keep v. (So total
//! energy is not conserved exactly with XSPH on.)
//!
//! This family computes Δ_i = v̂_i − v_i in a pre-pass of its `sides` and,
//! in the fused loop, adds the differences m_j (Δ_i − Δ_j)·∇_i W_ij to the
//! continuity and energy rates the hydro family computed with v. A uniform
//! flow has Δ = 0 exactly; a sinusoidal shear v = A sin(k·x) is smoothed to
//! v̂ = v (1 − ε (1 − Ŵ(k))) on a uniform lattice, Ŵ the kernel's Fourier
//! transform (tests/suite/gas_options.rs checks both).

use crate::kernel::{Kernel, KernelChoice};
use crate::particles::Vec3;

use super::super::family::{Ctx, Family, Row};
use super::super::PairGeom;

/// The XSPH family of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Xsph {
    /// `eps_xsph`.
    pub eps: f64,
    /// The (P_i + P_j)/(ρ_i ρ_j) pressure form of the hydro family.
    pub alt_pressure: bool,
    /// The hydro family's `h_vary` (vapour particles' dh/dt follows ∇·v̂).
    pub h_vary: bool,
    pub kernel: KernelChoice,
}

/// What one entry brings to an XSPH pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    pub m: f64,
    pub rho: f64,
    pub p: f64,
    /// v̂ − v.
    pub dv: Vec3,
}

/// A particle's XSPH sums: the corrections of the continuity and energy rates.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sum {
    pub drho: f64,
    pub de: f64,
    /// Δ_i itself (i's side, copied by its pairs; zero without neighbours,
    /// as Δ_i then is).
    pub dx: Vec3,
}

impl Xsph {
    /// Δ_i = v̂_i − v_i of every real particle (a pre-pass over the pairs).
    pub fn corrections(&self, ctx: &Ctx) -> Vec<Vec3> {
        let (nb, c, d, s) = (ctx.nb, ctx.c, ctx.d, ctx.s);
        // each MPI rank its share, gathered (family::per_real)
        crate::physics::family::per_real(&nb, |i| {
            let mut acc = Vec3::zeros();
            nb.for_each_grad_pair(i, |j, g| {
                let q = nb.source(j);
                let w = self.kernel.w(g.r, g.h);
                acc += (2.0 * c.m[q] / (d.rho[i] + d.rho[q]) * w) * (nb.velocity(s, j) - s.v[i]);
            });
            self.eps * acc
        })
    }
}

impl Family for Xsph {
    type Side = Side;
    type Sum = Sum;
    type Scratch = ();

    fn sides(&self, ctx: &Ctx) -> Vec<Side> {
        let delta = self.corrections(ctx);
        let (nb, c, d, s) = (&ctx.nb, &ctx.c, ctx.d, ctx.s);
        (0..nb.len())
            .map(|j| {
                let q = nb.source(j);
                let dv = if j < nb.n {
                    delta[q]
                } else {
                    // a ghost moves with the image of its source's v̂
                    let k = j - nb.n;
                    let (mut gx, mut gv) = (s.x[q], s.v[q] + delta[q]);
                    for (w, b) in ctx.boundaries.kinds.iter().enumerate() {
                        if nb.ghosts.mask[k] & (1 << w) != 0 {
                            (gx, gv) = b.image(gx, gv);
                        }
                    }
                    gv - nb.ghosts.v[k]
                };
                Side {
                    m: c.m[q],
                    rho: d.rho[q],
                    p: d.p[q],
                    dv,
                }
            })
            .collect()
    }

    #[inline]
    fn pair(&self, a: &Side, b: &Side, g: &PairGeom, _j: usize, sum: &mut Sum) {
        let t = b.m * (a.dv - b.dv).dot(&g.grad);
        let pa = if self.alt_pressure {
            a.p / (a.rho * b.rho)
        } else {
            a.p / (a.rho * a.rho)
        };
        sum.drho += t;
        sum.de += pa * t;
        sum.dx = a.dv;
    }

    fn finish(&self, i: usize, sum: &Sum, ctx: &Ctx, row: &mut Row) {
        row.drho += sum.drho;
        row.de += sum.de;
        let d = ctx.d;
        if self.h_vary && crate::eos::Phase::from_code(d.phase[i]).is_some_and(|p| p.is_vapor()) {
            let dim = ctx.geometry.dim() as f64;
            row.dh -= ctx.s.h[i] * sum.drho / (dim * d.rho[i]);
        }
        row.xsph = sum.dx;
    }
}
