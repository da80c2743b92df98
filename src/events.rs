//! Events between steps: the one place, run in a fixed order after each
//! accepted step, for whatever changes the particle set or the committed
//! state.
//!
//! 0. drive (§2.10, `frozen_velocity`): the particles of a driven frozen
//!    region take their table's velocity for the time reached (steps land
//!    on the table's times); the kinetic energy a jump adds is the
//!    constraint's work;
//! 1. wall crossings: a particle beyond a wall is acted on by that boundary
//!    (`reflect`: bounced back);
//! 2. commit of the trial state the last evaluation proposed (EOS history,
//!    per-bond state), which reports whether anything changed;
//! 3. quiet-start decay and release (§2.6): in a yielding strength run the
//!    density correction of a particle decays with its plastic distortion,
//!    linearly to none at 10 % strain ([`decay_quiet`]); a particle that
//!    melts or vaporizes loses it for good;
//! 4. defrost (§2.10): the particles of a frozen region whose defrost time
//!    has come are freed (the run's steps land on that time);
//! 5. hot-particle drop (§1.4, [`watch_hot`], called by the run loop with
//!    the step's diagnostics): a particle whose hydro step stays below a
//!    tenth of every other's for five accepted steps is removed.
//!
//! 2b. boundary zones and removals (§2.7, [`zones`]): particles whose
//!    crossing a boundary reports as removed go; a particle crossing an
//!    `outflow` plane joins its buffer and goes once past it; an `inflow`
//!    buffer particle reaching its plane is freed and replaced upstream by
//!    a copy with a new number. What enters and leaves is accounted in
//!    `RunState::flows`.
//!
//! The run loop applies particle division (§2.9, `crate::division`) after
//! the drop; later events go here too,
//! each reporting the same two facts:
//! whether the particle order changed (neighbour lists and the stepper's
//! state must then be rebuilt from the store) and whether the rates of the
//! first-same-as-last stage are stale (then they are evaluated again, so that
//! the next step depends only on the committed state, exactly as after a
//! restart).

use crate::boundary::{Crossing, Zone};
use crate::config::RunSpec;
use crate::particles::{Evolved, Particles, Vec3, FREE, INFLOW, OUTFLOW};
use crate::physics::Evaluation;
use crate::state::{Drops, Flows, HOT_RATIO, HOT_STEPS};

/// What the events of one step did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Outcome {
    /// Particles were added, removed or reordered.
    pub reordered: bool,
    /// Something the rates depend on changed: evaluate them again.
    pub stale: bool,
}

/// Run the events after an accepted step to state `y` at time `t` with
/// rates `ev`; on return the store holds the committed state (`y` included).
pub fn after_step(
    spec: &RunSpec,
    p: &mut Particles,
    y: &mut Evolved,
    ev: &Evaluation,
    t: f64,
    flows: &mut Flows,
) -> Outcome {
    let driven = drive(&spec.region_drive, &p.frozen, &p.region, &p.m, y, t, true);
    let crossings = spec.physics.boundaries.act_on_crossings(&mut y.x, &mut y.v);
    let crossed = !crossings.is_empty();
    p.s.clone_from(y);
    let mut committed = p.commit(&ev.derived);
    if let (Some(bonds), Some(trial)) = (p.bonds.as_mut(), ev.bonds.as_ref()) {
        committed |= bonds.commit(trial);
    }
    if let (true, Some(h)) = (p.groups.hoop, ev.hoop.as_ref()) {
        committed |= !crate::fields::same_bits(&p.eps_p_hoop, h);
        p.eps_p_hoop.clone_from(h);
    }
    let reordered = zones(spec, p, &crossings, flows);
    let decayed = decay_quiet(p, &ev.strain);
    let released = release_quiet(spec, p);
    let thawed = p.defrost(&spec.region_frozen, t);
    Outcome {
        reordered,
        stale: reordered || crossed || committed || decayed || released || thawed || driven,
    }
}

