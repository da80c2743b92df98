//! Symmetric 1D flyer-plate impacts (issue 5, manual §4.5 in 1D): the
//! pressure and particle velocity behind the shocks must be the
//! Rankine–Hugoniot state of the material's linear Us–Up fit,
//! up = v/2, Us = cs_0 + s·up, P = ρ0·Us·up.

use std::path::PathBuf;

use sphc::output::ScreenMode;

/// The bound on the Hugoniot pressure behind the shock.
const HUGONIOT_TOL: f64 = 0.03;
/// The particle velocity plateau is flat to well under a percent.
const UP_TOL: f64 = 0.01;

fn inputs() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("inputs")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphc-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Run a flyer deck to 0.2 µs and return (pressure, particle velocity) measured
/// between the two shocks, with the Hugoniot values.
fn shocked_state(deck: &str, material: &str, v_flyer: f64) -> ((f64, f64), (f64, f64)) {
    let text = std::fs::read_to_string(inputs().join(deck)).unwrap();
    // stop at the second of the deck's ten dumps: both shocks still in the plates
    let text = text
        .replace("max_time = 1.0e-6", "max_time = 0.2e-6")
        .replace("restart_dumps = 10", "restart_dumps = 2");
    let pr = sphc::problem::load_str(&text, deck, Some(&inputs())).unwrap();
    let dir = scratch(deck);
    sphc::driver::run_problem(&pr, &dir, ScreenMode::Quiet, false).unwrap();
    let d = sphc::dump::read_dump(&dir.join("s.02")).unwrap();
    let t: f64 = 0.2e-6;
    let m = &pr.materials.materials[pr.materials.find(material).unwrap()];
    let up = 0.5 * v_flyer;
    let us = m.cs_0 + m.s_shock * up;
    let p_h = m.rho_0 * us * up;
    // between the shocks: within a quarter of the shocked width of the interface
    let x_if = up * t;
    let half = 0.25 * (us - up) * t;
    let p = &d.particles;
    let sel: Vec<usize> = (0..p.len())
        .filter(|&i| (p.s.x[i].x - x_if).abs() < half)
        .collect();
    assert!(sel.len() > 20, "enough particles in the shocked zone");
    let p_num = median(sel.iter().map(|&i| p.p[i]).collect());
    let u_num = median(sel.iter().map(|&i| p.s.v[i].x).collect());
    std::fs::remove_dir_all(&dir).ok();
    ((p_num, u_num), (p_h, up))
}

#[test]
fn aluminium_at_1_km_s_gives_its_hugoniot_pressure() {
    let ((p, u), (p_h, up)) = shocked_state("flyer_al.inp", "al6061", 1.0e5);
    let err = (p - p_h).abs() / p_h;
    assert!(
        err < HUGONIOT_TOL,
        "P = {p:e} vs Hugoniot {p_h:e} ({err:e})"
    );
    assert!((u - up).abs() / up < UP_TOL, "up = {u} vs {up}");
    // the issue quotes about 8.3 GPa; the built-in constants give 8.14 GPa
    assert!((p_h / 8.3e10 - 1.0).abs() < HUGONIOT_TOL, "{p_h:e}");
}

#[test]
fn copper_at_2_km_s_gives_its_hugoniot_pressure() {
    let ((p, u), (p_h, up)) = shocked_state("flyer_cu.inp", "cu", 2.0e5);
    let err = (p - p_h).abs() / p_h;
    assert!(
        err < HUGONIOT_TOL,
        "P = {p:e} vs Hugoniot {p_h:e} ({err:e})"
    );
    assert!((u - up).abs() / up < UP_TOL, "up = {u} vs {up}");
}
