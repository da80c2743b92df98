//! The `soft_reflect` boundary (manual §2.7, src/boundary/soft_reflect.rs)
//! against truths: a uniform flow parallel to the face stays uniform to
//! round-off with nothing removed (the translated layer continues the
//! lattice); a flow into the face leaves through it where a reflect wall
//! stops it dead (the mass in the tube and the density perturbation,
//! measured against the inflow state); and in the §2.7 wind tunnel
//! (inputs/tunnel.inp, reduced) the bow wave disturbs the gas at the side
//! walls less than with reflect walls.
use crate::common::runs::{run_deck, Run, TempDir};
use sphc::dump::LoadedDump;
use sphc::output::ScreenMode;

/// A uniform state must stay uniform to round-off: the layer is the
/// lattice translated by whole spacings.
const UNIFORM_TOL: f64 = 1e-9;
/// The deck's gas: 1 g/cc, 300 K, gamma 5/3, mu 1 (sound speed 2.04e5 cm/s).
const RHO0: f64 = 1.0;
/// Flow speed into the face: half the sound speed.
const U: f64 = 1e5;
/// Of what entered the tube through the inflow face over the run, the
/// least fraction that must have left the tube through a soft_reflect
/// face (measured 0.72; a reflect wall lets none out at its face: what
/// leaves, 0.40, goes back out through the inflow face behind the shock). Not all of it: the
/// zeroth-order layer decelerates the flow at the face (docs/physics.md).
const LEFT_MIN: f64 = 0.6;
/// The largest |ρ/ρ0 − 1| in the tube with a soft_reflect face (measured
/// 0.48, the density blip of a particle between its crossing and its
/// removal; a reflect wall sends back a shock of 2.1).
const PILE_UP_MAX: f64 = 0.6;

fn run(text: &str, tag: &str) -> Vec<LoadedDump> {
    let dir = TempDir::new(tag);
    let pr = sphc::problem::load_str(text, "soft.inp", None).unwrap_or_else(|e| panic!("{e}"));
    sphc::driver::run_problem(&pr, dir.path(), ScreenMode::Quiet, false)
        .unwrap_or_else(|e| panic!("{e}"));
    Run { dir }.dumps()
}

#[test]
fn a_flow_parallel_to_the_face_stays_uniform() {
    let text = format!(
        "problem_title \"slide\"\n dimension = 2\n dx = 0.05\n max_time = 2e-6\n\
         restart_dumps = 2\n hist_dumps = 2\n\
         boundary xmin periodic\nboundary xmax periodic\nper_offset xmin 1\nper_offset xmax -1\n\
         boundary ymin soft_reflect\nboundary ymax soft_reflect\n\
         set_region \"gas\"\n material pg\n eos pg\n gamma = 5/3\n mu = 1\n density = {RHO0}\n\
         temp = 300\n velocity {U:e} 0\nend_region\nbegin_region \"gas\"\n do_block 1 0.5\n origin 0 0\n"
    );
    let dumps = run(&text, "soft-slide");
    let n0 = dumps[0].particles.len();
    let rho0 = dumps[0].particles.rho[0];
    let mut worst = 0.0f64;
    for d in &dumps {
        let p = &d.particles;
        assert_eq!(
            p.len(),
            n0,
            "no particle leaves through a face it slides along"
        );
        for i in 0..p.len() {
            worst = worst
                .max((p.rho[i] / rho0 - 1.0).abs())
                .max((p.s.v[i].x / U - 1.0).abs())
                .max((p.s.v[i].y / U).abs());
        }
    }
    println!("uniform flow along soft_reflect faces: worst relative change {worst:.2e}");
    assert!(worst <= UNIFORM_TOL, "the flow changed by {worst:e}");
}

fn tube(right: &str) -> Vec<LoadedDump> {
    let text = format!(
        "problem_title \"out\"\n dimension = 1\n dx = 1/200\n h_inp = 1.5\n max_time = 1e-5\n\
         restart_dumps = 4\n hist_dumps = 4\n boundary xmin inflow\nboundary xmax {right}\n\
         set_region \"gas\"\n material pg\n eos pg\n gamma = 5/3\n mu = 1\n density = {RHO0}\n\
         temp = 300\n velocity {U:e}\nend_region\nbegin_region \"gas\"\n do_block 1.0\n origin 0\n"
    );
    run(&text, &format!("soft-out-{right}"))
}

