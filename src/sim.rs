//! The run loop: the one place where infrastructure and physics meet.
//!
//! ```text
//! initialise: density → EOS(ρ, T) → energy → s.00, s.00.par, history
//! loop:       RKF 2(3) step (each stage: ghosts, tree, density, EOS, forces)
//!             → commit derived fields → history → dumps → screen
//! finish:     Finished block, CPU summary, status_final.txt, history_final
//! ```
//! Every phase runs under its timer (§2.3 CPU SUMMARY). With `time_steps =
//! individual` the loop is [`block`]'s (the block-step leapfrog).

pub mod block;

use rayon::prelude::*;

pub use crate::config::RunSpec;
use crate::output::{Output, OutputError};
use crate::parallel::Split;
use crate::particles::{Evolved, Particles};
use crate::physics::{evaluate, Consts, Evaluation, PhysicsConfig, PhysicsError, Scratch};
pub use crate::state::{RunState, Totals};
use crate::stepper::{self, StepError, System};
use crate::timers::{Phase as T, Timers};

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Physics(#[from] PhysicsError),
    #[error("{0}")]
    Step(String),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Health(#[from] crate::health::HealthError),
    #[error("particle {pnum} of region '{region}': {source}")]
    SetupEos {
        pnum: u64,
        region: String,
        source: crate::eos::EosError,
    },
}

/// The physics as a [`System`] for the stepper.
struct Rhs<'a> {
    cfg: &'a PhysicsConfig,
    c: Consts<'a>,
    /// Sound speeds of the committed state: scales of the error norm.
    cs: &'a [f64],
    scratch: &'a mut Scratch,
    timers: &'a mut Timers,
    /// Debug traces: Some(index of the traced particle, if any).
    debug: Option<Option<usize>>,
}

impl System for Rhs<'_> {
    type State = Evolved;
    type Rates = Evaluation;
    type Error = PhysicsError;

    fn rates(&mut self, t: f64, y: &Evolved) -> Result<Evaluation, PhysicsError> {
        self.timers.evaluations += 1;
        let r = evaluate(self.cfg, self.c, t, y, self.scratch, self.timers);
        if let Some(part) = self.debug.filter(|_| crate::parallel::is_root()) {
            trace(t, y, self.c.pnum, part, &r);
        }
        self.timers.start(T::Step);
        r
    }

    // each rank combines its share of the particles; the gather gives
    // every rank the whole new state (crate::parallel)
    fn combine(&self, y: &Evolved, dt: f64, terms: &[(f64, &Evaluation)], out: &mut Evolved) {
        let split = Split::even(y.len());
        Evolved::combine(y, dt, terms, |r| &r.rates, out, split.mine());
        if self.cfg.total_energy {
            internal_from_total(out, split.mine());
        }
        split.gather_fields(out);
        // the tensor form's von Mises return after every stage, with the
        // strain rate and temperature of the stage's latest evaluation
        if let (Some(sol), Some((_, ev))) = (&self.cfg.solid, terms.last()) {
            sol.return_all(
                out,
                crate::physics::solid::StageView {
                    region: self.c.region,
                    rate: &ev.solid_rate,
                    t: &ev.derived.t,
                    phase: &ev.derived.phase,
                    tau: dt * terms.iter().map(|(w, _)| w).sum::<f64>(),
                },
            );
        }
    }

    // the largest error of each rank's share, then the largest of the
    // ranks' (a max is exact in any order)
    fn error_norm(&self, y: &Evolved, dt: f64, terms: &[(f64, &Evaluation)]) -> f64 {
        let split = Split::even(y.len());
        let mine = Evolved::error_norm(y, dt, terms, |r| &r.rates, self.cs, split.mine());
        crate::parallel::all_parts(mine)
            .into_iter()
            .fold(0.0, f64::max)
    }

    fn physics_dt(&self, r: &Evaluation) -> f64 {
        r.diag.dt_hy.min(r.diag.dt_fl)
    }
}

