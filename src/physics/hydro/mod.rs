//! The hydro family (manual §1.3): the pressure force (eq. 4, or eq. 5 with
//! `alt_pressure_term`), the energy equation (7) with the artificial
//! viscosity Π_ij split half and half between the pair, Monaghan's
//! viscosity (with Balsara's switch when asked), the continuity term (3),
//! and the smoothing-length rate of `h_vary`. The pair physics is the pure
//! functions of `pair.rs`; this file is the family's contract.
//!
//! Code names → symbols: `av_alpha` α, `av_beta` β, `Side::balsara` f_i,
//! `Acc::drho` Σ_j m_j v_ij·∇_i W_ij, `Acc::mu_max` max |μ_ij|.

pub mod cd;
pub mod diffusion;
pub mod iad;
pub mod pair;
mod params;
pub mod pstab;
pub mod rz;
pub mod shear;
pub mod switch;
pub mod xsph;

pub use params::{HydroParams, HYDRO_PARAMS};

use crate::particles::Vec3;

use super::family::{Ctx, Family, Row};
use super::neighbours::GradBatch;
use super::PairGeom;
use pair::{hydro_batch, hydro_pair, PairParams, Side, SideBatch, TermBatch};

/// The hydro family of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydro {
    /// Viscosity coefficients and the form of the pressure term.
    pub pair: PairParams,
    /// Balsara's shear switch on the viscosity (an extra pass).
    pub balsara: bool,
    /// The shear limiter ξ of shear.rs scales each side's viscosity factor.
    pub shear_limiter: bool,
    /// The density is evolved by continuity: its rate is a rate of the state.
    pub continuity: bool,
    /// Vapour-state particles evolve h ∝ ρ^(−1/d).
    pub h_vary: bool,
    /// The viscosity switch (switch.rs): each side's viscosity factor is
    /// scaled by its α / α_max; None = off (α = av_alpha everywhere).
    pub switch: Option<switch::ViscSwitch>,
    /// `gradient_kind = corrected | iad`: the pair forces with linearly
    /// exact gradients of that weight (iad.rs); None = the kernel gradient.
    pub gradient: Option<iad::Weight>,
}

impl Hydro {
    /// The family a deck asks for. `forced_continuity` turns the continuity
    /// density on whatever the deck says (EOS test mode evaluates the EOS at
    /// exactly the densities it was given, §3.6).
    pub fn new(q: &HydroParams, forced_continuity: bool) -> Hydro {
        let continuity = q.continuity || forced_continuity;
        Hydro {
            pair: PairParams {
                av_alpha: q.av_alpha,
                av_beta: q.av_beta,
                alt_pressure: q.alt_pressure_term,
            },
            balsara: q.balsara,
            shear_limiter: q.visc_shear_limiter,
            continuity,
            h_vary: q.h_vary,
            switch: q.visc_switch.then_some(switch::ViscSwitch {
                alpha_min: q.visc_alpha_min.min(q.av_alpha),
                alpha_max: q.av_alpha,
                decay: q.visc_decay,
                limiter: q.balsara,
                kind: if q.visc_switch_kind == "cd" {
                    switch::Kind::CullenDehnen
                } else {
                    switch::Kind::MorrisMonaghan
                },
            }),
            gradient: iad::Weight::of(&q.gradient_kind),
        }
    }

    /// The sides of the neighbourhood's entries `entries` written to their
    /// slots of `out` (the other slots untouched), as [`Family::sides`]
    /// gives them with Balsara's switch, the shear limiter and the
    /// viscosity switch off — what `time_steps = individual` runs (config.rs
    /// refuses the others): a substep forms the sides its due particles'
    /// sums read, not every entry's.
    pub fn sides_of(&self, ctx: &Ctx, entries: &[u32], out: &mut [Side]) {
        debug_assert!(!self.balsara && !self.shear_limiter && self.switch.is_none());
        let (nb, c, s) = (&ctx.nb, &ctx.c, ctx.s);
        for &j in entries {
            let j = j as usize;
            let st = ctx.state(j);
            out[j] = Side::new(
                c.m[nb.source(j)],
                st.rho,
                st.p,
                st.cs,
                nb.velocity(s, j),
                1.0,
            );
        }
    }
}

/// Sums of the hydro pair terms of one particle.
#[derive(Clone, Copy, Default)]
pub struct Acc {
    dv: Vec3,
    de: f64,
    drho: f64,
    mu_max: f64,
    visc: f64,
    /// Entry (real or ghost) of the largest viscosity.
    visc_j: u32,
}

impl Acc {
    /// Add one pair's terms (entry `j`).
    #[inline(always)]
    fn add(&mut self, tm: &pair::PairTerms, j: usize) {
        self.dv += tm.dv;
        self.de += tm.de;
        self.drho += tm.drho;
        if tm.mu > self.mu_max {
            self.mu_max = tm.mu;
        }
        if tm.visc > self.visc {
            self.visc = tm.visc;
            self.visc_j = j as u32;
        }
    }
}

