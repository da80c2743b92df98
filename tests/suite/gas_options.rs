//! The gas-dynamics options of manual §1.3 and §2.6 (issue 14), each
//! against an exact answer:
//! * artificial thermal diffusion (`av_g1`, `av_g2`): the energy rate of a
//!   heat pulse in a compressing gas is the heat equation's κ e'' with
//!   Noh's κ = h (g1 c + g2 h |∇·v|); energy is conserved; the Noh problem's
//!   wall heating shrinks;
//! * XSPH (`x_sph`, `eps_xsph`): a uniform flow moves with its own velocity
//!   (bit for bit); a sinusoidal shear is smoothed by ε (1 − Ŵ(k)), Ŵ the
//!   kernel's Fourier transform computed here by quadrature;
//! * `pstab`, `p_offset`: a uniform-pressure lattice stays in equilibrium;
//! * `update_density = false` (§2.6): the EOS sees the quiet-start density
//!   (zero pressure), the dumps and forces the summed density;
//! * every option off: the rates are those of the code without it.
//!
//! The rates are evaluated once on a state set up from a deck (through the
//! library: setup, initialise, then `physics::evaluate`), so each test takes
//! milliseconds; the runs are the small shipped decks.

use crate::common;

use common::runs::{edited_deck, inputs, run_deck, TempDir};
use sphc::config::{spec_from_problem, RunSpec, ScreenMode};
use sphc::kernel::{Kernel, KernelChoice};
use sphc::particles::{Particles, Rates, Vec3};
use sphc::physics::hydro::diffusion::GATE;
use sphc::physics::{evaluate, Scratch};
use sphc::timers::Timers;

/// A deck of `n` particles of cold-ish perfect gas on [-0.5, 0.5] (1D) or
/// [-0.5, 0.5] × [-0.5, 0.5] (2D), no walls, with extra top-level lines.
fn gas_deck(dim: usize, n: usize, extra: &str) -> String {
    let (block, origin) = if dim == 1 {
        ("1", "-0.5")
    } else {
        ("1 1", "-0.5 -0.5")
    };
    format!(
        "problem_title \"gas options\"\n dimension = {dim}\n nparticles = {n}\n max_time = 1e-6\n\
         restart_dumps = 1\n {extra}\nset_region \"gas\"\n material pg\n eos pg\n gamma = 5/3\n mu = 1\n\
         density = 1\n temp = 300\nend_region\nbegin_region \"gas\"\n do_block {block}\n origin {origin}\n"
    )
}

/// The spec and the initialised particles of a deck text.
fn state(text: &str) -> (RunSpec, Particles) {
    let pr =
        sphc::problem::load_str(text, "gas.inp", Some(&inputs())).unwrap_or_else(|e| panic!("{e}"));
    let (mut p, _) = sphc::setup::make_particles(&pr).unwrap_or_else(|e| panic!("{e}"));
    let dir = TempDir::new("gasopt");
    let spec =
        spec_from_problem(&pr, &p, dir.path(), ScreenMode::Quiet).unwrap_or_else(|e| panic!("{e}"));
    sphc::sim::initialise(&spec, &mut p, &mut Timers::new()).unwrap_or_else(|e| panic!("{e}"));
    (spec, p)
}

