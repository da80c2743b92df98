//! Individual (block, power-of-two) time steps, `time_steps = individual`
//! (sphc extension; manual §2.4's one global RKF step stays the default).
//!
//! Kick–drift–kick leapfrog with power-of-two step bins, as in Gadget-2
//! (Springel 2005, MNRAS 364, 1105, §5), SWIFT (Schaller et al. 2024,
//! MNRAS 530, 2378) and Phantom (Price et al. 2018, PASA 35, e031, §2.3):
//! * a top step Δ from one synchronisation point (every particle at the
//!   same time) to the next: the largest particle step, at most 2^levels
//!   times the smallest, clipped to land on the dump and defrost times;
//! * each particle's step is `courant` × its own limit min(h/(c + μ_max),
//!   sqrt(h/|a|)) (the limits `assemble` reduces to the screen's dt_hy and
//!   dt_fl), rounded down to Δ/2^k; at the end of its step a particle may
//!   go to any finer level, or one level coarser where the time is on that
//!   level's grid;
//! * at a substep only the particles whose step ends get density, EOS
//!   rates and forces (`physics::active`): kick v, e, h with the mean of
//!   the old and new rates (KDK: v₁ = v₀ + (a₀ + a₁) τ/2); every particle
//!   drifts x with its half-step velocity v₀ + a₀ τ/2, and a particle that
//!   is not due brings its predicted state v₀ + a₀ (t − t₀), e, h likewise,
//!   and ρ₀ exp(ρ̇₀/ρ₀ (t − t₀)) (ρ̇ the continuity rate the pair loop
//!   carries; the exponential keeps it positive);
//! * the limiter (Saitoh & Makino 2009, ApJ 697, L99): no particle more
//!   than [`LIMITER_LEVELS`] levels coarser than a neighbour; and the
//!   wake-up (Durier & Dalla Vecchia 2012, MNRAS 419, 465): a particle in
//!   the middle of its step whose neighbour has just gone more than that
//!   much finer ends its step at the next point of the allowed level's
//!   grid, its kick then taken over the shortened step.
//!
//! Why not the RKF 2(3) error control of §2.4 per level: Fehlberg's stages
//! sit at c = 1/4 and 27/40 of a step, which are not on the dyadic grid the
//! other levels pass through, so the neighbours of a particle's stage would
//! have to be predicted to off-grid times at every stage (three evaluations
//! per step each needing the whole neighbourhood's prediction), and a
//! rejected step would have to undo its neighbours' kicks. The leapfrog
//! needs one evaluation per step and is time-reversible; its step is the
//! Courant-type criteria alone. The screen's error column reports instead
//! the largest predictor–corrector difference of an update's position,
//! |a₁ − a₀| τ²/4, in units of the particle's h (max over the top step).
//!
//! Exactness: each top step starts from the rates of every particle at a
//! synchronised state; after a dump (and at the start of a run or restart)
//! they are evaluated afresh at the dumped state, so a restart continues
//! bit for bit. Between dumps the next top step starts from the rates of
//! the last substep, where every particle was due (evaluated at the
//! predicted velocities, the KDK rule). Times are integer ticks of
//! Δ/2^levels; every reduction is exact (min, max) or in index order.

use rayon::prelude::*;

use crate::config::{Individual, RunSpec};
use crate::output::Output;
use crate::particles::{Evolved, Particles};
use crate::physics::active::{evaluate_due, Due, Lists};
use crate::physics::{Consts, Evaluation, Neighbourhood, PhysicsConfig};
use crate::sim::{consts, RunError, RunState};
use crate::timers::{Phase as T, Timers};

/// No particle's step more than 2^LIMITER_LEVELS times a neighbour's: the
/// factor 4 of Saitoh & Makino (2009), with which their blast into cold
/// gas stays right.
pub const LIMITER_LEVELS: u32 = 2;

/// What the block steps did over a run (the screen's closing line).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Counts {
    pub top_steps: u64,
    /// Particle updates (density, EOS rates and forces of one particle).
    pub updates: u64,
    /// Particles woken before their step's end.
    pub woken: u64,
    /// Updates whose step wanted a level finer than `time_step_levels`.
    pub capped: u64,
}

