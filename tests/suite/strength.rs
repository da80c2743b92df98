//! VSP strength (issue 10, manual §1.2 eq. 6, §3.7–3.10) against truths:
//! elastic wave speeds in 1D, 2D and 3D, the 1D elastic–plastic impact
//! (precursor at the Hugoniot elastic limit, plastic state on the
//! Hugoniot), the Johnson–Cook flow stress, and restarts of a strength run.
//!
//! Wave-speed measurement (docs/strength.md): two blocks of one material
//! in contact, one moving at v0 (along x for a longitudinal wave, along y
//! for a shear wave), the other at rest; the wave from the contact plane
//! carries half of v0. In the resting block, on the centre line (away from
//! the lateral surfaces, whose release has not reached it), the front is
//! where the velocity crosses v0/4; its speed is the difference of its
//! positions at two dumps over the time between them (so the start-up of
//! the front cancels).

use crate::common::runs::{assert_same_files, dump_files, TempDir, END_FILES};
use sphc::output::ScreenMode;

/// The issue's bound on the longitudinal speed.
pub(crate) const C_L_TOL: f64 = 0.02;
/// The issue's bound on the shear speed.
pub(crate) const C_S_TOL: f64 = 0.03;
/// The issue's bound on the precursor amplitude (the HEL).
pub(crate) const HEL_TOL: f64 = 0.05;
/// The issue's bound on the plastic state behind the shock.
const PLASTIC_TOL: f64 = 0.02;
/// Johnson–Cook flow stress against the formula (round-off only).
const JC_TOL: f64 = 1e-12;
/// Without strength the precursor's place (ahead of the shock) moves at
/// less than this fraction of the HEL particle velocity (median; the hydro
/// shock's exponential foot gives about 1 %).
const NO_PRECURSOR_FRAC: f64 = 0.05;
/// Initial speed of the moving block, cm/s (10 m/s: elastic for both
/// materials, strain ~ 1e-3 of yield).
pub(crate) const V0: f64 = 1.0e3;

pub(crate) struct Mat {
    name: &'static str,
    rho: f64,
    c0: f64,
    g: f64,
}

pub(crate) fn mat(name: &'static str) -> Mat {
    let t = sphc::materials::builtin();
    let m = t.get(t.find(name).unwrap());
    Mat {
        name,
        rho: m.rho_0,
        c0: m.cs_0,
        g: m.ey / (2.0 * (1.0 + m.pr)),
    }
}

pub(crate) fn run(text: &str, tag: &str) -> TempDir {
    let pr = sphc::problem::load_str(text, "t.inp", None).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let d = TempDir::new(tag);
    sphc::driver::run_problem(&pr, d.path(), ScreenMode::Quiet, false)
        .unwrap_or_else(|e| panic!("{e}\n{text}"));
    d
}

/// Position of the last crossing of `level` by component `comp` of the
/// velocity along x ≥ 0, averaging the particles of each x within `band`
/// of the centre line (y, z).
fn front(dir: &std::path::Path, dump: &str, comp: usize, level: f64, band: f64) -> f64 {
    let d = sphc::dump::read_dump(&dir.join(dump)).unwrap();
    let p = &d.particles;
    let mut pts: Vec<(f64, f64)> = (0..p.len())
        .filter(|&i| p.s.x[i].y.abs() < band && p.s.x[i].z.abs() < band)
        .map(|i| (p.s.x[i].x, p.s.v[i][comp]))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    // average the samples of one column
    let mut cols: Vec<(f64, f64, f64)> = Vec::new();
    for (x, v) in pts {
        match cols.last_mut() {
            Some(c) if (c.0 - x).abs() < 1e-9 => {
                c.1 += v;
                c.2 += 1.0;
            }
            _ => cols.push((x, v, 1.0)),
        }
    }
    let cols: Vec<(f64, f64)> = cols.into_iter().map(|(x, v, n)| (x, v / n)).collect();
    let mut xf = f64::NAN;
    for w in cols.windows(2) {
        let ((x0, v0), (x1, v1)) = (w[0], w[1]);
        if x0 >= 0.0 && (v0 - level) * (v1 - level) <= 0.0 && v0 != v1 {
            xf = x0 + (level - v0) * (x1 - x0) / (v1 - v0);
        }
    }
    assert!(xf.is_finite(), "{dump}: no front");
    xf
}

/// A wave-speed deck: dimension, material, spacing, end time (two dumps),
/// the moving block's velocity, block lengths along x, the lateral size,
/// extra lines.
#[allow(clippy::too_many_arguments)]
pub(crate) fn wave_deck(
    dim: usize,
    m: &str,
    dx: f64,
    t_end: f64,
    vel: &str,
    lx: f64,
    lat: &[f64],
    extra: &str,
) -> String {
    let (size, org_l, org_r) = match dim {
        1 => (format!("{lx}"), format!("{}", -lx), "0".to_string()),
        2 => (
            format!("{lx} {}", lat[0]),
            format!("{} {}", -lx, -lat[0] / 2.0),
            format!("0 {}", -lat[0] / 2.0),
        ),
        _ => (
            format!("{lx} {} {}", lat[0], lat[1]),
            format!("{} {} {}", -lx, -lat[0] / 2.0, -lat[1] / 2.0),
            format!("0 {} {}", -lat[0] / 2.0, -lat[1] / 2.0),
        ),
    };
    format!(
        "dimension = {dim}\ndx = {dx}\nmax_time = {t_end:e}\nrestart_dumps = 2\ncontinuity = true\nstrength_model = elastic\n{extra}\n\
         set_region left\n material {m}\n eos usup\n velocity {vel}\nend_region\n\
         set_region right\n material {m}\n eos usup\nend_region\n\
         begin_region left\n do_block {size}\n origin {org_l}\n\
         begin_region right\n do_block {size}\n origin {org_r}\n"
    )
}

