//! The right-hand side of the SPH equations (manual §1.3): from an evolved
//! state to its time derivatives, in phases —
//! ghosts + tree + neighbour lists → density → EOS → the families' fused
//! pair loop → assemble.
//!
//! Each phase gathers per particle over a neighbour list sorted by index, in
//! parallel with rayon; nothing is scattered, so results do not depend on the
//! number of threads. Physics a deck does not turn on is not computed:
//! continuity, the Balsara pass and `h_vary` each cost nothing when off, and
//! a physics family that is off is not in the loop (`family.rs`).
//!
//! Rooms: `neighbours.rs` (ghosts, tree, lists, the one pair loop),
//! `geometry.rs` (Cartesian or cylindrical hooks), `family.rs` (the family
//! contract and the fused loop), `hydro/` (the hydro family and its pure
//! pair functions).

pub mod active;
pub mod exchange;
pub mod family;
pub mod geometry;
pub mod gravity;
pub mod hydro;
pub mod neighbours;
pub mod solid;
pub mod strength;

use std::sync::Arc;

use rayon::prelude::*;

use crate::boundary::Boundaries;
use crate::eos::Eos;
use crate::kernel::KernelChoice;
use crate::parallel::Split;
use crate::particles::{Derived, Evolved, Rates, Vec3};
use crate::timers::{Phase as T, Timers};

pub use crate::fields::MIN_CHUNK;
pub use family::{Ctx, Family, Row, Rows};
pub use geometry::Geometry;
pub use hydro::Hydro;
pub use neighbours::{Neighbourhood, Scratch, SKIN};
pub use strength::Strength;

/// The physics of one run, fixed after validation: the geometry, the
/// kernel, the boundaries, each region's EOS and the families that are on.
#[derive(Debug, Clone)]
pub struct PhysicsConfig {
    pub geometry: Geometry,
    pub kernel: KernelChoice,
    /// The density is integrated by continuity instead of summed.
    pub continuity: bool,
    pub boundaries: Boundaries,
    /// The equation of state of each region.
    pub region_eos: Vec<Arc<dyn Eos>>,
    /// The hydro family (always on).
    pub hydro: Hydro,
    /// The VSP strength family (§3.7) on the particles' bonds; None: off,
    /// and not in the loop at all.
    pub strength: Option<Strength>,
    /// The tensor strength form (`strength_form = tensor`, physics/solid/):
    /// the evolved deviatoric stress; None: off (and `strength` holds the
    /// bonds' family, or nothing).
    pub solid: Option<solid::Solid>,
    /// Artificial thermal diffusion / conductivity (`av_g1`, `av_g2`,
    /// `av_cond`): its own pass, timed as `thm_diff`; None = off.
    pub diffusion: Option<hydro::diffusion::Diffusion>,
    /// XSPH (`x_sph`); None = off.
    pub xsph: Option<hydro::xsph::Xsph>,
    /// `pstab` and `p_offset`; None = both off.
    pub pressure_fix: Option<hydro::pstab::PressureFix>,
    /// `update_density = false` (§2.6): the quiet-start density enters the
    /// EOS only; every other use (forces, dumps) sees the summed density.
    pub eos_only_quiet: bool,
    /// `total_energy`: the state carries e + v²/2 (`etot`), whose rate is
    /// de/dt + v·dv/dt, and e is set from it after every stage (sim.rs).
    pub total_energy: bool,
    /// An external gravitational field (§3.15); None = off, nothing computed.
    pub gravity: Option<gravity::Gravity>,
    /// The largest smoothing length of each particle, by pnum − 1 (region
    /// option `h_max_mult`: that many times its h at t = 0; infinite for
    /// particles of regions without it); empty when no region sets it.
    pub h_cap: Vec<f64>,
}

impl PhysicsConfig {
    /// Number of space dimensions.
    pub fn dim(&self) -> usize {
        self.geometry.dim()
    }
}

/// Geometry of one pair, built once by the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairGeom {
    /// x_i − x_j.
    pub dx: Vec3,
    pub r: f64,
    /// Pair smoothing length (h_i + h_j)/2.
    pub h: f64,
    /// ∇_i W_ij = dW/dr · dx / r.
    pub grad: Vec3,
}

