//! Results do not depend on the thread count (project standard): the 1D
//! shock deck and the 2D shock deck, each run in a rayon pool of 1 and of 2
//! threads, must write byte-identical files — every restart dump and its
//! .par, the history and the status files (none carries a wall-clock field).

use std::path::{Path, PathBuf};

fn inputs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("inputs")
}

/// Run `deck` (with textual edits) in a pool of `threads` threads; returns
/// the run folder.
fn run_in_pool(deck: &str, edits: &[(&str, &str)], threads: usize, tag: &str) -> PathBuf {
    let mut text = std::fs::read_to_string(inputs().join(deck)).expect("deck");
    for (from, to) in edits {
        assert!(text.contains(from), "{deck}: no `{from}` to edit");
        text = text.replace(from, to);
    }
    let dir = std::env::temp_dir().join(format!(
        "sphc-threads-{tag}-{threads}-{}",
        crate::common::uid()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let pr =
        sphc::problem::load_str(&text, deck, Some(&inputs())).unwrap_or_else(|e| panic!("{e}"));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    pool.install(|| {
        sphc::driver::run_problem(&pr, &dir, sphc::output::ScreenMode::Quiet, false)
            .unwrap_or_else(|e| panic!("{deck} with {threads} threads: {e}"))
    });
    dir
}

/// Names of the files of a run folder, sorted.
fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("run folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn assert_identical_runs(deck: &str, edits: &[(&str, &str)], tag: &str, min_dumps: usize) {
    let one = run_in_pool(deck, edits, 1, tag);
    let two = run_in_pool(deck, edits, 2, tag);
    let names = files(&one);
    assert_eq!(names, files(&two), "{deck}: different file sets");
    let dumps = names
        .iter()
        .filter(|n| n.starts_with("s.") && !n.ends_with(".par"))
        .count();
    assert!(dumps >= min_dumps, "{deck}: only {dumps} dumps: {names:?}");
    for want in ["history", "history_final", "status_final.txt"] {
        assert!(names.iter().any(|n| n == want), "{deck}: no {want}");
    }
    for n in &names {
        let a = std::fs::read(one.join(n)).expect("file");
        let b = std::fs::read(two.join(n)).expect("file");
        let first = a.iter().zip(&b).position(|(x, y)| x != y);
        assert!(
            a == b,
            "{deck}: {n} differs between 1 and 2 threads (lengths {} / {}, first differing byte {first:?})",
            a.len(),
            b.len()
        );
    }
    let _ = std::fs::remove_dir_all(&one);
    let _ = std::fs::remove_dir_all(&two);
}

#[test]
fn shock_1d_same_bytes_with_1_and_2_threads() {
    assert_identical_runs("shock.inp", &[], "shock", 16);
}

#[test]
fn shock_1d_bs32_same_bytes_with_1_and_2_threads() {
    assert_identical_runs(
        "shock.inp",
        &[("err_tol = 1.e-4", "err_tol = 1.e-4\ntime_integrator = bs32")],
        "shock-bs32",
        16,
    );
}

#[test]
fn sod_2d_same_bytes_with_1_and_2_threads() {
    // half the end time keeps the test short; walls and corners are all exercised
    assert_identical_runs(
        "sod2d.inp",
        &[("max_time = 1.5e-6", "max_time = 0.75e-6")],
        "sod2d",
        4,
    );
}

/// A strength run (VSP bonds, per-bond plastic state in .nbr) writes the
/// same bytes with 1 and 2 threads, bond files included.
#[test]
fn strength_1d_same_bytes_with_1_and_2_threads() {
    assert_identical_runs(
        "flyer_ep.inp",
        &[
            ("max_time = 4.0e-6", "max_time = 1.0e-6"),
            ("dx = 0.005", "dx = 0.01"),
        ],
        "flyer-ep",
        4,
    );
}

/// flyer_ep.inp made a small 2D plate-on-plate run.
const FLYER_EP_2D: [(&str, &str); 7] = [
    ("dimension = 1", "dimension = 2"),
    ("max_time = 4.0e-6", "max_time = 0.5e-6"),
    ("dx = 0.005", "dx = 0.02"),
    ("do_block 1.0", "do_block 0.2 0.2"),
    ("origin -1.0", "origin -0.2 0"),
    ("do_block 3.0", "do_block 0.4 0.2"),
    ("origin 0\n", "origin 0 0\n"),
];

/// The 2D strength path (bond calibration, plasticity in 2D) likewise.
#[test]
fn strength_2d_same_bytes_with_1_and_2_threads() {
    assert_identical_runs("flyer_ep.inp", &FLYER_EP_2D, "flyer-ep-2d", 4);
}

/// The particle-level yield (`yield_ensemble`) in 2D: its gather per
/// particle and the pair rule min(f_i, f_j) keep the bytes.
#[test]
fn strength_ensemble_2d_same_bytes_with_1_and_2_threads() {
    let mut edits = FLYER_EP_2D.to_vec();
    edits.push((
        "strength_model = elas_perf_plas",
        "strength_model = elas_perf_plas\n    yield_ensemble = true",
    ));
    assert_identical_runs("flyer_ep.inp", &edits, "flyer-ep-2d-ens", 4);
}

/// A fracture run (broken flags in .nbr, nfrac, phase −10, the fragments
/// tables f.##) writes the same bytes with 1 and 2 threads.
#[test]
fn fracture_1d_same_bytes_with_1_and_2_threads() {
    assert_identical_runs(
        "spall.inp",
        &[("max_time = 4.0e-6", "max_time = 2.5e-6")],
        "spall",
        4,
    );
}

/// 2D fracture with Weibull flaws (the seeded per-particle draw, the
/// `weibull` column) likewise.
#[test]
fn fracture_weibull_2d_same_bytes_with_1_and_2_threads() {
    assert_identical_runs(
        "spall.inp",
        &[
            ("dimension = 1", "dimension = 2"),
            ("max_time = 4.0e-6", "max_time = 1.2e-6"),
            ("dx = 0.005", "dx = 0.02"),
            ("do_block 0.2", "do_block 0.2 0.2"),
            ("origin -0.2", "origin -0.2 0"),
            ("do_block 1.0", "do_block 0.6 0.2"),
            ("origin 0\n", "origin 0 0\n"),
            (
                "material al6061\n    eos usup\nend_region\n#",
                "material al6061\n    eos usup\n    weibull 0.5\nend_region\n#",
            ),
        ],
        "spall-2d",
        4,
    );
}

#[test]
fn gas_options_same_bytes_with_1_and_2_threads() {
    // every family of issue 14 on (thermal diffusion and conductivity pass,
    // XSPH pre-pass, pstab/p_offset, the viscosity switch's evolved alpha)
    assert_identical_runs(
        "sod2d.inp",
        &[
            ("max_time = 1.5e-6", "max_time = 0.3e-6"),
            (
                "    smooth_vars = 1",
                "    smooth_vars = 1\n    av_g1 = 1\n    av_g2 = 1\n    av_cond = 1\n    x_sph = true\n    pstab = true\n    p_offset = 0.1\n    visc_switch = true\n    balsara = true\n    total_energy = true",
            ),
        ],
        "sod2d-gas",
        4,
    );
}

#[test]
fn cd_switch_same_bytes_with_1_and_2_threads() {
    // Cullen & Dehnen's two passes (corrected gradients of v and of the
    // pressure acceleration, the walls' ghosts imaged) with the shear
    // limiter's pass and Balsara's
    assert_identical_runs(
        "sod2d.inp",
        &[
            ("max_time = 1.5e-6", "max_time = 0.3e-6"),
            (
                "    smooth_vars = 1",
                "    smooth_vars = 1\n    visc_switch = true\n    visc_switch_kind = cd\n    visc_shear_limiter = true\n    balsara = true",
            ),
        ],
        "sod2d-cd",
        4,
    );
}

#[test]
fn division_3d_same_bytes_with_1_and_2_threads() {
    // particle division (§2.9): the grown particle set, its numbers and the
    // children's orientations do not depend on the thread count
    assert_identical_runs("expand3d.inp", &[], "expand3d", 5);
}

/// A cylindrical (RZ) run: the axis ghosts and the hoop terms are gathered
/// per particle like every other sum.
/// The ambient face's layer (columns sorted, several images per source)
/// and its removals: the reduced wind tunnel with ambient side walls.
#[test]
fn ambient_2d_same_bytes_with_1_and_2_threads() {
    assert_identical_runs(
        "tunnel.inp",
        &[
            ("dx = 0.05", "dx = 0.1"),
            ("max_time = 4.e-5", "max_time = 1.e-5"),
            ("restart_dumps = 4", "restart_dumps = 2"),
            ("boundary ymin soft_reflect", "boundary ymin ambient"),
            ("boundary ymax soft_reflect", "boundary ymax ambient"),
        ],
        "ambient2d",
        3,
    );
}

#[test]
fn cylindrical_rz_same_bytes_with_1_and_2_threads() {
    assert_identical_runs(
        "sedov_rz.inp",
        &[("max_time = 1.e-8", "max_time = 2.e-9")],
        "sedov_rz",
        2,
    );
}