/// The energy particle `i` takes with it: kinetic + thermal (+ potential
/// with gravity) − the work its constraint had done (which leaves the
/// work total with it).
fn energy_of(p: &Particles, i: usize, gravity: Option<&crate::physics::gravity::Gravity>) -> f64 {
    let m = p.m[i];
    let mut e = m * (0.5 * p.s.v[i].norm_squared() + p.s.e[i]);
    if let Some(g) = gravity {
        e += m * g.potential(&p.s.x[i]);
    }
    if !p.s.work.is_empty() {
        e -= p.s.work[i];
    }
    e
}

/// The boundary zones and removals of §2.7 after a step (see the module
/// documentation, 2b); `crossings` are the crossings the ghost boundaries
/// reported. True if particles were added or removed. Nothing (not even a
/// pass over the particles) for a run without zones or removals.
pub fn zones(
    spec: &RunSpec,
    p: &mut Particles,
    crossings: &[(usize, Crossing)],
    flows: &mut Flows,
) -> bool {
    let zones = spec.physics.boundaries.zones();
    let removals = crossings.iter().any(|c| c.1.removes());
    if zones.is_empty() && !removals {
        return false;
    }
    let n = p.len();
    let mut gone = vec![false; n];
    // the flow work a particle vented through an open face takes with it
    let mut vented = Vec::new();
    for &(i, c) in crossings {
        if c.removes() {
            gone[i] = true;
        }
        if c == Crossing::Vented && !vented.contains(&i) {
            vented.push(i);
        }
    }
    let mut from: Vec<u32> = Vec::new();
    let mut shifts: Vec<Vec3> = Vec::new();
    for (z, b) in &zones {
        for (i, g) in gone.iter_mut().enumerate() {
            let d = b.distance(&p.s.x[i]);
            match (z, p.frozen[i]) {
                // out through the plane: into the buffer, then gone past it
                (Zone::Outflow(_), FREE) if d < 0.0 => p.frozen[i] = OUTFLOW,
                (Zone::Outflow(o), OUTFLOW) if d < -o.depth => *g = true,
                // in through the plane: freed, and its copy fills the buffer
                (Zone::Inflow(_), INFLOW) if d >= 0.0 => {
                    p.frozen[i] = FREE;
                    from.push(i as u32);
                    shifts.push(z.depth().1);
                }
                // back out through an inflow plane: it leaves
                (Zone::Inflow(_), FREE) if d < 0.0 => *g = true,
                _ => {}
            }
        }
    }
    let gravity = spec.physics.gravity.as_ref();
    for (i, _) in gone.iter().enumerate().filter(|g| *g.1) {
        flows.removed += 1;
        flows.mass_out += p.m[i];
        flows.energy_out += energy_of(p, i, gravity);
        flows.mom_out += p.m[i] * p.s.v[i];
    }
    for i in vented {
        flows.energy_out += p.m[i] * p.p[i] / p.rho[i];
    }
    p.append_copies(&from);
    for (k, shift) in shifts.iter().enumerate() {
        let j = n + k;
        p.s.x[j] += shift;
        p.frozen[j] = INFLOW;
        p.s.work[j] = 0.0;
        p.pnum[j] = flows.next_pnum;
        flows.next_pnum += 1;
        flows.injected += 1;
        flows.mass_in += p.m[j];
        flows.energy_in += energy_of(p, j, gravity);
        flows.mom_in += p.m[j] * p.s.v[j];
    }
    let any_gone = gone.iter().any(|&g| g);
    if any_gone {
        gone.resize(p.len(), false);
        let keep: Vec<bool> = gone.iter().map(|&g| !g).collect();
        p.retain(&keep);
    }
    any_gone || !from.is_empty()
}

/// Fill each zone's buffer at setup (§2.7, `boundary::inflow`,
/// `boundary::outflow`): the particles within a depth inside its plane are
/// copied one depth beyond it, held at their state (the zone's mobility
/// code), numbered on from the setup's largest. Nothing without a zone.
pub fn fill_zones(spec: &RunSpec, p: &mut Particles) {
    for (z, b) in spec.physics.boundaries.zones() {
        let (depth, shift) = z.depth();
        let n = p.len();
        let from: Vec<u32> = (0..n)
            .filter(|&i| {
                let d = b.distance(&p.s.x[i]);
                p.frozen[i] == FREE && (0.0..depth).contains(&d)
            })
            .map(|i| i as u32)
            .collect();
        let next = p.pnum.iter().copied().max().unwrap_or(0) + 1;
        p.append_copies(&from);
        for k in 0..from.len() {
            let j = n + k;
            p.s.x[j] += shift;
            p.frozen[j] = z.code();
            p.s.work[j] = 0.0;
            p.pnum[j] = next + k as u64;
        }
    }
}