/// One top step's outcome.
struct Top {
    dt: f64,
    /// The shortest particle step taken.
    dt_min: f64,
    /// The largest predictor–corrector difference, in units of h.
    error: f64,
    /// The last substep's evaluation: every particle due.
    last: Due,
}

/// The evaluation of every particle of state `y`.
fn all_due(
    cfg: &PhysicsConfig,
    c: Consts,
    t: f64,
    y: &Evolved,
    lists: &mut Lists,
    timers: &mut Timers,
) -> Result<Due, RunError> {
    timers.evaluations += 1;
    let all: Vec<u32> = (0..y.len() as u32).collect();
    // (no predicted density is asked for: every particle sums its density)
    Ok(evaluate_due(
        cfg,
        c,
        t,
        y,
        |_| f64::NAN,
        &all,
        lists,
        timers,
    )?)
}

/// The evaluation as the events and the health checks read it.
fn as_evaluation(d: &Due) -> Evaluation {
    Evaluation {
        derived: d.derived.clone(),
        diag: d.diag,
        ..Default::default()
    }
}

/// The level of a step `dt` under top step `top`: the smallest k with
/// top/2^k ≤ dt, at most `levels`; and whether it had to be capped.
fn level_of(top: f64, levels: u32, dt: f64) -> (u32, bool) {
    let mut k = 0;
    while k < levels && top / (1u64 << k) as f64 > dt {
        k += 1;
    }
    (k, top / (1u64 << k) as f64 > dt)
}

/// The largest level among the neighbours of real particle i (exact pair rule).
fn finest_neighbour(nb: &Neighbourhood, level: &[u32], i: usize) -> u32 {
    let mut k = 0;
    nb.for_each_pair(i, |j, _, _| k = k.max(level[nb.source(j)]));
    k
}

