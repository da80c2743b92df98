//! Strength in 2D cylindrical (r, z) geometry (issue 12; docs/strength.md
//! "Cylindrical (RZ) strength", src/physics/strength/rz.rs): a radial
//! elastic wave in a long rod at c_L, the conservation laws of a run, and
//! the `bop_mod` module (the BURT ball on plate, §4.4) run reduced from
//! `sphc b`, and as the default module without input.inp.

use std::path::Path;
use std::process::{Command, Output};

use crate::common;

use common::runs::{assert_sane, meta_time, TempDir};
use sphc::dump::read_dump;

fn run(text: &str, tag: &str) -> TempDir {
    let pr = sphc::problem::load_str(text, "t.inp", None).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let d = TempDir::new(tag);
    sphc::driver::run_problem(&pr, d.path(), sphc::output::ScreenMode::Quiet, false)
        .unwrap_or_else(|e| panic!("{e}\n{text}"));
    d
}

fn sphc(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sphc"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("start sphc")
}

/// A rod of al6061, 2 cm in radius, between reflecting walls 4 spacings
/// apart (bonded through them: a slice of an infinitely long rod), with a
/// Gaussian ring of outward velocity at r = 0.5 cm.
const WAVE: &str = r#"
problem_title "RZ radial wave"
run_title "elastic al6061"
    dimension = 2
    cylindrical = true
    dx = 0.025
    max_time = 2.0e-6
    restart_dumps = 4
    strength_model = elastic
boundary ymin reflect 0
boundary ymax reflect 0.1
set_region rod
    material al6061
    eos usup
    velocity_field 1e3*exp(-((x - 0.5)/0.1)^2), 0
end_region
begin_region rod
    do_block 2 0.1
    origin 0 0
"#;

/// The outgoing pulse's energy centroid (Σ r v_r² r / Σ v_r² r over the
/// ring energies beyond the window) travels at c_L = √((ρc0² + 4G/3)/ρ)
/// within 1 %, from 0.5 to 1.5 µs (travel 26 spacings, before the pulse
/// meets the free surface at r = 2 cm; measured −0.06 %, the same pulse as
/// a plane wave in Cartesian 2D −0.6 %). The energy centroid moves at the
/// group velocity; the pulse's peak (−3.8 %) and a threshold edge (+7.8 %)
/// do not, because the bond lattice's dispersion spreads the pulse forward
/// (the plane wave spreads the same way).
const WAVE_SPEED_REL: f64 = 0.01;

/// The energy centroid of the outgoing pulse on the row nearest
/// y = 0.0375 cm, beyond `inner` (which leaves out the pulse that went in
/// and came back from the axis).
fn energy_centroid(d: &sphc::dump::LoadedDump, inner: f64) -> f64 {
    let p = &d.particles;
    let (mut sw, mut sx) = (0.0, 0.0);
    for i in 0..p.len() {
        let (x, v) = (p.s.x[i].x, p.s.v[i].x);
        if (p.s.x[i].y - 0.0375).abs() < 0.005 && x > inner && v > 0.0 {
            sw += v * v * x;
            sx += v * v * x * x;
        }
    }
    sx / sw
}

#[test]
fn radial_elastic_wave_in_a_long_rod_runs_at_c_l() {
    let d = run(WAVE, "rz-wave");
    let a = read_dump(&d.path().join("s.01")).unwrap();
    let b = read_dump(&d.path().join("s.03")).unwrap();
    assert_sane("rz wave", &b);
    let (ta, tb) = (meta_time(&a), meta_time(&b));
    let t = sphc::materials::builtin();
    let m = t.get(t.find("al6061").unwrap());
    let g = m.ey / (2.0 * (1.0 + m.pr));
    let c_l = ((m.rho_0 * m.cs_0 * m.cs_0 + 4.0 * g / 3.0) / m.rho_0).sqrt();
    // the window: beyond half the way the outgoing pulse has come
    let inner = |t: f64| 0.5 + 0.5 * c_l * t;
    let speed = (energy_centroid(&b, inner(tb)) - energy_centroid(&a, inner(ta))) / (tb - ta);
    println!(
        "rz radial wave: {speed:.5e} cm/s vs c_L {c_l:.5e} ({:+.2} %)",
        100.0 * (speed / c_l - 1.0)
    );
    assert!(
        (speed / c_l - 1.0).abs() < WAVE_SPEED_REL,
        "speed {speed:e} vs c_L {c_l:e}"
    );
}

/// The module run's totals against their truths: the axial momentum is
/// conserved to round-off (the ring-weighted pair forces are equal and
/// opposite, the hoop force is radial; 1e-10 of it), the total energy to
/// the error tolerance (err_tol 1e-3: |Echeck| below 0.1 %).
const MOMENTUM_REL: f64 = 1e-10;
const BOP_ECHECK: f64 = 0.1;

#[test]
fn bop_mod_reduced_run_conserves_axial_momentum_and_energy() {
    let d = TempDir::new("bop-mod");
    std::fs::write(
        d.path().join("input.inp"),
        "bop_mod\nspacing = 0.06\nmax_time = 3.e-7\nrestart_dumps = 3\n",
    )
    .unwrap();
    let o = sphc(d.path(), &["b", "."]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let first = read_dump(&d.path().join("s.00")).unwrap();
    let last = read_dump(&d.path().join("s.03")).unwrap();
    assert_sane("bop_mod", &last);
    let pz = |d: &sphc::dump::LoadedDump| {
        let p = &d.particles;
        (0..p.len()).map(|i| p.m[i] * p.s.v[i].y).sum::<f64>()
    };
    let (p0, p1) = (pz(&first), pz(&last));
    assert!(p0 < 0.0, "the ball moves toward the plate");
    assert!(
        ((p1 - p0) / p0).abs() < MOMENTUM_REL,
        "axial momentum {p0:e} → {p1:e}"
    );
    let text = std::fs::read_to_string(d.path().join("history")).unwrap();
    let h = sphc::cdat::read_table(&text, &d.path().join("history")).unwrap();
    let c = h.columns.iter().position(|c| c == "Echeck").unwrap();
    let ec = h.data[c].iter().fold(0.0f64, |a, &e| a.max(e.abs()));
    println!("bop_mod reduced: p_z {p0:e} → {p1:e}, |Echeck| max {ec:.2e} %");
    assert!(ec < BOP_ECHECK, "Echeck {ec} %");
    // fracture is on in the module (§4.4): the plate is holed by 0.3 µs
    let nfrac = last.particles.nfrac.iter().filter(|&&k| k > 0).count();
    assert!(nfrac > 0, "no broken bonds");
}

/// The manual's BURT total mass, 1.391 g (§4.4), which the deck's ball and
/// plate reproduce within 1 % (the ring lattice of the ball; measured
/// +0.38 %).
const BURT_TM: f64 = 1.391;
const BURT_TM_REL: f64 = 0.01;

#[test]
fn no_input_inp_runs_the_default_module() {
    let d = TempDir::new("bop-default");
    let o = sphc(d.path(), &["s", "."]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("default module bop_mod") && err.contains("input.inp"),
        "{err}"
    );
    let s00 = read_dump(&d.path().join("s.00")).unwrap();
    let tm: f64 = s00.particles.m.iter().sum();
    assert!(
        (tm / BURT_TM - 1.0).abs() < BURT_TM_REL,
        "TM {tm} vs the manual's {BURT_TM}"
    );
}
