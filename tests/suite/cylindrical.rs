//! Cylindrical (axisymmetric) geometry, manual §2.7 (docs/physics.md
//! "Cylindrical geometry"): the 1D radial Noh problem against its exact
//! solution, the RZ Sedov blast against Sedov–Taylor and against the same
//! blast run in 3D, uniform states next to the axis (rest, translation
//! along z, homologous expansion) against their exact evolution, the
//! conservation laws, and the refusals.

use crate::common;

use common::runs::{assert_sane, meta_time, run_deck, Run, TempDir};
use sphc::dump::LoadedDump;

/// Run deck text through the library, quietly.
fn run_text(text: &str, tag: &str) -> Run {
    let run = Run {
        dir: TempDir::new(tag),
    };
    let pr = sphc::problem::load_str(text, "t.inp", None).unwrap_or_else(|e| panic!("{e}"));
    sphc::driver::run_problem(&pr, run.dir.path(), sphc::output::ScreenMode::Quiet, false)
        .unwrap_or_else(|e| panic!("{e}"));
    run
}

// ---- 1D radial Noh ------------------------------------------------------

const NOH_U0: f64 = 1.0e6;
/// Post-shock density ρ0((γ+1)/(γ−1))² = 16 on the plateau within 2 % (the
/// issue's bound; measured +0.27 %).
const NOH_PLATEAU_REL: f64 = 0.02;
/// Shock radius u0 t/3 within 2 % (the front is ~2h = 0.002 cm wide, 1 % of
/// r_s; measured −0.16 %).
const NOH_SHOCK_REL: f64 = 0.02;
/// |Echeck| of the run: the equations conserve energy exactly, the RK
/// integration at err_tol 1e-4 does not (measured −0.08 %).
const NOH_ECHECK: f64 = 0.3;

#[test]
fn noh_cyl_plateau_and_shock_speed() {
    let run = run_deck("noh_cyl.inp", &[], "noh_cyl");
    let d = run.dumps().pop().unwrap();
    assert_sane("noh_cyl", &d);
    let t = meta_time(&d);
    let rs = NOH_U0 * t / 3.0;
    let p = &d.particles;
    let plateau: Vec<f64> = (0..p.len())
        .filter(|&i| (0.4 * rs..0.9 * rs).contains(&p.s.x[i].x))
        .map(|i| p.rho[i])
        .collect();
    let mean = plateau.iter().sum::<f64>() / plateau.len() as f64;
    // the shock: outermost particle above half way between 16 and the exact
    // pre-shock density ρ0(1 + u0 t/r), interpolated to the next one
    let mid = |x: f64| 0.5 * (16.0 + 1.0 + NOH_U0 * t / x);
    let mut o: Vec<usize> = (0..p.len()).collect();
    o.sort_by(|&a, &b| p.s.x[a].x.total_cmp(&p.s.x[b].x));
    let k = (0..o.len() - 1)
        .rev()
        .find(|&k| p.rho[o[k]] > mid(p.s.x[o[k]].x))
        .expect("a shock");
    let (xa, xb) = (p.s.x[o[k]].x, p.s.x[o[k + 1]].x);
    let (fa, fb) = (p.rho[o[k]] - mid(xa), p.rho[o[k + 1]] - mid(xb));
    let shock = xa + (xb - xa) * fa / (fa - fb);
    let ec = run
        .column("Echeck")
        .iter()
        .fold(0.0f64, |a, &e| a.max(e.abs()));
    println!(
        "noh_cyl: t {t:e} plateau rho {mean:.4} ({:+.2}%, n {}) shock {shock:.5} vs {rs:.5} ({:+.2}%) |Echeck|max {ec:.3} %",
        100.0 * (mean / 16.0 - 1.0),
        plateau.len(),
        100.0 * (shock / rs - 1.0)
    );
    assert!(
        (mean / 16.0 - 1.0).abs() < NOH_PLATEAU_REL,
        "plateau {mean}"
    );
    assert!(
        (shock / rs - 1.0).abs() < NOH_SHOCK_REL,
        "shock {shock} vs {rs}"
    );
    assert!(ec < NOH_ECHECK, "Echeck {ec}");
}