/// Measured speed of the front between dumps 1 and 2 (times t/2 and t).
pub(crate) fn speed(text: &str, tag: &str, t_end: f64, comp: usize, band: f64) -> f64 {
    let d = run(text, tag);
    let a = front(d.path(), "s.01", comp, 0.25 * V0, band);
    let b = front(d.path(), "s.02", comp, 0.25 * V0, band);
    (b - a) / (0.5 * t_end)
}

pub(crate) fn c_l(m: &Mat) -> f64 {
    ((m.rho * m.c0 * m.c0 + 4.0 * m.g / 3.0) / m.rho).sqrt()
}

pub(crate) fn c_s(m: &Mat) -> f64 {
    (m.g / m.rho).sqrt()
}

pub(crate) fn check(what: &str, m: &Mat, got: f64, want: f64, tol: f64) {
    let err = got / want - 1.0;
    println!(
        "{what} {}: {got:.5e} vs {want:.5e} ({:+.2} %)",
        m.name,
        100.0 * err
    );
    assert!(
        err.abs() < tol,
        "{what} {}: {got:e} vs {want:e} ({err:+e})",
        m.name
    );
}

#[test]
fn longitudinal_wave_speed_1d() {
    for name in ["al6061", "cu"] {
        let m = mat(name);
        let t = 1.0 / c_l(&m); // the front crosses 1 cm
        let deck = wave_deck(1, name, 0.01, t, &format!("{V0:e}"), 1.5, &[], "");
        let v = speed(&deck, &format!("wave1-{name}"), t, 0, 1.0);
        check("1D c_L", &m, v, c_l(&m), C_L_TOL);
        // without strength the same front is slower (near the bulk sound
        // speed c0; the hydro-only front is ragged, so only the gap to c_L
        // is asserted): the test can tell strength from none
        let hydro = speed(
            &deck.replace("strength_model = elastic", ""),
            &format!("wave1h-{name}"),
            t,
            0,
            1.0,
        );
        println!("1D no strength {name}: {hydro:.4e} (c0 {:.4e})", m.c0);
        assert!(
            hydro < c_l(&m) * (1.0 - 2.0 * C_L_TOL),
            "{name} no strength: {hydro:e} vs c_L {:e}",
            c_l(&m)
        );
    }
}

#[test]
fn longitudinal_wave_speed_2d() {
    for name in ["al6061", "cu"] {
        let m = mat(name);
        // the front crosses 0.32 cm; the lateral release (at c_L) never
        // reaches the centre line: half-width > front distance
        let t = 0.32 / c_l(&m);
        let deck = wave_deck(2, name, 0.02, t, &format!("{V0:e}, 0"), 0.5, &[0.9], "");
        check(
            "2D c_L",
            &m,
            speed(&deck, &format!("wave2l-{name}"), t, 0, 0.03),
            c_l(&m),
            C_L_TOL,
        );
    }
}

#[test]
fn shear_wave_speed_2d() {
    for name in ["al6061", "cu"] {
        let m = mat(name);
        // the front crosses 0.2 cm; the release from the lateral surfaces
        // (at c_L ≈ 2 c_s) stays away from the centre line
        let t = 0.2 / c_s(&m);
        let deck = wave_deck(2, name, 0.01, t, &format!("0, {V0:e}"), 0.3, &[0.9], "");
        check(
            "2D c_s",
            &m,
            speed(&deck, &format!("wave2s-{name}"), t, 1, 0.015),
            c_s(&m),
            C_S_TOL,
        );
    }
}

#[test]
fn longitudinal_wave_speed_3d() {
    // reflecting walls at y and z keep the strain uniaxial; the wall rows
    // lag (their bonds across the wall are missing), so the front is read
    // on the centre line of a 16 × 16 section
    let walls = "boundary ymin reflect\nboundary ymax reflect\nboundary zmin reflect\nboundary zmax reflect";
    for name in ["al6061", "cu"] {
        let m = mat(name);
        let t = 0.32 / c_l(&m);
        let deck = wave_deck(
            3,
            name,
            0.02,
            t,
            &format!("{V0:e}, 0, 0"),
            0.4,
            &[0.32, 0.32],
            walls,
        );
        check(
            "3D c_L",
            &m,
            speed(&deck, &format!("wave3l-{name}"), t, 0, 0.03),
            c_l(&m),
            C_L_TOL,
        );
    }
}