/// (fraction of the inflow that left through the right face, largest
/// |ρ/ρ0 − 1| in the tube over the run).
fn outflow(dumps: &[LoadedDump]) -> (f64, f64) {
    let inside = |d: &LoadedDump| -> Vec<usize> {
        (0..d.particles.len())
            .filter(|&i| (0.0..=1.0).contains(&d.particles.s.x[i].x))
            .collect()
    };
    let d0 = &dumps[0];
    let rho_ref = d0.particles.rho[inside(d0)[100]];
    let m0: f64 = inside(d0).iter().map(|&i| d0.particles.m[i]).sum();
    let mut worst = 0.0f64;
    for d in dumps {
        for i in inside(d) {
            worst = worst.max((d.particles.rho[i] / rho_ref - 1.0).abs());
        }
    }
    let last = dumps.last().unwrap();
    let m1: f64 = inside(last).iter().map(|&i| last.particles.m[i]).sum();
    let t = crate::common::runs::meta_time(last);
    let entered = RHO0 * U * t;
    (1.0 - (m1 - m0) / entered, worst)
}

#[test]
fn a_flow_into_the_face_leaves_where_a_reflect_wall_stops_it() {
    let (soft_left, soft_rho) = outflow(&tube("soft_reflect"));
    let (wall_left, wall_rho) = outflow(&tube("reflect"));
    println!(
        "left the tube: soft_reflect {soft_left:.2}, reflect {wall_left:.2} (back through the inflow face); \
         max |rho/rho0 - 1|: {soft_rho:.2}, {wall_rho:.2}"
    );
    assert!(soft_left >= LEFT_MIN, "soft_reflect let {soft_left} out");
    assert!(soft_rho <= PILE_UP_MAX, "soft_reflect piles up {soft_rho}");
    assert!(
        wall_rho > 2.0 * PILE_UP_MAX,
        "the reflect wall sends back {wall_rho}: the test sees no shock"
    );
}

/// The wind tunnel's spacing in the test (the deck's 0.05 cm, coarsened).
const TUNNEL_DX: &str = "0.075";
/// The side-wall disturbance with soft_reflect walls, as a fraction of
/// that with reflect walls (mean |ρ/ρ0 − 1| of the gas within 2.5 spacings
/// of the walls at 3e-5 s; measured 0.66 here, 0.645 against 0.980; 0.48
/// at the deck's 0.05 cm; 0.37 at 0.03 cm with a smaller drop): a clear
/// reduction, which coarse spacings blur.
const SIDE_RATIO_MAX: f64 = 0.8;

/// Mean |ρ/ρ0 − 1| of the gas next to the side walls (0.3 < x < 2.7, within
/// 2.5 spacings of y = 0 or 1.5) at the end of the reduced tunnel run.
fn side_disturbance(walls: &str) -> f64 {
    let run = run_deck(
        "tunnel.inp",
        &[
            ("dx = 0.05", &format!("dx = {TUNNEL_DX}")),
            ("max_time = 4.e-5", "max_time = 3.e-5"),
            ("restart_dumps = 4", "restart_dumps = 1"),
            (
                "boundary ymin soft_reflect",
                &format!("boundary ymin {walls}"),
            ),
            (
                "boundary ymax soft_reflect",
                &format!("boundary ymax {walls}"),
            ),
        ],
        &format!("tunnel-{walls}"),
    );
    let d = run.dump(1);
    let p = &d.particles;
    let dx: f64 = TUNNEL_DX.parse().unwrap();
    let rho0 = 0.01;
    let band: Vec<f64> = (0..p.len())
        .filter(|&i| {
            let (x, y) = (p.s.x[i].x, p.s.x[i].y);
            p.region[i] == 0 && x > 0.3 && x < 2.7 && (y < 2.5 * dx || y > 1.5 - 2.5 * dx)
        })
        .map(|i| (p.rho[i] / rho0 - 1.0).abs())
        .collect();
    band.iter().sum::<f64>() / band.len() as f64
}

/// The side-wall disturbance with ambient walls (the far field the flow
/// next to them at t = 0), as a fraction of soft_reflect's: measured
/// 0.530 against 0.645 (reflect 0.980) here; at the deck's spacing the
/// raw band measure is lower too (0.506 against 0.664), while against the
/// unbounded flow the two are alike (0.118, 0.115; docs/validation.md).
const AMBIENT_RATIO_MAX: f64 = 0.95;

#[test]
fn the_bow_wave_leaves_through_soft_side_walls() {
    let soft = side_disturbance("soft_reflect");
    let wall = side_disturbance("reflect");
    let ambient = side_disturbance("ambient");
    println!(
        "tunnel side-wall disturbance: soft_reflect {soft:.3}, ambient {ambient:.3}, reflect {wall:.3}"
    );
    assert!(soft <= SIDE_RATIO_MAX * wall, "soft {soft}, reflect {wall}");
    assert!(
        ambient <= AMBIENT_RATIO_MAX * soft,
        "ambient {ambient}, soft {soft}"
    );
}