/// Advance `y` (synchronised at t0, with every particle's rates in `start`)
/// by one top step no longer than `limit`.
#[allow(clippy::too_many_arguments)]
fn top_step(
    cfg: &PhysicsConfig,
    ind: &Individual,
    c: Consts,
    y: &mut Evolved,
    start: &Due,
    t0: f64,
    limit: f64,
    lists: &mut Lists,
    timers: &mut Timers,
    counts: &mut Counts,
) -> Result<Top, RunError> {
    let n = y.len();
    let lv = ind.levels;
    let ticks = 1u64 << lv;
    let tf = ticks as f64;
    let (lo, hi) = start
        .dt
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &d| (a.min(d), b.max(d)));
    let (lo, hi) = (ind.courant * lo, ind.courant * hi);
    let top = hi.min(lo * tf).min(limit);
    let mut capped = 0u64;
    let mut level: Vec<u32> = start
        .dt
        .iter()
        .map(|&d| {
            let (k, cap) = level_of(top, lv, ind.courant * d);
            capped += cap as u64;
            k
        })
        .collect();
    // the limiter over the synchronised state, to a fixed point (each sweep
    // from the last one's levels: the same answer for any thread count)
    {
        let nb = lists.neighbourhood(n, &cfg.kernel);
        loop {
            let next: Vec<u32> = (0..n)
                .into_par_iter()
                .with_min_len(crate::fields::MIN_CHUNK)
                .map(|i| {
                    level[i].max(finest_neighbour(&nb, &level, i).saturating_sub(LIMITER_LEVELS))
                })
                .collect();
            if next == level {
                break;
            }
            level = next;
        }
    }
    let mut begin = vec![0u64; n];
    let mut len: Vec<u64> = level.iter().map(|&k| ticks >> k).collect();
    let (mut v0, mut e0, mut h0) = (y.v.clone(), y.e.clone(), y.h.clone());
    let mut rho0 = start.derived.rho.clone();
    let (mut a, mut de, mut dh, mut drho) = (
        start.dv.clone(),
        start.de.clone(),
        start.dh.clone(),
        start.drho.clone(),
    );
    let mut work = y.clone();
    let mut tick = 0u64;
    let (mut error, mut dt_min) = (0.0f64, f64::INFINITY);
    let real = |k: u64| top * (k as f64 / tf);
    loop {
        let next = (0..n).map(|i| begin[i] + len[i]).min().unwrap_or(ticks);
        // drift every particle with its half-step velocity
        let dtau = real(next - tick);
        work.x
            .par_iter_mut()
            .enumerate()
            .with_min_len(crate::fields::MIN_CHUNK)
            .for_each(|(i, x)| *x += (v0[i] + a[i] * (0.5 * real(len[i]))) * dtau);
        tick = next;
        let t = if tick == ticks {
            t0 + top
        } else {
            t0 + real(tick)
        };
        // the predicted state of every particle at t (the density only of
        // those the due sums read: `evaluate_due` asks for it)
        work.v
            .par_iter_mut()
            .zip(work.e.par_iter_mut())
            .zip(work.h.par_iter_mut())
            .enumerate()
            .with_min_len(crate::fields::MIN_CHUNK)
            .for_each(|(i, ((v, e), h))| {
                let el = real(tick - begin[i]);
                *v = v0[i] + a[i] * el;
                *e = e0[i] + de[i] * el;
                *h = h0[i] + dh[i] * el;
            });
        let rho_pred = |i: usize| {
            let el = real(tick - begin[i]);
            rho0[i] * (drho[i] / rho0[i] * el).exp()
        };
        let due: Vec<u32> = (0..n as u32)
            .filter(|&i| begin[i as usize] + len[i as usize] == tick)
            .collect();
        timers.evaluations += 1;
        let ev = evaluate_due(cfg, c, t, &work, rho_pred, &due, lists, timers)?;
        timers.start(T::Step);
        // kick the due particles with the mean of their old and new rates
        for (k, &i) in due.iter().enumerate() {
            let i = i as usize;
            let tau = real(len[i]);
            dt_min = dt_min.min(tau);
            let half = 0.5 * tau;
            v0[i] += (a[i] + ev.dv[k]) * half;
            e0[i] += (de[i] + ev.de[k]) * half;
            h0[i] += (dh[i] + ev.dh[k]) * half;
            error = error.max((ev.dv[k] - a[i]).norm() * tau * tau / (4.0 * h0[i]));
            rho0[i] = ev.rho[k];
            a[i] = ev.dv[k];
            de[i] = ev.de[k];
            dh[i] = ev.dh[k];
            drho[i] = ev.drho[k];
            begin[i] = tick;
        }
        counts.updates += due.len() as u64;
        if tick == ticks {
            // every particle is due at the top step's end
            debug_assert_eq!(due.len(), n);
            y.x.clone_from(&work.x);
            y.v = v0;
            y.e = e0;
            y.h = h0;
            counts.capped += capped;
            return Ok(Top {
                dt: top,
                dt_min,
                error,
                last: ev,
            });
        }
        // the due particles' next levels: finer freely, one coarser where
        // the time is on that level's grid, never more than the limiter's
        // levels coarser than a neighbour
        let nb = lists.neighbourhood(n, &cfg.kernel);
        let chosen: Vec<(u32, bool)> = due
            .par_iter()
            .zip(ev.dt.par_iter())
            .with_min_len(crate::fields::MIN_CHUNK)
            .map(|(&i, &d)| {
                let i = i as usize;
                let (want, cap) = level_of(top, lv, ind.courant * d);
                let old = level[i];
                let mut k = if want >= old {
                    want
                } else if tick.is_multiple_of(ticks >> (old - 1)) {
                    old - 1
                } else {
                    old
                };
                k = k.max(finest_neighbour(&nb, &level, i).saturating_sub(LIMITER_LEVELS));
                (k, cap)
            })
            .collect();
        for (&i, &(k, cap)) in due.iter().zip(&chosen) {
            level[i as usize] = k;
            len[i as usize] = ticks >> k;
            capped += cap as u64;
        }
        // the wake-up, in index order: a neighbour more than the limiter's
        // levels coarser ends its step at the next point of the allowed grid
        for &i in &due {
            let ki = level[i as usize];
            if ki <= LIMITER_LEVELS {
                continue;
            }
            let kq = ki - LIMITER_LEVELS;
            nb.for_each_pair(i as usize, |j, _, _| {
                let q = nb.source(j);
                if level[q] >= kq {
                    return;
                }
                let w = ticks >> kq;
                if begin[q] == tick {
                    // due now as well: its new step starts here
                    len[q] = w;
                } else {
                    let end = begin[q] + ((tick - begin[q]) / w + 1) * w;
                    debug_assert!(end <= begin[q] + len[q]);
                    len[q] = end - begin[q];
                    counts.woken += 1;
                }
                level[q] = kq;
            });
        }
    }
}

