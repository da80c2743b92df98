//! The `ambient` boundary (manual §2.7, src/boundary/ambient.rs) against
//! truths: a state equal to the ambient one stays uniform to round-off
//! (the ghosts carry exactly that state); an acoustic pulse leaves through
//! the face (a non-reflecting face returns nothing; a reflect wall, the
//! control, returns it); a tube above the ambient pressure relaxes to it
//! (linear acoustics with a non-reflecting face: no excess left after one
//! round trip 2L/c); a subsonic flow out through the face stays steady for
//! three crossing times; a restart continues with the same settled far
//! field bit for bit; an `ambient_state` on a face that is not ambient is
//! an error naming its line.
use crate::common::runs::{stage_restart, Run, TempDir};
use sphc::dump::LoadedDump;
use sphc::output::ScreenMode;
use std::process::Command;

/// A uniform state must stay uniform to round-off: the layer is the
/// lattice translated by whole spacings and its ghosts are at the state.
const UNIFORM_TOL: f64 = 1e-9;
/// Flow speed along the faces, cm/s (the gas's sound speed is 2.04e5).
const U: f64 = 1e5;
/// Particles across the 1 cm tube of the 1D decks.
const N: usize = 400;
/// Relative height of the acoustic pulse.
const AMP: f64 = 0.01;
/// Of the pulse's height, the largest fraction left in the tube once it
/// has passed the ambient face and a reflection of it would be on its way
/// back: measured 0.172 at 400 particles/cm and 0.161 at 800 (the same
/// deck in a tube twice as long, nothing reflected: 0.016 and 0.012, the
/// run's own wake; a reflect wall 0.76, the pulse's former 1.42 inverted).
/// The residual is the layer's zero normal gradient (docs/physics.md).
const ECHO_MAX: f64 = 0.2;
/// A reflect wall returns the pulse (measured 0.76): the test sees echoes.
const WALL_ECHO_MIN: f64 = 0.5;
/// Pressure excess of the relaxing tube over the ambient, relative.
const EXCESS: f64 = 0.1;
/// Of that excess, the largest fraction left in the tube after 2.5 L/c:
/// linear theory with a non-reflecting face leaves none after 2L/c;
/// measured −0.012 (−0.001 at 800 particles/cm, by hand); a reflect face keeps all
/// of it (measured 1.000).
const RELAX_MAX: f64 = 0.1;
/// A reflect face keeps the excess (measured 1.000).
const WALL_KEEPS_MIN: f64 = 0.995;
/// The outflow's Mach number and its crossing times of the tube.
const MACH: f64 = 0.4;
const CROSSINGS: f64 = 3.0;
/// A uniform flow out through the face (inflow at xmin, the far field the
/// flow's own state) stays steady: largest |ρ/ρ0 − 1| and |v/U − 1| in
/// the tube over three crossing times, measured 1.3e-3 and 6.6e-3 (the
/// inflow/outflow tube of flow_bounds: 5.1e-3, 4.6e-3 c); the mass in the
/// tube measured unchanged to round-off (the lattice leaves as it enters).
const STEADY_RHO: f64 = 5e-3;
const STEADY_V: f64 = 1e-2;
const STEADY_MASS: f64 = 1e-3;
/// |Echeck| (%) after three crossings: the flow work through the face is
/// counted as each particle leaves (its enthalpy), the ghosts push on
/// the domain all the time: measured 2.9 % (without the enthalpy count
/// the run stops at 100 % after 1.7 crossings).
const STEADY_ECHECK: f64 = 5.0;

fn run_text(text: &str, tag: &str) -> Vec<LoadedDump> {
    let dir = TempDir::new(tag);
    let pr = sphc::problem::load_str(text, "ambient.inp", None).unwrap_or_else(|e| panic!("{e}"));
    sphc::driver::run_problem(&pr, dir.path(), ScreenMode::Quiet, false)
        .unwrap_or_else(|e| panic!("{e}"));
    Run { dir }.dumps()
}

#[test]
fn a_state_equal_to_the_ambient_stays_uniform() {
    let text = format!(
        "problem_title \"slide\"\n dimension = 2\n dx = 0.05\n max_time = 2e-6\n\
         restart_dumps = 2\n hist_dumps = 2\n\
         boundary xmin periodic\nboundary xmax periodic\nper_offset xmin 1\nper_offset xmax -1\n\
         boundary ymin ambient\nboundary ymax ambient\n\
         set_region \"gas\"\n material pg\n eos pg\n gamma = 5/3\n mu = 1\n density = 1\n\
         temp = 300\n velocity {U:e} 0\nend_region\nbegin_region \"gas\"\n do_block 1 0.5\n origin 0 0\n"
    );
    let dumps = run_text(&text, "ambient-uniform");
    let n0 = dumps[0].particles.len();
    let (rho0, p0) = (dumps[0].particles.rho[0], dumps[0].particles.p[0]);
    let mut worst = 0.0f64;
    for d in &dumps {
        let p = &d.particles;
        assert_eq!(
            p.len(),
            n0,
            "no particle leaves a state at rest normal to the faces"
        );
        for i in 0..p.len() {
            worst = worst
                .max((p.rho[i] / rho0 - 1.0).abs())
                .max((p.p[i] / p0 - 1.0).abs())
                .max((p.s.v[i].x / U - 1.0).abs())
                .max((p.s.v[i].y / U).abs());
        }
    }
    println!("uniform flow along ambient faces: worst relative change {worst:.2e}");
    assert!(worst <= UNIFORM_TOL, "the state changed by {worst:e}");
}

