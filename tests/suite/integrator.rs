//! `time_integrator` (§2.4, sphc extension): Bogacki–Shampine 3(2) beside
//! the manual's Fehlberg 2(3). The pairs' order conditions, their dt³
//! convergence and the three evaluations per step are tested in
//! src/stepper.rs; here the deck side: the default writes what it always
//! did, bs32 conserves energy better at the same err_tol, and it is refused
//! with the block steps that do not read it. (Restarts and thread counts:
//! restart.rs, threads.rs.)

use crate::common;

use common::runs::{run_deck, Run};

/// The shock tube's err_tol line, and it with an integrator named.
const ERR_TOL: &str = "err_tol = 1.e-4";
const BS32: (&str, &str) = (ERR_TOL, "err_tol = 1.e-4\ntime_integrator = bs32");

fn files(run: &Run) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(run.dir.path())
        .expect("run folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| !n.ends_with(".lock"))
        .collect();
    v.sort();
    v
}

#[test]
fn rkf23_named_writes_the_same_files_as_unset() {
    let unset = run_deck("shock.inp", &[], "integ-unset");
    let named = run_deck(
        "shock.inp",
        &[(ERR_TOL, "err_tol = 1.e-4\ntime_integrator = rkf23")],
        "integ-rkf23",
    );
    let names = files(&unset);
    assert_eq!(names, files(&named));
    common::runs::assert_same_files(
        unset.dir.path(),
        named.dir.path(),
        &names,
        "with time_integrator = rkf23",
    );
}

/// The run's largest |Echeck| (percent of the initial energy) in the history.
fn worst_echeck(run: &Run) -> f64 {
    run.column("Echeck").iter().fold(0.0, |m, e| m.max(e.abs()))
}

#[test]
fn bs32_conserves_the_shock_tubes_energy_better_at_the_same_tolerance() {
    // The energy is conserved exactly by the equations; what the step loses
    // is its truncation error. Bogacki–Shampine propagates the 3rd-order
    // solution and estimates with the 2nd-order one, so at the same err_tol
    // its error is below Fehlberg's, whose estimate barely sees its own
    // solution's error (measured at err_tol 1e-4, end of run: 3.7e-4 % vs
    // 2.6e-3 %, 502 steps vs 248).
    const GAIN: f64 = 3.0;
    let rkf = run_deck("shock.inp", &[], "integ-e-rkf");
    let bs = run_deck("shock.inp", &[BS32], "integ-e-bs");
    let (e_rkf, e_bs) = (worst_echeck(&rkf), worst_echeck(&bs));
    assert!(e_bs < e_rkf / GAIN, "Echeck bs32 {e_bs} %, rkf23 {e_rkf} %");
}

#[test]
fn bs32_is_refused_with_individual_steps() {
    let region = "set_region gas\n material pg\n eos pg\n gamma = 5/3\n mu = 1\n density = 1\nend_region\nbegin_region gas\n do_block 1\nend_region\n";
    let text = format!("dx = 0.1\ntime_steps = individual\ntime_integrator = bs32\n{region}");
    let pr = sphc::problem::load_str(&text, "t.inp", None).unwrap_or_else(|e| panic!("{e}"));
    let m = sphc::config::check_supported(&pr)
        .err()
        .map(|e| e.to_string())
        .expect("bs32 with individual steps accepted");
    assert!(
        m.starts_with("t.inp:3:") && m.contains("time_integrator") && m.contains("no effect"),
        "{m}"
    );
}

#[test]
fn an_unknown_integrator_is_an_error_at_its_line() {
    let text = common::runs::edited_deck(
        "shock.inp",
        &[(ERR_TOL, "err_tol = 1.e-4\ntime_integrator = rk4")],
    );
    let e = match sphc::problem::load_str(&text, "shock.inp", Some(&common::runs::inputs())) {
        Ok(_) => panic!("rk4 accepted"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("shock.inp:12") && e.contains("rkf23") && e.contains("bs32"),
        "{e}"
    );
}
