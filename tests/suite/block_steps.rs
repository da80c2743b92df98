//! Individual (block, power-of-two) time steps, `time_steps = individual`
//! (src/block.rs, src/physics/active.rs), against truths:
//! * an evaluation with every particle due gives exactly (bit for bit) the
//!   global evaluation's rates, derived fields and step limits;
//! * the §4.1 shock tube (inputs/shock.inp) against the exact Riemann
//!   solution, within a stated factor of the global step's L1 error; mass
//!   exact, energy to the step error;
//! * a 3D Sedov blast (a reduced inputs/sedov3d.inp) against the
//!   Sedov–Taylor radius, energy conserved to a stated bound;
//! * a uniform gas at rest between reflecting walls stays at rest;
//! * a restart from a middle dump continues bit for bit; 1 and 2 threads
//!   write the same bytes; `time_steps = global` written out changes no
//!   byte; the unsupported combinations are refused with their deck line.

use crate::common;

use common::runs::{edited_deck, inputs, TempDir};
use sphc::config::{spec_from_problem, RunSpec, ScreenMode};
use sphc::particles::{Particles, Vec3};
use sphc::physics::active::evaluate_due;
use sphc::physics::{evaluate, Scratch};
use sphc::timers::Timers;

/// The spec and the initialised particles of a deck text.
fn state(text: &str, name: &str) -> (RunSpec, Particles) {
    let pr = sphc::problem::load_str(text, name, Some(&inputs())).unwrap_or_else(|e| panic!("{e}"));
    let (mut p, _) = sphc::setup::make_particles(&pr).unwrap_or_else(|e| panic!("{e}"));
    let dir = TempDir::new("block-state");
    let spec =
        spec_from_problem(&pr, &p, dir.path(), ScreenMode::Quiet).unwrap_or_else(|e| panic!("{e}"));
    sphc::sim::initialise(&spec, &mut p, &mut Timers::new()).unwrap_or_else(|e| panic!("{e}"));
    (spec, p)
}

/// Bits of a vector field, for exact comparisons.
fn bits3(v: &[Vec3]) -> Vec<[u64; 3]> {
    v.iter()
        .map(|x| [x.x.to_bits(), x.y.to_bits(), x.z.to_bits()])
        .collect()
}
fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Every particle due: the rates, derived fields and limits of `evaluate`.
fn all_due_is_the_global_evaluation(deck: &str, edits: &[(&str, &str)]) {
    let (spec, mut p) = state(&edited_deck(deck, edits), deck);
    // a velocity field that compresses and shears, so the viscosity and
    // the h rate are not zero
    for (i, v) in p.s.v.iter_mut().enumerate() {
        let k = i as f64;
        *v = Vec3::new(
            3e4 * (0.37 * k).sin(),
            2e4 * (0.11 * k).cos(),
            1e4 * (0.05 * k).sin(),
        );
        if spec.physics.dim() < 3 {
            v.z = 0.0;
        }
        if spec.physics.dim() < 2 {
            v.y = 0.0;
        }
    }
    let c = sphc::sim::consts(&p);
    let global = evaluate(
        &spec.physics,
        c,
        0.0,
        &p.s,
        &mut Scratch::default(),
        &mut Timers::new(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let all: Vec<u32> = (0..p.len() as u32).collect();
    // the predicted densities are never read with every particle due
    let junk = vec![f64::NAN; p.len()];
    let due = evaluate_due(
        &spec.physics,
        c,
        0.0,
        &p.s,
        &junk,
        &all,
        &mut Scratch::default(),
        &mut Timers::new(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let (g, d) = (&global, &due);
    assert!(
        g.diag.visc_max > 0.0,
        "{deck}: the test state has viscosity"
    );
    assert_eq!(bits3(&g.rates.dv), bits3(&d.dv), "{deck}: dv/dt");
    assert_eq!(bits(&g.rates.de), bits(&d.de), "{deck}: de/dt");
    assert_eq!(bits(&g.rates.dh), bits(&d.dh), "{deck}: dh/dt");
    let minus: Vec<f64> = d.drho.iter().map(|x| -x).collect();
    assert_eq!(bits(&g.derived.rhodelv), bits(&minus), "{deck}: ρ∇·v");
    for (name, a, b) in [
        ("rho", &g.derived.rho, &d.derived.rho),
        ("p", &g.derived.p, &d.derived.p),
        ("cs", &g.derived.cs, &d.derived.cs),
        ("art_visc", &g.derived.art_visc, &d.derived.art_visc),
        ("rhodelv", &g.derived.rhodelv, &d.derived.rhodelv),
    ] {
        assert_eq!(bits(a), bits(b), "{deck}: derived {name}");
    }
    assert_eq!(
        bits3(&g.derived.a),
        bits3(&d.derived.a),
        "{deck}: derived a"
    );
    assert_eq!(g.diag, d.diag, "{deck}: step limits");
    // each particle's limit is its own h/(c + μ) or sqrt(h/|a|), and the
    // smallest of them is the global physics step
    let least = d.dt.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(
        least,
        g.diag.dt_hy.min(g.diag.dt_fl),
        "{deck}: smallest limit"
    );
}

#[test]
fn all_due_evaluation_is_the_global_one_1d_2d_3d() {
    all_due_is_the_global_evaluation("shock.inp", &[]);
    all_due_is_the_global_evaluation("sod2d.inp", &[]);
    all_due_is_the_global_evaluation(
        "sedov3d.inp",
        &[("do_shell 0.02 0.24", "do_shell 0.02 0.08")],
    );
}