/// The rates of the particles' current state under `spec`.
fn rates(spec: &RunSpec, p: &Particles) -> (Rates, sphc::particles::Derived) {
    let c = sphc::sim::consts(p);
    let ev = evaluate(
        &spec.physics,
        c,
        0.0,
        &p.s,
        &mut Scratch::default(),
        &mut Timers::new(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    (ev.rates, ev.derived)
}

// --- thermal diffusion ---------------------------------------------------

/// Heat pulse: e = e0 (1 + A exp(−x²/2σ²)); A small so that c is uniform
/// to 0.1%, σ = 8 spacings so that the SPH second derivative is within a
/// few parts in 10³ of e'' (Brookshaw's form, error O(h²/σ²)).
const PULSE_A: f64 = 2e-3;
const PULSE_SIGMA: f64 = 0.04;
/// Compared where the pulse's curvature is large: |x| < 2σ, excluding the
/// zeros of e'' at |x| = σ (relative error undefined there), as an L1 over
/// the window relative to the L1 of the exact rate.
const PULSE_WINDOW: f64 = 2.0 * PULSE_SIGMA;
/// Measured 0.40% at σ = 8 spacings (0.09% at 16: the O(h²/σ²) of the
/// discrete second derivative); 1% is the bound — a wrong factor (2, ½, a
/// missing h, the 0.01 h² softening left out of the exact rate, which is
/// 1–2%) fails it.
const PULSE_REL: f64 = 0.01;
/// Uniform compression rate S of v = −S x, 1/s: |μ| = S h ≈ 0.1 c, where
/// the sound-speed term's compression gate |μ|/(|μ| + 0.1 c) is half on
/// (the hydro terms are subtracted; the state is only evaluated).
const COMPRESS_S: f64 = 4e6;

/// (x, exact rate, measured rate) over the window for coefficients g1, g2.
fn pulse_rates(g1: f64, g2: f64) -> Vec<(f64, f64, f64)> {
    let text = gas_deck(
        1,
        200,
        &format!("av_g1 = {g1}\n av_g2 = {g2}\n h_vary = false"),
    );
    let (spec, mut p) = state(&text);
    let e0 = p.s.e[100];
    for i in 0..p.len() {
        let x = p.s.x[i].x;
        p.s.v[i] = Vec3::new(-COMPRESS_S * x, 0.0, 0.0);
        p.s.e[i] = e0 * (1.0 + PULSE_A * (-x * x / (2.0 * PULSE_SIGMA * PULSE_SIGMA)).exp());
    }
    let (with, d) = rates(&spec, &p);
    let mut off = spec.clone();
    off.physics.diffusion = None;
    let (without, _) = rates(&off, &p);
    let s2 = PULSE_SIGMA * PULSE_SIGMA;
    (0..p.len())
        .filter(|&i| p.s.x[i].x.abs() < PULSE_WINDOW)
        .map(|i| {
            let x = p.s.x[i].x;
            let h = p.s.h[i];
            let epp = e0 * PULSE_A * (-x * x / (2.0 * s2)).exp() * (x * x / (s2 * s2) - 1.0 / s2);
            // Noh: κ = h (g1 c + g2 h |∇·v|), |∇·v| = S, each term with the
            // lattice constant of its pair form (the softened 1/r² of the
            // diffusion sum, the compression gate of the g1 term and the
            // softened μ of the g2 term)
            let c = d.cs[i];
            let mu = |r: f64| COMPRESS_S * h * soft(r, h);
            let kappa = h
                * (g1 * c * lattice_moment(h, |r| soft(r, h) * mu(r) / (mu(r) + GATE * c))
                    + g2 * h * COMPRESS_S * lattice_moment(h, |r| soft(r, h) * soft(r, h)));
            (x, kappa * epp, with.de[i] - without.de[i])
        })
        .collect()
}

/// r²/(r² + 0.01 h²): the softening of the pair sums.
fn soft(r: f64, h: f64) -> f64 {
    r * r / (r * r + 0.01 * h * h)
}

/// M = Σ_j Δ r_j (−W'(r_j)) w(r_j) over the 1D lattice r_j = |j| Δ
/// (Δ = h here): the constant by which the pair sum
/// Σ_j (m_j/ρ) (e_i − e_j) x_ij·∇W / r² · w(r) is ½ M e''. With w = 1 it
/// is the kernel's normalisation (1 to round-off on this lattice); the
/// pair form's weights are the softening, the softened μ of the g2 term
/// and the compression gate of the g1 term.
fn lattice_moment(h: f64, w: impl Fn(f64) -> f64) -> f64 {
    let kern = KernelChoice::analytic(1).unwrap();
    let mut m = 0.0;
    for j in [-2_i32, -1, 1, 2] {
        let r = (j.abs() as f64) * h;
        m += h * r * (-kern.dw(r, h)) * w(r);
    }
    m
}

fn rel_l1(rows: &[(f64, f64, f64)]) -> f64 {
    let err: f64 = rows.iter().map(|r| (r.2 - r.1).abs()).sum();
    let scale: f64 = rows.iter().map(|r| r.1.abs()).sum();
    err / scale
}

#[test]
fn thermal_diffusion_rate_is_the_heat_equation() {
    for (g1, g2) in [(1.0, 0.0), (0.0, 1.0), (0.5, 2.0)] {
        let rows = pulse_rates(g1, g2);
        let rel = rel_l1(&rows);
        println!("heat pulse g1 {g1} g2 {g2}: relative L1 of de/dt against kappa e'' = {rel:.3e}");
        assert!(rel < PULSE_REL, "g1 {g1} g2 {g2}: {rel}");
    }
}

#[test]
fn thermal_diffusion_is_off_for_a_gas_at_rest_and_conserves_energy() {
    let text = gas_deck(1, 200, "av_g1 = 1\n av_g2 = 1\n h_vary = false");
    let (spec, mut p) = state(&text);
    let e0 = p.s.e[100];
    for i in 0..p.len() {
        let x = p.s.x[i].x;
        p.s.e[i] = e0 * (1.0 + PULSE_A * (-x * x / (2.0 * PULSE_SIGMA * PULSE_SIGMA)).exp());
    }
    let mut off = spec.clone();
    off.physics.diffusion = None;
    // at rest: Noh's flux acts only in compression
    assert_eq!(rates(&spec, &p).0.de, rates(&off, &p).0.de);
    // compressing: the added heat sums to zero (Σ m de = 0 to round-off)
    for i in 0..p.len() {
        p.s.v[i] = Vec3::new(-COMPRESS_S * p.s.x[i].x, 0.0, 0.0);
    }
    let (with, _) = rates(&spec, &p);
    let (without, _) = rates(&off, &p);
    let net: f64 = (0..p.len())
        .map(|i| p.m[i] * (with.de[i] - without.de[i]))
        .sum();
    let gross: f64 = (0..p.len())
        .map(|i| (p.m[i] * (with.de[i] - without.de[i])).abs())
        .sum();
    assert!(gross > 0.0);
    assert!(net.abs() < 1e-12 * gross, "net heat {net:e} of {gross:e}");
}

/// Noh (inputs/noh.inp, N = 1000) with the manual's nominal coefficients
/// g1 = g2 = 1: the wall particle, measured ρ 2.34 → 3.56 (exact 4) and
/// e 9.49e11 → 5.55e11 erg/g (exact u0²/2 = 5e11); bound: both within 15%
/// of exact with the option (they are 41% and 90% off without it).
const NOH_WALL_REL: f64 = 0.15;

#[test]
fn thermal_diffusion_reduces_noh_wall_heating() {
    let wall = |edits: &[(&str, &str)]| {
        let run = run_deck("noh.inp", edits, "noh_diff");
        let d = run.dumps().pop().unwrap();
        let p = &d.particles;
        let i = (0..p.len())
            .min_by(|&a, &b| p.s.x[a].x.total_cmp(&p.s.x[b].x))
            .unwrap();
        (p.rho[i], p.s.e[i])
    };
    let (r_off, e_off) = wall(&[]);
    let (r_on, e_on) = wall(&[(
        "    err_tol = 1.e-4",
        "    err_tol = 1.e-4\n    av_g1 = 1\n    av_g2 = 1",
    )]);
    println!("noh wall particle: rho {r_off:.4} -> {r_on:.4} (exact 4), e {e_off:.4e} -> {e_on:.4e} (exact 5e11)");
    assert!(
        (r_on / 4.0 - 1.0).abs() < NOH_WALL_REL,
        "wall density {r_off} -> {r_on}"
    );
    assert!(
        (e_on / 5e11 - 1.0).abs() < NOH_WALL_REL,
        "wall energy {e_off} -> {e_on}"
    );
    assert!(
        (r_off / 4.0 - 1.0).abs() > NOH_WALL_REL,
        "the test can fail: without it {r_off}"
    );
}

// --- XSPH ----------------------------------------------------------------

#[test]
fn xsph_leaves_a_uniform_flow_alone() {
    let text = gas_deck(2, 400, "x_sph = true");
    let (spec, mut p) = state(&text);
    let u = Vec3::new(3.0e4, -1.0e4, 0.0);
    p.s.v.iter_mut().for_each(|v| *v = u);
    let (on, _) = rates(&spec, &p);
    let mut off = spec.clone();
    off.physics.xsph = None;
    let (plain, _) = rates(&off, &p);
    assert!(on.dx.iter().all(|&d| d == u), "positions move with v");
    assert_eq!(on.dv, plain.dv);
    assert_eq!(on.de, plain.de);
    assert_eq!(on.dh, plain.dh);
}

/// 2D shear v_x = A sin(k y), wavelength 8 h: 1 − Ŵ(k) ≈ 0.08, so the
/// smoothing is measurable; the lattice's aliasing (Ŵ at k + 2π/Δ) is
/// below 1e-4. Compared on the particles more than 3h from the edges.
const SHEAR_WAVELENGTHS_H: f64 = 8.0;
/// Measured agreement 1.0%: the lattice sum Σ_j (m_j/ρ) W_ij is 1 to
/// 1e-3 in 2D at h = 1.25 spacings (docs/physics.md), 1% of 1 − Ŵ(k) =
/// 0.093; bound 2% (a missing or doubled ε, or W at the wrong h, is off by
/// far more).
const SHEAR_REL: f64 = 0.02;

/// Ŵ(k) = ∫∫ W(r) cos(k y) dx dy of the 2D kernel with smoothing length h,
/// by the midpoint rule on a 600 × 600 grid over the support.
fn kernel_ft_2d(k: f64, h: f64) -> f64 {
    let kern = KernelChoice::analytic(2).unwrap();
    let n = 600;
    let a = kern.support() * h;
    let dx = 2.0 * a / n as f64;
    let mut s = 0.0;
    for iy in 0..n {
        let y = -a + (iy as f64 + 0.5) * dx;
        for ix in 0..n {
            let x = -a + (ix as f64 + 0.5) * dx;
            s += kern.w((x * x + y * y).sqrt(), h) * (k * y).cos();
        }
    }
    s * dx * dx
}

#[test]
fn xsph_smooths_a_shear_flow_by_the_kernel_transform() {
    let eps = 0.25;
    let text = gas_deck(2, 6400, &format!("x_sph = true\n eps_xsph = {eps}"));
    let (spec, mut p) = state(&text);
    let h = p.s.h[0];
    let k = 2.0 * std::f64::consts::PI / (SHEAR_WAVELENGTHS_H * h);
    let amp = 1.0e4;
    for i in 0..p.len() {
        p.s.v[i] = Vec3::new(amp * (k * p.s.x[i].y).sin(), 0.0, 0.0);
    }
    let (on, _) = rates(&spec, &p);
    let factor = -eps * (1.0 - kernel_ft_2d(k, h) / kernel_ft_2d(0.0, h));
    let inner = 0.5 - 3.0 * h;
    let (mut err, mut scale) = (0.0, 0.0);
    for i in 0..p.len() {
        let x = p.s.x[i];
        if x.x.abs() > inner || x.y.abs() > inner {
            continue;
        }
        let expect = factor * p.s.v[i].x;
        err += (on.dx[i].x - p.s.v[i].x - expect).abs();
        scale += expect.abs();
        assert_eq!(on.dx[i].y, 0.0);
    }
    let rel = err / scale;
    println!("xsph shear: factor {factor:.5e}, relative L1 {rel:.3e}");
    assert!(rel < SHEAR_REL, "{rel}");
}

// --- pstab, p_offset -----------------------------------------------------

/// An interior particle of a uniform lattice at uniform pressure feels no
/// force from either correction (the lattice sums of ∇W cancel): dv within
/// round-off of the pressure force scale m P/(ρ² h) per neighbour.
const EQUILIBRIUM_REL: f64 = 1e-10;

#[test]
fn pressure_corrections_keep_a_uniform_lattice_in_equilibrium() {
    for extra in [
        "pstab = true",
        "p_offset = 0.1",
        "pstab = true\n p_offset = 0.3",
    ] {
        let (spec, p) = state(&gas_deck(2, 1600, extra));
        assert!(spec.physics.pressure_fix.is_some());
        let (on, d) = rates(&spec, &p);
        let h = p.s.h[0];
        let scale = d.p[0] / (d.rho[0] * h);
        let inner = 0.5 - 3.0 * h;
        for i in 0..p.len() {
            if p.s.x[i].x.abs() < inner && p.s.x[i].y.abs() < inner {
                assert!(
                    on.dv[i].norm() < EQUILIBRIUM_REL * scale,
                    "{extra}: {}",
                    on.dv[i]
                );
            }
        }
        // and the corrections do act where the lattice ends
        let mut off = spec.clone();
        off.physics.pressure_fix = None;
        let (plain, _) = rates(&off, &p);
        assert_ne!(on.dv, plain.dv, "{extra}");
    }
}

// --- update_density = false ----------------------------------------------

#[test]
fn update_density_false_feeds_the_quiet_density_to_the_eos_only() {
    // a solid bar with quiet start (the default quiet_start_solid): the
    // summed density is low at the ends; r0 corrects it
    let deck = |extra: &str| {
        format!(
            "problem_title \"quiet\"\n dimension = 1\n nparticles = 50\n max_time = 1e-7\n restart_dumps = 1\n {extra}\n\
             set_region \"al\"\n material al6061\n eos usup\nend_region\n\
             begin_region \"al\"\n do_block 1\n origin 0\n"
        )
    };
    let (spec, p) = state(&deck(""));
    let (spec2, p2) = state(&deck("update_density = false"));
    assert!(spec2.physics.eos_only_quiet && !spec.physics.eos_only_quiet);
    assert!(p.r0.iter().any(|&f| f != 1.0), "the ends are corrected");
    let (_, d) = rates(&spec, &p);
    let (_, d2) = rates(&spec2, &p2);
    for i in 0..p.len() {
        // same pressure (the EOS sees the corrected density either way) ...
        assert_eq!(d.p[i], d2.p[i], "pressure of {i}");
        // ... but the density the run sees and dumps is the summed one
        let summed = d.rho[i] / p.r0[i];
        assert!(
            (d2.rho[i] - summed).abs() <= 1e-14 * summed,
            "{i}: {} vs {summed}",
            d2.rho[i]
        );
    }
    // and a run with it goes through, its dump carrying the summed density
    let text = deck("update_density = false");
    let dir = TempDir::new("updens");
    let pr = sphc::problem::load_str(&text, "q.inp", Some(&inputs())).unwrap();
    sphc::driver::run_problem(&pr, dir.path(), ScreenMode::Quiet, false).unwrap();
    let s0 = sphc::dump::read_dump(&dir.path().join("s.00")).unwrap();
    let (end, middle) = (s0.particles.rho[0], s0.particles.rho[25]);
    assert!(
        end < 0.9 * middle,
        "the end particle's dumped density {end} is the summed one ({middle} inside)"
    );
}

// --- off costs nothing -----------------------------------------------------

#[test]
fn options_off_build_no_family() {
    let (spec, _) = state(&gas_deck(1, 100, ""));
    let f = &spec.physics;
    assert!(
        f.diffusion.is_none() && f.xsph.is_none() && f.pressure_fix.is_none() && !f.eos_only_quiet
    );
    // and an edited shipped deck with an option on is accepted
    let text = edited_deck(
        "shock.inp",
        &[(
            "    smooth_vars = 1",
            "    smooth_vars = 1\n    x_sph = true\n    pstab = true\n    av_g1 = 1",
        )],
    );
    let pr = sphc::problem::load_str(&text, "shock.inp", Some(&inputs())).unwrap();
    let (p, _) = sphc::setup::make_particles(&pr).unwrap();
    let dir = TempDir::new("gasoff");
    let spec = spec_from_problem(&pr, &p, dir.path(), ScreenMode::Quiet).unwrap();
    assert!(
        spec.physics.diffusion.is_some()
            && spec.physics.xsph.is_some()
            && spec.physics.pressure_fix.is_some()
    );
}

// --- viscosity switch ------------------------------------------------------

/// Uniform gas at rest between reflecting walls: no compression, so each
/// particle's α decays as the switch's ODE says,
/// α(t) = α_min + (α_max − α_min) exp(−ℓ c t / h). α has no term in the
/// step error (a switch, not a solution variable: controlling it would cut
/// the steps at every shock), so what is left is the RKF 2(3) truncation
/// at the steps the hydro takes: measured 3.7e-3 relative after two decay
/// times; bound 1e-2 (a wrong decay rate — c/h vs 2c/h, ℓ missing — is off
/// by 50% or more).
const DECAY_REL: f64 = 1e-2;

#[test]
fn viscosity_switch_decays_at_rest_as_its_equation_says() {
    let text = format!(
        "{}boundary xmin reflect\nboundary xmax reflect\n",
        gas_deck(1, 100, "visc_switch = true")
    );
    let dir = TempDir::new("vsdecay");
    let pr = sphc::problem::load_str(&text, "d.inp", Some(&inputs())).unwrap();
    sphc::driver::run_problem(&pr, dir.path(), ScreenMode::Quiet, false).unwrap();
    // max_time 1e-6 s is about 2 decay times h/(ℓ c) = 4.9e-7 s
    let d = sphc::dump::read_dump(&dir.path().join("s.01")).unwrap();
    let t = common::runs::meta_time(&d);
    let p = &d.particles;
    assert_eq!(p.s.alpha.len(), p.len(), "alpha is dumped");
    let (amin, amax, l) = (0.1, 1.0, 0.1);
    let gamma: f64 = 5.0 / 3.0;
    let mut worst: f64 = 0.0;
    for i in 0..p.len() {
        let c = (gamma * (gamma - 1.0) * p.s.e[i]).sqrt();
        let exact = amin + (amax - amin) * (-l * c * t / p.s.h[i]).exp();
        worst = worst.max((p.s.alpha[i] / exact - 1.0).abs());
    }
    println!(
        "switch decay: t {t:e}, exact alpha {:.4}, worst rel err {worst:.2e}",
        {
            let c = (gamma * (gamma - 1.0) * p.s.e[0]).sqrt();
            amin + (amax - amin) * (-l * c * t / p.s.h[0]).exp()
        }
    );
    assert!(worst < DECAY_REL, "{worst}");
}

/// The last dump of shock.inp (N = 500) run with `options` added, its
/// time, the particles' x and the volume-weighted L1 of ρ against the exact
/// solution.
struct SwitchedTube {
    dump: sphc::dump::LoadedDump,
    t: f64,
    xs: Vec<f64>,
    l1: f64,
}

fn switched_tube(options: &str, tag: &str) -> SwitchedTube {
    let run = run_deck(
        "shock.inp",
        &[(
            "    smooth_vars = 1",
            &format!("    smooth_vars = 1\n{options}"),
        )],
        tag,
    );
    let dump = run.dump(15);
    let p = &dump.particles;
    let t = common::runs::meta_time(&dump);
    let ex = common::shock41::exact();
    let xs: Vec<f64> = (0..p.len()).map(|i| p.s.x[i].x).collect();
    let w: Vec<f64> = (0..p.len()).map(|i| p.m[i] / p.rho[i]).collect();
    let l1 = common::l1_error(&xs, &p.rho, |x| ex.at(0.0, t, x).rho, Some(&w));
    SwitchedTube { dump, t, xs, l1 }
}

/// Shock tube (N = 500) with the switch. A particle crossing a shock
/// gains α − α_min ≈ (α_max − α_min)(1 − ρ_pre/ρ_post) from the source
/// (∫ −∇·v dt = ln(ρ_post/ρ_pre)), less the decay: measured 0.34 at this
/// shock (compression 1.6); ahead of it α has decayed to α_min = 0.1.
/// Bounds: ≥ 0.25 at the shock (2.5 α_min), ≤ 0.15 ahead; and the density
/// L1, measured 4.1e-3 (defaults: 4.57e-3), under the defaults' bound of
/// tests/suite/shock_tube.rs.
const SWITCH_AT_SHOCK: f64 = 0.25;
const SWITCH_AHEAD: f64 = 0.15;
const SWITCH_L1_RHO: f64 = 5.5e-3;

#[test]
fn viscosity_switch_is_high_at_the_shock_and_low_elsewhere() {
    let tube = switched_tube("    visc_switch = true", "vsshock");
    let (d, t, xs, l1) = (&tube.dump, tube.t, &tube.xs, tube.l1);
    let p = &d.particles;
    let ex = common::shock41::exact();
    let shock = ex.wave_speeds().right.front() * t;
    let near = |x: f64| (x - shock).abs() < 0.01;
    let at_shock = (0..p.len())
        .filter(|&i| near(xs[i]))
        .map(|i| p.s.alpha[i])
        .fold(0.0, f64::max);
    let ahead = (0..p.len())
        .filter(|&i| xs[i] > shock + 0.1)
        .map(|i| p.s.alpha[i])
        .fold(0.0, f64::max);
    println!("switch shock tube: L1 rho {l1:.3e}, alpha at shock {at_shock:.3}, ahead {ahead:.3}");
    assert!(at_shock > SWITCH_AT_SHOCK, "{at_shock}");
    assert!(ahead < SWITCH_AHEAD, "{ahead}");
    assert!(l1 < SWITCH_L1_RHO, "{l1}");
}

// --- Cullen & Dehnen's switch (visc_switch_kind = cd) --------------------

/// The switch's lines for Cullen & Dehnen's source.
const CD_LINES: &str = "visc_switch = true\n visc_switch_kind = cd";

/// Round-off allowance of rates summed over a lattice neighbourhood.
const CD_ROUNDOFF: f64 = 1e-9;
/// Morris & Monaghan's source uses the plain SPH divergence, whose lattice
/// sum is exact to about 0.1 % (docs/physics.md, the 2D default h).
const MM_LATTICE: f64 = 1e-2;

/// Gas at rest: no gradient, so α_loc = 0 and v_sig = c; with α = 0.6 on
/// every particle, dα/dt = −(α − α_min) ℓ c/h exactly (the decay of
/// Cullen & Dehnen over h/(ℓ v_sig)), the free ends too (their pressure
/// acceleration has a divergence, but ξ = 0 without a velocity gradient).
#[test]
fn cd_switch_at_rest_decays_as_its_equation_says() {
    let (spec, mut p) = state(&gas_deck(1, 100, CD_LINES));
    assert!(p.s.alpha.iter().all(|&a| a == 0.1), "α starts at α_min");
    p.s.alpha.iter_mut().for_each(|a| *a = 0.6);
    let (r, d) = rates(&spec, &p);
    let mut worst: f64 = 0.0;
    for i in 0..p.len() {
        let want = -(0.6 - 0.1) * 0.1 * d.cs[i] / p.s.h[i];
        worst = worst.max((r.dalpha[i] / want - 1.0).abs());
    }
    println!("cd at rest: worst rel err of dalpha/dt {worst:.1e}");
    assert!(worst < CD_ROUNDOFF, "{worst}");
}

/// A homologous compression v = −k x of a 2D lattice at uniform pressure
/// (interior particles, 5h clear of the free edges, where the pressure
/// acceleration is zero): the corrected gradient is exact, G = −k I,
/// ∇·v = −2k, S = 0, R = −1, Ḋ = −tr G² = −2k², so A = 2k² and
/// α_loc = α_max H² A/(v_sig² + H² A) with H = 2h and
/// v_sig = c + k r_max, r_max the farthest lattice neighbour (< 2h).
/// At k = 0.05 c/h α_loc < α_min: Cullen & Dehnen's α stays at α_min
/// (dα/dt = 0), while Morris & Monaghan's rises at 2k(α_max − α_min)
/// (the pre-shock heating of Noh's inflow); at k = 0.5 c/h it rises
/// towards α_loc at v_sig/h as the closed form says.
#[test]
fn cd_switch_tells_a_smooth_compression_from_a_shock() {
    // 40 × 40 particles (nparticles counts them all in 2D)
    let n = 40;
    for k_ch in [0.05, 0.5] {
        let (spec, mut p) = state(&gas_deck(2, n * n, CD_LINES));
        let (spec_mm, _) = state(&gas_deck(2, n * n, "visc_switch = true"));
        assert_eq!(p.len(), n * n);
        let (_, d0) = rates(&spec, &p);
        let (h, c) = (p.s.h[0], d0.cs[0]);
        let k = k_ch * c / h;
        for i in 0..p.len() {
            p.s.v[i] = -k * p.s.x[i];
        }
        p.s.alpha.iter_mut().for_each(|a| *a = 0.1);
        let (r, d) = rates(&spec, &p);
        let (r_mm, _) = rates(&spec_mm, &p);
        let dx = 1.0 / n as f64;
        let r_max = (-3i32..=3)
            .flat_map(|a| (-3i32..=3).map(move |b| dx * ((a * a + b * b) as f64).sqrt()))
            .filter(|&r| r < 2.0 * h)
            .fold(0.0, f64::max);
        let vsig = c + k * r_max;
        let big_h = 2.0 * h;
        let a = 2.0 * k * k;
        let loc = big_h * big_h * a / (vsig * vsig + big_h * big_h * a);
        let want = (loc.max(0.1) - 0.1) * vsig / h;
        let inner = |i: usize| {
            let x = p.s.x[i];
            x.x.abs().max(x.y.abs()) < 0.5 - 5.0 * h
        };
        let mut count = 0;
        for i in (0..p.len()).filter(|&i| inner(i)) {
            count += 1;
            assert!((d.cs[i] / c - 1.0).abs() < CD_ROUNDOFF);
            let err = (r.dalpha[i] - want).abs() / (vsig / h);
            assert!(
                err < CD_ROUNDOFF,
                "k {k_ch} c/h: dalpha {} vs {want}",
                r.dalpha[i]
            );
            let mm = 2.0 * k * 0.9;
            assert!(
                (r_mm.dalpha[i] / mm - 1.0).abs() < MM_LATTICE,
                "{}",
                r_mm.dalpha[i]
            );
        }
        println!(
            "cd homologous k = {k_ch} c/h: alpha_loc {loc:.4} (alpha_min 0.1), cd dalpha {want:.3e}, mm dalpha {:.3e} ({count} particles)",
            2.0 * k * 0.9
        );
        assert!(count > 100, "{count} of {} (h {h})", p.len());
    }
}

/// Shock tube N = 500 with Cullen & Dehnen's switch: the bounds on
/// the 1D tube (L1 ρ ≤ 4.6e-3, KE within 0.3 % of the exact integral).
const CD_TUBE_L1_RHO: f64 = 4.6e-3;
const CD_TUBE_KE_REL: f64 = 3e-3;

#[test]
fn cd_switch_keeps_the_shock_tube() {
    let tube = switched_tube(
        "    visc_switch = true\n    visc_switch_kind = cd",
        "cdshock",
    );
    let (d, t, xs, l1) = (&tube.dump, tube.t, &tube.xs, tube.l1);
    let p = &d.particles;
    let ex = common::shock41::exact();
    let ke: f64 = (0..p.len())
        .map(|i| 0.5 * p.m[i] * p.s.v[i].norm_squared())
        .sum();
    let ke_exact = common::riemann::integrals(&ex, 0.0, t, -0.4, 0.6).kinetic;
    let shock = ex.wave_speeds().right.front() * t;
    let at_shock = (0..p.len())
        .filter(|&i| (xs[i] - shock).abs() < 0.01)
        .map(|i| p.s.alpha[i])
        .fold(0.0, f64::max);
    println!(
        "cd shock tube: L1 rho {l1:.3e}, KE {:+.3} % of exact, alpha at the shock {at_shock:.3}",
        100.0 * (ke / ke_exact - 1.0)
    );
    assert!(l1 < CD_TUBE_L1_RHO, "{l1}");
    assert!(
        (ke / ke_exact - 1.0).abs() < CD_TUBE_KE_REL,
        "{ke} vs {ke_exact}"
    );
}

// --- validation table (docs/validation.md, "Gas options") -----------------

/// Gas constant of the decks' perfect gas, erg/(g K).
const R_GAS: f64 = 8.317e7;

/// Option sets of the table: (label, deck lines).
const OPTION_SETS: [(&str, &str); 11] = [
    ("defaults", ""),
    ("cd", "visc_switch = true\n visc_switch_kind = cd"),
    (
        "cd+g",
        "visc_switch = true\n visc_switch_kind = cd\n av_g1 = 1\n av_g2 = 1",
    ),
    (
        "cd+cond",
        "visc_switch = true\n visc_switch_kind = cd\n av_cond = 1",
    ),
    ("av_g1=av_g2=1", "av_g1 = 1\n av_g2 = 1"),
    ("av_cond=1", "av_cond = 1"),
    ("visc_switch", "visc_switch = true"),
    ("x_sph", "x_sph = true"),
    (
        "switch+cond+g",
        "visc_switch = true\n av_cond = 1\n av_g1 = 1\n av_g2 = 1",
    ),
    ("corrected", "gradient_kind = corrected"),
    ("corrected+cond", "gradient_kind = corrected\n av_cond = 1"),
];

/// One 1D Riemann deck: (L1 ρ, L1 u, L1 e) volume-weighted over |x − x0| <
/// window, and the worst relative ρ and p errors over the star region
/// (between the left and right waves' inner edges, 3 h clear of each).
fn riemann_errors(
    d: &sphc::dump::LoadedDump,
    ex: &common::riemann::Riemann,
    gamma: f64,
    window: f64,
) -> [f64; 5] {
    let p = &d.particles;
    let t = common::runs::meta_time(d);
    let w = ex.wave_speeds();
    let h = p.s.h.iter().cloned().fold(0.0, f64::max);
    let (lo, hi) = (
        w.left.span().1 * t + 3.0 * h,
        w.right.span().0 * t - 3.0 * h,
    );
    let (mut sw, mut lr, mut lu, mut le, mut wr, mut wp) = (0.0, 0.0, 0.0, 0.0, 0.0_f64, 0.0_f64);
    for i in 0..p.len() {
        let x = p.s.x[i].x;
        if x.abs() > window {
            continue;
        }
        let e = ex.at(0.0, t, x);
        let vol = p.m[i] / p.rho[i];
        sw += vol;
        lr += vol * (p.rho[i] - e.rho).abs();
        lu += vol * (p.s.v[i].x - e.u).abs();
        le += vol * (p.s.e[i] - e.p / ((gamma - 1.0) * e.rho)).abs();
        if x > lo && x < hi {
            wr = wr.max((p.rho[i] / e.rho - 1.0).abs());
            wp = wp.max((p.p[i] / e.p - 1.0).abs());
        }
    }
    [lr / sw, lu / sw, le / sw, wr, wp]
}

/// (deck, the `nparticles` line to edit, its two replacements, the exact
/// solution, γ, the comparison half-window).
type TableCase<'a> = (
    &'a str,
    &'a str,
    [&'a str; 2],
    &'a common::riemann::Riemann,
    f64,
    f64,
);

/// Prints the table of docs/validation.md ("Gas options"): each problem
/// with the defaults and each option set, at two resolutions, with wall
/// time. A measurement, not a check (about 3 minutes on 2 cores):
/// `cargo test --release --test suite gas_options::validation_table -- --ignored --nocapture`
#[test]
#[ignore]
fn validation_table() {
    use common::riemann::{Prim, Riemann};
    let gam53 = 5.0 / 3.0;
    let shock = Riemann::solve(
        Prim::new(4.0, 0.0, 4.0 * R_GAS * 300.0),
        Prim::new(1.0, 0.0, R_GAS * 300.0),
        gam53,
    )
    .unwrap();
    let blast = Riemann::solve(
        Prim::new(1.0, 0.0, R_GAS * 1e7),
        Prim::new(1.0, 0.0, R_GAS * 100.0),
        1.4,
    )
    .unwrap();
    let t123 = Riemann::solve(
        Prim::new(1.0, -5e5, R_GAS * 300.0),
        Prim::new(1.0, 5e5, R_GAS * 300.0),
        1.4,
    )
    .unwrap();
    let noh = common::noh::noh_riemann(1.0, 1e6, R_GAS, gam53).unwrap();
    // (deck, N edit at two resolutions, exact, gamma, window, x offset of the edit)
    let cases: [TableCase; 4] = [
        (
            "shock.inp",
            "nparticles = 500",
            ["nparticles = 500", "nparticles = 1000"],
            &shock,
            gam53,
            0.4,
        ),
        (
            "blast.inp",
            "nparticles = 1000",
            ["nparticles = 500", "nparticles = 1000"],
            &blast,
            1.4,
            0.45,
        ),
        (
            "toro123.inp",
            "nparticles = 1000",
            ["nparticles = 500", "nparticles = 1000"],
            &t123,
            1.4,
            0.6,
        ),
        (
            "noh.inp",
            "nparticles = 1000",
            ["nparticles = 500", "nparticles = 1000"],
            &noh,
            gam53,
            0.45,
        ),
    ];
    println!("| problem | N | options | L1 ρ | L1 u | L1 e | max ρ err (star) | max p err (star) | wall s |");
    println!("|---|---|---|---|---|---|---|---|---|");
    // GAS_TABLE_DECKS / GAS_TABLE_SETS (comma lists) pick rows
    let pick = |var: &str, name: &str| {
        std::env::var(var)
            .map(|v| v.split(',').any(|w| w == name))
            .unwrap_or(true)
    };
    for (deck, from, sizes, ex, gamma, window) in cases {
        if !pick("GAS_TABLE_DECKS", deck) {
            continue;
        }
        for size in sizes {
            for (label, lines) in OPTION_SETS {
                if !pick("GAS_TABLE_SETS", label) {
                    continue;
                }
                let to = format!("{size}\n    {lines}");
                let t0 = std::time::Instant::now();
                let run = run_deck(deck, &[(from, &to)], "gastable");
                let secs = t0.elapsed().as_secs_f64();
                let d = run.dumps().pop().unwrap();
                let e = riemann_errors(&d, ex, gamma, window);
                println!(
                    "| {deck} | {} | {label} | {:.3e} | {:.3e} | {:.3e} | {:.1} % | {:.1} % | {secs:.1} |",
                    d.particles.len(),
                    e[0],
                    e[1],
                    e[2],
                    100.0 * e[3],
                    100.0 * e[4]
                );
            }
        }
    }
}

// --- planar Noh at N = 100 (issue 14: Spheral's regression problem) --------

/// The planar Noh: 100 particles on [0, 1], γ = 5/3, cold gas at
/// unit inflow speed (here 1 cm, 1e6 cm/s, so t = 0.6 is 6e-7 s), mean
/// absolute errors over 0.05 < x < 0.35 (clear of the wall heating) in
/// units of ρ0, u0 and u0², against the p0 = 0 solution.
fn noh100(extra: &str) -> [f64; 3] {
    noh100_run(extra).1
}

/// The N = 100 planar Noh run and its mean absolute errors (ρ, u, e).
fn noh100_run(extra: &str) -> (common::runs::Run, [f64; 3]) {
    let run = run_deck(
        "noh.inp",
        &[
            (
                "nparticles = 1000",
                &format!("nparticles = 100\n    {extra}"),
            ),
            ("max_time = 4.5e-7", "max_time = 6e-7"),
        ],
        "noh100",
    );
    let d = run.dumps().pop().unwrap();
    let t = common::runs::meta_time(&d);
    let p = &d.particles;
    let u0 = 1e6;
    let (mut n, mut er, mut eu, mut ee) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..p.len() {
        let x = p.s.x[i].x;
        if !(0.05..0.35).contains(&x) {
            continue;
        }
        let ex = common::noh::noh_planar(1.0, u0, 5.0 / 3.0, t, x);
        let e_ex = if ex.u == 0.0 { 0.5 * u0 * u0 } else { 0.0 };
        n += 1.0;
        er += (p.rho[i] - ex.rho).abs();
        eu += (p.s.v[i].x - ex.u).abs() / u0;
        ee += (p.s.e[i] - e_ex).abs() / (u0 * u0);
    }
    let errs = [er / n, eu / n, ee / n];
    (run, errs)
}

/// The targets (Spheral's CRKSPH regression values on this problem
/// and window): mean abs errors ρ ≤ 0.05, u ≤ 0.008, e ≤ 0.005.
const NOH100_TARGET: [f64; 3] = [0.05, 0.008, 0.005];
/// The defaults, measured 0.0468, 0.0166, 0.00549 (the 0.047,
/// 0.017, 0.0056): bounds 10% above, a regression guard.
const NOH100_DEFAULTS: [f64; 3] = [0.052, 0.0183, 0.0061];

/// With the recommended settings for converging shocks (visc_switch with
/// av_g1 = av_g2 = 1), measured 0.0367, 0.0074, 0.00456: all three within
/// the targets. Each option alone is not: thermal diffusion alone 0.0356,
/// 0.0156, 0.00956; the switch alone 0.0507, 0.0176, 0.00553.
#[test]
fn planar_noh_100_particles_meets_the_regression_targets() {
    let d = noh100("");
    let rec = noh100("visc_switch = true\n    av_g1 = 1\n    av_g2 = 1");
    println!(
        "noh100 defaults: mean abs err rho {:.4} u {:.4} e {:.5}",
        d[0], d[1], d[2]
    );
    println!(
        "noh100 visc_switch + av_g1 = av_g2 = 1: rho {:.4} u {:.4} e {:.5}",
        rec[0], rec[1], rec[2]
    );
    for k in 0..3 {
        assert!(d[k] < NOH100_DEFAULTS[k], "defaults {k}: {}", d[k]);
        assert!(rec[k] < NOH100_TARGET[k], "recommended {k}: {}", rec[k]);
    }
}

// --- total_energy (docs/physics.md, "Total-energy form") -------------------

/// Largest |E − E0| / E0 over the history rows of a run (E = KE + TE).
fn energy_drift(run: &common::runs::Run) -> f64 {
    let e = run.column("E");
    e.iter()
        .map(|x| (x - e[0]).abs() / e[0])
        .fold(0.0, f64::max)
}

/// With `total_energy` the step conserves Σ m (e + v²/2) as it conserves
/// any linear sum of the state: the rates' sum Σ m (de/dt + v·dv/dt)
/// cancels pair by pair to round-off. The bound (Spheral's
/// regression tests hold 1e-13).
const TOTAL_ENERGY_DRIFT: f64 = 1e-12;
/// Without it the drift is the time-integration error, set by err_tol:
/// measured 2.6e-5 (shock tube) and 7.4e-4 (Noh): the test requires it to
/// be far above round-off, so the comparison can fail.
const INTEGRATION_DRIFT_MIN: f64 = 1e-7;
/// The shock tube's L1 ρ at N = 500 over |x| < 0.4: the defaults measure
/// 4.717e-3 (docs/validation.md "Gas options"); the total-energy form must
/// not make the tube worse than that by more than 6 %.
const SHOCK_L1_RHO: f64 = 5.0e-3;

/// The shock tube (§4.1, N = 500): energy to round-off with
/// `total_energy`, and the Riemann errors no worse than the defaults'.
#[test]
fn total_energy_conserves_energy_to_round_off_on_the_shock_tube() {
    use common::riemann::{Prim, Riemann};
    let gam53 = 5.0 / 3.0;
    let exact = Riemann::solve(
        Prim::new(4.0, 0.0, 4.0 * R_GAS * 300.0),
        Prim::new(1.0, 0.0, R_GAS * 300.0),
        gam53,
    )
    .unwrap();
    let run = |extra: &str, tag: &str| {
        run_deck(
            "shock.inp",
            &[("err_tol = 1.e-4", &format!("err_tol = 1.e-4\n    {extra}"))],
            tag,
        )
    };
    let base = run("", "te-shock-off");
    let tot = run("total_energy = true", "te-shock-on");
    let (d0, d1) = (base.dumps().pop().unwrap(), tot.dumps().pop().unwrap());
    let (e0, e1) = (
        riemann_errors(&d0, &exact, gam53, 0.4),
        riemann_errors(&d1, &exact, gam53, 0.4),
    );
    let (drift0, drift1) = (energy_drift(&base), energy_drift(&tot));
    println!(
        "shock tube: energy drift {drift0:.3e} (e) vs {drift1:.3e} (total_energy); \
         L1 rho {:.4e} vs {:.4e}, L1 u {:.4e} vs {:.4e}, L1 e {:.4e} vs {:.4e}",
        e0[0], e1[0], e0[1], e1[1], e0[2], e1[2]
    );
    assert!(drift1 < TOTAL_ENERGY_DRIFT, "total_energy drift {drift1:e}");
    assert!(drift0 > INTEGRATION_DRIFT_MIN, "default drift {drift0:e}");
    assert!(e1[0] < SHOCK_L1_RHO, "L1 rho {}", e1[0]);
}

/// The planar Noh (N = 100): with the recommended settings and
/// `total_energy`, |ΔE/E| ≤ 1e-12 over the run and the regression targets
/// still met.
#[test]
fn total_energy_planar_noh_meets_targets_with_energy_to_round_off() {
    let (run, err) =
        noh100_run("visc_switch = true\n    av_g1 = 1\n    av_g2 = 1\n    total_energy = true");
    let drift = energy_drift(&run);
    println!(
        "noh100 recommended + total_energy: rho {:.4} u {:.4} e {:.5}, energy drift {drift:.3e}",
        err[0], err[1], err[2]
    );
    assert!(drift < TOTAL_ENERGY_DRIFT, "drift {drift:e}");
    for k in 0..3 {
        assert!(err[k] < NOH100_TARGET[k], "{k}: {}", err[k]);
    }
}
