//! The 2D and 3D decks (issue 3): inputs/sod2d.inp, the §4.1 shock tube
//! across a 1.0 × 0.1 cm box with reflecting walls, must follow the 1D exact
//! Riemann solution along its axis; inputs/sedov3d.inp, a point blast in one
//! octant, must follow the Sedov–Taylor law R = ξ0 (E t²/ρ0)^(1/5).
//! Both must keep their mass exactly and |Echeck| < 0.1 %.
//!
//! ξ0 for γ = 5/3 in 3D: the Sedov energy integral is α = 0.4936
//! (Kamm & Timmes, "On efficient generation of numerically robust Sedov
//! solutions", LA-UR-07-2849, 2007, Table 2; Sedov, "Similarity and
//! Dimensional Methods in Mechanics", 1959, ch. IV), so ξ0 = α^(−1/5) = 1.1517.

use crate::common;

use common::riemann::{Prim, Riemann};
use common::runs::{assert_sane, meta_time, run_deck, Run};
use common::{shock_position_from, Side};
use sphc::dump::LoadedDump;
use sphc::eos::R_GAS;

/// Mass is a sum of equal products: a few ulps per particle.
const MASS_REL_TOL: f64 = 1e-12;
/// The energy bound, percent.
const ECHECK_MAX: f64 = 0.1;

/// Mass constant and equal to `exact` over the history; |Echeck| small.
fn check_totals(run: &Run, exact_mass: f64) -> f64 {
    for m in run.column("TM") {
        assert!(
            ((m - exact_mass) / exact_mass).abs() < MASS_REL_TOL,
            "TM {m} vs {exact_mass}"
        );
    }
    let ec = run
        .column("Echeck")
        .iter()
        .fold(0.0f64, |a, &e| a.max(e.abs()));
    assert!(ec < ECHECK_MAX, "|Echeck| {ec} %");
    ec
}

// ---- 2D shock tube -----------------------------------------------------

/// Bins of 2 spacings along x.
const BIN: f64 = 0.01;
/// Measured binned L1 errors against the 1D exact solution at N = 4000
/// (spacing 0.005 cm, 2.5× the 1D deck's; h_inp = 1.2): ρ 0.0165 g/cc,
/// u 1385 cm/s, p 6.57e8 dyn/cm²; margin ×1.5.
const SOD2D_L1_RHO: f64 = 0.025;
const SOD2D_L1_U: f64 = 2100.0;
const SOD2D_L1_P: f64 = 1.0e9;
/// Shock position: measured 0.40171 vs 0.40165 cm (0.02%); 1% is 0.8 spacing.
const SOD2D_SHOCK_REL: f64 = 0.01;
/// Spread of ρ across y in a post-shock bin, relative: measured 4.5e-5.
const SOD2D_Y_SPREAD: f64 = 1.0e-3;
/// Star-plateau pressures vs p* = 4.7535e10: measured +0.3% / −0.4%.
const SOD2D_STAR_P_REL: f64 = 0.02;

/// What the 2D shock tube measures against the 1D exact solution.
struct Sod2d {
    l1: (f64, f64, f64),
    shock: (f64, f64),
    /// Mean pressure of the bins in the left and right star plateaus.
    star_p: (f64, f64),
    exact_p_star: f64,
    y_spread: f64,
}

/// Bin means along x (bins of [`BIN`] from x = −0.4) of the particles and
/// of the exact solution at the same particles: [count, ρ, u, p, ρ_ex,
/// u_ex, p_ex, x] per non-empty bin (1D and 2D dumps alike).
fn binned(d: &sphc::dump::LoadedDump, ex: &Riemann, t: f64) -> Vec<[f64; 8]> {
    let q = &d.particles;
    let (x0, nb) = (-0.4, 100usize);
    let mut sum = vec![[0.0f64; 8]; nb];
    for i in 0..q.len() {
        let x = q.s.x[i].x;
        let b = ((x - x0) / BIN).floor();
        if b < 0.0 || b >= nb as f64 {
            continue;
        }
        let e = ex.at(0.0, t, x);
        let s = &mut sum[b as usize];
        for (k, v) in [1.0, q.rho[i], q.s.v[i].x, q.p[i], e.rho, e.u, e.p, x]
            .into_iter()
            .enumerate()
        {
            s[k] += v;
        }
    }
    sum.iter()
        .filter(|s| s[0] > 0.0)
        .map(|s| {
            let mut m = *s;
            for v in m.iter_mut().skip(1) {
                *v /= s[0];
            }
            m
        })
        .collect()
}