/// The hot-particle test of §1.4 after an accepted step whose end state has
/// the diagnostics `d`: the particle setting the hydro step is watched
/// while its step is below [`HOT_RATIO`] of every other particle's; after
/// [`HOT_STEPS`] accepted steps in a row it is the index to drop. A run of
/// a single particle has nothing to compare with and drops nothing.
pub fn watch_hot(w: &mut Drops, d: &crate::physics::StageDiag, pnum: &[u64]) -> Option<usize> {
    let hot = d.dt_hy2.is_finite() && d.dt_hy < HOT_RATIO * d.dt_hy2;
    if !hot {
        w.watch_pnum = 0;
        w.watch_steps = 0;
        return None;
    }
    let q = pnum[d.i_hy];
    if q == w.watch_pnum {
        w.watch_steps += 1;
    } else {
        w.watch_pnum = q;
        w.watch_steps = 1;
    }
    (w.watch_steps >= HOT_STEPS).then_some(d.i_hy)
}

/// Drop particle `i` (§1.4): its mass and its energy less its constraint's
/// work (with `gravity`, its potential energy too) are added to `w`, the
/// watch is reset, and the store keeps every other particle in order (the
/// bonds follow). The caller rebuilds what depends on the particle order.
pub fn drop_particle(
    w: &mut Drops,
    p: &mut Particles,
    i: usize,
    gravity: Option<&crate::physics::gravity::Gravity>,
) {
    let m = p.m[i];
    let e = energy_of(p, i, gravity);
    w.count += 1;
    w.mass += m;
    w.energy += e;
    w.watch_pnum = 0;
    w.watch_steps = 0;
    let keep: Vec<bool> = (0..p.len()).map(|k| k != i).collect();
    p.retain(&keep);
}

/// The velocity of a driven frozen region at time t (§2.10): the V of the
/// last table entry at or before t (to one part in 1e12), None before the
/// first (the particle keeps its own). Piecewise constant.
pub fn drive_velocity(table: &[(f64, Vec3)], t: f64) -> Option<Vec3> {
    table
        .iter()
        .take_while(|(at, _)| t >= at * (1.0 - 1e-12))
        .last()
        .map(|e| e.1)
}

/// Set the velocity of every frozen particle of a driven region to its
/// table's value at t; with `count_work`, the kinetic energy that adds is
/// the constraint's work (Echeck). True if any velocity changed. Nothing
/// without a driven region.
pub fn drive(
    tables: &[Vec<(f64, Vec3)>],
    frozen: &[u8],
    region: &[u32],
    m: &[f64],
    y: &mut Evolved,
    t: f64,
    count_work: bool,
) -> bool {
    if tables.iter().all(|tb| tb.is_empty()) {
        return false;
    }
    let mut changed = false;
    for i in 0..frozen.len() {
        if frozen[i] != crate::particles::FROZEN {
            continue;
        }
        let Some(v) = drive_velocity(&tables[region[i] as usize], t) else {
            continue;
        };
        if v != y.v[i] {
            if count_work {
                y.work[i] += 0.5 * m[i] * (v.norm_squared() - y.v[i].norm_squared());
            }
            y.v[i] = v;
            changed = true;
        }
    }
    changed
}

/// The distortion at which the quiet-start correction is gone (§2.6: "the
/// corrections set to zero if the particle's strain reaches 10%").
pub const QUIET_DECAY_STRAIN: f64 = 0.1;

/// The quiet-start correction of a particle whose setup correction is
/// `r0_setup` and whose distortion has reached `strain` (its running
/// maximum): linear from `r0_setup` at 0 to exactly 1 at
/// [`QUIET_DECAY_STRAIN`] and beyond (docs/physics.md, "Quiet start").
pub fn quiet_correction(r0_setup: f64, strain: f64) -> f64 {
    if strain >= QUIET_DECAY_STRAIN {
        1.0
    } else {
        1.0 + (r0_setup - 1.0) * (1.0 - strain / QUIET_DECAY_STRAIN)
    }
}

