//! The breaking wave of §4.6 (inputs/wave1.inp), reduced: at a coarse
//! spacing for 0.3 s. Checked: the frozen nylon beach does not move (its
//! particles keep their setup positions exactly), no water enters the
//! beach (every water particle stays above the staircase's surface), and
//! the energy check including gravity stays bounded (|E − E0| against
//! the potential energy the slug releases).
use crate::common::runs::run_deck;

/// The test's spacing, cm (the deck's 20 cm, coarsened).
const DX: f64 = 50.0;
/// The deck's beach: toe, step width and rise, berm height (cm).
const TOE: f64 = 800.0;
const STEP_W: f64 = 125.0;
const STEP_H: f64 = 25.0;
const BERM: f64 = 300.0;
/// A water particle may sit as close to the beach's surface as a lattice
/// particle of its own block does (half a spacing above it) less a
/// quarter spacing of compression under the bore.
const PENETRATION: f64 = 0.25 * DX;
/// |E − E0| over the run, as a fraction of the potential energy released
/// (PE0 − PE). Measured 0.29 at this coarse spacing (the slug is six
/// particles tall; most of the loss is in the first 0.2 s, as at full
/// size), 0.058 at the deck's 20 cm over 2 s (docs/validation.md).
const ENERGY_MAX: f64 = 0.4;

/// The beach's surface height at x.
fn beach(x: f64) -> f64 {
    if x < TOE {
        0.0
    } else {
        (STEP_H * (((x - TOE) / STEP_W).floor() + 1.0)).min(BERM)
    }
}

#[test]
fn the_wave_runs_onto_a_frozen_beach_it_cannot_enter() {
    let run = run_deck(
        "wave1.inp",
        &[
            ("dx = 20", &format!("dx = {DX}")),
            ("max_time = 2.0", "max_time = 0.3"),
            ("restart_dumps = 4", "restart_dumps = 3"),
        ],
        "wave1",
    );
    let dumps = run.dumps();
    let beach_region = 2; // the deck's third region
    let d0 = &dumps[0];
    let frozen0: Vec<_> = (0..d0.particles.len())
        .filter(|&i| d0.particles.region[i] == beach_region)
        .map(|i| (d0.particles.pnum[i], d0.particles.s.x[i]))
        .collect();
    assert!(!frozen0.is_empty());
    let mut deepest = f64::INFINITY;
    for d in &dumps {
        let p = &d.particles;
        let frozen: Vec<_> = (0..p.len())
            .filter(|&i| p.region[i] == beach_region)
            .map(|i| (p.pnum[i], p.s.x[i]))
            .collect();
        assert_eq!(frozen, frozen0, "the frozen beach moved");
        for i in (0..p.len()).filter(|&i| p.region[i] != beach_region) {
            let (x, y) = (p.s.x[i].x, p.s.x[i].y);
            deepest = deepest.min(y - beach(x));
        }
    }
    println!("lowest water particle above the beach surface: {deepest:.1} cm");
    assert!(
        deepest >= -PENETRATION,
        "water {deepest} cm inside the beach"
    );
    let e = run.column("E");
    let pe = run.column("PE");
    let released = pe[0] - pe.iter().cloned().fold(f64::INFINITY, f64::min);
    let drift = e.iter().map(|x| (x - e[0]).abs()).fold(0.0, f64::max);
    println!("|E - E0| max {drift:.3e} erg, potential energy released {released:.3e} erg");
    assert!(released > 0.0, "the slug must fall");
    assert!(drift <= ENERGY_MAX * released, "energy drift {drift:e}");
}