impl PairGeom {
    /// The same pair seen from j: dx and ∇W change sign.
    pub fn reversed(&self) -> PairGeom {
        PairGeom {
            dx: -self.dx,
            grad: -self.grad,
            ..*self
        }
    }
}

/// Step-limit and viscosity diagnostics of one evaluation (§2.3 screen lines).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StageDiag {
    /// Hydro (Courant) step min h/(c + μ_max) and the particle index setting it.
    pub dt_hy: f64,
    pub i_hy: usize,
    /// The smallest hydro step of the other particles (all but `i_hy`):
    /// the hot-particle test of §1.4 compares the two.
    pub dt_hy2: f64,
    /// Flow step min sqrt(h/|a|) and its particle.
    pub dt_fl: f64,
    pub i_fl: usize,
    /// Largest viscosity and the pair (i, j) where it occurs (indices; j may be a ghost's source).
    pub visc_max: f64,
    pub visc_pair: (usize, usize),
}

impl StageDiag {
    /// The limits of no particle (infinite steps, no viscosity).
    pub fn none() -> StageDiag {
        StageDiag {
            dt_hy: f64::INFINITY,
            dt_hy2: f64::INFINITY,
            dt_fl: f64::INFINITY,
            ..Default::default()
        }
    }

    /// Notes particle i's hydro step: the smallest (the earlier particle on
    /// a tie) and the smallest of the others.
    #[inline]
    pub fn note_hydro(&mut self, dt: f64, i: usize) {
        if dt < self.dt_hy {
            self.dt_hy2 = self.dt_hy;
            self.dt_hy = dt;
            self.i_hy = i;
        } else if dt < self.dt_hy2 {
            self.dt_hy2 = dt;
        }
    }

    /// Notes particle i's flow step (the earlier particle on a tie).
    #[inline]
    pub fn note_flow(&mut self, dt: f64, i: usize) {
        if dt < self.dt_fl {
            self.dt_fl = dt;
            self.i_fl = i;
        }
    }

    /// Notes the largest viscosity of particle i, met with j (the earlier
    /// pair on a tie).
    #[inline]
    pub fn note_visc(&mut self, visc: f64, i: usize, j: usize) {
        if visc > self.visc_max {
            self.visc_max = visc;
            self.visc_pair = (i, j);
        }
    }

    /// The limits of two consecutive index ranges, `self` the earlier, as
    /// one pass over both finds them (`assemble`): the smaller step wins and
    /// an equal one keeps the earlier particle; the second hydro step is the
    /// smallest of all but the winner's; the largest viscosity keeps the
    /// earlier pair on a tie. Minima and maxima are exact, so merging the
    /// ranks' partial limits in rank order gives the serial ones.
    pub fn merge(self, later: StageDiag) -> StageDiag {
        let (a, b) = (self, later);
        let mut m = a;
        if b.dt_hy < a.dt_hy {
            m.dt_hy = b.dt_hy;
            m.i_hy = b.i_hy;
            m.dt_hy2 = a.dt_hy.min(b.dt_hy2);
        } else {
            m.dt_hy2 = a.dt_hy2.min(b.dt_hy);
        }
        if b.dt_fl < a.dt_fl {
            m.dt_fl = b.dt_fl;
            m.i_fl = b.i_fl;
        }
        if b.visc_max > a.visc_max {
            m.visc_max = b.visc_max;
            m.visc_pair = b.visc_pair;
        }
        m
    }
}