/// `total_energy`: e = etot − v²/2, the internal energy every stage sees,
/// for the particles of `range`.
fn internal_from_total(y: &mut Evolved, range: std::ops::Range<usize>) {
    let Evolved { e, etot, v, .. } = y;
    e[range.clone()]
        .par_iter_mut()
        .zip(etot[range.clone()].par_iter())
        .zip(v[range].par_iter())
        .with_min_len(crate::fields::MIN_CHUNK)
        .for_each(|((e, &et), v)| *e = et - 0.5 * v.norm_squared());
}

/// The debug trace of one evaluation (§2.2: "full details ... for a single particle").
fn trace(
    t: f64,
    y: &Evolved,
    pnum: &[u64],
    part: Option<usize>,
    r: &Result<Evaluation, PhysicsError>,
) {
    use crate::fmt::fmt_e;
    let ev = match r {
        Ok(ev) => ev,
        Err(e) => {
            println!("  [debug t={}] evaluation failed: {e}", fmt_e(t, 6));
            return;
        }
    };
    let d = &ev.derived;
    let range = |v: &[f64]| {
        v.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            })
    };
    let (r0, r1) = range(&d.rho);
    let (p0, p1) = range(&d.p);
    let (c0, c1) = range(&d.cs);
    let (h0, h1) = range(&y.h);
    println!(
        "  [debug t={}] tree: N={} h={}..{}",
        fmt_e(t, 6),
        y.len(),
        fmt_e(h0, 3),
        fmt_e(h1, 3)
    );
    println!(
        "  [debug] density: {}..{}  eos: p={}..{} c={}..{}",
        fmt_e(r0, 4),
        fmt_e(r1, 4),
        fmt_e(p0, 4),
        fmt_e(p1, 4),
        fmt_e(c0, 4),
        fmt_e(c1, 4)
    );
    let g = &ev.diag;
    println!(
        "  [debug] hydro: visc max={} at {}/{}  dt_hy={} ({})  dt_fl={} ({})",
        fmt_e(g.visc_max, 3),
        pnum[g.visc_pair.0],
        pnum[g.visc_pair.1],
        fmt_e(g.dt_hy, 3),
        pnum[g.i_hy],
        fmt_e(g.dt_fl, 3),
        pnum[g.i_fl]
    );
    if let Some(i) = part {
        let k = &ev.rates;
        println!(
            "  [debug part {}] x=({}, {}, {}) v=({}, {}, {}) e={} h={}",
            pnum[i],
            fmt_e(y.x[i].x, 6),
            fmt_e(y.x[i].y, 6),
            fmt_e(y.x[i].z, 6),
            fmt_e(y.v[i].x, 6),
            fmt_e(y.v[i].y, 6),
            fmt_e(y.v[i].z, 6),
            fmt_e(y.e[i], 6),
            fmt_e(y.h[i], 6)
        );
        println!(
            "  [debug part {}] rho={} p={} T={} c={} phase={} visc={}",
            pnum[i],
            fmt_e(d.rho[i], 6),
            fmt_e(d.p[i], 6),
            fmt_e(d.t[i], 6),
            fmt_e(d.cs[i], 6),
            d.phase[i],
            fmt_e(d.art_visc[i], 3)
        );
        println!(
            "  [debug part {}] a=({}, {}, {}) de/dt={} dh/dt={} rho*div(v)={}",
            pnum[i],
            fmt_e(k.dv[i].x, 6),
            fmt_e(k.dv[i].y, 6),
            fmt_e(k.dv[i].z, 6),
            fmt_e(k.de[i], 6),
            fmt_e(k.dh[i], 6),
            fmt_e(d.rhodelv[i], 6)
        );
    }
}