#[test]
fn shear_wave_speed_3d() {
    // a slab free in z (a free z surface is traction-free in this shear),
    // wide in y; read on the centre line, mid-thickness. Its surface layers
    // are soft (deficient SPH sums): with 12 layers the mid-plane front ran
    // 3.3 % slow, with 20 layers 2.0 % (al6061)
    for name in ["al6061", "cu"] {
        let m = mat(name);
        let t = 0.16 / c_s(&m);
        let deck = wave_deck(
            3,
            name,
            0.02,
            t,
            &format!("0, {V0:e}, 0"),
            0.24,
            &[0.7, 0.4],
            "",
        );
        check(
            "3D c_s",
            &m,
            speed(&deck, &format!("wave3s-{name}"), t, 1, 0.03),
            c_s(&m),
            C_S_TOL,
        );
    }
}

/// The symmetric-impact states of the elastic–plastic flyer (al6061,
/// elas_perf_plas, 0.5 km/s): the precursor (HEL, its particle velocity)
/// and the plastic shock's (density, pressure), from the jump conditions
/// with σ = P + 2Y/3 in the plastic state and P on the hydro Hugoniot of
/// the linear Us–up fit (the heating of the two-wave path differs from the
/// one-wave Hugoniot's by a fraction of the 2 % bound at 4 GPa).
pub(crate) struct EpStates {
    pub(crate) hel: f64,
    pub(crate) u1: f64,
    pub(crate) rho2: f64,
    pub(crate) p2: f64,
    pub(crate) us: f64,
}

pub(crate) fn ep_states(v: f64) -> EpStates {
    let t = sphc::materials::builtin();
    let m = t.get(t.find("al6061").unwrap());
    let (rho0, c0, s) = (m.rho_0, m.cs_0, m.s_shock);
    let nu = m.pr;
    let y = m.sy;
    let g = m.ey / (2.0 * (1.0 + nu));
    let cl = ((rho0 * c0 * c0 + 4.0 * g / 3.0) / rho0).sqrt();
    let hel = y * (1.0 - nu) / (1.0 - 2.0 * nu);
    let u1 = hel / (rho0 * cl);
    let rho1 = rho0 / (1.0 - u1 / cl);
    let u2 = 0.5 * v;
    let ph = |rho: f64| {
        let eta = 1.0 - rho0 / rho;
        rho0 * c0 * c0 * eta / (1.0 - s * eta).powi(2)
    };
    let (mut lo, mut hi) = (rho1 * (1.0 + 1e-6), rho0 * 1.3);
    let mut us = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        us = (mid * u2 - rho1 * u1) / (mid - rho1);
        let f = ph(mid) + 2.0 * y / 3.0 - hel - rho1 * (us - u1) * (u2 - u1);
        if f > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let rho2 = 0.5 * (lo + hi);
    EpStates {
        hel,
        u1,
        rho2,
        p2: ph(rho2),
        us,
    }
}

pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    assert!(!v.is_empty());
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// (x, vx, p, rho) of the last dump of inputs/flyer_ep.inp with `edits`.
pub(crate) fn flyer_ep(edits: &[(&str, &str)], tag: &str) -> Vec<(f64, f64, f64, f64)> {
    let mut text =
        std::fs::read_to_string(crate::common::runs::inputs().join("flyer_ep.inp")).unwrap();
    for (a, b) in edits {
        assert!(text.contains(a), "{a}");
        text = text.replace(a, b);
    }
    let d = run(&text, tag);
    let dump = sphc::dump::read_dump(&d.path().join("s.04")).unwrap();
    let p = &dump.particles;
    (0..p.len())
        .map(|i| (p.s.x[i].x, p.s.v[i].x, p.p[i], p.rho[i]))
        .collect()
}

/// Manual §3.7 / issue 10: the 1D elastic–plastic impact shows an elastic
/// precursor at the HEL ahead of the plastic shock, whose state is the
/// Hugoniot's; with no_strength there is no precursor.
#[test]
fn elastic_plastic_flyer_has_the_hel_precursor_and_the_hugoniot_state() {
    let want = ep_states(5.0e4);
    let rows = flyer_ep(&[], "flyer-ep");
    let (xs, xe) = flyer_fronts(&want);
    check_flyer_ep(&rows, &want);
    let gap = xe - xs;

    // no strength: where the precursor stood, the material is (nearly) at
    // rest — only the exponential foot of the hydro shock reaches there
    let hydro = flyer_ep(
        &[(
            "strength_model = elas_perf_plas",
            "strength_model = no_strength",
        )],
        "flyer-ep-none",
    );
    let ahead: Vec<f64> = hydro
        .iter()
        .filter(|r| r.0 > xs + 0.3 * gap && r.0 < xe - 0.3 * gap)
        .map(|r| r.1.abs())
        .collect();
    let u_none = median(ahead);
    println!("no strength: median |v| where the precursor stood {u_none:.1} cm/s");
    assert!(
        u_none < NO_PRECURSOR_FRAC * want.u1,
        "precursor without strength: {u_none}"
    );
}

/// The flyer's plastic shock and elastic front positions at 4 µs.
fn flyer_fronts(want: &EpStates) -> (f64, f64) {
    let t = 4.0e-6;
    (want.us * t, c_l(&mat("al6061")) * t)
}