/// Rates with the derived fields and diagnostics of the state they were evaluated at.
#[derive(Debug, Clone, Default)]
pub struct Evaluation {
    pub rates: Rates,
    pub derived: Derived,
    pub diag: StageDiag,
    /// The per-bond trial state a bonded family (strength) proposes from the
    /// committed bonds; None while no family changes bond state.
    pub bonds: Option<crate::bonds::BondTrial>,
    /// Per particle, its permanent distortion in this state (the strength
    /// family's largest |plastic pair strain|, `StrengthRow::eps`), which
    /// the quiet-start correction decays with (§2.6); empty unless a
    /// yielding strength run has quiet-start corrections.
    pub strain: Vec<f64>,
    /// The rings' trial plastic hoop strain (strength with `cylindrical`,
    /// a yielding law); None otherwise.
    pub hoop: Option<Vec<f64>>,
    /// The tensor form's equivalent strain rate of each particle (the
    /// return after a stage reads it); empty without the tensor form.
    pub solid_rate: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PhysicsError {
    #[error("particle {pnum} has non-finite or non-positive {what} = {value:e} at t = {t:e} s")]
    BadValue {
        pnum: u64,
        what: &'static str,
        value: f64,
        t: f64,
    },
}

/// Per-particle constants the physics reads.
#[derive(Debug, Clone, Copy)]
pub struct Consts<'a> {
    pub m: &'a [f64],
    pub region: &'a [u32],
    pub pnum: &'a [u64],
    /// Committed EOS history (porosity).
    pub hist: &'a [f64],
    /// Quiet-start density corrections (§2.6); empty when no particle has one.
    pub r0: &'a [f64],
    /// Frozen flags (§2.10); empty when no region is frozen.
    pub frozen: &'a [u8],
    /// The committed bonds and their state (a strength run).
    pub bonds: Option<&'a crate::bonds::BondStore>,
    /// Weibull flaw factors (§3.12); empty when no region has flaws.
    pub flaw: &'a [f64],
    /// The rings' committed hoop state (strength with `cylindrical`).
    pub hoop: Option<strength::rz::HoopState<'a>>,
}

fn neighbours(cfg: &PhysicsConfig, s: &Evolved, scratch: &mut Scratch, timers: &mut Timers) {
    neighbours::build(&cfg.boundaries, &cfg.kernel, cfg.dim(), s, scratch, timers);
}

/// The pair loops' context of state `s` with its derived fields `d`, over
/// the lists in `scratch` (no Cullen & Dehnen locals yet).
fn pair_ctx<'a>(
    cfg: &'a PhysicsConfig,
    c: Consts<'a>,
    s: &'a Evolved,
    d: &'a Derived,
    scratch: &'a Scratch,
) -> Ctx<'a> {
    Ctx {
        geometry: cfg.geometry,
        c,
        s,
        d,
        nb: Neighbourhood::of(scratch, s.len(), &cfg.kernel),
        boundaries: &cfg.boundaries,
        cd: &[],
    }
}

/// Density by the sum of masses (eq. 2) over the lists in `scratch`.
fn sum_density(cfg: &PhysicsConfig, m: &[f64], s: &Evolved, scratch: &Scratch) -> Vec<f64> {
    let nb = Neighbourhood::of(scratch, s.len(), &cfg.kernel);
    if cfg.geometry.is_cylindrical() {
        return sum_density_rz(m, s, &nb);
    }
    sum_masses(m, &nb)
}

/// Σ_j m_j W_ij of every real particle (self term first, neighbours in
/// index order) for the masses `m` of the reals, a ghost bringing its
/// source's: each rank sums its share (fixed at the list build); the
/// gather gives every rank every density.
fn sum_masses(m: &[f64], nb: &Neighbourhood) -> Vec<f64> {
    let entries: Vec<f64> = (0..nb.len()).map(|j| m[nb.source(j)]).collect();
    let split = family::pair_split(nb);
    let mine = split
        .mine()
        .into_par_iter()
        .with_min_len(MIN_CHUNK)
        .map(|i| nb.density_sum(i, &entries))
        .collect();
    split.gather(mine)
}

/// The cylindrical density (geometry.rs): the planar sum of the planar
/// masses μ = m/(2π R̃); a mirror ghost across the axis brings its source's.
fn sum_density_rz(m: &[f64], s: &Evolved, nb: &Neighbourhood) -> Vec<f64> {
    let mu: Vec<f64> = (0..s.len())
        .map(|i| geometry::planar_mass(m[i], s.x[i].x, s.h[i]))
        .collect();
    sum_masses(&mu, nb)
}

