//! The rates of the particles due at a substep of individual time steps
//! (`time_steps = individual`, src/sim/block.rs): the phases of
//! [`super::evaluate`] — ghosts, tree and lists, density, EOS, the hydro
//! pair loop, assemble — with the density sum, the pair loop and assemble
//! for the due particles only. A neighbour that is not due brings its
//! predicted state: the caller's drifted positions and predicted v, e, h,
//! and its predicted density `rho_pred` (docs/physics.md, "Individual time
//! steps"); the EOS runs for every particle, so its pressure and sound
//! speed follow the prediction.
//!
//! With every particle due the rates, derived fields and step limits are
//! those of [`super::evaluate`], bit for bit (tests/suite/block_steps.rs):
//! the same terms
//! in the same order.
//!
//! Gas only: the families and options that config.rs refuses with
//! `time_steps = individual` are not composed here.

use rayon::prelude::*;

use crate::particles::{Derived, Evolved, Vec3};
use crate::timers::{Phase as T, Timers};

use super::{
    equation_of_state, family, neighbours, pair_ctx, Consts, Neighbourhood, PhysicsConfig,
    PhysicsError, Scratch, StageDiag, MIN_CHUNK,
};

/// What the evaluation of the due particles gives.
#[derive(Debug, Clone, Default)]
pub struct Due {
    /// Every particle's EOS fields at the (predicted) state; `art_visc`,
    /// `rhodelv` and `a` of the due particles (zero for the others).
    pub derived: Derived,
    /// The step limits and the viscosity over the due particles (as
    /// `assemble` finds them over all).
    pub diag: StageDiag,
    /// Per due particle k (particle `due[k]`): dv/dt, de/dt, dh/dt, the
    /// continuity rate dρ/dt (Σ m_j v_ij·∇W, what predicts its density
    /// while it is not due), and its own physics step min(h/(c + μ_max),
    /// the families' limit, sqrt(h/|a|)).
    pub dv: Vec<Vec3>,
    pub de: Vec<f64>,
    pub dh: Vec<f64>,
    pub drho: Vec<f64>,
    pub dt: Vec<f64>,
}

/// Evaluate the particles `due` (indices in increasing order) of state `s`
/// at time `t`; every other particle brings `rho_pred` as its density.
#[allow(clippy::too_many_arguments)]
pub fn evaluate_due(
    cfg: &PhysicsConfig,
    c: Consts,
    t: f64,
    s: &Evolved,
    rho_pred: &[f64],
    due: &[u32],
    scratch: &mut Scratch,
    timers: &mut Timers,
) -> Result<Due, PhysicsError> {
    debug_assert!(!cfg.continuity && !cfg.geometry.is_cylindrical() && cfg.xsph.is_none());
    if due.len() == s.len() {
        neighbours(cfg, s, scratch, timers);
    } else {
        let mut mask = vec![false; s.len()];
        for &i in due {
            mask[i as usize] = true;
        }
        let dim = cfg.dim();
        super::neighbours::build_due(&cfg.boundaries, &cfg.kernel, dim, s, &mask, scratch, timers);
    }
    timers.start(T::Density);
    let mut rho = rho_pred.to_vec();
    {
        let nb = Neighbourhood::of(scratch, s.len(), &cfg.kernel);
        let entries: Vec<f64> = (0..nb.len()).map(|j| c.m[nb.source(j)]).collect();
        let sums: Vec<f64> = due
            .par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|&i| nb.density_sum(i as usize, &entries))
            .collect();
        for (&i, r) in due.iter().zip(sums) {
            let i = i as usize;
            // quiet start (§2.6), as `density` scales the sum
            rho[i] = if c.r0.is_empty() { r } else { r * c.r0[i] };
        }
    }
    for (i, &r) in rho.iter().enumerate() {
        if !(r > 0.0 && r.is_finite()) {
            return Err(PhysicsError::BadValue {
                pnum: c.pnum[i],
                what: "density",
                value: r,
                t,
            });
        }
    }
    timers.start(T::Eos);
    let mut d = equation_of_state(cfg, c, t, s, rho)?;
    timers.start(T::Hydro);
    let rows = {
        let ctx = pair_ctx(cfg, c, s, &d, scratch);
        family::force_pass_of(&cfg.hydro, &ctx, due)
    };
    timers.start(T::Compute);
    let n = s.len();
    d.art_visc = vec![0.0; n];
    d.rhodelv = vec![0.0; n];
    d.a = vec![Vec3::zeros(); n];
    let mut out = Due {
        diag: StageDiag::none(),
        dv: Vec::with_capacity(due.len()),
        de: Vec::with_capacity(due.len()),
        dh: Vec::with_capacity(due.len()),
        drho: Vec::with_capacity(due.len()),
        dt: Vec::with_capacity(due.len()),
        ..Default::default()
    };
    let diag = &mut out.diag;
    // the limits in index order with assemble's rules (ties keep the
    // earlier particle), so an all-due evaluation finds assemble's
    for (&i, o) in due.iter().zip(&rows) {
        let i = i as usize;
        d.art_visc[i] = o.visc;
        d.rhodelv[i] = -o.drho;
        d.a[i] = o.dv;
        let dt_hy = (s.h[i] / (d.cs[i] + o.mu_max)).min(o.dt);
        diag.note_hydro(dt_hy, i);
        let an = o.dv.norm();
        let dt_fl = if an > 0.0 {
            (s.h[i] / an).sqrt()
        } else {
            f64::INFINITY
        };
        diag.note_flow(dt_fl, i);
        diag.note_visc(o.visc, i, o.visc_j);
        out.dv.push(o.dv);
        out.de.push(o.de);
        out.dh.push(o.dh);
        out.drho.push(o.drho);
        out.dt.push(dt_hy.min(dt_fl));
    }
    out.derived = d;
    timers.stop();
    Ok(out)
}