/// The precursor at the HEL (within HEL_TOL) and the plastic state of the
/// Hugoniot (within PLASTIC_TOL) of a flyer_ep run's last dump.
pub(crate) fn check_flyer_ep(rows: &[(f64, f64, f64, f64)], want: &EpStates) {
    let v = 5.0e4;
    // precursor: between the plastic shock and the elastic front, with a
    // margin of a quarter of the gap at each end (the fronts' widths)
    let (xs, xe) = flyer_fronts(want);
    let gap = xe - xs;
    let pre: Vec<f64> = rows
        .iter()
        .filter(|r| r.0 > xs + 0.3 * gap && r.0 < xe - 0.3 * gap)
        .map(|r| r.1)
        .collect();
    assert!(pre.len() >= 8, "{} precursor particles", pre.len());
    let u1 = median(pre);
    let hel = want.hel * u1 / want.u1;
    let err = hel / want.hel - 1.0;
    println!(
        "HEL: {hel:.4e} vs {:.4e} ({:+.2} %), u1 {u1:.1} vs {:.1}",
        want.hel,
        100.0 * err,
        want.u1
    );
    assert!(err.abs() < HEL_TOL, "HEL {hel:e} vs {:e}", want.hel);
    // plastic state: behind the shock, ahead of the flyer's release
    let plastic: Vec<&(f64, f64, f64, f64)> = rows
        .iter()
        .filter(|r| r.0 > 0.5 * xs && r.0 < 0.9 * xs)
        .collect();
    assert!(plastic.len() >= 20);
    let p2 = median(plastic.iter().map(|r| r.2).collect());
    let rho2 = median(plastic.iter().map(|r| r.3).collect());
    let up = median(plastic.iter().map(|r| r.1).collect());
    println!(
        "plastic: P {p2:.4e} vs {:.4e} ({:+.2} %), rho {rho2:.5} vs {:.5}, up {up:.1}",
        want.p2,
        100.0 * (p2 / want.p2 - 1.0),
        want.rho2
    );
    assert!(
        (p2 / want.p2 - 1.0).abs() < PLASTIC_TOL,
        "P2 {p2:e} vs {:e}",
        want.p2
    );
    assert!(
        (rho2 / want.rho2 - 1.0).abs() < PLASTIC_TOL,
        "rho2 {rho2} vs {}",
        want.rho2
    );
    assert!((up / (0.5 * v) - 1.0).abs() < PLASTIC_TOL, "up {up}");
}

/// The particle-level yield of the bond ensemble (`yield_ensemble`) in the
/// same 1D impact: in 1D the von Mises surface of the bonds' uniaxial-strain
/// deviator is the pair rule's |τ| = 2Y/3, so the precursor is at the HEL
/// and the plastic state on the Hugoniot within the same bounds.
#[test]
fn yield_ensemble_flyer_has_the_hel_precursor_and_the_hugoniot_state() {
    let want = ep_states(5.0e4);
    let rows = flyer_ep(
        &[(
            "strength_model = elas_perf_plas",
            "strength_model = elas_perf_plas\n    yield_ensemble = true",
        )],
        "flyer-ep-ensemble",
    );
    check_flyer_ep(&rows, &want);
}

/// §3.7, §3.9, §3.10: the Johnson–Cook flow stress of the code is the
/// formula [A + B εⁿ][1 + C ln ε̇][1 − T*ᵐ] (OFHC Cu constants of the
/// Taylor deck) at a table of strains, rates and temperatures.
#[test]
fn johnson_cook_flow_stress_is_the_formula() {
    use sphc::physics::strength::{FlowLaw, JcParams, Model};
    let (a, b, n, c, m, tmelt) = (9.0e8, 2.92e9, 0.31, 0.025, 1.09, 1356.0);
    let law = FlowLaw {
        model: Model::JohnsonCook,
        sy: a,
        st: 2.16e9,
        em: 0.48,
        ey: 1.284e12,
        jc: Some(JcParams { a, b, n }),
        c: Some(c),
        m: Some(m),
        tmelt,
    };
    for eps in [0.0, 1e-3, 0.05, 0.3, 1.2] {
        for rate in [1.0, 10.0, 1.0e3, 1.0e5] {
            for temp in [300.0, 500.0, 900.0, 1300.0] {
                let ts: f64 = (temp - 300.0) / (tmelt - 300.0);
                let want =
                    (a + b * f64::powf(eps, n)) * (1.0 + c * f64::ln(rate)) * (1.0 - ts.powf(m));
                let got = law.flow_stress(eps, rate, temp);
                assert!(
                    ((got - want) / want).abs() < JC_TOL,
                    "ε {eps} ε̇ {rate} T {temp}: {got:e} vs {want:e}"
                );
            }
        }
    }
    // one-argument form: A = Sy, B = (St − Sy)/(Em − εy)ⁿ
    let one = JcParams::from_args(&[0.3], 2.76e9, 3.1e9, 0.12, 7.4e11).unwrap();
    assert_eq!(one.a, 2.76e9);
    let want_b = (3.1e9 - 2.76e9) / f64::powf(0.12 - 2.76e9 / 7.4e11, 0.3);
    assert!(((one.b - want_b) / want_b).abs() < JC_TOL);
}