/// The densities the run would see for state `s` (sum of masses, or the
/// evolved density with continuity), checked positive and finite.
pub fn density(
    cfg: &PhysicsConfig,
    c: Consts,
    t: f64,
    s: &Evolved,
    scratch: &mut Scratch,
    timers: &mut Timers,
) -> Result<Vec<f64>, PhysicsError> {
    let rho = if cfg.continuity {
        s.rho.clone()
    } else {
        neighbours(cfg, s, scratch, timers);
        timers.start(T::Density);
        let mut rho = sum_density(cfg, c.m, s, scratch);
        // quiet start: the summed density scaled to the setup density (§2.6);
        // with update_density = false only the EOS sees the scaled one
        if !cfg.eos_only_quiet {
            for (r, f) in rho.iter_mut().zip(c.r0) {
                *r *= f;
            }
        }
        rho
    };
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
    Ok(rho)
}

/// Evaluate the rates of state `s` at time `t`: one phase after another,
/// each under its timer.
pub fn evaluate(
    cfg: &PhysicsConfig,
    c: Consts,
    t: f64,
    s: &Evolved,
    scratch: &mut Scratch,
    timers: &mut Timers,
) -> Result<Evaluation, PhysicsError> {
    if cfg.continuity {
        neighbours(cfg, s, scratch, timers);
    }
    let rho = density(cfg, c, t, s, scratch, timers)?;
    timers.start(T::Eos);
    let mut d = equation_of_state(cfg, c, t, s, rho)?;
    timers.start(T::Hydro);
    let rows = {
        let ctx = pair_ctx(cfg, c, s, &d, scratch);
        // Cullen & Dehnen's indicator: its two passes, only when asked
        let cd = match &cfg.hydro.switch {
            Some(sw) if sw.kind == hydro::switch::Kind::CullenDehnen => {
                hydro::cd::locals(&ctx, sw.alpha_max)
            }
            _ => Vec::new(),
        };
        let ctx = Ctx { cd: &cd, ..ctx };
        // cylindrical geometry has its own hydro family and refuses the
        // options (config.rs), so nothing composes with it
        let mut rows = if cfg.geometry.is_cylindrical() {
            family::force_pass(&hydro::rz::HydroRz::of(&cfg.hydro), &ctx)
        } else if let Some(weight) = cfg.hydro.gradient {
            let iad = hydro::iad::HydroIad {
                base: cfg.hydro,
                weight,
                kernel: &cfg.kernel,
            };
            pass_fix(&iad, cfg, &ctx)
        } else {
            pass_fix(cfg.hydro, cfg, &ctx)
        };
        if let Some(diff) = &cfg.diffusion {
            timers.start(T::ThmDiff);
            let extra = family::force_pass(diff, &ctx);
            debug_assert_eq!(extra.split, rows.split);
            for (r, x) in rows.rows.iter_mut().zip(&extra.rows) {
                r.de += x.de;
                r.dt = r.dt.min(x.dt);
            }
        }
        rows
    };
    let mut rows = rows;
    let mut strain = Vec::new();
    let mut hoop = None;
    let bonds = match (&cfg.strength, c.bonds) {
        (Some(f), Some(b)) => {
            // (timed as hydro: the force phase)
            let view = strength::View {
                x: &s.x,
                v: &s.v,
                h: &s.h,
                m: c.m,
                region: c.region,
                rho: &d.rho,
                t: &d.t,
                phase: &d.phase,
                flaw: c.flaw,
            };
            // each rank the particles of its rows and the bonds they own
            // (docs/mpi.md); the strength rows join the rank's pair rows
            let share = strength::Share::of(&rows.split, b);
            let (extra, trial) = match &c.hoop {
                Some(hs) => {
                    let out = f.evaluate_rz(&view, &d.cs, b, &cfg.kernel, hs, &share);
                    hoop = out.hoop;
                    (out.rows, out.bonds)
                }
                None => f.evaluate(&view, &d.cs, b, &cfg.kernel, &share),
            };
            debug_assert_eq!(extra.len(), rows.rows.len());
            for (row, x) in rows.rows.iter_mut().zip(&extra) {
                row.dv += x.dv;
                row.de += x.de;
                row.dt = row.dt.min(x.dt);
            }
            if f.quiet_decay && !c.r0.is_empty() {
                strain = rows.split.gather(extra.iter().map(|x| x.eps).collect());
            }
            trial
        }
        _ => None,
    };
    let mut solid_rows = Vec::new();
    if let Some(sol) = &cfg.solid {
        // (timed as hydro: the force phase)
        let ctx = pair_ctx(cfg, c, s, &d, scratch);
        // each rank its share's stress terms (docs/mpi.md); they join the
        // rank's share of the pair rows, and assemble gathers their rates
        solid_rows = sol.pass(&ctx);
        debug_assert_eq!(solid_rows.len(), rows.rows.len());
        for (row, x) in rows.rows.iter_mut().zip(&solid_rows) {
            row.dv += x.dv;
            row.de += x.de;
            row.dt = row.dt.min(x.dt);
        }
        if sol.quiet_decay && !c.r0.is_empty() {
            strain.clone_from(&s.eps_bar);
        }
    }
    timers.start(T::Compute);
    let (rates, diag) = assemble(cfg, c, s, &mut d, &rows, &solid_rows);
    // the return after a stage reads every particle's strain rate
    let solid_rate = if cfg.solid.is_some() {
        rows.split
            .gather(solid_rows.iter().map(|x| x.rate).collect())
    } else {
        Vec::new()
    };
    timers.stop();
    Ok(Evaluation {
        rates,
        derived: d,
        diag,
        bonds,
        strain,
        hoop,
        solid_rate,
    })
}