/// The per-particle constants the physics reads, from the store.
pub fn consts(p: &Particles) -> Consts<'_> {
    let quiet = p.r0.iter().any(|&f| f != 1.0);
    Consts {
        m: &p.m,
        region: &p.region,
        pnum: &p.pnum,
        hist: &p.eos_hist,
        r0: if quiet { &p.r0 } else { &[] },
        frozen: &p.frozen,
        bonds: p.bonds.as_ref(),
        flaw: &p.weibull,
        hoop: p
            .groups
            .hoop
            .then_some(crate::physics::strength::rz::HoopState {
                r0: &p.r_axis0,
                eps_p: &p.eps_p_hoop,
            }),
    }
}

fn rhs<'a>(
    cfg: &'a PhysicsConfig,
    p: &'a Particles,
    scratch: &'a mut Scratch,
    timers: &'a mut Timers,
    debug: Option<Option<usize>>,
) -> Rhs<'a> {
    Rhs {
        cfg,
        c: consts(p),
        cs: &p.cs,
        scratch,
        timers,
        debug,
    }
}

/// Set the initial energies from the setup's temperatures (EOS setup form),
/// at the density the run will see (the sum of masses unless continuity).
pub fn initialise(spec: &RunSpec, p: &mut Particles, timers: &mut Timers) -> Result<(), RunError> {
    timers.start(T::Setup);
    let cfg = &spec.physics;
    p.set_continuity(cfg.continuity);
    match &cfg.hydro.switch {
        Some(sw) => p.set_visc_switch(true, sw.alpha0()),
        None => p.set_visc_switch(false, 0.0),
    }
    p.set_tensor(cfg.solid.is_some());
    let b = &spec.physics.boundaries;
    let layers = b.layers();
    p.set_mobility(
        &spec.region_frozen,
        !b.zones().is_empty() || !layers.is_empty(),
    );
    // the wall layers (§2.7 fixed, glued): the setup's particles beyond
    // their inner boundary, at rest from the start
    for w in &layers {
        for i in 0..p.len() {
            if w.holds(&p.s.x[i]) {
                p.frozen[i] = w.code();
                p.s.v[i] = crate::particles::Vec3::zeros();
            }
        }
    }
    if let Some(dv) = &spec.division {
        dv.start(p);
    }
    // a driven frozen region starts at its table's velocity for t = 0 (the
    // initial energy, not work)
    let (frozen, region, m) = (p.frozen.clone(), p.region.clone(), p.m.clone());
    crate::events::drive(
        &spec.region_drive,
        &frozen,
        &region,
        &m,
        &mut p.s,
        0.0,
        false,
    );
    let mut scratch = Scratch::default();
    p.r0.iter_mut().for_each(|f| *f = 1.0);
    let rho = crate::physics::density(cfg, consts(p), 0.0, &p.s, &mut scratch, timers)?;
    timers.start(T::Eos);
    for (i, &rho_sum) in rho.iter().enumerate() {
        let region = p.region[i] as usize;
        let eos = &cfg.region_eos[region];
        let fail = |source| RunError::SetupEos {
            pnum: p.pnum[i],
            region: spec.region_names[region].clone(),
            source,
        };
        let mut th = eos
            .from_rho_t(rho[i], p.t[i], p.eos_hist[i])
            .map_err(fail)?;
        // Quiet start (§2.6): a solid (or, with quiet_start, liquid) particle
        // starts at exactly the setup density, the correction kept as r0.
        let quiet = !cfg.continuity
            && spec.region_quiet[region]
            && spec.quiet.is_some_and(|limit| th.phase.code() < limit);
        if quiet {
            p.r0[i] = p.rho[i] / rho_sum;
            th = eos
                .from_rho_t(p.rho[i], p.t[i], p.eos_hist[i])
                .map_err(fail)?;
        } else {
            p.rho[i] = rho_sum;
        }
        p.s.e[i] = th.e;
    }
    for _ in 0..spec.smooth_vars {
        smooth_energy(spec, p);
    }
    // the zones' buffers (§2.7) copy the initialised state next to their planes
    crate::events::fill_zones(spec, p);
    // total_energy: etot = e + v²/2, and e as every later stage will see
    // it (etot − v²/2, which may differ from e in the last bit)
    p.set_total_energy(cfg.total_energy);
    if cfg.total_energy {
        let n = p.len();
        internal_from_total(&mut p.s, 0..n);
    }
    // the derived fields of the initial state, as the run will compute them
    let ev = evaluate(cfg, consts(p), 0.0, &p.s, &mut scratch, timers)?;
    let _ = p.commit(&ev.derived);
    timers.stop();
    Ok(())
}