/// Quiet start decays with distortion (§2.6) in a yielding strength run:
/// each particle's running maximum of its plastic distortion takes in
/// `strain` (the accepted state's, from the strength family; empty:
/// nothing to do) and
/// its correction r0 follows [`quiet_correction`]. Monotone: the running
/// maximum never decreases, so a correction never comes back. True if any
/// r0 changed.
pub fn decay_quiet(p: &mut Particles, strain: &[f64]) -> bool {
    if !p.groups.quiet_decay || strain.is_empty() {
        return false;
    }
    let mut changed = false;
    for (i, &eps) in strain.iter().enumerate() {
        if p.r0_setup[i] == 1.0 || eps <= p.qs_strain[i] {
            continue;
        }
        p.qs_strain[i] = eps;
        let r0 = quiet_correction(p.r0_setup[i], eps);
        if r0 != p.r0[i] {
            p.r0[i] = r0;
            changed = true;
        }
    }
    changed
}

/// Quiet start ends for a particle that melts or vaporizes (§2.6): its
/// correction is set to 1 for good (with its setup value, so that the
/// decay of a strength run cannot bring it back). True if any changed.
pub fn release_quiet(spec: &RunSpec, p: &mut Particles) -> bool {
    let Some(limit) = spec.quiet else {
        return false;
    };
    let decay = p.groups.quiet_decay;
    let mut changed = false;
    for i in 0..p.len() {
        if p.r0[i] != 1.0 && p.phase[i] >= limit {
            p.r0[i] = 1.0;
            if decay {
                p.r0_setup[i] = 1.0;
            }
            changed = true;
        }
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A setup correction at a free-surface edge (§2.6: "about 10%") and
    /// one at a corner ("could be 30%").
    const SETUP: [f64; 2] = [1.1, 1.3];

    #[test]
    fn quiet_correction_is_gone_at_ten_percent_and_halfway_at_five() {
        for r in SETUP {
            assert_eq!(quiet_correction(r, 0.0), r);
            assert_eq!(quiet_correction(r, QUIET_DECAY_STRAIN), 1.0);
            assert_eq!(quiet_correction(r, 0.37), 1.0);
            let half = quiet_correction(r, 0.05);
            assert!(
                (half - (1.0 + 0.5 * (r - 1.0))).abs() <= 4.0 * f64::EPSILON,
                "{half} at 5 % for {r}"
            );
            // monotone between: more strain, less correction
            let mut last = r;
            for k in 1..=20 {
                let now = quiet_correction(r, 0.005 * k as f64);
                assert!(now < last, "not decreasing at {k}");
                last = now;
            }
        }
    }

    #[test]
    fn decay_keeps_the_running_maximum() {
        let mut p = Particles::default();
        for _ in 0..3 {
            p.push(Vec3::zeros(), Vec3::zeros(), 1.0, 1.0, 1.0, 300.0, 0, 0);
        }
        p.groups.quiet_decay = true;
        p.r0_setup = vec![1.2, 1.2, 1.0];
        p.r0 = p.r0_setup.clone();
        p.qs_strain = vec![0.0; 3];
        assert!(decay_quiet(&mut p, &[0.05, 0.2, 0.5]));
        assert!((p.r0[0] - 1.1).abs() < 1e-15);
        assert_eq!(p.r0[1], 1.0);
        assert_eq!(p.r0[2], 1.0);
        assert_eq!(p.qs_strain[2], 0.0, "no correction: nothing to track");
        // the strain falls back: the correction does not come back
        assert!(!decay_quiet(&mut p, &[0.01, 0.0, 0.0]));
        assert!((p.r0[0] - 1.1).abs() < 1e-15);
        assert_eq!(p.qs_strain, vec![0.05, 0.2, 0.0]);
        // an empty strain (no corrections left): nothing
        assert!(!decay_quiet(&mut p, &[]));
    }
}