// The fused loop with the families a deck turns on, composed in a fixed
// order (hydro, pstab/p_offset, XSPH, viscosity switch), monomorphised: a
// family that is off is not in the loop.
fn pass_fix<F: Family>(base: F, cfg: &PhysicsConfig, ctx: &Ctx) -> Rows {
    match &cfg.pressure_fix {
        None => pass_xsph(base, cfg, ctx),
        Some(f) => pass_xsph((base, f), cfg, ctx),
    }
}
fn pass_xsph<F: Family>(base: F, cfg: &PhysicsConfig, ctx: &Ctx) -> Rows {
    match &cfg.xsph {
        None => pass_switch(base, cfg, ctx),
        Some(x) => pass_switch((base, x), cfg, ctx),
    }
}
fn pass_switch<F: Family>(base: F, cfg: &PhysicsConfig, ctx: &Ctx) -> Rows {
    match &cfg.hydro.switch {
        None => family::force_pass(&base, ctx),
        Some(sw) => family::force_pass(&(base, sw), ctx),
    }
}

/// Pressure, temperature, sound speed, phase and history of every particle
/// from its region's EOS (run form), checked finite with a positive sound speed.
fn equation_of_state(
    cfg: &PhysicsConfig,
    c: Consts,
    t: f64,
    s: &Evolved,
    rho: Vec<f64>,
) -> Result<Derived, PhysicsError> {
    // each rank's share; the gather gives every rank every particle's
    let split = Split::even(s.len());
    let thermo: Vec<_> = split
        .mine()
        .into_par_iter()
        .with_min_len(MIN_CHUNK)
        .map(|i| {
            let r = if cfg.eos_only_quiet && !c.r0.is_empty() {
                rho[i] * c.r0[i]
            } else {
                rho[i]
            };
            cfg.region_eos[c.region[i] as usize].from_rho_e(r, s.e[i], c.hist[i])
        })
        .collect();
    let d = Derived {
        rho,
        p: split.gather(thermo.iter().map(|th| th.p).collect()),
        t: split.gather(thermo.iter().map(|th| th.t).collect()),
        cs: split.gather(thermo.iter().map(|th| th.cs).collect()),
        phase: split.gather(thermo.iter().map(|th| th.phase.code()).collect()),
        eos_hist: split.gather(thermo.iter().map(|th| th.hist).collect()),
        ..Default::default()
    };
    for i in 0..s.len() {
        if !(d.p[i].is_finite() && d.cs[i] > 0.0 && d.cs[i].is_finite()) {
            let (what, value) = if d.p[i].is_finite() {
                ("sound speed", d.cs[i])
            } else {
                ("pressure", d.p[i])
            };
            return Err(PhysicsError::BadValue {
                pnum: c.pnum[i],
                what,
                value,
                t,
            });
        }
    }
    Ok(d)
}