/// The 1D tube of flow_bounds: `n` particles over [0, 1] cm, h_inp = 1.5,
/// reflect at xmin, `right` at xmax; `extra` lines and the region's fields.
fn tube_n(n: usize, max_time: f64, right: &str, extra: &str, fields: &str) -> String {
    format!(
        "problem_title \"tube\"\n dimension = 1\n dx = 1/{n}\n h_inp = 1.5\n max_time = {max_time:e}\n\
         restart_dumps = 4\n hist_dumps = 4\n boundary xmin reflect\nboundary xmax {right}\n{extra}\
         A = {AMP:e}\n T0 = 300\n c = sqrt(5/3*8.317e7*T0)\n\
         set_region \"gas\"\n material pg\n eos pg\n gamma = 5/3\n mu = 1\n{fields}\
         end_region\nbegin_region \"gas\"\n do_block 1.0\n origin 0\n"
    )
}

fn tube(max_time: f64, right: &str, extra: &str, fields: &str) -> String {
    tube_n(N, max_time, right, extra, fields)
}

/// A right-moving Gaussian pulse of height A at x = 0.5 (ρ, u = cA·shape,
/// isentropic T).
const PULSE: &str = " density_field 1 + A*exp(-((x-0.5)/0.04)^2)\n\
     velocity_field c*A*exp(-((x-0.5)/0.04)^2)\n\
     temp_field T0*(1 + A*exp(-((x-0.5)/0.04)^2))^(2/3)\n";

/// The largest |ρ/ρ_ref − 1| / A in [0, 0.95] at 4 µs with `n`
/// particles/cm: the pulse reached the face at 2.4 µs; a reflection would
/// be near x = 0.7.
fn echo(n: usize, right: &str) -> f64 {
    let dumps = run_text(
        &tube_n(n, 4e-6, right, "", PULSE),
        &format!("ambient-echo-{right}-{n}"),
    );
    let rho_ref = dumps[0].particles.rho[n / 10];
    let p = &dumps.last().unwrap().particles;
    (0..p.len())
        .filter(|&i| (0.0..=0.95).contains(&p.s.x[i].x))
        .map(|i| (p.rho[i] / rho_ref - 1.0).abs())
        .fold(0.0f64, f64::max)
        / AMP
}

#[test]
fn an_acoustic_pulse_leaves_through_the_ambient_face() {
    for n in [N, 2 * N] {
        let out = echo(n, "ambient");
        println!("left in the tube at {n} particles/cm: {out:.3} of A with ambient");
        assert!(out <= ECHO_MAX, "the ambient face reflects {out} at {n}");
    }
    let wall = echo(N, "reflect");
    println!("left in the tube with reflect: {wall:.3} of A");
    assert!(
        wall > WALL_ECHO_MIN,
        "reflect returns {wall}: the test sees no echo"
    );
}

/// (p̄ − p_a)/(p0 − p_a) of the particles in [0, 0.9] at 2.5 L/c, the tube
/// at T0 (1 + EXCESS) against an ambient at T0.
fn relaxed(right: &str) -> f64 {
    let c = (5.0 / 3.0 * 8.317e7 * 300.0 * (1.0 + EXCESS)).sqrt();
    let t = 2.5 / c;
    let extra = if right == "ambient" {
        "ambient_state xmax 1 300\n"
    } else {
        ""
    };
    let fields = format!(" density = 1\n temp = {}\n", 300.0 * (1.0 + EXCESS));
    let dumps = run_text(
        &tube(t, right, extra, &fields),
        &format!("ambient-relax-{right}"),
    );
    let p_a = 8.317e7 * 300.0; // ρ R T / μ at 1 g/cc
    let mean = |d: &LoadedDump| {
        let p = &d.particles;
        let ins: Vec<usize> = (0..p.len()).filter(|&i| p.s.x[i].x <= 0.9).collect();
        ins.iter().map(|&i| p.p[i]).sum::<f64>() / ins.len() as f64
    };
    let p0 = mean(&dumps[0]);
    (mean(dumps.last().unwrap()) - p_a) / (p0 - p_a)
}