/// The buffers of a batch of hydro pairs (a worker's, [`Family::Scratch`]).
#[derive(Default)]
pub struct Batch {
    sides: SideBatch,
    terms: TermBatch,
}

impl Family for Hydro {
    type Side = Side;
    type Sum = Acc;
    type Scratch = Batch;

    /// What each entry brings to its pairs: a real particle its own values,
    /// a ghost its source's (as its boundary gives them) and its own velocity.
    fn sides(&self, ctx: &Ctx) -> Vec<Side> {
        let balsara = if self.balsara {
            balsara_factors(ctx)
        } else {
            Vec::new()
        };
        let xi = if self.shear_limiter {
            shear::factors(ctx, false)
        } else {
            Vec::new()
        };
        let (nb, c, s) = (&ctx.nb, &ctx.c, ctx.s);
        let alpha = |q: usize| {
            let a = match &self.switch {
                None => 1.0,
                Some(sw) => sw.used(s.alpha[q], ctx.cd.get(q)) / sw.alpha_max,
            };
            if xi.is_empty() {
                a
            } else {
                a * xi[q]
            }
        };
        let factor = |q: usize| if balsara.is_empty() { 1.0 } else { balsara[q] } * alpha(q);
        let d = ctx.d;
        // the reals their own state (what `Ctx::state` gives a real), then
        // the ghosts as their boundaries give them
        let mut sides = Vec::with_capacity(nb.len());
        sides.extend(
            (0..nb.n).map(|q| Side::new(c.m[q], d.rho[q], d.p[q], d.cs[q], s.v[q], factor(q))),
        );
        sides.extend((nb.n..nb.len()).map(|j| {
            let q = nb.source(j);
            let st = ctx.state(j);
            Side::new(c.m[q], st.rho, st.p, st.cs, nb.velocity(s, j), factor(q))
        }));
        sides
    }

    #[inline(always)]
    fn pair(&self, a: &Side, b: &Side, g: &PairGeom, j: usize, out: &mut Acc) {
        out.add(&hydro_pair(a, b, g, &self.pair), j);
    }

    /// The batch's terms in one vectorised loop ([`pair::hydro_batch`], the
    /// same bits as [`hydro_pair`]; AVX2 where the CPU has it,
    /// `neighbours::wide`), then added in order with the sums in
    /// registers.
    #[inline(always)]
    fn pairs<'s>(
        &self,
        a: &Side,
        side: impl Fn(usize) -> &'s Side,
        g: &GradBatch,
        buf: &mut Batch,
        out: &mut Acc,
    ) {
        let pp = &self.pair;
        super::neighbours::wide(
            #[inline(always)]
            || {
                buf.sides.gather(g, side);
                hydro_batch(a, &buf.sides, g, pp, &mut buf.terms);
            },
        );
        let mut acc = *out;
        for q in 0..g.len() {
            acc.add(&buf.terms.get(q), g.j[q] as usize);
        }
        *out = acc;
    }

    fn finish(&self, i: usize, o: &Acc, ctx: &Ctx, row: &mut Row) {
        row.dv = o.dv;
        row.de = o.de;
        row.drho = o.drho;
        let d = ctx.d;
        if self.h_vary && crate::eos::Phase::from_code(d.phase[i]).is_some_and(|p| p.is_vapor()) {
            // h ∝ ρ^(-1/d): dh/dt = −(h/(d ρ)) dρ/dt = (h/d) ∇·v, dρ/dt = Σ m_j v_ij·∇W
            let dim = ctx.geometry.dim() as f64;
            row.dh = -ctx.s.h[i] * o.drho / (dim * d.rho[i]);
        }
        row.mu_max = o.mu_max;
        row.visc = o.visc;
        row.visc_j = ctx.nb.source(o.visc_j as usize);
    }
}

/// Balsara's switch f_i = |∇·v| / (|∇·v| + |∇×v| + 1e-4 c/h) from SPH
/// estimates of the divergence and curl (an extra pass, only when asked).
fn balsara_factors(ctx: &Ctx) -> Vec<f64> {
    let (nb, c, d, s) = (ctx.nb, ctx.c, ctx.d, ctx.s);
    // each MPI rank its share, gathered (family::per_real)
    super::family::per_real(&nb, |i| {
        let mut div = 0.0;
        let mut curl = Vec3::zeros();
        nb.for_each_grad_pair(i, |j, g| {
            let vji = nb.velocity(s, j) - s.v[i];
            let mj = c.m[nb.source(j)];
            div += mj * vji.dot(&g.grad);
            curl += mj * vji.cross(&g.grad);
        });
        let div = (div / d.rho[i]).abs();
        let curl = curl.norm() / d.rho[i];
        div / (div + curl + 1e-4 * d.cs[i] / s.h[i])
    })
}