/// A strength run restarted from a middle dump with its rs.nbr writes the
/// same bytes as the uninterrupted run (dumps, bond files, history,
/// status); without rs.nbr the restart is refused.
#[test]
fn strength_run_restarts_bit_for_bit_from_its_bonds() {
    restart_from_bonds("", "ep-restart");
}

/// The same with the particle-level yield (`yield_ensemble`): its state is
/// the bonds' (eps_p, yield_state), so rs.nbr restarts it bit for bit.
#[test]
fn yield_ensemble_run_restarts_bit_for_bit_from_its_bonds() {
    restart_from_bonds("\n    yield_ensemble = true", "ens-restart");
}

fn restart_from_bonds(extra: &str, tag: &str) {
    use std::process::Command;
    let deck_text = std::fs::read_to_string(crate::common::runs::inputs().join("flyer_ep.inp"))
        .unwrap()
        .replace("max_time = 4.0e-6", "max_time = 1.0e-6")
        .replace("dx = 0.005", "dx = 0.01")
        .replace(
            "strength_model = elas_perf_plas",
            &format!("strength_model = elas_perf_plas{extra}"),
        );
    let full = TempDir::new(&format!("{tag}-full"));
    let deck = full.path().join("ep.inp");
    std::fs::write(&deck, &deck_text).unwrap();
    let sphc = |dir: &std::path::Path, args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_sphc"))
            .args(args)
            .arg(dir)
            .env("RAYON_NUM_THREADS", "1")
            .output()
            .unwrap()
    };
    let deck_s = deck.to_str().unwrap();
    let run_dir = full.path().join("run");
    std::fs::create_dir_all(&run_dir).unwrap();
    assert!(sphc(&run_dir, &["-q", "i", deck_s]).status.success());
    let read = |p: std::path::PathBuf| {
        std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
    };
    // plastic flow happened: some bond has a plastic strain at the end
    let nbr = String::from_utf8(read(run_dir.join("s.04.nbr"))).unwrap();
    assert!(
        nbr.lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .any(|l| l.split(' ').nth(3) != Some("0")),
        "no plastic bond in s.04.nbr"
    );
    let k = 2;
    let d = TempDir::new(&format!("{tag}-k2"));
    crate::common::runs::stage_restart(&run_dir, d.path(), k);
    // without rs.nbr: refused, naming the file
    let o = sphc(d.path(), &["-q", "r", "i", deck_s]);
    assert!(!o.status.success());
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(msg.contains("rs.nbr"), "{msg}");
    restarted_with_bonds_as_the_run(
        &run_dir,
        d.path(),
        k,
        4,
        &|args| sphc(d.path(), args),
        deck_s,
    );
}