/// The binned L1(ρ) of a shock-tube dump at 1.5 µs against the §4.1 exact
/// solution.
fn binned_l1_rho(d: &sphc::dump::LoadedDump) -> f64 {
    let (pl, pr) = (4.0 * R_GAS * 300.0, R_GAS * 300.0);
    let ex = Riemann::solve(Prim::new(4.0, 0.0, pl), Prim::new(1.0, 0.0, pr), 5.0 / 3.0).unwrap();
    let bins = binned(d, &ex, meta_time(d));
    bins.iter().map(|b| (b[1] - b[4]).abs()).sum::<f64>() / bins.len() as f64
}

/// Issue 14's 2D error against 1D: the binned L1(ρ) of sod2d.inp along its
/// axis over that of shock.inp at the same spacing and options, at two
/// spacings (0.005, 0.0025 cm). A measurement, not a check (docs/validation.md
/// "Gas options in 2D and 3D"):
/// `cargo test --release --test suite multi_dim::sod2d_axis_ratio -- --ignored --nocapture`
/// (SOD_SETS=label,.. picks option sets).
#[test]
#[ignore]
fn sod2d_axis_ratio() {
    let sets: [(&str, &str); 8] = [
        ("defaults", ""),
        ("visc_switch", "visc_switch = true"),
        ("cd", "visc_switch = true\n visc_switch_kind = cd"),
        ("visc_shear_limiter", "visc_shear_limiter = true"),
        (
            "cd+shear",
            "visc_switch = true\n visc_switch_kind = cd\n visc_shear_limiter = true",
        ),
        ("balsara", "balsara = true"),
        ("iad", "gradient_kind = iad"),
        ("corrected", "gradient_kind = corrected"),
    ];
    println!("| spacing cm | options | 2D binned L1 ρ | 1D binned L1 ρ | ratio | 2D wall s |");
    println!("|---|---|---|---|---|---|");
    for (n2, n1, dx) in [(4000, 200, 0.005), (16000, 400, 0.0025)] {
        for (label, lines) in sets {
            if std::env::var("SOD_SETS").is_ok_and(|v| !v.split(',').any(|w| w == label)) {
                continue;
            }
            let opts = format!("    smooth_vars = 1\n    {lines}");
            let t0 = std::time::Instant::now();
            let n2s = format!("nparticles = {n2}");
            let run2 = run_deck(
                "sod2d.inp",
                &[("nparticles = 4000", &n2s), ("    smooth_vars = 1", &opts)],
                &format!("axis2d-{n2}-{label}"),
            );
            let wall = t0.elapsed().as_secs_f64();
            let l2 = binned_l1_rho(&run2.dump(3));
            let n1s = format!("nparticles = {n1}");
            let run1 = run_deck(
                "shock.inp",
                &[("nparticles = 500", &n1s), ("    smooth_vars = 1", &opts)],
                &format!("axis1d-{n1}-{label}"),
            );
            let l1 = binned_l1_rho(&run1.dump(15));
            println!(
                "| {dx} | {label} | {l2:.4e} | {l1:.4e} | {:.2} | {wall:.1} |",
                l2 / l1
            );
        }
    }
}