// ---- Sedov blast in RZ and in 3D ------------------------------------------

/// ξ0 = α^(−1/5) with α = 0.4936 (γ = 5/3, spherical; Kamm & Timmes 2007,
/// as in multi_dim.rs).
const XI0: f64 = 1.1517;
/// The RZ blast radius within 3 % of Sedov–Taylor (the bound).
const SEDOV_RZ_REL: f64 = 0.03;
/// The RZ and 3D scaled radii R/(E t²/ρ0)^(1/5) agree within 3 %: the same
/// blast measured the same way, so the front-smearing bias (~+3 % in 3D at
/// its spacing) largely cancels.
const SEDOV_RZ_3D_REL: f64 = 0.03;
const SEDOV_R_OUT: f64 = 0.24;
/// |Echeck| of the RZ run (the integration's error only).
const SEDOV_ECHECK: f64 = 0.1;

/// The blast energy of a run, all space: `copies` × Σ m (e − e_cold) at s.00.
fn blast_energy(d0: &LoadedDump, copies: f64) -> f64 {
    let q = &d0.particles;
    let e_cold = q.s.e.iter().copied().fold(f64::INFINITY, f64::min);
    copies
        * (0..q.len())
            .map(|i| q.m[i] * (q.s.e[i] - e_cold))
            .sum::<f64>()
}

/// The blast radius in spherical shells of width `bin`
/// (`common::blast_radius`).
fn blast_radius(d: &LoadedDump, bin: f64) -> f64 {
    let nb = (SEDOV_R_OUT / bin).ceil() as usize;
    common::blast_radius(d, bin, nb).0
}

/// ξ = R/(E t²/ρ0)^(1/5) of the last dump.
fn scaled_radius(run: &Run, copies: f64, bin: f64) -> (f64, f64, f64) {
    let e = blast_energy(&run.dump(0), copies);
    let d = run.dumps().pop().unwrap();
    assert_sane("sedov", &d);
    let t = meta_time(&d);
    let r = blast_radius(&d, bin);
    (r / (e * t * t).powf(0.2), r, e)
}

#[test]
fn sedov_rz_radius_against_sedov_taylor_and_3d() {
    let rz = run_deck("sedov_rz.inp", &[], "sedov_rz");
    // the rings are whole rings: the z >= 0 half (symmetry y) is half the blast
    let (xi_rz, r_rz, e_rz) = scaled_radius(&rz, 2.0, 0.005);
    let ec = rz
        .column("Echeck")
        .iter()
        .fold(0.0f64, |a, &e| a.max(e.abs()));
    let d3 = run_deck("sedov3d.inp", &[], "sedov_rz_3d");
    let (xi_3d, r_3d, e_3d) = scaled_radius(&d3, 8.0, 0.01);
    println!(
        "sedov_rz: E {e_rz:.4e} R {r_rz:.4} xi {xi_rz:.4} ({:+.2}% of {XI0}); 3D: E {e_3d:.4e} R {r_3d:.4} xi {xi_3d:.4} ({:+.2}%); RZ/3D {:+.2}%; |Echeck|max {ec:.3e} %",
        100.0 * (xi_rz / XI0 - 1.0),
        100.0 * (xi_3d / XI0 - 1.0),
        100.0 * (xi_rz / xi_3d - 1.0)
    );
    assert!((xi_rz / XI0 - 1.0).abs() < SEDOV_RZ_REL, "RZ xi {xi_rz}");
    assert!(
        (xi_rz / xi_3d - 1.0).abs() < SEDOV_RZ_3D_REL,
        "RZ {xi_rz} 3D {xi_3d}"
    );
    assert!(ec < SEDOV_ECHECK, "Echeck {ec}");
}