#[test]
fn a_tube_above_the_ambient_pressure_relaxes_to_it() {
    let amb = relaxed("ambient");
    let wall = relaxed("reflect");
    println!("excess pressure left after 2.5 L/c: ambient {amb:.3}, reflect {wall:.3}");
    assert!(amb.abs() <= RELAX_MAX, "ambient keeps {amb} of the excess");
    assert!(
        wall > WALL_KEEPS_MIN,
        "a reflect face keeps the excess: {wall}"
    );
}

#[test]
fn a_subsonic_outflow_through_the_face_stays_steady() {
    let c = (5.0f64 / 3.0 * 8.317e7 * 300.0).sqrt();
    let u = MACH * c;
    let t = CROSSINGS / u;
    let text = format!(
        "problem_title \"out\"\n dimension = 1\n dx = 1/200\n h_inp = 1.5\n max_time = {t:e}\n\
         restart_dumps = 6\n hist_dumps = 6\n boundary xmin inflow\nboundary xmax ambient\n\
         set_region \"gas\"\n material pg\n eos pg\n gamma = 5/3\n mu = 1\n density = 1\n\
         temp = 300\n velocity {u:e}\nend_region\nbegin_region \"gas\"\n do_block 1.0\n origin 0\n"
    );
    let dir = TempDir::new("ambient-outflow");
    let pr = sphc::problem::load_str(&text, "out.inp", None).unwrap_or_else(|e| panic!("{e}"));
    sphc::driver::run_problem(&pr, dir.path(), ScreenMode::Quiet, false)
        .unwrap_or_else(|e| panic!("{e}"));
    let run = Run { dir };
    let dumps = run.dumps();
    let inside = |d: &LoadedDump| -> Vec<usize> {
        (0..d.particles.len())
            .filter(|&i| (0.0..=1.0).contains(&d.particles.s.x[i].x))
            .collect()
    };
    let d0 = &dumps[0];
    let rho0 = d0.particles.rho[inside(d0)[100]];
    let m0: f64 = inside(d0).iter().map(|&i| d0.particles.m[i]).sum();
    let (mut rho, mut v, mut mass) = (0.0f64, 0.0f64, 0.0f64);
    for d in &dumps {
        let p = &d.particles;
        for i in inside(d) {
            rho = rho.max((p.rho[i] / rho0 - 1.0).abs());
            v = v.max((p.s.v[i].x / u - 1.0).abs());
        }
        let m: f64 = inside(d).iter().map(|&i| p.m[i]).sum();
        mass = mass.max((m / m0 - 1.0).abs());
    }
    let end = crate::common::runs::meta_time(dumps.last().unwrap());
    let echeck = run.column("Echeck").last().copied().unwrap().abs();
    println!(
        "Mach {MACH} out through ambient, {:.2} crossings: |rho/rho0 - 1| {rho:.2e}, |v/U - 1| {v:.2e}, \
         mass {mass:.2e}, |Echeck| {echeck:.2} %",
        end * u
    );
    assert!(end * u >= 0.99 * CROSSINGS, "the run ended at {end:e} s");
    assert!(rho <= STEADY_RHO, "density changed by {rho}");
    assert!(v <= STEADY_V, "velocity changed by {v}");
    assert!(mass <= STEADY_MASS, "mass in the tube changed by {mass}");
    assert!(echeck <= STEADY_ECHECK, "Echeck {echeck} %");
}

#[test]
fn a_restart_keeps_the_settled_far_field() {
    let a = TempDir::new("ambient-run");
    let inp = a.path().join("tube.inp");
    std::fs::write(&inp, tube(4e-6, "ambient", "", PULSE)).unwrap();
    let sphc = |dir: &std::path::Path, args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_sphc"))
            .args(args)
            .arg(dir)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "sphc {args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    sphc(a.path(), &["-q", "i", inp.to_str().unwrap()]);
    let r = TempDir::new("ambient-restart");
    stage_restart(a.path(), r.path(), 2);
    sphc(r.path(), &["-q", "r"]);
    for name in ["history", "s.03", "s.04", "status_final.txt"] {
        let x = std::fs::read(a.path().join(name)).unwrap();
        let y = std::fs::read(r.path().join(name)).unwrap();
        assert!(x == y, "restart from s.02: {name} differs");
    }
}

#[test]
fn an_ambient_state_needs_an_ambient_face() {
    let text = tube(
        1e-6,
        "reflect",
        "ambient_state xmax 1 300\n",
        " density = 1\n temp = 300\n",
    );
    let e = sphc::problem::load_str(&text, "ambient.inp", None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("ambient.inp:10") && e.contains("has no effect"),
        "{e}"
    );
}