fn sod2d(edits: &[(&str, &str)], tag: &str) -> Sod2d {
    let run = run_deck("sod2d.inp", edits, tag);
    let d = run.dump(3);
    assert_sane("sod2d", &d);
    let t = meta_time(&d);
    assert!((t - 1.5e-6).abs() < 1e-18, "ended at {t}");
    let ec = check_totals(&run, 4.0 * 0.4 * 0.1 + 1.0 * 0.6 * 0.1);
    let (pl, pr) = (4.0 * R_GAS * 300.0, R_GAS * 300.0);
    let ex = Riemann::solve(Prim::new(4.0, 0.0, pl), Prim::new(1.0, 0.0, pr), 5.0 / 3.0).unwrap();
    let q = &d.particles;
    let bins = binned(&d, &ex, t);
    let l1 =
        |k: usize| bins.iter().map(|b| (b[k] - b[k + 3]).abs()).sum::<f64>() / bins.len() as f64;
    let centres: Vec<f64> = bins.iter().map(|b| b[7]).collect();
    let rho_bins: Vec<f64> = bins.iter().map(|b| b[1]).collect();
    let w = ex.wave_speeds();
    let (tail, contact, shock) = match w.left {
        common::riemann::Wave::Rarefaction { tail, .. } => {
            (tail * t, w.contact * t, w.right.front() * t)
        }
        common::riemann::Wave::Shock { .. } => panic!("Sod: the left wave is a fan"),
    };
    let rho2 = ex.sample(0.5 * (w.contact + w.right.front())).rho;
    let xs = shock_position_from(&centres, &rho_bins, 1.0, rho2, Side::Right).expect("shock");
    // star plateaus: the middle half between fan tail and contact, contact and shock
    let mean_p = |a: f64, b: f64| {
        let (lo, hi) = (a + 0.25 * (b - a), b - 0.25 * (b - a));
        let v: Vec<f64> = bins
            .iter()
            .filter(|b| b[7] >= lo && b[7] <= hi)
            .map(|b| b[3])
            .collect();
        assert!(!v.is_empty(), "no bin in [{lo}, {hi}]");
        v.iter().sum::<f64>() / v.len() as f64
    };
    let star_p = (mean_p(tail, contact), mean_p(contact, shock));
    // planarity: spread of ρ across y in the bin halfway between contact and shock
    let xm = 0.5 * (contact + shock);
    let (lo, hi) = (0..q.len())
        .filter(|&i| (q.s.x[i].x - xm).abs() < 0.5 * BIN)
        .map(|i| q.rho[i])
        .fold((f64::INFINITY, 0.0f64), |(a, b), r| (a.min(r), b.max(r)));
    let r = Sod2d {
        l1: (l1(1), l1(2), l1(3)),
        shock: (xs, shock),
        star_p,
        exact_p_star: ex.sample(w.contact).p,
        y_spread: (hi - lo) / rho2,
    };
    println!(
        "sod2d {tag}: N {} binned L1 rho {:.4e} u {:.4e} p {:.4e}; shock {:.5} exact {:.5}; star p \
         {:.4e} | {:.4e} exact {:.4e}; y-spread {:.3e}; |Echeck|max {ec:.3e} %",
        q.len(),
        r.l1.0,
        r.l1.1,
        r.l1.2,
        xs,
        shock,
        star_p.0,
        star_p.1,
        r.exact_p_star,
        r.y_spread
    );
    r
}

#[test]
fn sod2d_follows_1d_exact() {
    let r = sod2d(&[], "sod2d");
    let (lr, lu, lp) = r.l1;
    assert!(lr < SOD2D_L1_RHO, "L1 rho {lr}");
    assert!(lu < SOD2D_L1_U, "L1 u {lu}");
    assert!(lp < SOD2D_L1_P, "L1 p {lp}");
    let (xs, xs_exact) = r.shock;
    assert!(
        ((xs - xs_exact) / xs_exact).abs() < SOD2D_SHOCK_REL,
        "shock {xs} vs {xs_exact}"
    );
    for p in [r.star_p.0, r.star_p.1] {
        let rel = (p - r.exact_p_star) / r.exact_p_star;
        assert!(rel.abs() < SOD2D_STAR_P_REL, "star p {p}");
    }
    assert!(r.y_spread < SOD2D_Y_SPREAD, "spread {}", r.y_spread);
}

/// The same deck at h = 1 spacing (8 neighbours on the square lattice, the
/// 1D default): the star pressures then miss p* by +12% / −3%, which is why
/// the 2D default is 1.25 spacings (docs/physics.md). The test pins that the
/// coarse choice really is worse, so the default is not an accident.
#[test]
fn sod2d_at_one_spacing_is_worse_than_the_default() {
    let coarse = sod2d(
        &[("    dimension = 2\n", "    dimension = 2\n    h_inp = 1\n")],
        "sod2d-h1",
    );
    let worst = |r: &Sod2d| {
        [r.star_p.0, r.star_p.1]
            .iter()
            .map(|p| ((p - r.exact_p_star) / r.exact_p_star).abs())
            .fold(0.0, f64::max)
    };
    let default = sod2d(&[], "sod2d-hdef");
    assert!(
        worst(&coarse) > SOD2D_STAR_P_REL,
        "h = 1 spacing: {}",
        worst(&coarse)
    );
    assert!(
        worst(&default) < SOD2D_STAR_P_REL,
        "default h: {}",
        worst(&default)
    );
}

/// `gradient_kind = corrected` (docs/physics.md, "Linearly exact
/// gradients"): shock position within 0.25 % of exact (measured +0.10 %;
/// the kernel gradient's −0.51 % fails it).
const SOD2D_CORRECTED_SHOCK_REL: f64 = 0.0025;
/// ... and both star plateaus within 0.4 % of p* (measured +0.12 %,
/// +0.14 %; the kernel gradient's +0.60 % on the right plateau fails it).
const SOD2D_CORRECTED_STAR_P_REL: f64 = 0.004;