/// `balsara` in RZ (the switch from the corrected gradient with the hoop
/// rate, shear.rs): the blast is a compression without curl, so the factor
/// stays near 1 in the shock and the radius keeps its bound; the run's
/// energy stays conserved.
#[test]
fn sedov_rz_with_balsara_keeps_the_sedov_radius() {
    let rz = run_deck(
        "sedov_rz.inp",
        &[(
            "cylindrical = true",
            "cylindrical = true\n    balsara = true",
        )],
        "sedov_rz_balsara",
    );
    let (xi, r, e) = scaled_radius(&rz, 2.0, 0.005);
    let ec = rz
        .column("Echeck")
        .iter()
        .fold(0.0f64, |a, &e| a.max(e.abs()));
    println!(
        "sedov_rz balsara: E {e:.4e} R {r:.4} xi {xi:.4} ({:+.2}% of {XI0}); |Echeck|max {ec:.3e} %",
        100.0 * (xi / XI0 - 1.0)
    );
    assert!((xi / XI0 - 1.0).abs() < SEDOV_RZ_REL, "RZ xi {xi}");
    assert!(ec < SEDOV_ECHECK, "Echeck {ec}");
}

// ---- uniform states next to the axis ------------------------------------

/// A 2D RZ block of gas at `temp` K, r in [0, 0.1], z in [0, 0.1], spacing
/// 0.005, with the statements `extra` and the region's velocity `vel`.
fn uniform_deck(extra: &str, temp: &str, vel: &str, max_time: &str) -> String {
    format!(
        "problem_title \"RZ uniform\"\nrun_title \"rz\"\n dimension = 2\n cylindrical = true\n \
         max_time = {max_time}\n err_tol = 1.e-4\n restart_dumps = 2\n hist_dumps = 10\n a = 1.e6\n\
         {extra}\nset_region \"gas\"\n material pg\n eos pg\n gamma = 5/3\n mu = 1\n density = 1\n \
         temp = {temp}\n {vel}\nend_region\nbegin_region \"gas\"\n do_block 0.1 0.1\n origin 0 0\n \
         spacing = 0.005\n"
    )
}

/// Spread (max − min)/mean of a field over the particles `sel`.
fn spread(v: &[f64], sel: impl Iterator<Item = usize>) -> f64 {
    let (mut lo, mut hi, mut sum, mut n) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0);
    for i in sel {
        lo = lo.min(v[i]);
        hi = hi.max(v[i]);
        sum += v[i];
        n += 1;
    }
    (hi - lo) / (sum / n as f64)
}

/// Round-off bound for a uniform state: relative spread of density and
/// pressure over all particles, |v_r|/c and |v_z − V|/c, and the change of
/// the z-momentum, after ~50 steps of sums of ~20 terms (measured 1.1e-14
/// and 1.4e-15; the bound leaves two decades).
const UNIFORM_ROUNDOFF: f64 = 1e-12;

/// A uniform gas translating along the axis, periodic in z, with a wall at
/// r = 0.1 and the axis at 0: every particle, the axis row included, keeps
/// the same density and pressure and no radial velocity, to round-off; the
/// z-momentum is conserved. (max_cou_mult = 0.5: at the default 5 the
/// second-order step, with nothing to limit it in a flow without
/// gradients, amplifies round-off at the particle scale — in a Cartesian
/// box too, measured 1e-3 of ρ after the same time.)
#[test]
fn uniform_translation_along_z_stays_uniform_at_the_axis() {
    let text = uniform_deck(
        " max_cou_mult = 0.5\nboundary xmax reflect\nboundary ymin periodic\nboundary ymax periodic\nper_offset ymin 0.1\nper_offset ymax -0.1",
        "1.e4",
        "velocity 0 1.e5",
        "2.e-7",
    );
    let run = run_text(&text, "rz-translate");
    let d = run.dumps().pop().unwrap();
    let p = &d.particles;
    let n = p.len();
    assert!(meta_time(&d) > 1.9e-7);
    let s_rho = spread(&p.rho, 0..n);
    let s_p = spread(&p.p, 0..n);
    let cs = (5.0 / 3.0 * p.p[0] / p.rho[0]).sqrt();
    let vr = (0..n).fold(0.0f64, |a, i| a.max(p.s.v[i].x.abs())) / cs;
    let vz = (0..n).fold(0.0f64, |a, i| a.max((p.s.v[i].y - 1e5).abs())) / cs;
    let pz = run.column("py");
    let dpz = (pz.last().unwrap() - pz[0]).abs() / pz[0].abs();
    println!("rz translation: spread rho {s_rho:.2e} p {s_p:.2e}, |v_r|/c {vr:.2e}, |v_z - V|/c {vz:.2e}, d(pz)/pz {dpz:.2e}");
    for (what, v) in [
        ("rho", s_rho),
        ("p", s_p),
        ("v_r", vr),
        ("v_z", vz),
        ("pz", dpz),
    ] {
        assert!(v < UNIFORM_ROUNDOFF, "{what}: {v:e}");
    }
}