/// One kernel-weighted (SPH) smoothing pass of the initial specific energy
/// over each particle's neighbours, across region boundaries: it spreads an
/// initial jump of temperature over about 2h, as the sum of masses already
/// spreads a jump of density (smooth_vars, §4.1).
fn smooth_energy(spec: &RunSpec, p: &mut Particles) {
    use crate::kernel::Kernel;
    use crate::tree::{neighbour_lists, Tree};
    let cfg = &spec.physics;
    let k = &cfg.kernel;
    let tree = Tree::build(&p.s.x, &p.s.h, cfg.dim());
    let nl = neighbour_lists(&tree, &p.s.x, &p.s.h, p.len(), k.support());
    let new: Vec<f64> = (0..p.len())
        .into_par_iter()
        .with_min_len(crate::physics::MIN_CHUNK)
        .map(|i| {
            // e_i + Σ w (e_j − e_i) / Σ w: exactly e_i where the field is uniform
            let mut num = 0.0;
            let mut den = p.m[i] / p.rho[i] * k.w(0.0, p.s.h[i]);
            for j in nl.of(i) {
                let j = j as usize;
                let w = k.w((p.s.x[i] - p.s.x[j]).norm(), 0.5 * (p.s.h[i] + p.s.h[j])) * p.m[j]
                    / p.rho[j];
                num += w * (p.s.e[j] - p.s.e[i]);
                den += w;
            }
            p.s.e[i] + num / den
        })
        .collect();
    p.s.e = new;
}

/// The earliest defrost time or velocity-table time after `t` (infinite: none).
fn next_defrost(spec: &RunSpec, t: f64) -> f64 {
    spec.region_frozen
        .iter()
        .flatten()
        .copied()
        .chain(spec.region_drive.iter().flatten().map(|e| e.0))
        .filter(|&at| at > t * (1.0 + 1e-12) && at.is_finite())
        .fold(f64::INFINITY, f64::min)
}

/// Output times k·max_time/n for k = 1..n.
fn next_time(max_time: f64, n: i64, done: i64) -> f64 {
    if n <= 0 {
        f64::INFINITY
    } else {
        max_time * (done + 1) as f64 / n as f64
    }
}

/// The clock and counters after an accepted step of `dt` (a global step or
/// a top step of the block steps): the time lands exactly on the next dump
/// when within round-off of it.
pub(crate) fn end_step(
    spec: &RunSpec,
    st: &mut RunState,
    dt: f64,
    t_next_dump: f64,
    error: f64,
    cou_mult: f64,
) {
    st.time += dt;
    if (st.time - t_next_dump).abs() <= 1e-12 * spec.max_time {
        st.time = t_next_dump;
    }
    st.step += 1;
    st.last_error = error;
    st.last_cou_mult = cou_mult;
}

/// The next time a step must land on: a dump, max_time or a defrost time (§2.10).
pub(crate) fn next_stop(spec: &RunSpec, st: &RunState) -> f64 {
    next_time(spec.max_time, spec.restart_dumps, st.n_restart)
        .min(next_time(spec.max_time, spec.plot_dumps, st.n_plot))
        .min(spec.max_time)
        .min(next_defrost(spec, st.time))
}

/// What is due after a step that reached `st.time`.
pub(crate) struct Outputs {
    pub hist: bool,
    pub restart: bool,
    pub plot: bool,
    pub finished: bool,
}