/// The 2D tube with linearly exact gradients follows the exact solution
/// more closely than the kernel form does (the bounds above fail for it),
/// and keeps the default test's L1 bounds, mass and energy.
#[test]
fn sod2d_with_corrected_gradients_is_closer_to_exact() {
    let r = sod2d(
        &[(
            "    dimension = 2\n",
            "    dimension = 2\n    gradient_kind = corrected\n",
        )],
        "sod2d-corrected",
    );
    let (lr, lu, lp) = r.l1;
    assert!(
        lr < SOD2D_L1_RHO && lu < SOD2D_L1_U && lp < SOD2D_L1_P,
        "L1 {:?}",
        r.l1
    );
    let (xs, xs_exact) = r.shock;
    assert!(
        ((xs - xs_exact) / xs_exact).abs() < SOD2D_CORRECTED_SHOCK_REL,
        "shock {xs} vs {xs_exact}"
    );
    for p in [r.star_p.0, r.star_p.1] {
        let rel = (p - r.exact_p_star) / r.exact_p_star;
        assert!(
            rel.abs() < SOD2D_CORRECTED_STAR_P_REL,
            "star p {p}: {rel:+.3e}"
        );
    }
    assert!(r.y_spread < SOD2D_Y_SPREAD, "spread {}", r.y_spread);
}

// ---- 3D Sedov blast ----------------------------------------------------

/// ξ0 = α^(−1/5) with α = 0.4936 (γ = 5/3, spherical; see the header).
const XI0: f64 = 1.1517;
const SEDOV_SPACING: f64 = 0.01;
const SEDOV_R_OUT: f64 = 0.24;
/// Blast radius (half-way down the binned density front) vs Sedov–Taylor:
/// measured +3.9% at 5e-9 s and +1.0% at 1e-8 s. SPH smears the front over
/// ~2h = 0.02 cm (13–17% of R) and the hot start is 2 spacings wide, so the
/// tolerance is loose: 10%.
const SEDOV_R_REL: f64 = 0.1;

/// Lattice points (k + ½)s of the octant inside radius r: brute force.
fn octant_count(r: f64, s: f64) -> usize {
    let n = (r / s).ceil() as i64;
    let mut c = 0;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let p = [i, j, k].map(|a| (a as f64 + 0.5) * s);
                if p.iter().map(|a| a * a).sum::<f64>().sqrt() <= r {
                    c += 1;
                }
            }
        }
    }
    c
}

/// The blast front in shells of one spacing (`common::blast_radius`).
fn blast_radius(d: &LoadedDump) -> (f64, f64) {
    let nb = (SEDOV_R_OUT / SEDOV_SPACING).ceil() as usize;
    crate::common::blast_radius(d, SEDOV_SPACING, nb)
}

#[test]
fn sedov3d_blast_radius() {
    let run = run_deck("sedov3d.inp", &[], "sedov3d");
    let d0 = run.dump(0);
    let n = octant_count(SEDOV_R_OUT, SEDOV_SPACING);
    assert_eq!(d0.particles.len(), n, "lattice count");
    let m_exact = n as f64 * SEDOV_SPACING.powi(3);
    let ec = check_totals(&run, m_exact);
    // blast energy: the hot region's energy above the cold gas's, all 8 octants
    let q = &d0.particles;
    let e_cold =
        q.s.e
            .iter()
            .zip(&q.region)
            .find(|(_, &r)| r == 1)
            .map(|(&e, _)| e)
            .unwrap();
    let e_blast: f64 = 8.0
        * (0..q.len())
            .map(|i| q.m[i] * (q.s.e[i] - e_cold))
            .sum::<f64>();
    for k in [1, 2] {
        let d = run.dump(k);
        assert_sane("sedov3d", &d);
        let t = meta_time(&d);
        let r_st = XI0 * (e_blast * t * t / 1.0).powf(0.2);
        let (rs, peak) = blast_radius(&d);
        println!(
            "sedov3d: N {n} E {e_blast:.4e} erg t {t:e} R {rs:.4} Sedov {r_st:.4} ({:+.2}%) peak rho \
             {peak:.3} (strong-shock 4); |Echeck|max {ec:.3e} %",
            100.0 * (rs / r_st - 1.0)
        );
        assert!(
            ((rs - r_st) / r_st).abs() < SEDOV_R_REL,
            "t {t}: R {rs} vs {r_st}"
        );
    }
}