/// The interior of a homologous expansion against the exact one: density
/// (measured 2.6e-6) and pressure (3.2e-4, the RK error over a t = 0.1).
const EXPANSION_INTERIOR_RHO: f64 = 1e-4;
const EXPANSION_INTERIOR_P: f64 = 2e-3;
/// The axis artefact of a homologous expansion: the axis column (r < 2h)
/// against the interior. Within 2h of the axis the mirror ghosts bring
/// R̃ = |x|, not the odd continuation x, to the pair weights and the hoop
/// sum, so the axis column cools a little faster and is pushed in
/// (docs/physics.md); measured ρ +0.70 % and p −0.22 % (column means) after
/// a t = 0.1 (ρ down 25 %), the first row ρ +1.3 %, p −0.5 %.
const EXPANSION_AXIS_RHO: f64 = 0.015;
const EXPANSION_AXIS_P: f64 = 0.006;

/// Homologous expansion v = a x (a = 1e6 /s) of a free block of gas at 100 K
/// (symmetry at z = 0): the exact solution keeps the gas uniform,
/// ρ ∝ (1 + a t)^−3 and p ∝ ρ^(5/3). Compared at z < 0.05 before the
/// edges' rarefactions (0.007 cm in the run) arrive: the interior
/// (0.02 ≤ r < 0.05) with the exact values, the axis column with the interior.
#[test]
fn uniform_expansion_near_the_axis() {
    let text = uniform_deck("symmetry y", "100", "velocity_field a*x, a*y", "1.e-7");
    let run = run_text(&text, "rz-expand");
    let d0 = run.dump(0);
    let d = run.dumps().pop().unwrap();
    let t = meta_time(&d);
    let (p0, p) = (&d0.particles, &d.particles);
    assert_eq!(p.pnum, p0.pnum);
    let h0 = p0.s.h[0];
    // by the initial position: the particles move homologously
    let x0 = &p0.s.x;
    let zone = |i: usize| x0[i].y < 0.05;
    let axis: Vec<usize> = (0..p.len())
        .filter(|&i| zone(i) && x0[i].x < 2.0 * h0)
        .collect();
    let inner: Vec<usize> = (0..p.len())
        .filter(|&i| zone(i) && (0.02..0.05).contains(&x0[i].x))
        .collect();
    let mean = |v: &[f64], s: &[usize]| s.iter().map(|&i| v[i]).sum::<f64>() / s.len() as f64;
    let f = 1.0 + 1e6 * t;
    let rho_in = mean(&p.rho, &inner) / (mean(&p0.rho, &inner) / f.powi(3)) - 1.0;
    let p_in = mean(&p.p, &inner) / (mean(&p0.p, &inner) / f.powi(5)) - 1.0;
    let rho_ax = mean(&p.rho, &axis) / mean(&p.rho, &inner) - 1.0;
    let p_ax = mean(&p.p, &axis) / mean(&p.p, &inner) - 1.0;
    println!(
        "rz expansion t {t:e}: interior vs exact rho {rho_in:+.2e} p {p_in:+.2e}; axis column vs interior rho {:+.3}% p {:+.3}%",
        100.0 * rho_ax,
        100.0 * p_ax
    );
    assert!(
        rho_in.abs() < EXPANSION_INTERIOR_RHO,
        "interior rho {rho_in:e}"
    );
    assert!(p_in.abs() < EXPANSION_INTERIOR_P, "interior p {p_in:e}");
    assert!(rho_ax.abs() < EXPANSION_AXIS_RHO, "axis rho {rho_ax:e}");
    assert!(p_ax.abs() < EXPANSION_AXIS_P, "axis p {p_ax:e}");
}