/// Restart the run of `run_dir` from dump k, staged in `dir`, with its
/// s.k.nbr as rs.nbr (`sphc` runs the binary in `dir`); the restart writes
/// dumps k..=last (with .par and .nbr) and the end files byte for byte as
/// the uninterrupted run did.
fn restarted_with_bonds_as_the_run(
    run_dir: &std::path::Path,
    dir: &std::path::Path,
    k: usize,
    last: usize,
    sphc: &dyn Fn(&[&str]) -> std::process::Output,
    deck: &str,
) {
    std::fs::copy(run_dir.join(format!("s.{k:02}.nbr")), dir.join("rs.nbr")).unwrap();
    let o = sphc(&["-q", "r", "i", deck]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let after = "after the restart";
    assert_same_files(
        run_dir,
        dir,
        &dump_files(k..=last, &["", ".par", ".nbr"]),
        after,
    );
    assert_same_files(run_dir, dir, &END_FILES, after);
}

/// Angular momentum L_z about the centre of mass, ω = L/I and the largest
/// particle separation (the rod's length) of a dump; and the torque
/// Σ m x × a of its accelerations relative to Σ m |x||a|.
pub(crate) fn rod_state(path: &std::path::Path) -> (f64, f64, f64, f64) {
    let d = sphc::dump::read_dump(path).unwrap();
    let p = &d.particles;
    let m: f64 = p.m.iter().sum();
    let xc = (0..p.len())
        .map(|i| p.m[i] * p.s.x[i])
        .sum::<sphc::particles::Vec3>()
        / m;
    let (mut l, mut inertia, mut torque, mut scale) = (0.0, 0.0, 0.0, 0.0);
    let mut len: f64 = 0.0;
    for i in 0..p.len() {
        let r = p.s.x[i] - xc;
        l += p.m[i] * (r.x * p.s.v[i].y - r.y * p.s.v[i].x);
        inertia += p.m[i] * r.norm_squared();
        if !p.a.is_empty() {
            torque += p.m[i] * (r.x * p.a[i].y - r.y * p.a[i].x);
            scale += p.m[i] * r.norm() * p.a[i].norm();
        }
        for j in 0..i {
            len = len.max((p.s.x[i] - p.s.x[j]).norm());
        }
    }
    (
        l,
        l / inertia,
        len,
        if scale > 0.0 {
            torque.abs() / scale
        } else {
            0.0
        },
    )
}

/// Σ m x × a of the VSP and hydro forces vanishes to round-off (central
/// pair forces); the step integrates L to its error tolerance.
const TORQUE_TOL: f64 = 1e-12;
/// L over half a revolution at err_tol 1e-4 (measured 2e-7; 7.7e-7 over two
/// revolutions): the RK2 step, not the forces, sets it.
const L_DRIFT_TOL: f64 = 1e-6;
/// The issue's bounds on ω (0.5 %) and on the length (1 %).
const OMEGA_TOL: f64 = 0.005;
const LENGTH_TOL: f64 = 0.01;

/// Manual §4.2, reduced (40 × 4 particles, half a revolution; the full
/// two-revolution run is in docs/validation.md): the spinning rod keeps
/// its angular momentum, spin rate and length; without strength it flies
/// apart.
#[test]
fn rotating_rod_keeps_its_spin_and_length() {
    let text = std::fs::read_to_string(crate::common::runs::inputs().join("rotrod.inp"))
        .unwrap()
        .replace("dx = 0.1/6", "dx = 0.1/4\n    dump_accel = true")
        .replace("max_time = 2.0e-4", "max_time = 1.6e-4")
        .replace("restart_dumps = 20", "restart_dumps = 2");
    let d = run(&text, "rotrod");
    let (l0, w0, len0, _) = rod_state(&d.path().join("s.00"));
    let (l1, w1, len1, torque) = rod_state(&d.path().join("s.02"));
    println!(
        "rod: dL/L {:.2e}, dω/ω {:.2e}, dlen/len {:.2e}, torque {torque:.1e}",
        l1 / l0 - 1.0,
        w1 / w0 - 1.0,
        len1 / len0 - 1.0
    );
    assert!((w0 / 2.0e4 - 1.0).abs() < 1e-12, "spin set up: {w0}");
    assert!(torque < TORQUE_TOL, "torque {torque:e}");
    assert!((l1 / l0 - 1.0).abs() < L_DRIFT_TOL, "L {l0} -> {l1}");
    assert!((w1 / w0 - 1.0).abs() < OMEGA_TOL, "ω {w0} -> {w1}");
    assert!(
        (len1 / len0 - 1.0).abs() < LENGTH_TOL,
        "length {len0} -> {len1}"
    );
    // without strength: a fluid rod stretches far beyond 1 %
    let fluid = run(
        &text.replace("strength_model = elastic", "strength_model = no_strength"),
        "rotrod-fluid",
    );
    let (_, _, len_f, _) = rod_state(&fluid.path().join("s.02"));
    println!("rod without strength: length {len0:.4} -> {len_f:.4}");
    assert!(
        len_f > len0 * (1.0 + 10.0 * LENGTH_TOL),
        "fluid rod {len0} -> {len_f}"
    );
}

// ---- mirror bonds: symmetry planes and walls (docs/strength.md) -------------

/// A body and its quarter between a reflecting wall and a symmetry plane
/// agree to round-off: the summation orders differ, nothing else. Measured
/// 1e-13 of the largest displacement; the bound leaves room for the
/// round-off the RK steps carry over a few hundred steps.
const MIRROR_TOL: f64 = 1e-8;

/// A 2D block of al6061 compressed by a smooth velocity field that is odd
/// in x and in y (so the planes x = 0 and y = 0 are planes of symmetry),
/// elastic–perfectly plastic and hard enough that it yields: the whole
/// body, and its quarter x, y > 0 with `symmetry x` and `symmetry y` (the
/// corner particles are bonded through both planes). The quarter's particles must follow their twins of
/// the whole body: position, velocity, density, the strength columns. With
/// the ghosts unbonded (before the mirror bonds) the particles next to the
/// planes had no bonds across them, a free surface for the deviatoric
/// stress.
#[test]
fn quarter_with_mirror_bonds_follows_the_whole_body() {
    let deck = |quarter: bool| {
        let (size, origin, bounds) = if quarter {
            ("0.2 0.2", "0 0", "symmetry x\nsymmetry y\n")
        } else {
            ("0.4 0.4", "-0.2 -0.2", "")
        };
        format!(
            "dimension = 2\ndx = 0.02\nmax_time = 2.0e-6\nrestart_dumps = 2\nstrength_model = elas_perf_plas\n{bounds}\
             set_region b\n material al6061\n eos usup\n velocity_field -2e4*x/0.2*(1 + y*y/0.04), -1e4*y/0.2*(1 - x*x/0.04)\nend_region\n\
             begin_region b\n do_block {size}\n origin {origin}\n"
        )
    };
    let whole = run(&deck(false), "mirror-whole");
    let quarter = run(&deck(true), "mirror-quarter");
    let a0 = sphc::dump::read_dump(&whole.path().join("s.00")).unwrap();
    let a = sphc::dump::read_dump(&whole.path().join("s.02")).unwrap();
    let b0 = sphc::dump::read_dump(&quarter.path().join("s.00")).unwrap();
    let b = sphc::dump::read_dump(&quarter.path().join("s.02")).unwrap();
    let (pa, pb) = (&a.particles, &b.particles);
    // the twin of each quarter particle: the whole body's particle at the
    // same place at t = 0 (same lattice)
    let twin = |k: usize| {
        let x = b0.particles.s.x[k];
        (0..a0.particles.len())
            .find(|&i| (a0.particles.s.x[i] - x).norm() < 1e-9)
            .unwrap_or_else(|| panic!("no twin of {x:?}"))
    };
    let at = |d: &sphc::dump::LoadedDump, pnum: u64| {
        (0..d.particles.len())
            .find(|&i| d.particles.pnum[i] == pnum)
            .unwrap()
    };
    let mut disp = 0.0f64;
    let (mut dx, mut dv, mut drho, mut deps) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut vmax, mut eps_y) = (0.0f64, 0.0f64);
    for k in 0..b0.particles.len() {
        let i = at(&a, a0.particles.pnum[twin(k)]);
        let j = at(&b, b0.particles.pnum[k]);
        disp = disp.max((pa.s.x[i] - b0.particles.s.x[k]).norm());
        dx = dx.max((pa.s.x[i] - pb.s.x[j]).norm());
        dv = dv.max((pa.s.v[i] - pb.s.v[j]).norm());
        vmax = vmax.max(pa.s.v[i].norm());
        drho = drho.max((pa.rho[i] - pb.rho[j]).abs() / pa.rho[i]);
        deps = deps.max((pa.eps_yield[i] - pb.eps_yield[j]).abs());
        eps_y = eps_y.max(pa.eps_yield[i]);
    }
    println!(
        "mirror quarter vs whole: |dx| {:.1e} of the displacement {disp:.2e} cm, |dv| {:.1e} of {vmax:.2e}, drho/rho {drho:.1e}, d eps_yield {deps:.1e} of {eps_y:.2e}",
        dx / disp,
        dv / vmax
    );
    assert!(eps_y > 0.0, "no plastic flow");
    assert!(dx < MIRROR_TOL * disp, "positions {dx} vs {disp}");
    assert!(dv < MIRROR_TOL * vmax, "velocities {dv} vs {vmax}");
    assert!(drho < MIRROR_TOL, "density {drho}");
    assert!(deps < MIRROR_TOL * eps_y, "eps_yield {deps} vs {eps_y}");
}