/// The run loop of `time_steps = individual` (sim::run's, with top steps
/// in place of RKF steps): from an initialised state to max_time or
/// max_steps (counted in top steps).
pub fn run(
    spec: &RunSpec,
    ind: &Individual,
    p: &mut Particles,
    st: &mut RunState,
    out: &mut Output,
    timers: &mut Timers,
) -> Result<crate::health::Ending, RunError> {
    let cfg = &spec.physics;
    let mut y = p.s.clone();
    let mut lists = Lists::default();
    let mut counts = Counts::default();
    // the rates of the starting state, as after a dump of an uninterrupted run
    let mut start = all_due(cfg, consts(p), st.time, &y, &mut lists, timers)?;
    let _ = p.commit(&start.derived);
    let mut progress = crate::progress::Progress::new(spec.screen, spec.max_time, st.time, st.step);
    while st.time < spec.max_time * (1.0 - 1e-12) && st.step < spec.max_steps {
        progress.tick(st.time, st.step);
        let t_next_dump = crate::sim::next_stop(spec, st);
        timers.start(T::Step);
        let updates_before = counts.updates;
        let top = top_step(
            cfg,
            ind,
            consts(p),
            &mut y,
            &start,
            st.time,
            t_next_dump - st.time,
            &mut lists,
            timers,
            &mut counts,
        )?;
        timers.start(T::Step);
        counts.top_steps += 1;
        crate::sim::end_step(spec, st, top.dt, t_next_dump, top.error, ind.courant);
        // the screen's DT and the history's dt: the top step just taken
        st.stepper.dt = top.dt;
        let happened = crate::events::after_step(
            spec,
            p,
            &mut y,
            &as_evaluation(&top.last),
            st.time,
            &mut st.flows,
        );
        if happened.reordered {
            y.clone_from(&p.s);
            lists = Lists::default();
        }
        let due = crate::sim::Outputs::of(spec, st);
        start = if happened.stale || due.restart || due.plot || due.finished {
            // the rates of the synchronised state, as a restart from it sees them
            let s = all_due(cfg, consts(p), st.time, &y, &mut lists, timers)?;
            let _ = p.commit(&s.derived);
            s
        } else {
            top.last
        };
        // §1.4: a single particle that keeps the step far below everyone
        // else's is dropped; the rates are then those of the reduced set
        if super::drop_hot(cfg, p, st, out, &start.diag) {
            y.clone_from(&p.s);
            lists = Lists::default();
            start = all_due(cfg, consts(p), st.time, &y, &mut lists, timers)?;
            let _ = p.commit(&start.derived);
        }
        crate::health::check_step(spec, p, st, top.dt_min, &start.diag, out)?;
        out.count_step((counts.updates - updates_before) as usize);
        timers.start(T::Io);
        crate::sim::write_outputs(spec, p, st, out, &due, &start.diag)?;
        timers.stop();
    }
    let per = counts.updates as f64 / p.len().max(1) as f64;
    out.notice(&format!(
        "individual time steps: {} top steps, {} particle updates ({} per particle), {} woken, {} capped at level {}",
        counts.top_steps,
        counts.updates,
        crate::fmt::fmt_e(per, 4),
        counts.woken,
        counts.capped,
        ind.levels
    ));
    Ok(crate::health::Ending::of(spec, st))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_round_down_to_powers_of_two() {
        assert_eq!(level_of(1.0, 10, 1.0), (0, false));
        assert_eq!(level_of(1.0, 10, 0.99), (1, false));
        assert_eq!(level_of(1.0, 10, 0.5), (1, false));
        assert_eq!(level_of(1.0, 10, 0.3), (2, false));
        assert_eq!(level_of(1.0, 3, 0.01), (3, true));
    }
}