impl Outputs {
    pub(crate) fn of(spec: &RunSpec, st: &RunState) -> Outputs {
        let finished = st.time >= spec.max_time * (1.0 - 1e-12) || st.step >= spec.max_steps;
        Outputs {
            hist: st.time >= next_time(spec.max_time, spec.hist_dumps, st.n_hist) * (1.0 - 1e-12),
            // a run that stops (max_time or max_steps) always leaves its final state in a dump
            restart: (finished && spec.restart_dumps > 0)
                || st.time
                    >= next_time(spec.max_time, spec.restart_dumps, st.n_restart) * (1.0 - 1e-12),
            plot: st.time >= next_time(spec.max_time, spec.plot_dumps, st.n_plot) * (1.0 - 1e-12),
            finished,
        }
    }
}

/// The screen line, history entry, dumps and status that are due after a step.
pub(crate) fn write_outputs(
    spec: &RunSpec,
    p: &mut Particles,
    st: &mut RunState,
    out: &mut Output,
    due: &Outputs,
    diag: &crate::physics::StageDiag,
) -> Result<(), RunError> {
    let show = due.restart || due.plot || due.finished || out.every_step();
    if !(show || due.hist) {
        out.end_step();
        return Ok(());
    }
    let totals = Totals::of_run(spec, p);
    if show {
        out.screen_step(spec, p, st, &totals, diag);
    }
    if due.hist {
        st.n_hist += 1;
        out.history(spec, st, &totals, p)?;
    }
    if due.restart || due.plot {
        strength_diagnostics(spec, p);
    }
    if due.restart {
        st.n_restart += 1;
        out.restart_dump(spec, p, st)?;
    }
    if due.plot {
        st.n_plot += 1;
        out.plot_dump(spec, p, st)?;
    }
    if due.restart || due.finished {
        out.status(spec, st, &totals, false)?;
    }
    out.end_step();
    Ok(())
}

/// Run from an initialised state to max_time or max_steps (which of the two
/// is the [`crate::health::Ending`]). `out` writes the files and screen
/// lines; the initial dump is written by the caller.
pub fn run(
    spec: &RunSpec,
    p: &mut Particles,
    st: &mut RunState,
    out: &mut Output,
    timers: &mut Timers,
) -> Result<crate::health::Ending, RunError> {
    if let Some(ind) = &spec.individual {
        return block::run(spec, ind, p, st, out, timers);
    }
    let cfg = &spec.physics;
    let mut y = p.s.clone();
    let mut y_tmp = Evolved::default();
    let mut scratch = Scratch::default();
    let debug = spec
        .debug
        .then(|| p.pnum.iter().position(|&q| q == spec.debug_part));
    let mut k1 = rhs(cfg, p, &mut scratch, timers, debug).rates(st.time, &y)?;
    // The derived fields of the starting state, exactly as the last step of
    // an uninterrupted run left them (a restart reads only the evolved state).
    let _ = p.commit(&k1.derived);
    let mut division_full = false;
    let mut progress = crate::progress::Progress::new(spec.screen, spec.max_time, st.time, st.step);
    while st.time < spec.max_time * (1.0 - 1e-12) && st.step < spec.max_steps {
        progress.tick(st.time, st.step);
        let t_next_dump = next_stop(spec, st);
        let report = {
            let mut sys = rhs(cfg, p, &mut scratch, timers, debug);
            sys.timers.start(T::Step);
            stepper::step(
                &mut sys,
                &spec.stepper,
                &mut st.stepper,
                st.time,
                &mut y,
                &mut k1,
                &mut y_tmp,
                t_next_dump - st.time,
            )
        };
        let report = report.map_err(|e| match e {
            StepError::System(e) => RunError::Physics(e),
            e @ (StepError::TooSmall { .. } | StepError::StageFailed { .. }) => {
                RunError::Step(e.to_string())
            }
        })?;
        timers.start(T::Step);
        end_step(
            spec,
            st,
            report.dt,
            t_next_dump,
            report.error,
            report.cou_mult,
        );
        // The first-same-as-last rates belong to the state before the
        // events; where an event changed what the rates depend on (a bounce,
        // a new EOS history, a released quiet start), they are evaluated
        // again so the next step depends only on the committed state (as
        // after a restart).
        let happened = crate::events::after_step(spec, p, &mut y, &k1, st.time, &mut st.flows);
        if happened.reordered {
            y.clone_from(&p.s);
            scratch = Scratch::default();
        }
        if happened.stale {
            k1 = rhs(cfg, p, &mut scratch, timers, debug).rates(st.time, &y)?;
            // the new evaluation's trial state is committed as it stands
            let _ = p.commit(&k1.derived);
        }
        // §1.4: a single particle that keeps the step far below everyone
        // else's is dropped; the rates are then those of the reduced set
        if drop_hot(cfg, p, st, out, &k1.diag) {
            y.clone_from(&p.s);
            scratch = Scratch::default();
            k1 = rhs(cfg, p, &mut scratch, timers, debug).rates(st.time, &y)?;
            let _ = p.commit(&k1.derived);
        }
        // §2.9: particles whose h has grown beyond their trigger divide;
        // the rates are then those of the grown set
        if let Some(dv) = &spec.division {
            let done = dv.divide(p, &mut st.growth, &mut st.flows.next_pnum, &cfg.boundaries);
            if done.full && !division_full {
                division_full = true;
                out.notice(&format!(
                    "particle division stopped: nparticles = {} reached",
                    dv.capacity
                ));
            }
            if done.count > 0 {
                y.clone_from(&p.s);
                scratch = Scratch::default();
                k1 = rhs(cfg, p, &mut scratch, timers, debug).rates(st.time, &y)?;
                let _ = p.commit(&k1.derived);
            }
        }
        crate::health::check_step(spec, p, st, report.dt, &k1.diag, out)?;
        out.count_step(p.len());
        timers.start(T::Io);
        let due = Outputs::of(spec, st);
        write_outputs(spec, p, st, out, &due, &k1.diag)?;
        timers.stop();
    }
    Ok(crate::health::Ending::of(spec, st))
}