/// Rates, the derived diagnostics and the step limits from the rows. Each
/// rank assembles the particles of its rows' share; the rates and
/// diagnostic fields are then gathered, and the step limits merged from the
/// ranks' partial ones in rank order ([`StageDiag::merge`]: exactly the
/// serial minima and their particles).
fn assemble(
    cfg: &PhysicsConfig,
    c: Consts,
    s: &Evolved,
    d: &mut Derived,
    rows: &Rows,
    solid: &[solid::SolidRow],
) -> (Rates, StageDiag) {
    let (xsph, gravity, h_cap) = (cfg.xsph.is_some(), cfg.gravity.as_ref(), &cfg.h_cap);
    let n = s.len();
    let mut rates = Rates::zeros_like(s);
    let mut diag = StageDiag::none();
    d.art_visc = vec![0.0; n];
    d.rhodelv = vec![0.0; n];
    d.a = vec![Vec3::zeros(); n];
    let start = rows.split.mine().start;
    for (k, o) in rows.rows.iter().enumerate() {
        let i = start + k;
        // the body force (§3.15) joins the hydro's acceleration; without
        // gravity the row is used as it stands (no added zero)
        let dv = match gravity {
            None => o.dv,
            Some(g) => o.dv + g.accel(&s.x[i]),
        };
        rates.dx[i] = if xsph { s.v[i] + o.xsph } else { s.v[i] };
        // a frozen particle (§2.10) keeps its velocity and its energy; the
        // work its constraint does is what the withheld terms would have taken
        let frozen = !c.frozen.is_empty() && c.frozen[i] != 0;
        if frozen && c.frozen[i] == crate::particles::GLUED {
            // a glued wall particle (§2.7) is held in place; it heats
            rates.dwork[i] = -c.m[i] * s.v[i].dot(&dv);
            rates.de[i] = o.de;
        } else if frozen {
            rates.dwork[i] = -c.m[i] * (s.v[i].dot(&dv) + o.de);
        } else {
            rates.dv[i] = dv;
            rates.de[i] = o.de;
        }
        if !rates.drho.is_empty() {
            rates.drho[i] = o.drho;
        }
        rates.dh[i] = if h_cap.is_empty() || o.dh <= 0.0 {
            o.dh
        } else {
            // h_max_mult: a particle at its bound stops growing
            let cap = h_cap
                .get((c.pnum[i] as usize).wrapping_sub(1))
                .copied()
                .unwrap_or(f64::INFINITY);
            if s.h[i] >= cap {
                0.0
            } else {
                o.dh
            }
        };
        if !rates.dalpha.is_empty() {
            rates.dalpha[i] = o.dalpha;
        }
        // the tensor form's stress rate (`solid`: the rows' share, or
        // empty); a frozen particle (§2.10) keeps its stress as it keeps
        // its velocity
        if let Some(x) = solid.get(k) {
            if !frozen {
                rates.dstress_dev[i] = x.ds;
            }
        }
        if !rates.detot.is_empty() {
            // d(e + v²/2)/dt: every force and heating term at once, so the
            // step conserves Σ m (e + v²/2) as it conserves any linear sum
            rates.detot[i] = rates.de[i] + s.v[i].dot(&rates.dv[i]);
        }
        d.art_visc[i] = o.visc;
        d.rhodelv[i] = -o.drho;
        d.a[i] = dv;
        diag.note_hydro((s.h[i] / (d.cs[i] + o.mu_max)).min(o.dt), i);
        let an = if frozen { 0.0 } else { dv.norm() };
        if an > 0.0 {
            diag.note_flow((s.h[i] / an).sqrt(), i);
        }
        diag.note_visc(o.visc, i, o.visc_j);
    }
    let split = &rows.split;
    if split.parts() > 1 {
        split.gather_fields(&mut rates);
        split.gather_in_place(&mut d.art_visc);
        split.gather_in_place(&mut d.rhodelv);
        split.gather_in_place(&mut d.a);
        diag = crate::parallel::all_parts(diag)
            .into_iter()
            .fold(StageDiag::none(), StageDiag::merge);
    }
    (rates, diag)
}