/// A longitudinal wave in a section only 4 × 4 particles wide between
/// reflecting walls, read over every row of the section (not only the
/// centre line): with the bonds through the walls it runs at c_L (before
/// them the rows next to a wall were soft, and an 8 × 8 section's centre
/// line ran 2.6 % slow).
#[test]
fn longitudinal_wave_speed_3d_in_a_narrow_section() {
    let walls = "boundary ymin reflect\nboundary ymax reflect\nboundary zmin reflect\nboundary zmax reflect";
    let m = mat("cu");
    let t = 0.32 / c_l(&m);
    let deck = wave_deck(
        3,
        "cu",
        0.02,
        t,
        &format!("{V0:e}, 0, 0"),
        0.4,
        &[0.08, 0.08],
        walls,
    );
    check(
        "3D c_L, 4 x 4 section, all rows",
        &m,
        speed(&deck, "wave3l-narrow", t, 0, 0.05),
        c_l(&m),
        C_L_TOL,
    );
}

/// The compressed state behind the wave must be uniform up to the wall
/// particle: measured spread 3.3e-6 of ρ0 and the mean 1e-5 below
/// ρ0/(1 − v0/c_L); the bound is a twentieth of the compression
/// v0/c_L = 2.1e-3 (a wall particle without its bond through the wall is
/// a free surface for the deviatoric stress, over-compressed).
const WALL_RHO_TOL: f64 = 1e-4;

/// A 1D copper bar pressed onto a reflecting wall at 10 m/s: while the
/// wave runs up the bar the compressed part, the wall particle included, is
/// at the jump condition's density ρ0/(1 − v0/c_L) with c_L the elastic
/// longitudinal speed (not c0: the deviatoric stress acts up to the wall).
#[test]
fn bar_pressed_on_a_wall_is_uniform_to_the_wall() {
    let m = mat("cu");
    let l = 0.5;
    let t_c = 2.0 * l / c_l(&m);
    let deck = format!(
        "dimension = 1\ndx = 0.005\nmax_time = {:e}\nrestart_dumps = 2\nstrength_model = elastic\nboundary xmin reflect 0\n\
         set_region bar\n material cu\n eos usup\n velocity {:e}\nend_region\n\
         begin_region bar\n do_block {l}\n origin 0\n",
        0.5 * t_c,
        -V0
    );
    let d = run(&deck, "wall-bar");
    // s.02 at t_c/4: the wave is half way up the bar
    let a = sphc::dump::read_dump(&d.path().join("s.02")).unwrap();
    let p = &a.particles;
    let x_front = 0.5 * l;
    let behind: Vec<f64> = (0..p.len())
        .filter(|&i| p.s.x[i].x < 0.6 * x_front)
        .map(|i| p.rho[i])
        .collect();
    let rho1 = m.rho / (1.0 - V0 / c_l(&m));
    let (lo, hi) = behind
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &r| (a.min(r), b.max(r)));
    println!(
        "bar on a wall: behind the wave rho {lo:.6}..{hi:.6} (rho0/(1 - v0/c_L) = {rho1:.6}, spread {:.1e} of rho0)",
        (hi - lo) / m.rho
    );
    assert!(
        behind.len() > 10,
        "{} particles behind the wave",
        behind.len()
    );
    assert!(
        (hi - rho1).abs() < WALL_RHO_TOL * m.rho,
        "max {hi} vs {rho1}"
    );
    assert!(
        (lo - rho1).abs() < WALL_RHO_TOL * m.rho,
        "min {lo} vs {rho1}"
    );
}