// ---- refusals ----------------------------------------------------------

const GAS: &str =
    "set_region gas\n material pg\n eos pg\n gamma = 5/3\n mu = 1\n density = 1\nend_region\n";

/// The error a deck stops with (load, setup or configuration), as text.
fn error_of(text: &str) -> String {
    let pr = match sphc::problem::load_str(text, "t.inp", None) {
        Ok(pr) => pr,
        Err(e) => return e.to_string(),
    };
    let dir = TempDir::new("rz-refuse");
    match sphc::driver::run_problem(&pr, dir.path(), sphc::output::ScreenMode::Quiet, false) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn cylindrical_refusals_name_their_line() {
    let head = "dimension = 2\ncylindrical = true\ndx = 0.1\nmax_time = 1e-9\n";
    let build = "begin_region gas\n do_block 1 1\nend_region\n";
    // (the statement at line 5, a word the message must hold)
    for (stmt, word) in [
        ("continuity = true", "continuity"),
        ("x_sph = true", "x_sph"),
        ("av_g1 = 1", "av_g1"),
        ("pstab = true", "pstab"),
        ("visc_switch = true", "visc_switch"),
        ("alt_pressure_term = true", "alt_pressure_term"),
        ("symmetry x", "axis"),
        ("boundary xmin reflect", "axis"),
        ("gravity 0 -980", "gravity"),
    ] {
        let m = error_of(&format!("{head}{stmt}\n{GAS}{build}"));
        assert!(m.contains("t.inp:5:") && m.contains(word), "{stmt}: {m}");
    }
    // strength in 1D radial: refused at `strength_model` (2D RZ strength
    // works: tests/suite/rz_strength.rs)
    let m = error_of(&format!(
        "dimension = 1\ncylindrical = true\ndx = 0.1\nmax_time = 1e-9\nstrength_model = elastic\n{GAS}begin_region gas\n do_block 1\nend_region\n"
    ));
    assert!(
        m.contains("t.inp:5:") && m.contains("hoop") && m.contains("1D"),
        "{m}"
    );
    // 3D
    let m = error_of(&format!(
        "dimension = 3\ncylindrical = true\ndx = 0.1\n{GAS}{build}"
    ));
    assert!(m.contains("t.inp:2:") && m.contains("dimension"), "{m}");
    // a block reaching x < 0 (line 13: its do_block)
    let m = error_of(&format!(
        "{head}{GAS}begin_region gas\n do_block 1 1\n origin -0.5 0\nend_region\n"
    ));
    assert!(m.contains("t.inp:13:") && m.contains("radius"), "{m}");
}

/// A ball centred on the axis is clipped to x > 0 (§2.7) and its rings
/// weigh 2π r × cell × ρ: the total mass is the ball's, to the lattice's
/// resolution of its surface.
#[test]
fn setup_makes_rings_and_clips_at_the_axis() {
    let deck = format!(
        "dimension = 2\ncylindrical = true\nmax_time = 1e-9\nrestart_dumps = 1\n{GAS}begin_region gas\n do_sphere 1\n spacing = 0.02\nend_region\n"
    );
    let pr = sphc::problem::load_str(&deck, "t.inp", None).unwrap();
    let (p, _) = sphc::setup::make_particles(&pr).unwrap();
    assert!(p.s.x.iter().all(|x| x.x > 0.0));
    let m: f64 = p.m.iter().sum();
    let exact = 4.0 / 3.0 * std::f64::consts::PI;
    println!("rz ball: N {} mass {m:.5} exact {exact:.5}", p.len());
    // the lattice's staircase surface: ~ spacing/R
    assert!((m / exact - 1.0).abs() < 0.02, "mass {m}");
}
