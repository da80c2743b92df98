//! Individual (block, power-of-two) time steps, `time_steps = individual`
//! (src/sim/block.rs, src/physics/active.rs), against truths:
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

use common::riemann::Riemann;
use common::runs::{edited_deck, inputs, run_deck, TempDir};
use sphc::config::{spec_from_problem, RunSpec, ScreenMode};
use sphc::particles::{Particles, Vec3};
use sphc::physics::active::{evaluate_due, Lists};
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
    // no predicted density is asked for with every particle due
    let due = evaluate_due(
        &spec.physics,
        c,
        0.0,
        &p.s,
        |_| f64::NAN,
        &all,
        &mut Lists::default(),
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

/// Some particles due: each gets exactly (bit for bit) the rates, density
/// and step an evaluation of every particle gives it, when the others bring
/// the densities that evaluation summed — at a first substep (a fresh tree)
/// and a second (the tree refitted). The due lists in exact reach, the
/// refitted tree and the EOS of only the particles the due sums read
/// therefore change nothing; a neighbour whose EOS were skipped would bring
/// a zero pressure and sound speed.
fn some_due_get_the_rates_of_all_due(deck: &str, edits: &[(&str, &str)]) {
    let (spec, mut p) = state(&edited_deck(deck, edits), deck);
    for (i, v) in p.s.v.iter_mut().enumerate() {
        let k = i as f64;
        *v = Vec3::new(3e4 * (0.37 * k).sin(), 2e4 * (0.11 * k).cos(), 0.0);
        if spec.physics.dim() == 3 {
            v.z = 1e4 * (0.05 * k).sin();
        }
        if spec.physics.dim() < 2 {
            v.y = 0.0;
        }
    }
    let c = sphc::sim::consts(&p);
    let n = p.len();
    let mut lists = Lists::default();
    let all: Vec<u32> = (0..n as u32).collect();
    let full = evaluate_due(
        &spec.physics,
        c,
        0.0,
        &p.s,
        |_| f64::NAN,
        &all,
        &mut lists,
        &mut Timers::new(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    // scattered particles (leaves with few due) and a block of them (leaves
    // with many: the lists made from a leaf's sorted candidates)
    let block = n / 3..n / 3 + n / 10;
    let due: Vec<u32> = (0..n as u32)
        .filter(|&i| i % 7 == 0 || block.contains(&(i as usize)))
        .collect();
    assert!(due.len() < n / 2, "{deck}: some particles are not due");
    for substep in ["first", "second"] {
        let part = evaluate_due(
            &spec.physics,
            c,
            0.0,
            &p.s,
            |i| full.derived.rho[i],
            &due,
            &mut lists,
            &mut Timers::new(),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert!(part.derived.rho.is_empty(), "{deck}: no fields of all");
        let pick = |v: &[f64]| bits(&due.iter().map(|&i| v[i as usize]).collect::<Vec<_>>());
        let pick3 = |v: &[Vec3]| bits3(&due.iter().map(|&i| v[i as usize]).collect::<Vec<_>>());
        let what = format!("{deck}, {substep} substep");
        assert_eq!(bits(&part.rho), pick(&full.rho), "{what}: density");
        assert_eq!(bits3(&part.dv), pick3(&full.dv), "{what}: dv/dt");
        assert_eq!(bits(&part.de), pick(&full.de), "{what}: de/dt");
        assert_eq!(bits(&part.dh), pick(&full.dh), "{what}: dh/dt");
        assert_eq!(bits(&part.drho), pick(&full.drho), "{what}: drho/dt");
        assert_eq!(bits(&part.dt), pick(&full.dt), "{what}: step limit");
    }
    assert!(
        lists.refits >= 1 && lists.tree_builds == 1,
        "{deck}: one tree built, then refitted"
    );
}

#[test]
fn some_due_get_the_rates_of_all_due_1d_2d_3d() {
    some_due_get_the_rates_of_all_due("shock.inp", &[]);
    some_due_get_the_rates_of_all_due("sod2d.inp", &[]);
    some_due_get_the_rates_of_all_due(
        "sedov3d.inp",
        &[("do_shell 0.02 0.24", "do_shell 0.02 0.08")],
    );
}

// ---- the shock tube against the exact Riemann solution ------------------

/// shock.inp's RKF error control line, replaced by the option.
const INDIVIDUAL: (&str, &str) = ("err_tol = 1.e-4", "time_steps = individual");
/// The block steps' L1 error of density may exceed the global step's by
/// this factor: the leapfrog at time_step_courant 0.1 is second order like
/// RKF 2(3), and the shock's error is the smearing of the viscosity, which
/// neither step changes much (measured: 1.0x; see docs/validation.md).
const SOD_L1_FACTOR: f64 = 1.1;
/// |Echeck| of the shock tube under block steps, %: the leapfrog
/// conserves energy to its step error (measured 7e-5 %), not exactly.
const SOD_ECHECK_PCT: f64 = 0.01;
/// Total momentum against the walls' impulse (p_L − p_R) t before a wave
/// reaches a wall (t ≤ 3e-7 s): exact to rounding with the global step;
/// block steps kick a pair's two particles at different times, so it is
/// kept only to the step error (measured 9e-5 relative).
const SOD_MOMENTUM_REL: f64 = 1e-3;
/// The perfect gas's R of the manual, erg/(g K), and the tube's 300 K.
const GAS_R_T: f64 = 8.317e7 * 300.0;

fn l1_rho(d: &sphc::dump::LoadedDump) -> f64 {
    let r: Riemann = common::shock41::exact();
    let t = common::runs::meta_time(d);
    let p = &d.particles;
    let xs: Vec<f64> = p.s.x.iter().map(|x| x.x).collect();
    let vol: Vec<f64> = p.m.iter().zip(&p.rho).map(|(m, rho)| m / rho).collect();
    common::l1_error(&xs, &p.rho, |x| r.at(0.0, t, x).rho, Some(&vol))
}

fn status_num(dir: &std::path::Path, key: &str) -> f64 {
    let text = std::fs::read_to_string(dir.join("status_final.txt")).expect("status_final.txt");
    text.lines()
        .filter_map(|l| l.split_once(" = "))
        .find(|(k, _)| k.trim() == key)
        .and_then(|(_, v)| v.trim().trim_matches('"').parse().ok())
        .unwrap_or_else(|| panic!("status_final.txt has no {key}"))
}

#[test]
fn shock_tube_against_the_exact_solution() {
    let ind = run_deck("shock.inp", &[INDIVIDUAL], "block-sod-i");
    let glob = run_deck("shock.inp", &[], "block-sod-g");
    let (di, dg) = (ind.dump(15), glob.dump(15));
    assert_eq!(
        common::runs::meta_time(&di),
        1.5e-6,
        "the last dump lands on max_time"
    );
    let (ei, eg) = (l1_rho(&di), l1_rho(&dg));
    let ec = status_num(ind.dir.path(), "Echeck_percent");
    eprintln!("shock tube L1(rho): individual {ei:.4e}, global {eg:.4e}; Echeck {ec:.3e} %");
    assert!(
        ei <= SOD_L1_FACTOR * eg,
        "L1 {ei} against the global step's {eg}"
    );
    assert!(ec.abs() < SOD_ECHECK_PCT, "Echeck {ec} %");
    // momentum: the walls' impulse (ρ_L − ρ_R) R T t per unit area
    let (time, px) = (ind.column("time"), ind.column("px"));
    let mut checked = 0;
    for (&t, &p) in time.iter().zip(&px) {
        if t > 0.0 && t <= 3e-7 {
            let want = 3.0 * GAS_R_T * t;
            assert!(
                ((p - want) / want).abs() < SOD_MOMENTUM_REL,
                "t {t}: px {p} against {want}"
            );
            checked += 1;
        }
    }
    assert!(
        checked >= 10,
        "{checked} history rows before the waves reach a wall"
    );
    // mass: every history row the setup's, bit for bit
    let tm = ind.column("TM");
    assert!(
        tm.iter().all(|m| m.to_bits() == tm[0].to_bits()),
        "TM {tm:?}"
    );
}

// ---- a 3D Sedov blast ----------------------------------------------------

/// ξ0 for γ = 5/3, from `sphc::exact::sedov` (tested there against
/// Kamm & Timmes 2007).
fn xi0() -> f64 {
    sphc::exact::sedov::Sedov::new(5.0 / 3.0).xi0
}
const SEDOV_SPACING: f64 = 0.01;
/// The blast radius (half-way down the shell-binned density front) against
/// Sedov–Taylor: SPH smears the front over 2h (13–17 % of R here) and the
/// hot start is 2 spacings wide; the global step's is +4.8 % at 5e-9 s
/// (docs/validation.md), so the same 10 % as multi_dim.rs.
const SEDOV_R_REL: f64 = 0.1;
/// |Echeck| of the blast, %: the leapfrog's energy error at
/// time_step_courant 0.1 (measured 0.12 % here, 0.14 % on the whole
/// sedov3d.inp; the global RKF step's is 2e-3 %).
const SEDOV_ECHECK_PCT: f64 = 0.5;

#[test]
fn sedov_blast_radius_and_energy() {
    let run = run_deck(
        "sedov3d.inp",
        &[
            ("err_tol = 1.e-4", "time_steps = individual"),
            ("max_time = 1.e-8", "max_time = 5.e-9"),
            ("restart_dumps = 2", "restart_dumps = 1"),
            ("do_shell 0.02 0.24", "do_shell 0.02 0.16"),
        ],
        "block-sedov",
    );
    let q = &run.dump(0).particles;
    let e_cold = q.s.e.iter().copied().fold(f64::INFINITY, f64::min);
    let e_blast: f64 = 8.0
        * (0..q.len())
            .map(|i| q.m[i] * (q.s.e[i] - e_cold))
            .sum::<f64>();
    let d = run.dump(1);
    let t = common::runs::meta_time(&d);
    let r_st = xi0() * (e_blast * t * t).powf(0.2);
    // shells one spacing thick, out to 16 spacings
    let (rs, peak) = common::blast_radius(&d, SEDOV_SPACING, 16);
    let ec = status_num(run.dir.path(), "Echeck_percent");
    eprintln!(
        "sedov (individual): N {} E {e_blast:.4e} t {t:e} R {rs:.4} Sedov {r_st:.4} ({:+.2} %) peak {peak:.3} Echeck {ec:.3e} %",
        d.particles.len(),
        100.0 * (rs / r_st - 1.0)
    );
    assert!(
        ((rs - r_st) / r_st).abs() < SEDOV_R_REL,
        "R {rs} against {r_st}"
    );
    assert!(ec.abs() < SEDOV_ECHECK_PCT, "Echeck {ec} %");
    let tm = run.column("TM");
    assert!(
        tm.iter().all(|m| m.to_bits() == tm[0].to_bits()),
        "TM {tm:?}"
    );
}

// ---- a gas at rest stays at rest -----------------------------------------

/// The largest speed a uniform gas at rest between reflecting walls may
/// pick up, in units of its sound speed: the lattice's forces cancel to
/// rounding (1e-16 of p/(ρh) per pair), far below this.
const STATIC_SPEED: f64 = 1e-9;

#[test]
fn uniform_gas_at_rest_stays_at_rest() {
    let text = "problem_title \"static\"\n dimension = 2\n nparticles = 400\n max_time = 2e-6\n\
                restart_dumps = 1\n time_steps = individual\nboundary xmin reflect\nboundary xmax reflect\n\
                boundary ymin reflect\nboundary ymax reflect\nset_region \"gas\"\n material pg\n eos pg\n\
                gamma = 5/3\n mu = 1\n density = 1\n temp = 300\nend_region\nbegin_region \"gas\"\n\
                do_block 1 1\n origin 0 0\n";
    let dir = TempDir::new("block-static");
    let pr = sphc::problem::load_str(text, "static.inp", Some(&inputs()))
        .unwrap_or_else(|e| panic!("{e}"));
    sphc::driver::run_problem(&pr, dir.path(), ScreenMode::Quiet, false)
        .unwrap_or_else(|e| panic!("{e}"));
    let d = sphc::dump::read_dump(&dir.path().join("s.01")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(common::runs::meta_time(&d), 2e-6);
    let p = &d.particles;
    // (the sound speed is not a dump column: the perfect gas's √(γ p/ρ))
    let c = (0..p.len())
        .map(|i| (5.0 / 3.0 * p.p[i] / p.rho[i]).sqrt())
        .fold(f64::INFINITY, f64::min);
    let vmax = p.s.v.iter().map(|v| v.norm()).fold(0.0, f64::max);
    eprintln!("static box: |v|max/c = {:.3e}", vmax / c);
    assert!(vmax < STATIC_SPEED * c, "|v| {vmax} against c {c}");
}

// ---- exactness -------------------------------------------------------------

fn sphc_cmd(dir: &std::path::Path, args: &[&str], threads: &str) {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_sphc"))
        .args(args)
        .arg(dir)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .expect("sphc runs");
    assert!(
        o.status.success(),
        "sphc {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn restart_from_a_middle_dump_continues_bit_for_bit() {
    let decks = TempDir::new("block-restart-deck");
    let deck = decks.path().join("shock_i.inp");
    std::fs::write(&deck, edited_deck("shock.inp", &[INDIVIDUAL])).expect("deck");
    let deck = deck.to_str().expect("utf-8 path");
    let full = TempDir::new("block-restart-full");
    sphc_cmd(full.path(), &["-q", "i", deck], "1");
    for k in [0, 7, 14] {
        let d = TempDir::new(&format!("block-restart-k{k}"));
        common::runs::stage_restart(full.path(), d.path(), k);
        sphc_cmd(d.path(), &["-q", "r", "i", deck], "2");
        let mut names = common::runs::dump_files(k..=15, &["", ".par"]);
        names.extend(common::runs::END_FILES.iter().map(|s| s.to_string()));
        common::runs::assert_same_files(
            full.path(),
            d.path(),
            &names,
            &format!("after a restart from s.{k:02}"),
        );
    }
}

/// Every file of a run of `deck` (with edits) in a pool of `threads`.
fn run_in_pool(deck: &str, edits: &[(&str, &str)], threads: usize, tag: &str) -> TempDir {
    let text = edited_deck(deck, edits);
    let dir = TempDir::new(&format!("{tag}-{threads}"));
    let pr =
        sphc::problem::load_str(&text, deck, Some(&inputs())).unwrap_or_else(|e| panic!("{e}"));
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool")
        .install(|| sphc::driver::run_problem(&pr, dir.path(), ScreenMode::Quiet, false))
        .unwrap_or_else(|e| panic!("{deck}: {e}"));
    dir
}

fn files(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("run folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn one_and_two_threads_write_the_same_bytes() {
    for (deck, tag) in [("shock.inp", "block-thr-1d"), ("sod2d.inp", "block-thr-2d")] {
        let a = run_in_pool(deck, &[INDIVIDUAL], 1, tag);
        let b = run_in_pool(deck, &[INDIVIDUAL], 2, tag);
        let names = files(a.path());
        assert_eq!(names, files(b.path()), "{deck}: file sets");
        assert!(names.iter().any(|n| n == "s.03"), "{deck}: {names:?}");
        common::runs::assert_same_files(
            a.path(),
            b.path(),
            &names,
            &format!("{deck}: 1 against 2 threads"),
        );
    }
}

#[test]
fn time_steps_global_written_out_changes_no_byte() {
    let plain = run_in_pool("shock.inp", &[], 1, "block-off-plain");
    let said = run_in_pool(
        "shock.inp",
        &[(
            "err_tol = 1.e-4",
            "err_tol = 1.e-4\n    time_steps = global",
        )],
        1,
        "block-off-said",
    );
    let names = files(plain.path());
    assert_eq!(names, files(said.path()));
    common::runs::assert_same_files(
        plain.path(),
        said.path(),
        &names,
        "with time_steps = global",
    );
}

#[test]
fn unsupported_combinations_are_refused_at_their_line() {
    let refusal = |text: &str| {
        let pr = sphc::problem::load_str(text, "t.inp", None).unwrap_or_else(|e| panic!("{e}"));
        sphc::config::check_supported(&pr)
            .err()
            .map(|e| e.to_string())
    };
    let region = "set_region gas\n material pg\n eos pg\n gamma = 5/3\n mu = 1\n density = 1\nend_region\nbegin_region gas\n do_block 1\nend_region\n";
    for (stmt, word) in [
        ("continuity = true", "continuity"),
        ("visc_switch = true", "visc_switch"),
        ("x_sph = true", "x_sph"),
        ("err_tol = 1e-3", "no effect"),
        ("courant = 0.3", "no effect"),
        ("boundary xmin soft_reflect", "soft_reflect"),
    ] {
        let m = refusal(&format!(
            "dx = 0.1\ntime_steps = individual\n{stmt}\n{region}"
        ))
        .unwrap_or_else(|| panic!("{stmt} accepted"));
        assert!(m.starts_with("t.inp:3:"), "{stmt}: {m}");
        assert!(m.contains(word), "{stmt}: {m}");
    }
    for stmt in ["time_step_levels = 5", "time_step_courant = 0.2"] {
        let m = refusal(&format!("dx = 0.1\n{stmt}\n{region}"))
            .unwrap_or_else(|| panic!("{stmt} accepted"));
        assert!(
            m.starts_with("t.inp:2:") && m.contains("no effect"),
            "{stmt}: {m}"
        );
    }
    assert_eq!(
        refusal(&format!("dx = 0.1\ntime_steps = individual\n{region}")),
        None
    );
}

/// `sphc d` traces the RKF stages: with individual steps it is refused,
/// naming the `time_steps` line, before any work: the data folder it
/// names is not even created.
#[test]
fn debug_mode_is_refused_with_individual_steps() {
    let decks = TempDir::new("block-debug-deck");
    let deck = decks.path().join("sod.inp");
    std::fs::write(&deck, edited_deck("shock.inp", &[INDIVIDUAL])).expect("deck written");
    let run = TempDir::new("block-debug-run");
    let data = run.path().join("new");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_sphc"))
        .args(["-q", "d", "i"])
        .arg(&deck)
        .arg(&data)
        .output()
        .expect("sphc runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "sphc d ran: {err}");
    assert!(
        err.contains("sod.inp:") && err.contains("`sphc d` with `time_steps = individual`"),
        "{err}"
    );
    assert!(!data.exists(), "the refused run created its data folder");
}