/// §1.4: drops the particle the hot-particle watch names (the message on
/// the screen, the drop in the run's accounts); true if one was dropped,
/// and the caller's state and rates are then stale.
fn drop_hot(
    cfg: &PhysicsConfig,
    p: &mut Particles,
    st: &mut RunState,
    out: &mut Output,
    diag: &crate::physics::StageDiag,
) -> bool {
    let Some(i) = crate::events::watch_hot(&mut st.drops, diag, &p.pnum) else {
        return false;
    };
    out.notice(&format!(
        "Particle {} is very hot and/or small, DROPPED",
        p.pnum[i]
    ));
    crate::events::drop_particle(&mut st.drops, p, i, cfg.gravity.as_ref());
    true
}

/// Run the loop to its end; a run stopped by an error says so on the screen
/// and in status_final.txt before the error is returned. eos_test (§3.6)
/// finishes after its one step by design.
pub fn run_to_end(
    spec: &RunSpec,
    p: &mut Particles,
    st: &mut RunState,
    out: &mut Output,
    timers: &mut Timers,
    eos_test: bool,
) -> Result<crate::state::Ending, RunError> {
    match run(spec, p, st, out, timers) {
        Ok(_) if eos_test => Ok(crate::state::Ending::Finished),
        Ok(ending) => Ok(ending),
        Err(e) => {
            out.stopped_by_error(spec, st, &e.to_string());
            Err(e)
        }
    }
}

/// The strength view of the committed particle state.
fn strength_view(p: &Particles) -> crate::physics::strength::View<'_> {
    crate::physics::strength::View {
        x: &p.s.x,
        v: &p.s.v,
        h: &p.s.h,
        m: &p.m,
        region: &p.region,
        rho: &p.rho,
        t: &p.t,
        phase: &p.phase,
        flaw: &p.weibull,
    }
}