/// A run with mirror bonds (the Taylor quarter at R/3: symmetry planes and
/// a wall, bonds with images in its .nbr) restarted from s.02 with its
/// rs.nbr writes the uninterrupted run's s.02–s.04, their .par and .nbr,
/// and the history byte for byte.
#[test]
fn mirror_bond_run_restarts_bit_for_bit() {
    use std::process::Command;
    let deck_text = std::fs::read_to_string(crate::common::runs::inputs().join("taylor_cu.inp"))
        .unwrap()
        .replace("dx = 0.381/6", "dx = 0.381/3")
        .replace("origin 0 0 0.03175", "origin 0 0 0.0635")
        .replace("max_time = 1.0e-4", "max_time = 2.0e-5")
        .replace("restart_dumps = 10", "restart_dumps = 4")
        // the decay of the quiet start is restarted too (the deck keeps it off)
        .replace("quiet_decay = false", "quiet_decay = true");
    let full = TempDir::new("mirror-restart-full");
    let deck = full.path().join("t.inp");
    std::fs::write(&deck, &deck_text).unwrap();
    let sphc = |dir: &std::path::Path, args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_sphc"))
            .args(args)
            .arg(dir)
            .env("RAYON_NUM_THREADS", "2")
            .output()
            .unwrap()
    };
    let deck_s = deck.to_str().unwrap();
    let run_dir = full.path().join("run");
    std::fs::create_dir_all(&run_dir).unwrap();
    assert!(sphc(&run_dir, &["-q", "i", deck_s]).status.success());
    let read = |p: std::path::PathBuf| {
        std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
    };
    let nbr = String::from_utf8(read(run_dir.join("s.02.nbr"))).unwrap();
    assert!(nbr.starts_with("i j image "), "no image column");
    // the restart below crosses the decay of the quiet start (§2.6)
    quiet_start_decays_with_strain(&run_dir.join("s.02"), &run_dir.join("s.04"));
    let k = 2;
    let d = TempDir::new("mirror-restart-k2");
    crate::common::runs::stage_restart(&run_dir, d.path(), k);
    restarted_with_bonds_as_the_run(
        &run_dir,
        d.path(),
        k,
        4,
        &|args| sphc(d.path(), args),
        deck_s,
    );
}

/// Quiet start with strength (§2.6) in two dumps of one run, `a` before
/// `b`: every particle's r0 is the decay law of its setup correction and
/// its running strain, exactly (r0 = 1 bit for bit once the strain reached
/// 10 %); the running strain never decreases; and between the dumps some
/// particle with a correction passed 10 % and some other is partly decayed
/// (the checks can fail), so a restart from `a` crosses the decay.
fn quiet_start_decays_with_strain(a: &std::path::Path, b: &std::path::Path) {
    use sphc::events::{quiet_correction, QUIET_DECAY_STRAIN};
    let (da, db) = (
        sphc::dump::read_dump(a).unwrap().particles,
        sphc::dump::read_dump(b).unwrap().particles,
    );
    for p in [&da, &db] {
        assert!(p.groups.quiet_decay, "no r0_setup, qs_strain columns");
        for i in 0..p.len() {
            let want = quiet_correction(p.r0_setup[i], p.qs_strain[i]);
            assert_eq!(p.r0[i].to_bits(), want.to_bits(), "r0 of {}", p.pnum[i]);
            if p.qs_strain[i] >= QUIET_DECAY_STRAIN {
                assert_eq!(p.r0[i], 1.0);
            }
        }
    }
    assert_eq!(da.pnum, db.pnum);
    let mut passed = 0;
    let mut partial = 0;
    for i in 0..da.len() {
        assert!(
            db.qs_strain[i] >= da.qs_strain[i],
            "strain of {} fell",
            da.pnum[i]
        );
        if da.r0_setup[i] != 1.0 && da.r0[i] != 1.0 && db.r0[i] == 1.0 {
            passed += 1;
        }
        if db.r0_setup[i] != 1.0 && db.qs_strain[i] > 0.0 && db.r0[i] != 1.0 {
            assert!((db.r0[i] - 1.0).abs() < (db.r0_setup[i] - 1.0).abs());
            partial += 1;
        }
    }
    eprintln!("quiet start: {passed} particles lost their correction between the dumps, {partial} partly decayed");
    assert!(
        passed > 0 && partial > 0,
        "{passed} passed 10 %, {partial} partly decayed"
    );
}