/// A strength run's bonds at setup (after the initialisation: final
/// positions and smoothing lengths), unless the store has them already (a
/// restart, or bonds a caller attached). Nothing for a run without strength.
pub fn attach_bonds(spec: &RunSpec, p: &mut Particles) -> Result<(), RunError> {
    let cfg = &spec.physics;
    if let Some(sol) = &cfg.solid {
        // the tensor form has no bonds; its state is the particles'
        if sol.quiet_decay && !p.groups.quiet_decay {
            start_quiet_decay(p);
        }
        return Ok(());
    }
    let Some(f) = &cfg.strength else {
        return Ok(());
    };
    if !f.flaws.is_empty() && !p.groups.weibull {
        // the Weibull flaws (§3.12), unless a restart dump brought them
        let w = f.draw_flaws(f.seed, &p.region, &p.pnum);
        p.groups.weibull = true;
        p.weibull = w;
    }
    if f.quiet_decay && p.bonds.is_none() && !p.groups.quiet_decay {
        start_quiet_decay(p);
    }
    let rz = cfg.geometry.is_cylindrical();
    if rz && !p.groups.hoop {
        // the rings' hoop state (physics/strength/rz.rs), unless a restart
        // dump brought it
        p.groups.hoop = true;
        p.r_axis0 = crate::physics::strength::rz::setup_radii(&p.s.x, &p.s.h);
        p.eps_p_hoop = vec![0.0; p.len()];
    }
    if p.bonds.is_none() {
        let view = strength_view(p);
        let b = if rz {
            f.build_bonds_rz(&view, &cfg.kernel)
        } else {
            f.build_bonds(&view, &cfg.kernel)
        }
        .map_err(|e| RunError::Step(e.to_string()))?;
        p.bonds = Some(b);
    }
    strength_diagnostics(spec, p);
    Ok(())
}

/// §2.6: in a yielding strength run the quiet-start correction decays with
/// the plastic distortion (`events::decay_quiet`), where the setup made
/// corrections; a restart dump brings the setup correction and the running
/// strain instead.
fn start_quiet_decay(p: &mut Particles) {
    if p.r0.iter().any(|&f| f != 1.0) {
        p.groups.quiet_decay = true;
        p.r0_setup.clone_from(&p.r0);
        p.qs_strain = vec![0.0; p.len()];
    }
}

/// Fill the strength dump columns (eps, stress, eps_yield; strain_rate and
/// temp_var when on) from the committed state; nothing without strength.
pub fn strength_diagnostics(spec: &RunSpec, p: &mut Particles) {
    let cfg = &spec.physics;
    let (Some(f), Some(b)) = (&cfg.strength, p.bonds.as_ref()) else {
        return;
    };
    let d = if cfg.geometry.is_cylindrical() {
        f.diagnostics_rz(&strength_view(p), b, &cfg.kernel)
    } else {
        f.diagnostics(&strength_view(p), b, &cfg.kernel)
    };
    p.groups.strength = true;
    p.eps = d.eps;
    p.stress = d.stress;
    p.eps_yield = d.eps_yield;
    if f.rate_on {
        p.groups.jc_rate = true;
        p.strain_rate = d.strain_rate;
    }
    if f.temp_on {
        p.groups.jc_temp = true;
        p.temp_var = d.temp_var;
    }
    if !d.nfrac.is_empty() {
        // §3.11: phase −10 marks a separation plane, at least 1 (1D), 2 (2D)
        // or 3 (3D) broken bonds; a display code of the dumps (solid
        // particles only: a fluid keeps its phase), the physics reads the
        // EOS phase of each evaluation
        let least = f.dim as u32;
        let melt = crate::eos::Phase::Melting.code();
        for (ph, &k) in p.phase.iter_mut().zip(&d.nfrac) {
            if k >= least && *ph < melt {
                *ph = crate::physics::strength::FRACTURED_PHASE;
            }
        }
        p.groups.fracture = true;
        p.nfrac = d.nfrac;
    }
}
