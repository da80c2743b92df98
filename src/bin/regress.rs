//! Regression runs of the shipped decks (issue 16 item 6): every deck of
//! inputs/ at full size, each figure against a physical truth (the exact
//! Riemann solution, the Noh and Sedov–Taylor solutions, the
//! Rankine–Hugoniot jump conditions, the perfect-gas law) or a figure the
//! SPHC manual prints, with a named tolerance; a Markdown table on stdout,
//! exit status 1 if any figure fails.
//!
//!     cargo run --release --bin regress                 # every deck (~1 min on 2 cores)
//!     cargo run --release --bin regress -- --quick      # shock.inp and eos_test.inp only
//!     cargo run --release --bin regress -- --only noh,blast
//!
//! Stored results are never a truth here; `scripts/deck_checksums.sh` is the
//! change detector. The tolerances are the validated bounds of the test
//! suite (docs/validation.md: measured value plus a margin).

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use sphc::cdat::{MetaValue, Table};
use sphc::dump::{read_dump, LoadedDump};
use sphc::eos::R_GAS;
use sphc::exact::hugoniot::{impedance_match, linear_us_up};
use sphc::exact::riemann::{Riemann, State};
use sphc::output::ScreenMode;
use sphc::problem::Problem;

const USAGE: &str =
    "usage: regress [--quick] [--only DECK[,DECK...]] [--work DIR] [--tolerance-factor F]

Runs every deck of inputs/ (but units.inp) at full size and prints, for each,
its figures against their references (exact solutions, jump conditions, the
manual's printed figures) with the tolerance, pass/fail, the wall time and
the grind (µs per particle-step: wall time / (steps × particles)).
Exit status 0 if every figure passes, 1 if one fails, 2 on a usage error.

  --quick               only shock.inp and eos_test.inp (a few seconds)
  --only A,B            only these decks (names with or without .inp)
  --work DIR            keep the runs in DIR/<deck> (default: a temporary folder, removed)
  --inputs DIR          read the decks from DIR (default: the shipped inputs/), e.g. copies
                        edited with options (scripts/gas_multid.sh)
  --tolerance-factor F  multiply every tolerance by F (F < 1 shows how close each figure is)";

/// How close a value must be to its reference.
#[derive(Clone, Copy)]
enum Tol {
    /// |value − reference| ≤ tol·|reference|
    Rel(f64),
    /// |value − reference| ≤ tol
    Abs(f64),
    /// value ≥ reference (a bound, not an estimate)
    AtLeast,
}

struct Row {
    figure: String,
    value: f64,
    reference: f64,
    /// Where the reference comes from.
    source: &'static str,
    tol: Tol,
}

impl Row {
    fn new(figure: &str, value: f64, reference: f64, source: &'static str, tol: Tol) -> Row {
        Row {
            figure: figure.into(),
            value,
            reference,
            source,
            tol,
        }
    }
    fn passes(&self, factor: f64) -> bool {
        let d = (self.value - self.reference).abs();
        match self.tol {
            Tol::Rel(r) => d <= r * factor * self.reference.abs(),
            Tol::Abs(a) => d <= a * factor,
            Tol::AtLeast => self.value >= self.reference,
        }
    }
    fn tol_text(&self, factor: f64) -> String {
        match self.tol {
            Tol::Rel(r) => format!("±{}", pct(r * factor)),
            Tol::Abs(a) => format!("±{}", num(a * factor)),
            Tol::AtLeast => "≥ reference".into(),
        }
    }
    /// The deviation in the tolerance's own terms.
    fn dev_text(&self) -> String {
        let d = self.value - self.reference;
        match self.tol {
            Tol::Rel(_) if self.reference != 0.0 => {
                let r = d / self.reference.abs();
                format!("{}{}", if r >= 0.0 { "+" } else { "" }, pct(r))
            }
            _ => num(d),
        }
    }
}

fn pct(r: f64) -> String {
    let p = 100.0 * r;
    if p.abs() >= 0.1 || p == 0.0 {
        format!("{p:.2} %")
    } else {
        format!("{p:.1e} %")
    }
}

fn num(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if (1e-3..1e6).contains(&x.abs()) {
        // six significant digits
        let prec = (5 - x.abs().log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.prec$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.4e}")
    }
}

/// A finished run of one deck.
struct Run {
    dir: PathBuf,
    pr: Problem,
    wall: f64,
}

#[derive(Debug)]
struct Fail(String);

impl<E: std::fmt::Display> From<E> for Fail {
    fn from(e: E) -> Fail {
        Fail(e.to_string())
    }
}

impl Run {
    fn dump(&self, k: usize) -> Result<LoadedDump, Fail> {
        Ok(read_dump(&self.dir.join(format!("s.{k:02}")))?)
    }
    fn last_dump(&self) -> Result<LoadedDump, Fail> {
        let n = (0..1000)
            .take_while(|k| self.dir.join(format!("s.{k:02}")).exists())
            .count();
        if n == 0 {
            return Err(Fail("no dump written".into()));
        }
        self.dump(n - 1)
    }
    fn history(&self) -> Result<Table, Fail> {
        let path = self.dir.join("history");
        let text = std::fs::read_to_string(&path)?;
        Ok(sphc::cdat::read_table(&text, &path)?)
    }
    fn column(&self, name: &str) -> Result<Vec<f64>, Fail> {
        let h = self.history()?;
        h.column(name)
            .map(|c| c.to_vec())
            .ok_or_else(|| Fail(format!("history has no {name}")))
    }
    /// The largest |Echeck| (percent) of the history.
    /// The row every deck has: max |Echeck| % of the history against 0.
    fn echeck_row(&self, tol: f64) -> Result<Row, Fail> {
        Ok(Row::new(
            "max |Echeck| %",
            self.max_echeck()?,
            0.0,
            CONSERVED,
            Tol::Abs(tol),
        ))
    }
    fn max_echeck(&self) -> Result<f64, Fail> {
        Ok(self
            .column("Echeck")?
            .iter()
            .fold(0.0f64, |a, e| a.max(e.abs())))
    }
    /// Initial (ρ, u, p) of region k, a perfect gas: p = ρ R T / μ.
    fn gas_state(&self, k: usize) -> Result<(State, f64), Fail> {
        let r = self
            .pr
            .regions
            .get(k)
            .ok_or_else(|| Fail(format!("no region {k}")))?;
        let s = &r.eos_settings;
        let gamma = s.get("gamma").unwrap_or(5.0 / 3.0);
        let mu = s.get("mu").unwrap_or(1.0);
        Ok((
            State::new(r.density, r.velocity.x, r.density * R_GAS * r.temp / mu),
            gamma,
        ))
    }

    /// A two-region Riemann deck's last dump, its time and the exact
    /// solution of its regions' initial states.
    fn riemann_end(&self) -> Result<(LoadedDump, f64, Riemann), Fail> {
        let d = self.last_dump()?;
        let t = meta_num(&d, "time").ok_or(Fail("no time".into()))?;
        let (l, g) = self.gas_state(0)?;
        let (r, _) = self.gas_state(1)?;
        Ok((d, t, Riemann::solve(l, r, g)?))
    }
}

fn meta_num(d: &LoadedDump, key: &str) -> Option<f64> {
    d.meta.iter().find_map(|(k, v)| match (k == key, v) {
        (true, MetaValue::Num(x)) => Some(*x),
        (true, MetaValue::Int(i)) => Some(*i as f64),
        _ => None,
    })
}

/// (x, ρ, u, p, volume m/ρ) of the particles with x in [xa, xb], in x order.
struct Line {
    x: Vec<f64>,
    rho: Vec<f64>,
    u: Vec<f64>,
    p: Vec<f64>,
    vol: Vec<f64>,
}

fn line(d: &LoadedDump, xa: f64, xb: f64) -> Line {
    let q = &d.particles;
    let mut idx: Vec<usize> = (0..q.len())
        .filter(|&i| (xa..=xb).contains(&q.s.x[i].x))
        .collect();
    idx.sort_by(|&a, &b| q.s.x[a].x.total_cmp(&q.s.x[b].x));
    Line {
        x: idx.iter().map(|&i| q.s.x[i].x).collect(),
        rho: idx.iter().map(|&i| q.rho[i]).collect(),
        u: idx.iter().map(|&i| q.s.v[i].x).collect(),
        p: idx.iter().map(|&i| q.p[i]).collect(),
        vol: idx.iter().map(|&i| q.m[i] / q.rho[i]).collect(),
    }
}

impl Line {
    /// Volume-weighted L1 error Σ (m/ρ)|f − f_exact| / Σ (m/ρ).
    fn l1(&self, f: &[f64], exact: impl Fn(f64) -> f64) -> f64 {
        let (mut s, mut w) = (0.0, 0.0);
        for ((&x, &v), &fi) in self.x.iter().zip(&self.vol).zip(f) {
            s += v * (fi - exact(x)).abs();
            w += v;
        }
        s / w
    }
}

/// Where f crosses half-way between `pre` (ahead of the front) and `post`
/// (behind it), scanning from the far (unshocked) end at larger x
/// (`from_right`) or smaller x, linearly interpolated.
fn front(x: &[f64], f: &[f64], pre: f64, post: f64, from_right: bool) -> Option<f64> {
    let mid = 0.5 * (pre + post);
    let sign = if post > pre { 1.0 } else { -1.0 };
    let mut idx: Vec<usize> = (0..x.len()).collect();
    if from_right {
        idx.reverse();
    }
    idx.windows(2).find_map(|w| {
        let (la, lb) = (sign * (f[w[0]] - mid), sign * (f[w[1]] - mid));
        (la < 0.0 && lb >= 0.0).then(|| x[w[0]] + (x[w[1]] - x[w[0]]) * (-la) / (lb - la))
    })
}

fn median(mut v: Vec<f64>) -> Result<f64, Fail> {
    if v.is_empty() {
        return Err(Fail("no particle in the measuring window".into()));
    }
    v.sort_by(f64::total_cmp);
    Ok(v[v.len() / 2])
}

/// Speed of the right-facing shock of a Riemann problem (Toro eq. 4.59).
fn right_shock_speed(ex: &Riemann) -> f64 {
    let (g, r) = (ex.gamma, ex.right);
    let c = (g * r.p / r.rho).sqrt();
    r.u + c * ((g + 1.0) / (2.0 * g) * ex.p_star / r.p + (g - 1.0) / (2.0 * g)).sqrt()
}

/// ∫ f(exact(x)) dx over [a, b] by the midpoint rule on this many cells:
/// the exact profile is piecewise smooth with jumps, so the error is about
/// one cell's share of a jump, 1e-6 of the integral here.
const EXACT_CELLS: usize = 1_000_000;

fn integrate(a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
    let dx = (b - a) / EXACT_CELLS as f64;
    (0..EXACT_CELLS)
        .map(|i| f(a + (i as f64 + 0.5) * dx))
        .sum::<f64>()
        * dx
}

/// Linear interpolation of history column `ys` at time t.
fn at_time(ts: &[f64], ys: &[f64], t: f64) -> Option<f64> {
    let k = ts.windows(2).position(|w| w[0] <= t && t <= w[1])?;
    let (t0, t1) = (ts[k], ts[k + 1]);
    Some(ys[k] + (ys[k + 1] - ys[k]) * (t - t0) / (t1 - t0))
}

const EXACT: &str = "exact Riemann (Toro ch. 4)";
const CONSERVED: &str = "0: energy conserved";

// ---- shock.inp: manual §4.1 ------------------------------------------------

/// L1 bounds of the N = 500 tube (tests/suite/shock_tube.rs): measured
/// 4.57e-3 g/cc, 1.77e8 dyn/cm², margin ×1.2.
const SHOCK_L1_RHO: f64 = 5.5e-3;
const SHOCK_L1_P: f64 = 2.2e8;
/// Shock position: 1 % of the distance travelled (measured −0.09 %).
const SHOCK_POS_REL: f64 = 0.01;
/// KE within 1 %, TE within 0.2 % of the exact integrals (measured −0.27 %, +0.012 %).
const SHOCK_KE_REL: f64 = 0.01;
const SHOCK_TE_REL: f64 = 0.002;
/// |Echeck| below 0.01 % (measured 2.6e-3 %).
const SHOCK_ECHECK: f64 = 0.01;
/// The manual's §4.1 final screen: KE = 4.149e9 erg at t = 1.452 µs.
const SPHC_KE: f64 = 4.149e9;
const SPHC_T: f64 = 1.452e-6;

fn shock(run: &Run) -> Result<Vec<Row>, Fail> {
    let (d, t, ex) = run.riemann_end()?;
    let s = line(&d, -0.4, 0.6);
    let xs_exact = right_shock_speed(&ex) * t;
    let star_r = ex.at(0.0, t, 0.5 * xs_exact).rho;
    let xs = front(&s.x, &s.rho, ex.right.rho, star_r, true).ok_or(Fail("no shock".into()))?;
    let ke = |t: f64| {
        integrate(-0.4, 0.6, |x| {
            let q = ex.at(0.0, t, x);
            0.5 * q.rho * q.u * q.u
        })
    };
    let te = integrate(-0.4, 0.6, |x| {
        let q = ex.at(0.0, t, x);
        q.rho * ex.energy(&q)
    });
    let (ts, kes) = (run.column("time")?, run.column("KE")?);
    let ke_code = *kes.last().ok_or(Fail("empty history".into()))?;
    let te_code = *run.column("TE")?.last().unwrap_or(&f64::NAN);
    let ke_sphc_t = at_time(&ts, &kes, SPHC_T).ok_or(Fail("no history at 1.452 µs".into()))?;
    let ke_exact_sphc_t = ke(SPHC_T);
    let sphc_err = (SPHC_KE / ke_exact_sphc_t - 1.0).abs();
    Ok(vec![
        Row::new(
            "L1(ρ) g/cc",
            s.l1(&s.rho, |x| ex.at(0.0, t, x).rho),
            0.0,
            EXACT,
            Tol::Abs(SHOCK_L1_RHO),
        ),
        Row::new(
            "L1(p) dyn/cm²",
            s.l1(&s.p, |x| ex.at(0.0, t, x).p),
            0.0,
            EXACT,
            Tol::Abs(SHOCK_L1_P),
        ),
        Row::new(
            "shock position cm",
            xs,
            xs_exact,
            EXACT,
            Tol::Rel(SHOCK_POS_REL),
        ),
        Row::new(
            "KE erg (1.5 µs)",
            ke_code,
            ke(t),
            EXACT,
            Tol::Rel(SHOCK_KE_REL),
        ),
        Row::new(
            "TE erg (1.5 µs)",
            te_code,
            te,
            EXACT,
            Tol::Rel(SHOCK_TE_REL),
        ),
        Row::new(
            "KE erg (1.452 µs), within SPHC's error",
            ke_sphc_t,
            ke_exact_sphc_t,
            "exact; tol = SPHC's KE 4.149e9 (§4.1)",
            Tol::Rel(sphc_err),
        ),
        run.echeck_row(SHOCK_ECHECK)?,
    ])
}

// ---- blast.inp, toro123.inp: Toro's tests 3 and 2 --------------------------

/// tests/suite/hard_cases.rs: measured value × 1.5 (Echeck × 2.5 for blast,
/// × 10 for the 123 problem, whose Echeck is roundoff-level).
const BLAST_L1_RHO: f64 = 5.0e-3;
const BLAST_L1_P: f64 = 1.2e12;
/// Shock position within 0.5 % (~1 spacing; measured +0.01 %).
const BLAST_SHOCK_REL: f64 = 5.0e-3;
const BLAST_ECHECK: f64 = 5.0e-3;
const T123_L1_RHO: f64 = 3.2e-3;
const T123_L1_U: f64 = 660.0;
const T123_L1_P: f64 = 5.2e7;
const T123_ECHECK: f64 = 1.0e-3;
/// The emptied centre: the lowest density within a factor 2 of ρ* (SPH's
/// central heating keeps it 35 % above; docs/validation.md).
const T123_RHO_MIN_REL: f64 = 1.0;

fn blast(run: &Run) -> Result<Vec<Row>, Fail> {
    let (d, t, ex) = run.riemann_end()?;
    let s = line(&d, -0.5, 0.5);
    let xs_exact = right_shock_speed(&ex) * t;
    let star_r = ex.at(0.0, t, xs_exact * (1.0 - 1e-6)).rho;
    let xs = front(&s.x, &s.rho, ex.right.rho, star_r, true).ok_or(Fail("no shock".into()))?;
    Ok(vec![
        Row::new(
            "L1(ρ) g/cc",
            s.l1(&s.rho, |x| ex.at(0.0, t, x).rho),
            0.0,
            EXACT,
            Tol::Abs(BLAST_L1_RHO),
        ),
        Row::new(
            "L1(p) dyn/cm²",
            s.l1(&s.p, |x| ex.at(0.0, t, x).p),
            0.0,
            EXACT,
            Tol::Abs(BLAST_L1_P),
        ),
        Row::new(
            "shock position cm",
            xs,
            xs_exact,
            EXACT,
            Tol::Rel(BLAST_SHOCK_REL),
        ),
        run.echeck_row(BLAST_ECHECK)?,
    ])
}

/// Toro's test 5 (toro5.inp): the L1 errors measured × 1.5; the shocks
/// within 0.5 % (about a spacing); the star region's worst pressure error
/// (the collision's blip at the contact), over the particles 3 h clear of
/// both shocks, bounded at the measured value × 1.5 — the 3 % is a
/// target this version misses (docs/validation.md).
const T5_L1_RHO: f64 = 0.062;
const T5_L1_P: f64 = 4.5e10;
const T5_SHOCK_REL: f64 = 5.0e-3;
const T5_STAR_P: f64 = 0.28;
const T5_ECHECK: f64 = 1.0e-2;

fn left_shock_speed(ex: &Riemann) -> f64 {
    let (g, l) = (ex.gamma, ex.left);
    let c = (g * l.p / l.rho).sqrt();
    l.u - c * ((g + 1.0) / (2.0 * g) * ex.p_star / l.p + (g - 1.0) / (2.0 * g)).sqrt()
}

fn toro5(run: &Run) -> Result<Vec<Row>, Fail> {
    let (d, t, ex) = run.riemann_end()?;
    let s = line(&d, -0.4, 0.6);
    let (xl, xr) = (left_shock_speed(&ex) * t, right_shock_speed(&ex) * t);
    let star_r = ex.at(0.0, t, xr * (1.0 - 1e-6)).rho;
    let xs = front(&s.x, &s.rho, ex.right.rho, star_r, true).ok_or(Fail("no shock".into()))?;
    // the largest h between the shocks (the free ends' expanded h are not
    // the star region's)
    let q = &d.particles;
    let h = (0..q.len())
        .filter(|&i| (xl..=xr).contains(&q.s.x[i].x))
        .map(|i| q.s.h[i])
        .fold(0.0, f64::max);
    let star_p =
        s.x.iter()
            .zip(&s.p)
            .filter(|(&x, _)| x > xl + 3.0 * h && x < xr - 3.0 * h)
            .map(|(_, &p)| (p / ex.p_star - 1.0).abs())
            .fold(0.0, f64::max);
    Ok(vec![
        Row::new(
            "L1(ρ) g/cc, [-0.4, 0.6]",
            s.l1(&s.rho, |x| ex.at(0.0, t, x).rho),
            0.0,
            EXACT,
            Tol::Abs(T5_L1_RHO),
        ),
        Row::new(
            "L1(p) dyn/cm²",
            s.l1(&s.p, |x| ex.at(0.0, t, x).p),
            0.0,
            EXACT,
            Tol::Abs(T5_L1_P),
        ),
        Row::new(
            "right shock position cm",
            xs,
            xr,
            EXACT,
            Tol::Rel(T5_SHOCK_REL),
        ),
        Row::new(
            "star region max |p/p* − 1|",
            star_p,
            0.0,
            EXACT,
            Tol::Abs(T5_STAR_P),
        ),
        run.echeck_row(T5_ECHECK)?,
    ])
}

fn toro123(run: &Run) -> Result<Vec<Row>, Fail> {
    let (d, t, ex) = run.riemann_end()?;
    let s = line(&d, -0.6, 0.6);
    let rho_star = ex.sample(ex.u_star).rho;
    let centre = line(&d, -0.1, 0.1);
    let rho_min = centre.rho.iter().copied().fold(f64::INFINITY, f64::min);
    Ok(vec![
        Row::new(
            "L1(ρ) g/cc, |x| < 0.6",
            s.l1(&s.rho, |x| ex.at(0.0, t, x).rho),
            0.0,
            EXACT,
            Tol::Abs(T123_L1_RHO),
        ),
        Row::new(
            "L1(u) cm/s",
            s.l1(&s.u, |x| ex.at(0.0, t, x).u),
            0.0,
            EXACT,
            Tol::Abs(T123_L1_U),
        ),
        Row::new(
            "L1(p) dyn/cm²",
            s.l1(&s.p, |x| ex.at(0.0, t, x).p),
            0.0,
            EXACT,
            Tol::Abs(T123_L1_P),
        ),
        Row::new(
            "lowest ρ, |x| < 0.1, g/cc",
            rho_min,
            rho_star,
            "exact ρ*",
            Tol::Rel(T123_RHO_MIN_REL),
        ),
        run.echeck_row(T123_ECHECK)?,
    ])
}

// ---- noh.inp ---------------------------------------------------------------

/// Plateau density within 1 % of (γ+1)/(γ−1)·ρ0 (measured +0.25 %).
const NOH_RHO_REL: f64 = 0.01;
/// Plateau pressure within 2 % of ½(γ+1)ρ0u0²: the p0 = 0 formula; the
/// deck's p0/(ρ0u0²) = 8.3e-5 moves it by less than 0.01 %.
const NOH_P_REL: f64 = 0.02;
/// Shock position within 0.5 % (measured −0.15 %).
const NOH_SHOCK_REL: f64 = 5.0e-3;
/// |Echeck| below 0.1 % (measured 7.4e-2 %: the time integration of the
/// impact on the wall at err_tol 1e-4).
const NOH_ECHECK: f64 = 0.1;

fn noh(run: &Run) -> Result<Vec<Row>, Fail> {
    let d = run.last_dump()?;
    let t = meta_num(&d, "time").ok_or(Fail("no time".into()))?;
    let (g0, g) = run.gas_state(0)?;
    let (rho0, u0) = (g0.rho, -g0.u);
    let dd = 0.5 * (g - 1.0) * u0; // shock speed
    let rho1 = rho0 * (g + 1.0) / (g - 1.0);
    let p1 = 0.5 * (g + 1.0) * rho0 * u0 * u0;
    let xs_exact = dd * t;
    let s = line(&d, 0.0, 0.45);
    let xs = front(&s.x, &s.rho, rho0, rho1, true).ok_or(Fail("no shock".into()))?;
    let plateau = line(&d, 0.3 * xs_exact, 0.8 * xs_exact);
    let rho_pl = plateau.rho.iter().sum::<f64>() / plateau.rho.len().max(1) as f64;
    let p_pl = median(plateau.p.clone())?;
    let src = "Noh 1987, p0 → 0";
    Ok(vec![
        Row::new("plateau ρ g/cc", rho_pl, rho1, src, Tol::Rel(NOH_RHO_REL)),
        Row::new(
            "plateau p dyn/cm² (median)",
            p_pl,
            p1,
            src,
            Tol::Rel(NOH_P_REL),
        ),
        Row::new(
            "shock position cm",
            xs,
            xs_exact,
            src,
            Tol::Rel(NOH_SHOCK_REL),
        ),
        run.echeck_row(NOH_ECHECK)?,
    ])
}

// ---- sod2d.inp -------------------------------------------------------------

/// Binned L1(ρ) (bins of two spacings in x) against the 1D exact solution:
/// measured 1.90e-2 g/cc (tests/suite/multi_dim.rs bound 2.5e-2).
const SOD2D_L1_RHO: f64 = 2.5e-2;
/// Shock position within 1 % (measured −0.5 %).
const SOD2D_SHOCK_REL: f64 = 0.01;
/// Star pressures within 2 % of p* (measured +0.2 %, +0.6 %).
const SOD2D_PSTAR_REL: f64 = 0.02;
const SOD2D_ECHECK: f64 = 0.1;
/// sod2d's lattice spacing (1.0 cm / 200).
const SOD2D_SPACING: f64 = 0.005;

fn sod2d(run: &Run) -> Result<Vec<Row>, Fail> {
    let (d, t, ex) = run.riemann_end()?;
    // bin in x, two spacings wide: the mean of ρ and of the exact ρ at the same particles
    let bw = 2.0 * SOD2D_SPACING;
    let nb = (1.0 / bw).round() as usize;
    let mut bins = vec![(0.0f64, 0.0f64, 0.0f64, 0usize); nb];
    let q = &d.particles;
    for i in 0..q.len() {
        let x = q.s.x[i].x;
        let b = ((x + 0.4) / bw).floor();
        if b >= 0.0 && (b as usize) < nb {
            let e = &mut bins[b as usize];
            e.0 += q.rho[i];
            e.1 += ex.at(0.0, t, x).rho;
            e.2 += x;
            e.3 += 1;
        }
    }
    let bins: Vec<(f64, f64, f64)> = bins
        .iter()
        .filter(|b| b.3 > 0)
        .map(|b| (b.2 / b.3 as f64, b.0 / b.3 as f64, b.1 / b.3 as f64))
        .collect();
    let l1 = bins.iter().map(|b| (b.1 - b.2).abs()).sum::<f64>() / bins.len() as f64;
    let bx: Vec<f64> = bins.iter().map(|b| b.0).collect();
    let brho: Vec<f64> = bins.iter().map(|b| b.1).collect();
    let xs_exact = right_shock_speed(&ex) * t;
    let star_r = ex.at(0.0, t, 0.5 * xs_exact).rho;
    let xs = front(&bx, &brho, ex.right.rho, star_r, true).ok_or(Fail("no shock".into()))?;
    // the plateaus: middle 60 % between the rarefaction tail and the contact, and the contact and the shock
    let xc = ex.u_star * t;
    let (g, l) = (ex.gamma, ex.left);
    let c_l = (g * l.p / l.rho).sqrt();
    let tail = (ex.u_star - c_l * (ex.p_star / l.p).powf((g - 1.0) / (2.0 * g))) * t;
    let window = |a: f64, b: f64| {
        let w = b - a;
        median(
            (0..q.len())
                .filter(|&i| (a + 0.2 * w..=b - 0.2 * w).contains(&q.s.x[i].x))
                .map(|i| q.p[i])
                .collect(),
        )
    };
    let (p_left, p_right) = (window(tail, xc)?, window(xc, xs_exact)?);
    let mass: f64 = q.m.iter().sum();
    let mass0: f64 = run.dump(0)?.particles.m.iter().sum();
    Ok(vec![
        Row::new(
            "binned L1(ρ) g/cc",
            l1,
            0.0,
            "exact Riemann, 1D",
            Tol::Abs(SOD2D_L1_RHO),
        ),
        Row::new(
            "shock position cm (binned)",
            xs,
            xs_exact,
            EXACT,
            Tol::Rel(SOD2D_SHOCK_REL),
        ),
        Row::new(
            "star p, left plateau dyn/cm²",
            p_left,
            ex.p_star,
            EXACT,
            Tol::Rel(SOD2D_PSTAR_REL),
        ),
        Row::new(
            "star p, right plateau dyn/cm²",
            p_right,
            ex.p_star,
            EXACT,
            Tol::Rel(SOD2D_PSTAR_REL),
        ),
        Row::new(
            "total mass g",
            mass,
            mass0,
            "s.00: mass conserved",
            Tol::Rel(MASS_REL),
        ),
        run.echeck_row(SOD2D_ECHECK)?,
    ])
}

/// Total mass to 1e-12: the sums differ only by the order of additions.
const MASS_REL: f64 = 1e-12;

// ---- sedov3d.inp -----------------------------------------------------------

/// ξ0 = α^(−1/5) for γ = 5/3, α = 0.4936 (Kamm & Timmes, LA-UR-07-2849).
const SEDOV_XI0: f64 = 1.1517;
/// The blast radius within 10 %: the front is smeared over ~2h (13–17 % of
/// R) and the hot start is two spacings wide (measured +3.6 % at 1e-8 s).
const SEDOV_R_REL: f64 = 0.1;
/// sedov3d's spacing and outer radius (the deck's `spacing` and `do_shell`).
const SEDOV_SPACING: f64 = 0.01;
const SEDOV_R_OUT: f64 = 0.24;
const SEDOV_ECHECK: f64 = 0.1;

fn sedov3d(run: &Run) -> Result<Vec<Row>, Fail> {
    // one octant of eight
    sedov(run, 8.0, SEDOV_SPACING, SEDOV_R_REL)
}

/// sedov_rz.inp: its spacing (the density is binned in shells of one).
const SEDOV_RZ_SPACING: f64 = 0.005;
/// The RZ blast radius within 3 % (issue 12's bound; measured +2.7 %).
const SEDOV_RZ_R_REL: f64 = 0.03;

fn sedov_rz(run: &Run) -> Result<Vec<Row>, Fail> {
    // whole rings, z >= 0 (symmetry y): half of all space
    sedov(run, 2.0, SEDOV_RZ_SPACING, SEDOV_RZ_R_REL)
}

/// The blast radius of a Sedov deck against Sedov–Taylor: the blast energy
/// above the cold gas's, `copies` × the modelled part's, the density
/// binned in shells of width `bin` out to SEDOV_R_OUT.
fn sedov(run: &Run, copies: f64, bin: f64, tol: f64) -> Result<Vec<Row>, Fail> {
    let d0 = run.dump(0)?;
    let q0 = &d0.particles;
    let e_cold = q0.s.e.iter().copied().fold(f64::INFINITY, f64::min);
    let e_blast = copies
        * (0..q0.len())
            .map(|i| q0.m[i] * (q0.s.e[i] - e_cold))
            .sum::<f64>();
    let rho0 = run.pr.regions.get(1).map(|r| r.density).unwrap_or(1.0);
    let d = run.last_dump()?;
    let t = meta_num(&d, "time").ok_or(Fail("no time".into()))?;
    let q = &d.particles;
    let nb = (SEDOV_R_OUT / bin).ceil() as usize;
    let shells =
        sphc::exact::Shells::of((0..q.len()).map(|i| (q.s.x[i].norm(), q.rho[i])), bin, nb);
    let (ipk, peak) = shells.peak();
    let (r, rho) = (&shells.r, &shells.rho);
    let rs = front(&r[ipk..], &rho[ipk..], rho0, peak, true).ok_or(Fail("no front".into()))?;
    let r_st = SEDOV_XI0 * (e_blast * t * t / rho0).powf(0.2);
    Ok(vec![
        Row::new("blast radius cm", rs, r_st, "Sedov–Taylor", Tol::Rel(tol)),
        run.echeck_row(SEDOV_ECHECK)?,
    ])
}

// ---- flyer_al.inp, flyer_cu.inp, foam.inp ----------------------------------

/// Hugoniot pressure within 3 % (the bound; measured −0.3 %, −0.5 %).
const FLYER_P_REL: f64 = 0.03;
/// Particle velocity within 1 % of v/2.
const FLYER_UP_REL: f64 = 0.01;
/// The flyer decks' dump at 0.2 µs (ten dumps over 1 µs): both shocks still in the plates.
const FLYER_DUMP: usize = 2;
/// |Echeck| over the full 1 µs below 0.2 % (measured −0.078 % for cu).
const FLYER_ECHECK: f64 = 0.2;

fn flyer(run: &Run) -> Result<Vec<Row>, Fail> {
    let d = run.dump(FLYER_DUMP)?;
    let t = meta_num(&d, "time").ok_or(Fail("no time".into()))?;
    let fl = run.pr.regions.first().ok_or(Fail("no flyer".into()))?;
    let m = run.pr.materials.get(fl.material);
    let v = fl.velocity.x;
    let up = 0.5 * v;
    let (us, p_h) = linear_us_up(m.rho_0, m.cs_0, m.s_shock, up);
    // between the shocks: within a quarter of the shocked width of the interface
    let (x_if, half) = (up * t, 0.25 * (us - up) * t);
    let s = line(&d, x_if - half, x_if + half);
    let src = "Hugoniot, linear Us–Up";
    Ok(vec![
        Row::new(
            "P behind the shocks dyn/cm² (median, 0.2 µs)",
            median(s.p.clone())?,
            p_h,
            src,
            Tol::Rel(FLYER_P_REL),
        ),
        Row::new(
            "up cm/s (median)",
            median(s.u.clone())?,
            up,
            "v/2 (symmetric impact)",
            Tol::Rel(FLYER_UP_REL),
        ),
        run.echeck_row(FLYER_ECHECK)?,
    ])
}

/// Crushed foam density within 1 %, interface speed within 0.5 % of the
/// exact porous Hugoniot (measured +0.03 %, +0.004 %).
const FOAM_RHO_REL: f64 = 0.01;
const FOAM_UP_REL: f64 = 0.005;
/// The dump at 0.6 µs: the crushed layer is thick, the flyer's release has
/// not reached the interface.
const FOAM_DUMP: usize = 6;
/// Foam moving within 10 % of the interface speed is "crushed" (leaves out the front).
const FOAM_MOVING: f64 = 0.1;

fn foam(run: &Run) -> Result<Vec<Row>, Fail> {
    let side = |k: usize| -> Result<_, Fail> {
        let r = run
            .pr
            .regions
            .get(k)
            .ok_or(Fail(format!("no region {k}")))?;
        let e0 = r
            .eos
            .from_rho_t(r.density, r.temp, r.eos.initial_history())?
            .e;
        Ok((r.eos.clone(), r.density, e0, r.velocity.x))
    };
    let (fe, frho, fe0, v) = side(0)?;
    let (te, trho, te0, _) = side(1)?;
    let (up, rho_x, _) = impedance_match((&*fe, frho, fe0), (&*te, trho, te0), v)
        .ok_or(Fail("no impedance match".into()))?;
    let d = run.dump(FOAM_DUMP)?;
    let q = &d.particles;
    let moving: Vec<usize> = (0..q.len())
        .filter(|&i| q.region[i] == 1 && (q.s.v[i].x - up).abs() < FOAM_MOVING * up)
        .collect();
    if moving.is_empty() {
        return Err(Fail("no crushed foam".into()));
    }
    let mean =
        |f: &dyn Fn(usize) -> f64| moving.iter().map(|&i| f(i)).sum::<f64>() / moving.len() as f64;
    let src = "porous Hugoniot (code's EOS)";
    Ok(vec![
        Row::new(
            "crushed foam ρ g/cc (0.6 µs)",
            mean(&|i| q.rho[i]),
            rho_x,
            src,
            Tol::Rel(FOAM_RHO_REL),
        ),
        Row::new(
            "interface speed cm/s",
            mean(&|i| q.s.v[i].x),
            up,
            src,
            Tol::Rel(FOAM_UP_REL),
        ),
    ])
}

// ---- eos_test.inp: manual §3.6 ----------------------------------------------

/// (R/μ)ρT to roundoff.
const EOS_TEST_REL: f64 = 1e-12;

fn eos_test(run: &Run) -> Result<Vec<Row>, Fail> {
    let d = run.dump(0)?;
    let r = run.pr.regions.first().ok_or(Fail("no region".into()))?;
    let mu = r.eos_settings.get("mu").unwrap_or(1.0);
    let q = &d.particles;
    let worst = (0..q.len())
        .map(|i| (q.p[i] / (R_GAS / mu * q.rho[i] * q.t[i]) - 1.0).abs())
        .fold(0.0f64, f64::max);
    let steps = meta_num(&run.last_dump()?, "step").unwrap_or(f64::NAN);
    Ok(vec![
        Row::new(
            "max |p/((R/μ)ρT) − 1| in s.00",
            worst,
            0.0,
            "perfect-gas law",
            Tol::Abs(EOS_TEST_REL),
        ),
        Row::new("steps", steps, 1.0, "§3.6: one step", Tol::Abs(0.0)),
    ])
}

/// Piston (§2.10): shock speed and post-shock state within 1 % of the
/// piston-Riemann solution (measured 0.01 %, 0.02 %); the frozen region's
/// constraint work within 1 % of P2 u_p t (measured 0.27 % low: the start-up).
const PISTON_REL: f64 = 0.01;
/// The piston deck's dumps at 1 and 2 µs (the defrost).
const PISTON_DUMPS: (usize, usize) = (2, 4);
/// |Echeck| of the piston run, percent (measured 0.061 %).
const PISTON_ECHECK: f64 = 0.2;

fn piston(run: &Run) -> Result<Vec<Row>, Fail> {
    let (gas, gamma) = run.gas_state(1)?;
    let up = run
        .pr
        .regions
        .first()
        .ok_or(Fail("no piston".into()))?
        .velocity
        .x;
    let c = (gamma * gas.p / gas.rho).sqrt();
    let a = (gamma + 1.0) * up / 4.0;
    let us = a + (a * a + c * c).sqrt();
    let rho2 = gas.rho * us / (us - up);
    let p2 = gas.p + gas.rho * us * up;
    let front = |k: usize| -> Result<(f64, LoadedDump), Fail> {
        let d = run.dump(k)?;
        let l = line(&d, 0.0, f64::INFINITY);
        let mid = 0.5 * (gas.rho + rho2);
        let i = (0..l.x.len().saturating_sub(1))
            .rev()
            .find(|&i| l.rho[i] > mid && l.rho[i + 1] <= mid)
            .ok_or(Fail(format!("no shock in s.{k:02}")))?;
        let x = l.x[i] + (l.x[i + 1] - l.x[i]) * (l.rho[i] - mid) / (l.rho[i] - l.rho[i + 1]);
        Ok((x, d))
    };
    let (x1, d1) = front(PISTON_DUMPS.0)?;
    let (x2, d2) = front(PISTON_DUMPS.1)?;
    let t1 = meta_num(&d1, "time").ok_or(Fail("no time".into()))?;
    let t2 = meta_num(&d2, "time").ok_or(Fail("no time".into()))?;
    // the shocked gas between the piston face and the shock, away from both
    let s = line(&d2, up * t2 + 0.05, x2 - 0.05);
    let work: f64 = d2.particles.s.work.iter().sum();
    let src = "piston-Riemann (exact)";
    Ok(vec![
        Row::new(
            "shock speed cm/s (1–2 µs)",
            (x2 - x1) / (t2 - t1),
            us,
            src,
            Tol::Rel(PISTON_REL),
        ),
        Row::new(
            "ρ behind the shock g/cc (median, 2 µs)",
            median(s.rho.clone())?,
            rho2,
            src,
            Tol::Rel(PISTON_REL),
        ),
        Row::new(
            "P behind the shock dyn/cm² (median)",
            median(s.p.clone())?,
            p2,
            src,
            Tol::Rel(PISTON_REL),
        ),
        Row::new(
            "constraint work erg (2 µs)",
            work,
            p2 * up * t2,
            "P2·u_p·t",
            Tol::Rel(PISTON_REL),
        ),
        run.echeck_row(PISTON_ECHECK)?,
    ])
}

/// Elastic–plastic flyer (§3.7): the precursor's stress ρ0 c_L u1 within 5 %
/// of the Hugoniot elastic limit Y(1 − ν)/(1 − 2ν) (measured +2.1 % from the
/// median velocity of this band; the test's band gives +0.73 %; the bound), and the particle velocity behind the plastic shocks
/// within 2 % of v/2 (symmetric impact: exact whatever the strength).
const EP_HEL_REL: f64 = 0.05;
const EP_UP_REL: f64 = 0.02;
/// The flyer_ep dump at 1 µs.
const EP_UP_DUMP: usize = 1;

fn flyer_ep(run: &Run) -> Result<Vec<Row>, Fail> {
    let d = run.last_dump()?;
    let t = meta_num(&d, "time").ok_or(Fail("no time".into()))?;
    let fl = run.pr.regions.first().ok_or(Fail("no flyer".into()))?;
    let m = run.pr.materials.get(fl.material);
    let g = m.ey / (2.0 * (1.0 + m.pr));
    let cl = ((m.rho_0 * m.cs_0 * m.cs_0 + 4.0 * g / 3.0) / m.rho_0).sqrt();
    let hel = m.sy * (1.0 - m.pr) / (1.0 - 2.0 * m.pr);
    // the precursor: just behind its front, ahead of the plastic shock
    // (which runs below c0 + s·up < c_L)
    let us_plastic = m.cs_0 + m.s_shock * 0.5 * fl.velocity.x;
    let (xa, xb) = (
        us_plastic * t + 0.1 * (cl - us_plastic) * t,
        cl * t - 0.2 * (cl - us_plastic) * t,
    );
    let band = line(&d, xa, xb);
    let u1 = median(band.u.clone())?;
    // behind the plastic shocks, around the interface (it moves at v/2), at
    // 1 µs: before the release from the flyer's free back reaches it
    let early = run.dump(EP_UP_DUMP)?;
    let te = meta_num(&early, "time").ok_or(Fail("no time".into()))?;
    let up = 0.5 * fl.velocity.x;
    let mid = line(&early, up * te - 0.1, up * te + 0.1);
    Ok(vec![
        Row::new(
            "precursor stress ρ0·c_L·u1 dyn/cm²",
            m.rho_0 * cl * u1,
            hel,
            "HEL Y(1−ν)/(1−2ν)",
            Tol::Rel(EP_HEL_REL),
        ),
        Row::new(
            "up cm/s behind the plastic shocks (median)",
            median(mid.u.clone())?,
            up,
            "v/2 (symmetric impact)",
            Tol::Rel(EP_UP_REL),
        ),
        run.echeck_row(FLYER_ECHECK)?,
    ])
}

/// Rotating rod (§4.2): a rigid rotation is a solution, so ω (|L|/I), the
/// rod's length and L keep their start values: ω within 0.5 % and length
/// within 1 % (the bounds), L within 1e-6 (the RK step's drift,
/// measured 2e-7 over the run); KE against the manual's printed 4.548e6 erg
/// at the end (its run has 396 particles, ours its own lattice) within 1 %.
const ROD_OMEGA_REL: f64 = 0.005;
const ROD_LENGTH_REL: f64 = 0.01;
const ROD_L_REL: f64 = 1e-6;
const ROD_KE_MANUAL: f64 = 4.548e6;
const ROD_KE_REL: f64 = 0.01;

fn rod_state(d: &LoadedDump) -> (f64, f64, f64) {
    let p = &d.particles;
    let m: f64 = p.m.iter().sum();
    let xc = (0..p.len())
        .map(|i| p.m[i] * p.s.x[i])
        .sum::<sphc::particles::Vec3>()
        / m;
    let (mut l, mut inertia, mut len) = (0.0, 0.0, 0.0f64);
    for i in 0..p.len() {
        let r = p.s.x[i] - xc;
        l += p.m[i] * (r.x * p.s.v[i].y - r.y * p.s.v[i].x);
        inertia += p.m[i] * r.norm_squared();
        for j in 0..i {
            len = len.max((p.s.x[i] - p.s.x[j]).norm());
        }
    }
    (l, l / inertia, len)
}

fn rotrod(run: &Run) -> Result<Vec<Row>, Fail> {
    let (l0, w0, len0) = rod_state(&run.dump(0)?);
    let (l1, w1, len1) = rod_state(&run.last_dump()?);
    let ke = *run
        .column("KE")?
        .last()
        .ok_or(Fail("empty history".into()))?;
    let rigid = "rigid rotation (start value)";
    Ok(vec![
        Row::new(
            "ω = L/I rad/s at the end",
            w1,
            w0,
            rigid,
            Tol::Rel(ROD_OMEGA_REL),
        ),
        Row::new(
            "rod length cm at the end",
            len1,
            len0,
            rigid,
            Tol::Rel(ROD_LENGTH_REL),
        ),
        Row::new(
            "angular momentum L",
            l1,
            l0,
            "conserved",
            Tol::Rel(ROD_L_REL),
        ),
        Row::new(
            "KE erg at the end",
            ke,
            ROD_KE_MANUAL,
            "manual §4.2 printout",
            Tol::Rel(ROD_KE_REL),
        ),
    ])
}

// ---- flyer2d.inp, tennis.inp, taylor_cu.inp: strength decks (§4.5, §4.3, §3.8)

/// 2D flyer (§4.5): the first wave's pressure (median of the centre rows
/// y in [0.02, 0.08], x in [0.05, 0.2] at 0.6 µs) within 2 % of the
/// elastic–plastic Hugoniot (the bound; measured −0.77 %), and no
/// particle pairing in the target at the end: its nearest pair within 5 %
/// of dx (in tension ρ ≤ ρ0, so the 1D answer's spacing is at least dx;
/// measured 0.98 dx, 0.81 dx without strength: tests/suite/strength_decks.rs).
const F2D_P_REL: f64 = 0.02;
const F2D_PAIR_TOL: f64 = 0.05;
const F2D_FIRST_WAVE_DUMP: usize = 6;
/// |Echeck| of the 2D flyer below 0.01 % (measured 6.4e-4 %).
const F2D_ECHECK: f64 = 0.01;

/// Elastic–plastic symmetric impact at flyer speed v (σ = P + 2Y/3 behind
/// the plastic shock, P on the linear Us–up Hugoniot; the precursor at the
/// HEL): the plastic state's pressure (tests/suite/strength.rs `ep_states`).
fn ep_pressure(m: &sphc::materials::Material, v: f64) -> f64 {
    let (rho0, c0, s, nu, y) = (m.rho_0, m.cs_0, m.s_shock, m.pr, m.sy);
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
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let us = (mid * u2 - rho1 * u1) / (mid - rho1);
        let f = ph(mid) + 2.0 * y / 3.0 - hel - rho1 * (us - u1) * (u2 - u1);
        if f > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    ph(0.5 * (lo + hi))
}

/// The smallest distance between two particles of region `r`.
fn nearest_pair(d: &LoadedDump, r: u32) -> f64 {
    let p = &d.particles;
    let idx: Vec<usize> = (0..p.len()).filter(|&i| p.region[i] == r).collect();
    let mut dmin = f64::INFINITY;
    for (k, &i) in idx.iter().enumerate() {
        for &j in &idx[..k] {
            dmin = dmin.min((p.s.x[i] - p.s.x[j]).norm());
        }
    }
    dmin
}

fn flyer2d(run: &Run) -> Result<Vec<Row>, Fail> {
    let fl = run.pr.regions.first().ok_or(Fail("no flyer".into()))?;
    let m = run.pr.materials.get(fl.material);
    let d = run.dump(F2D_FIRST_WAVE_DUMP)?;
    let q = &d.particles;
    let p1 = median(
        (0..q.len())
            .filter(|&i| (0.02..=0.08).contains(&q.s.x[i].y) && (0.05..=0.2).contains(&q.s.x[i].x))
            .map(|i| q.p[i])
            .collect(),
    )?;
    let dx = run.pr.params.dx;
    let pair = nearest_pair(&run.last_dump()?, 1) / dx;
    Ok(vec![
        Row::new(
            "first-wave pressure dyn/cm² (centre rows, 0.6 µs)",
            p1,
            ep_pressure(m, fl.velocity.x),
            "elastic–plastic Hugoniot",
            Tol::Rel(F2D_P_REL),
        ),
        Row::new(
            "target's nearest pair / dx at the end",
            pair,
            1.0,
            "no pairing: ρ ≤ ρ0 in tension",
            Tol::Abs(F2D_PAIR_TOL),
        ),
        run.echeck_row(F2D_ECHECK)?,
    ])
}

/// Tennis ball (§4.3): it bounces (0 < e = v_out/v_in < 1: rebound slower
/// than the impact, an elastic ball keeps part of its energy in vibration;
/// measured 0.475) and stays one body (every particle within 2h of a
/// neighbour at the end; measured 1.0 h), energy conserved (|Echeck| below
/// 1e-4 %, measured 2.2e-6 %).
const TENNIS_ECHECK: f64 = 1e-4;

fn tennis(run: &Run) -> Result<Vec<Row>, Fail> {
    let b = run.pr.regions.first().ok_or(Fail("no ball".into()))?;
    let d = run.last_dump()?;
    let p = &d.particles;
    let m: f64 = p.m.iter().sum();
    let vx = (0..p.len()).map(|i| p.m[i] * p.s.v[i].x).sum::<f64>() / m;
    let mut worst: f64 = 0.0;
    for i in 0..p.len() {
        let nn = (0..p.len())
            .filter(|&j| j != i)
            .map(|j| (p.s.x[i] - p.s.x[j]).norm())
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(nn / (2.0 * p.s.h[i]));
    }
    Ok(vec![
        Row::new(
            "rebound e = v_com,x / |v_in|",
            vx / b.velocity.x.abs(),
            0.5,
            "0 < e < 1: bounced, slower",
            Tol::Abs(0.5),
        ),
        Row::new(
            "largest nearest-neighbour distance / 2h",
            worst,
            0.0,
            "one body: ≤ 1",
            Tol::Abs(1.0),
        ),
        run.echeck_row(TENNIS_ECHECK)?,
    ])
}

/// Taylor cylinder (OFHC Cu, 190 m/s): final length within 5 % and
/// impact-end diameter within 8 % of the experiment (Lf 16.2 mm, Df 13.6 mm:
/// the bounds; docs/validation.md gives the source and the measured
/// values: with the decks' full viscosity the length fails, +14.0 % (3D
/// R/6) and +13.1 % (RZ R/8), the 3D diameter passes (−3.3 %), the RZ one
/// fails (+9.2 %); with `visc_shear_limiter` the length is +3.8 % in RZ at
/// R/12 (3D +7.2 % at R/6) but the foot is 15–33 % wide: "The shear limiter on the Taylor
/// cylinder"); the particle-level yield `yield_ensemble` (a von Mises bond
/// ensemble to ε̄ = 2) widens the foot further (RZ R/8 +13.2 %, +37.4 % with
/// the limiter: "The particle-level yield on the Taylor cylinder"), so the
/// decks keep the pair rule and these bounds are the issue's.
const TAYLOR_LF: f64 = 1.62;
const TAYLOR_DF: f64 = 1.36;
const TAYLOR_LF_REL: f64 = 0.05;
const TAYLOR_DF_REL: f64 = 0.08;
/// |Echeck| below 0.01 % (measured 8.5e-5 % at the deck's dx R/6).
const TAYLOR_ECHECK: f64 = 0.01;

fn taylor(run: &Run) -> Result<Vec<Row>, Fail> {
    let d = run.last_dump()?;
    let p = &d.particles;
    let dx = run.pr.params.dx;
    let zmax = (0..p.len()).map(|i| p.s.x[i].z).fold(f64::MIN, f64::max);
    let zmin = (0..p.len()).map(|i| p.s.x[i].z).fold(f64::MAX, f64::min);
    let r_foot = (0..p.len())
        .filter(|&i| p.s.x[i].z < zmin + 0.5 * p.s.h[i])
        .map(|i| p.s.x[i].x.hypot(p.s.x[i].y))
        .fold(0.0, f64::max);
    let exp = "experiment (Johnson & Cook 1983)";
    Ok(vec![
        Row::new(
            "final length cm (lattice extent)",
            zmax - zmin + dx,
            TAYLOR_LF,
            exp,
            Tol::Rel(TAYLOR_LF_REL),
        ),
        Row::new(
            "impact-end diameter cm",
            2.0 * r_foot + dx,
            TAYLOR_DF,
            exp,
            Tol::Rel(TAYLOR_DF_REL),
        ),
        run.echeck_row(TAYLOR_ECHECK)?,
    ])
}

/// taylor_rz.inp: the Taylor cylinder of taylor_cu.inp in 2D (r, z), the
/// same measures (x the radius, y the axis) against the same experiment.
fn taylor_rz(run: &Run) -> Result<Vec<Row>, Fail> {
    let d = run.last_dump()?;
    let p = &d.particles;
    let dx = run.pr.params.dx;
    let zmax = (0..p.len()).map(|i| p.s.x[i].y).fold(f64::MIN, f64::max);
    let zmin = (0..p.len()).map(|i| p.s.x[i].y).fold(f64::MAX, f64::min);
    let r_foot = (0..p.len())
        .filter(|&i| p.s.x[i].y < zmin + 0.5 * p.s.h[i])
        .map(|i| p.s.x[i].x)
        .fold(0.0, f64::max);
    let exp = "experiment (Johnson & Cook 1983)";
    Ok(vec![
        Row::new(
            "final length cm (lattice extent)",
            zmax - zmin + dx,
            TAYLOR_LF,
            exp,
            Tol::Rel(TAYLOR_LF_REL),
        ),
        Row::new(
            "impact-end diameter cm",
            2.0 * r_foot + dx,
            TAYLOR_DF,
            exp,
            Tol::Rel(TAYLOR_DF_REL),
        ),
        run.echeck_row(TAYLOR_ECHECK)?,
    ])
}

/// A cylindrical run's totals of a dump: (TM, KE, TE, V) with V the
/// axial momentum over the mass (the screen's V in RZ).
fn rz_totals(d: &LoadedDump) -> (f64, f64, f64, f64) {
    let p = &d.particles;
    let (mut tm, mut ke, mut te, mut pz) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..p.len() {
        tm += p.m[i];
        ke += 0.5 * p.m[i] * p.s.v[i].y * p.s.v[i].y + 0.5 * p.m[i] * p.s.v[i].x * p.s.v[i].x;
        te += p.m[i] * p.s.e[i];
        pz += p.m[i] * p.s.v[i].y;
    }
    (tm, ke, te, pz.abs() / tm)
}

/// BURT (§4.4) against the manual's screen at 2 µs. Our deck's lattice
/// has N = 964 (986) and its plate is our reading of the screen's totals
/// (inputs/burt.inp), so these are not tight: TM within 1 % (measured
/// +0.38 %), KE 2 % (+0.33 %), V 1 % (+0.19 %), TE 15 % (+11.3 %: the
/// heating depends on the plate's thickness, which the screen does not fix).
const BURT_TM_REL: f64 = 0.01;
const BURT_KE_REL: f64 = 0.02;
const BURT_V_REL: f64 = 0.01;
const BURT_TE_REL: f64 = 0.15;
/// |Echeck| %, err_tol 1e-3 (the manual's −0.21 %; measured −6.8e-3 %).
const BURT_ECHECK: f64 = 0.21;

fn burt(run: &Run) -> Result<Vec<Row>, Fail> {
    let (tm, ke, te, v) = rz_totals(&run.last_dump()?);
    let m = "the manual's screen at 2 µs (§4.4)";
    let mut rows = vec![
        Row::new("TM g", tm, 1.391, m, Tol::Rel(BURT_TM_REL)),
        Row::new("KE erg", ke, 2.729e11, m, Tol::Rel(BURT_KE_REL)),
        Row::new("TE erg", te, 8.979e9, m, Tol::Rel(BURT_TE_REL)),
        Row::new("V cm/s", v, 5.934e5, m, Tol::Rel(BURT_V_REL)),
        run.echeck_row(BURT_ECHECK)?,
    ];
    rows.extend(debris_rows(run, BURT_LEAD_REL)?);
    Ok(rows)
}

/// The debris cloud's leading edge (d.##, docs/strength.md) against the
/// 1D free-surface speed 2u_p of the plate struck by the ball (the
/// impedance match of the two Hugoniots, the release taken as the mirror of
/// the Hugoniot): BURT at 2 µs measured +10.9 % (the foremost 1 % of the
/// debris mass, the fastest of it next to the axis), UDRI at 2.5 µs
/// −5.0 %; 15 % and 12 % bound them.
const BURT_LEAD_REL: f64 = 0.15;
const UDRI_LEAD_REL: f64 = 0.12;

/// The last d.## of a `debris_cloud` run: its columns by name.
fn last_debris(run: &Run) -> Result<Table, Fail> {
    let n = (0..1000)
        .take_while(|k| run.dir.join(format!("d.{k:02}")).exists())
        .count();
    if n == 0 {
        return Err(Fail("no d.## written (debris_cloud)".into()));
    }
    let path = run.dir.join(format!("d.{:02}", n - 1));
    let text = std::fs::read_to_string(&path)?;
    Ok(sphc::cdat::read_table(&text, &path)?)
}

/// The leading-edge speed against 2u_p, and the hole diameter against the
/// projectile's diameter, which a hypervelocity perforation always exceeds
/// (D_h/d > 1 in every thin-plate series; the model's hole may reach the
/// plate's edge, then D_h is a lower bound and still must exceed d).
fn debris_rows(run: &Run, lead_rel: f64) -> Result<Vec<Row>, Fail> {
    let side = |k: usize| -> Result<_, Fail> {
        let r = run
            .pr
            .regions
            .get(k)
            .ok_or(Fail(format!("no region {k}")))?;
        let e0 = r
            .eos
            .from_rho_t(r.density, r.temp, r.eos.initial_history())?
            .e;
        Ok((r.eos.clone(), r.density, e0, r.velocity.y.abs()))
    };
    let (be, brho, be0, v) = side(0)?;
    let (pe, prho, pe0, _) = side(1)?;
    let (up, _, _) = impedance_match((&*be, brho, be0), (&*pe, prho, pe0), v)
        .ok_or(Fail("no impedance match".into()))?;
    let d = last_debris(run)?;
    let col = |name: &str| -> Result<f64, Fail> {
        d.column(name)
            .and_then(|c| c.first().copied())
            .ok_or_else(|| Fail(format!("d.## has no {name}")))
    };
    Ok(vec![
        Row::new(
            "debris leading-edge speed cm/s (foremost 1 %)",
            col("lead_speed")?,
            2.0 * up,
            "1D free surface 2u_p (impedance match)",
            Tol::Rel(lead_rel),
        ),
        Row::new(
            "hole diameter / ball diameter",
            col("hole_diameter")? / col("diameter")?,
            1.0,
            "hypervelocity perforation: D_h > d",
            Tol::AtLeast,
        ),
    ])
}

/// UDRI 4-1360 (§2.3) against the manual's step-1 line (the state at
/// t = 0, which the deck was built from): TM, KE, V within 1 % (measured
/// +0.05 %, +0.18 %, +0.13 %); TE within 6 % (measured −4.6 %: the 300 K
/// internal energy, c_v of this port's material table against SPHC
/// 12.08's); |Echeck| at 2.5 µs against the manual's −0.16 % (measured
/// −7.9e-3 %).
const UDRI_REL: f64 = 0.01;
const UDRI_TE_REL: f64 = 0.06;
const UDRI_ECHECK: f64 = 0.16;

fn udri(run: &Run) -> Result<Vec<Row>, Fail> {
    let (tm, ke, te, v) = rz_totals(&run.dump(0)?);
    let m = "the manual's step 1 (§2.3)";
    let mut rows = vec![
        Row::new("TM g", tm, 1.659, m, Tol::Rel(UDRI_REL)),
        Row::new("KE erg", ke, 2.770e11, m, Tol::Rel(UDRI_REL)),
        Row::new("TE erg", te, 4.401e9, m, Tol::Rel(UDRI_TE_REL)),
        Row::new("V cm/s", v, 5.046e5, m, Tol::Rel(UDRI_REL)),
        run.echeck_row(UDRI_ECHECK)?,
    ];
    rows.extend(debris_rows(run, UDRI_LEAD_REL)?);
    Ok(rows)
}

/// Each shipped deck and what checks it; units.inp is a `read_file` library.
/// 2D Noh with the manual's defaults: SPH's known deficit (wall heating at
/// the centre, the viscosity compressing the converging pre-shock gas):
/// measured −3.0 % on the plateau and the shock +2–5 % out at dx = 0.01
/// (issue 14 records the same); the bounds keep that honest, not hidden.
const NOH2D_PLATEAU_REL: f64 = 0.04;
const NOH2D_SHOCK_REL: f64 = 0.06;

/// noh2d.inp: plateau ρ = 16 behind a shock at r = u0 t/3 (Noh 1987).
fn noh2d(run: &Run) -> Result<Vec<Row>, Fail> {
    let d = run.last_dump()?;
    let t = meta_num(&d, "time").ok_or(Fail("no time".into()))?;
    let u0 = 1.0e6;
    let rs = u0 * t / 3.0;
    let p = &d.particles;
    let r = |i: usize| p.s.x[i].x.hypot(p.s.x[i].y);
    // the plateau away from the centre's wall heating and from the shock
    let plateau: Vec<f64> = (0..p.len())
        .filter(|&i| (0.4 * rs..0.9 * rs).contains(&r(i)))
        .map(|i| p.rho[i])
        .collect();
    let n = plateau.len();
    let mean = plateau.iter().sum::<f64>() / n.max(1) as f64;
    // the shock: the outermost radius where the binned ρ is above half way
    // between the plateau and the exact pre-shock ρ0 (1 + u0 t / r)
    let bin = 0.01;
    let mut sums = vec![(0.0, 0usize); (2.0 * rs / bin) as usize + 1];
    for i in 0..p.len() {
        let b = (r(i) / bin) as usize;
        if let Some(s) = sums.get_mut(b) {
            s.0 += p.rho[i];
            s.1 += 1;
        }
    }
    let mean_of = |b: usize| sums[b].0 / sums[b].1.max(1) as f64;
    let mid = |b: usize| {
        let rb = (b as f64 + 0.5) * bin;
        0.5 * (16.0 + 1.0 + u0 * t / rb)
    };
    let b = (1..sums.len() - 1)
        .rev()
        .find(|&b| mean_of(b) > mid(b))
        .ok_or(Fail("no shock".into()))?;
    let (ra, rb) = ((b as f64 + 0.5) * bin, (b as f64 + 1.5) * bin);
    let (fa, fb) = (mean_of(b) - mid(b), mean_of(b + 1) - mid(b + 1));
    let shock = ra + (rb - ra) * fa / (fa - fb);
    let src = "Noh (1987), exact";
    Ok(vec![
        Row::new(
            "plateau ρ g/cc (0.4–0.9 r_s)",
            mean,
            16.0,
            src,
            Tol::Rel(NOH2D_PLATEAU_REL),
        ),
        Row::new("shock radius cm", shock, rs, src, Tol::Rel(NOH2D_SHOCK_REL)),
    ])
}

/// noh_cyl.inp, 1D radial: the plateau ρ = 16 within 2 % and the shock at
/// u0 t/3 within 2 % (issue 12's bounds; measured +0.27 % and −0.16 %).
const NOH_CYL_PLATEAU_REL: f64 = 0.02;
const NOH_CYL_SHOCK_REL: f64 = 0.02;
/// |Echeck| of noh_cyl (measured 0.08 %).
const NOH_CYL_ECHECK: f64 = 0.3;

fn noh_cyl(run: &Run) -> Result<Vec<Row>, Fail> {
    let d = run.last_dump()?;
    let t = meta_num(&d, "time").ok_or(Fail("no time".into()))?;
    let u0 = 1.0e6;
    let rs = u0 * t / 3.0;
    let p = &d.particles;
    let plateau: Vec<f64> = (0..p.len())
        .filter(|&i| (0.4 * rs..0.9 * rs).contains(&p.s.x[i].x))
        .map(|i| p.rho[i])
        .collect();
    if plateau.is_empty() {
        return Err(Fail("no particle on the plateau".into()));
    }
    let mean = plateau.iter().sum::<f64>() / plateau.len() as f64;
    // the outermost particle above half way between 16 and ρ0 (1 + u0 t/r)
    let mid = |x: f64| 0.5 * (16.0 + 1.0 + u0 * t / x);
    let mut o: Vec<usize> = (0..p.len()).collect();
    o.sort_by(|&a, &b| p.s.x[a].x.total_cmp(&p.s.x[b].x));
    let k = (0..o.len().saturating_sub(1))
        .rev()
        .find(|&k| p.rho[o[k]] > mid(p.s.x[o[k]].x))
        .ok_or(Fail("no shock".into()))?;
    let (xa, xb) = (p.s.x[o[k]].x, p.s.x[o[k + 1]].x);
    let (fa, fb) = (p.rho[o[k]] - mid(xa), p.rho[o[k + 1]] - mid(xb));
    let shock = xa + (xb - xa) * fa / (fa - fb);
    let src = "Noh (1987), exact";
    Ok(vec![
        Row::new(
            "plateau ρ g/cc (0.4–0.9 r_s)",
            mean,
            16.0,
            src,
            Tol::Rel(NOH_CYL_PLATEAU_REL),
        ),
        Row::new(
            "shock radius cm",
            shock,
            rs,
            src,
            Tol::Rel(NOH_CYL_SHOCK_REL),
        ),
        run.echeck_row(NOH_CYL_ECHECK)?,
    ])
}

/// A region's mean flaw factor against the law's mean: 4 standard errors
/// of the mean of its n draws (σ of Weibull(w, k) = w √(Γ(1+2/k) − Γ(1+1/k)²)).
const FLAW_MEAN_SIGMAS: f64 = 4.0;
/// The drop's impact: Echeck of a 2D fracture run with three solids.
const WEIBULL_LAYERS_ECHECK: f64 = 0.2;

/// weibull_layers.inp (§3.12's example): the two glass layers' flaw
/// factors f = 1 + Weibull(width, 2) have the law's mean 1 + w Γ(3/2).
fn weibull_layers(run: &Run) -> Result<Vec<Row>, Fail> {
    let d0 = run.dump(0)?;
    let p = &d0.particles;
    if p.weibull.is_empty() {
        return Err(Fail("no weibull column in s.00".into()));
    }
    // Γ(3/2) = √π/2, Γ(2) = 1: shape 2's mean and variance factors
    let (g1, g2) = (std::f64::consts::PI.sqrt() / 2.0, 1.0);
    let mut rows = Vec::new();
    for (name, width) in [("plate", 0.5), ("scell", 2.0)] {
        let r = run
            .pr
            .regions
            .iter()
            .position(|g| g.name == name)
            .ok_or(Fail(format!("no region {name}")))? as u32;
        let f: Vec<f64> = (0..p.len())
            .filter(|&i| p.region[i] == r)
            .map(|i| p.weibull[i])
            .collect();
        let n = f.len().max(1) as f64;
        let sigma = width * (g2 - g1 * g1).sqrt();
        let mean = 1.0 + width * g1;
        rows.push(Row::new(
            &format!("{name}: mean flaw factor (width {width}, shape 2)"),
            f.iter().sum::<f64>() / n,
            mean,
            "Weibull law's mean",
            Tol::Abs(FLAW_MEAN_SIGMAS * sigma / n.sqrt()),
        ));
    }
    rows.push(run.echeck_row(WEIBULL_LAYERS_ECHECK)?);
    Ok(rows)
}

/// Issue 13's bound on the periodic box's sound speed.
const WAVE_SPEED_REL: f64 = 0.005;
/// The 1 % wave's amplitude after 1.2 periods (viscous and stepper damping).
const WAVE_AMPLITUDE_REL: f64 = 0.02;

/// periodic_wave.inp: the initial fields' travelling wave moves at c = √(γP0/ρ0).
fn periodic_wave(run: &Run) -> Result<Vec<Row>, Fail> {
    let (k, amp, gamma) = (2.0 * std::f64::consts::PI, 0.01, 5.0 / 3.0);
    let d0 = run.dump(0)?;
    let p0 = &d0.particles;
    let i0 = (0..p0.len())
        .min_by(|&a, &b| p0.s.x[a].x.abs().total_cmp(&p0.s.x[b].x.abs()))
        .ok_or(Fail("no particles".into()))?;
    // P ∝ ρ^γ on the isentrope: the mean state from the particle nearest x = 0
    let p_mean = p0.p[i0] / (1.0 + amp * (k * p0.s.x[i0].x).sin()).powf(gamma);
    let c = (gamma * p_mean).sqrt();
    let d = run.last_dump()?;
    let t = meta_num(&d, "time").ok_or(Fail("no time".into()))?;
    let p = &d.particles;
    let (mut sn, mut cs) = (0.0, 0.0);
    for i in 0..p.len() {
        sn += (p.rho[i] - 1.0) * (k * p.s.x[i].x).sin();
        cs += (p.rho[i] - 1.0) * (k * p.s.x[i].x).cos();
    }
    let tau = 2.0 * std::f64::consts::PI;
    let phase = (-cs).atan2(sn).rem_euclid(tau);
    let turns = ((c * t * k - phase) / tau).round();
    let src = "linear acoustics (exact)";
    Ok(vec![
        Row::new(
            "phase speed cm/s",
            (phase + turns * tau) / (k * t),
            c,
            src,
            Tol::Rel(WAVE_SPEED_REL),
        ),
        Row::new(
            "density amplitude",
            2.0 * sn.hypot(cs) / p.len() as f64,
            amp,
            src,
            Tol::Rel(WAVE_AMPLITUDE_REL),
        ),
    ])
}

/// expand3d.inp (§2.9): the manual's division example grows "from 500
/// particles to 4000"; division conserves the mass exactly and the energy
/// to the step's error.
fn expand3d(run: &Run) -> Result<Vec<Row>, Fail> {
    let d0 = run.dump(0)?;
    let d = run.last_dump()?;
    let (m0, m) = (d0.particles.total_mass(), d.particles.total_mass());
    Ok(vec![
        Row::new(
            "particles at the end",
            d.particles.len() as f64,
            4000.0,
            "the manual's example (§2.9)",
            Tol::Rel(DIVISION_COUNT_REL),
        ),
        Row::new("total mass g", m, m0, CONSERVED, Tol::Rel(1e-12)),
        run.echeck_row(DIVISION_ECHECK_PCT)?,
    ])
}

/// The wind tunnel (§2.7, soft_reflect side walls): the mass in the run is
/// the setup's plus what entered less what left (M_in, M_out of the
/// history: every particle the faces add or remove is counted), to
/// round-off (measured −1.4e-14 relative). The side-wall comparison with
/// reflect walls needs a second run and is the suite's
/// `soft_bounds::the_bow_wave_leaves_through_soft_side_walls`.
const TUNNEL_MASS_REL: f64 = 1e-12;

fn tunnel(run: &Run) -> Result<Vec<Row>, Fail> {
    let d0 = run.dump(0)?;
    let d = run.last_dump()?;
    let m_in = meta_num(&d, "mass_in").unwrap_or(0.0);
    let m_out = meta_num(&d, "mass_out").unwrap_or(0.0);
    let expect = d0.particles.total_mass() + m_in - m_out;
    Ok(vec![
        Row::new(
            "mass = M0 + M_in - M_out, g",
            d.particles.total_mass(),
            expect,
            "mass conserved",
            Tol::Rel(TUNNEL_MASS_REL),
        ),
        run.echeck_row(TUNNEL_ECHECK_PCT)?,
    ])
}

/// |Echeck| of the tunnel, percent: not closed by the soft_reflect faces'
/// flow work (docs/physics.md; measured 0.51 %).
const TUNNEL_ECHECK_PCT: f64 = 1.0;

/// The breaking wave (§4.6): the frozen beach stays where it was built
/// (largest displacement of a beach particle, exactly 0), and the total
/// energy with gravity drifts by less than a tenth of the potential energy
/// the slug releases (Echeck in % of E is not the figure here: E is mostly
/// the water's internal energy; measured 6 % at full size).
const WAVE_ENERGY_FRAC: f64 = 0.1;

fn wave1(run: &Run) -> Result<Vec<Row>, Fail> {
    let d0 = run.dump(0)?;
    let d = run.last_dump()?;
    let beach = |dd: &LoadedDump| -> Vec<(u64, sphc::particles::Vec3)> {
        let p = &dd.particles;
        (0..p.len())
            .filter(|&i| p.region[i] == 2)
            .map(|i| (p.pnum[i], p.s.x[i]))
            .collect()
    };
    let moved = beach(&d0)
        .iter()
        .zip(beach(&d).iter())
        .map(|(a, b)| {
            if a.0 == b.0 {
                (a.1 - b.1).norm()
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0f64, f64::max);
    let e = run.column("E")?;
    let pe = run.column("PE")?;
    let released = pe[0] - pe.iter().cloned().fold(f64::INFINITY, f64::min);
    let drift = e.iter().map(|x| (x - e[0]).abs()).fold(0.0, f64::max);
    Ok(vec![
        Row::new(
            "beach displacement cm",
            moved,
            0.0,
            "0: frozen",
            Tol::Abs(0.0),
        ),
        Row::new(
            "max |E - E0| / PE released",
            drift / released,
            0.0,
            CONSERVED,
            Tol::Abs(WAVE_ENERGY_FRAC),
        ),
    ])
}

/// The division run's final count against the manual's 4000: the capacity
/// stops it there, the last divisions may not fit (3999 measured).
const DIVISION_COUNT_REL: f64 = 0.05;
/// |Echeck| of expand3d, percent: the step error at the default err_tol
/// (1.43e-2 % measured, 1.0e-2 % of it before the first division).
const DIVISION_ECHECK_PCT: f64 = 0.03;

/// Spall (§3.11, issue 11): the spall zone (the target's fractured
/// particles in its rear half, mean initial position) within 2 spacings of
/// the 1D wave analysis's plane, d from the target's rear (flyer and target
/// of one material: the pulse is 2d long, tension first where the two
/// releases meet); the rear particle's velocity (the scab's) at the end
/// stays near the free-surface velocity 2u_p = v0 instead of returning to
/// rest: within 20 % of v0 (measured −10.5 %: the pull-back and the scab's
/// reverberation).
const SPALL_SPACINGS: f64 = 2.0;
const SPALL_SCAB_REL: f64 = 0.2;

fn spall(run: &Run) -> Result<Vec<Row>, Fail> {
    let d0 = run.dump(0)?;
    let d = run.last_dump()?;
    let fl = match run.pr.regions.as_slice() {
        [a, _, ..] => a,
        _ => return Err(Fail("two regions expected".into())),
    };
    let p0 = &d0.particles;
    let x0: std::collections::HashMap<u64, f64> =
        (0..p0.len()).map(|i| (p0.pnum[i], p0.s.x[i].x)).collect();
    let reach = |r: u32| {
        let xs = (0..p0.len())
            .filter(|&i| p0.region[i] == r)
            .map(|i| p0.s.x[i].x);
        xs.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)))
    };
    let (f_lo, f_hi) = reach(0);
    let (t_lo, t_hi) = reach(1);
    let dx = (t_hi - t_lo) / (p0.region.iter().filter(|&&r| r == 1).count() as f64 - 1.0);
    let (d_flyer, target) = (f_hi - f_lo + dx, t_hi - t_lo + dx);
    let p = &d.particles;
    if p.nfrac.is_empty() {
        return Err(Fail("no nfrac column: fracture is off".into()));
    }
    let zone: Vec<f64> = (0..p.len())
        .filter(|&i| p.nfrac[i] > 0 && x0[&p.pnum[i]] > t_lo + 0.5 * target)
        .map(|i| x0[&p.pnum[i]])
        .collect();
    if zone.is_empty() {
        return Err(Fail("the target did not spall".into()));
    }
    let plane = zone.iter().sum::<f64>() / zone.len() as f64;
    let rear = (0..p.len())
        .max_by(|&a, &b| x0[&p.pnum[a]].total_cmp(&x0[&p.pnum[b]]))
        .ok_or(Fail("no particles".into()))?;
    Ok(vec![
        Row::new(
            "spall plane cm (initial position)",
            plane,
            t_lo - 0.5 * dx + target - d_flyer,
            "1D waves: d from the rear",
            Tol::Abs(SPALL_SPACINGS * dx),
        ),
        Row::new(
            "rear (scab) velocity cm/s at the end",
            p.s.v[rear].x,
            fl.velocity.x,
            "free surface 2u_p = v0",
            Tol::Rel(SPALL_SCAB_REL),
        ),
        run.echeck_row(FLYER_ECHECK)?,
    ])
}

/// Expanding ring (issue 11): the fragments at the end against Grady's
/// energy-balance size (Grady 1982, J. Appl. Phys. 53, 322:
/// s = (√24 K_IC/(ρ c ε̇))^{2/3}, c = √(E/ρ)) for silica glass,
/// K_IC = 0.75 MPa√m = 7.5e7 dyn/cm^1.5 (a handbook value for fused silica;
/// the material table has none) at the deck's hoop strain rate v0/R_mid:
/// s = 0.063 cm, N = 2πR_mid/s = 109. Compared: the mass-equivalent number
/// of fragments M/⟨m⟩ (⟨m⟩ the mass-weighted mean fragment mass; the
/// plain count, 1424, is mostly single particles: the lattice shatters at
/// dx = s/3). Measured 116 (+6 %); bound a factor 2 (Grady's estimate is
/// an order-of-magnitude theory, and the run resolves s with 3 spacings).
const RING_K_IC: f64 = 7.5e7;
const RING_N_FACTOR: f64 = 2.0;

fn ring(run: &Run) -> Result<Vec<Row>, Fail> {
    let n = (0..1000)
        .take_while(|k| run.dir.join(format!("f.{k:02}")).exists())
        .count();
    let path = run.dir.join(format!("f.{:02}", n.max(1) - 1));
    let t = sphc::cdat::read_table(&std::fs::read_to_string(&path)?, &path)?;
    let (id, mass) = (
        t.column("id").ok_or(Fail("no id".into()))?,
        t.column("mass").ok_or(Fail("no mass".into()))?,
    );
    let frags: Vec<f64> = (0..t.rows)
        .filter(|&k| id[k] > 0.0)
        .map(|k| mass[k])
        .collect();
    let total: f64 = frags.iter().sum();
    let m2: f64 = frags.iter().map(|m| m * m).sum();
    let n_eq = total * total / m2;
    let r = run.pr.regions.first().ok_or(Fail("no region".into()))?;
    let mat = run.pr.materials.get(r.material);
    // the hoop strain rate v_r/r and the mean radius of the setup
    let d0 = run.dump(0)?;
    let p0 = &d0.particles;
    let (mut rate, mut r_mean) = (0.0, 0.0);
    for i in 0..p0.len() {
        let rad = p0.s.x[i].norm();
        rate += p0.s.v[i].dot(&p0.s.x[i]) / (rad * rad);
        r_mean += rad;
    }
    rate /= p0.len() as f64;
    r_mean /= p0.len() as f64;
    let c = (mat.ey / mat.rho_0).sqrt();
    let s = (24f64.sqrt() * RING_K_IC / (mat.rho_0 * c * rate)).powf(2.0 / 3.0);
    let n_grady = std::f64::consts::TAU * r_mean / s;
    if frags.len() < 2 {
        return Err(Fail(format!(
            "{} fragment(s): the ring did not break",
            frags.len()
        )));
    }
    Ok(vec![Row::new(
        "ln(M²/Σm² / N_Grady), mass-equivalent fragments",
        (n_eq / n_grady).ln(),
        0.0,
        "Grady 1982 energy balance",
        Tol::Abs(RING_N_FACTOR.ln()),
    )])
}

type Check = fn(&Run) -> Result<Vec<Row>, Fail>;
const DECKS: &[(&str, Check)] = &[
    ("shock", shock),
    ("blast", blast),
    ("toro123", toro123),
    ("toro5", toro5),
    ("noh", noh),
    ("noh2d", noh2d),
    ("sod2d", sod2d),
    ("sedov3d", sedov3d),
    ("noh_cyl", noh_cyl),
    ("sedov_rz", sedov_rz),
    ("flyer_al", flyer),
    ("flyer_cu", flyer),
    ("flyer_ep", flyer_ep),
    ("rotrod", rotrod),
    ("flyer2d", flyer2d),
    ("tennis", tennis),
    ("taylor_cu", taylor),
    ("taylor_rz", taylor_rz),
    ("burt", burt),
    ("udri", udri),
    ("spall", spall),
    ("ring", ring),
    ("weibull_layers", weibull_layers),
    ("foam", foam),
    ("piston", piston),
    ("periodic_wave", periodic_wave),
    ("expand3d", expand3d),
    ("tunnel", tunnel),
    ("wave1", wave1),
    ("eos_test", eos_test),
];
const QUICK: &[&str] = &["shock", "eos_test"];

struct Args {
    only: Option<Vec<String>>,
    work: Option<PathBuf>,
    factor: f64,
    /// The decks' folder (default: the shipped inputs/).
    inputs: Option<PathBuf>,
}

fn parse(args: &[String]) -> Result<Args, String> {
    let mut a = Args {
        only: None,
        work: None,
        factor: 1.0,
        inputs: None,
    };
    let mut it = args.iter();
    while let Some(w) = it.next() {
        let mut val = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value"))
        };
        match w.as_str() {
            "--quick" => a.only = Some(QUICK.iter().map(|s| s.to_string()).collect()),
            "--only" => {
                a.only = Some(
                    val("--only")?
                        .split(',')
                        .map(|s| s.trim().trim_end_matches(".inp").to_string())
                        .collect(),
                )
            }
            "--work" => a.work = Some(PathBuf::from(val("--work")?)),
            "--inputs" => a.inputs = Some(PathBuf::from(val("--inputs")?)),
            "--tolerance-factor" => {
                let v = val("--tolerance-factor")?;
                a.factor = v
                    .parse()
                    .ok()
                    .filter(|f: &f64| f.is_finite() && *f >= 0.0)
                    .ok_or_else(|| {
                        format!("--tolerance-factor: expected a number ≥ 0, got `{v}`")
                    })?;
            }
            "-h" | "--help" => return Err(String::new()),
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    if let Some(only) = &a.only {
        for n in only {
            if !DECKS.iter().any(|(d, _)| d == n) {
                let names: Vec<&str> = DECKS.iter().map(|d| d.0).collect();
                return Err(format!("no deck `{n}` (the decks: {})", names.join(", ")));
            }
        }
    }
    Ok(a)
}

fn run_deck(inputs: &Path, name: &str, dir: &Path) -> Result<Run, Fail> {
    std::fs::create_dir_all(dir)?;
    let deck = inputs.join(format!("{name}.inp"));
    let pr = sphc::problem::load(&deck, Some(inputs))?;
    let start = Instant::now();
    sphc::driver::run_problem(&pr, dir, ScreenMode::Quiet, false)?;
    Ok(Run {
        dir: dir.to_path_buf(),
        pr,
        wall: start.elapsed().as_secs_f64(),
    })
}

/// A line of the table on stdout. If stdout is gone (a closed pipe, as in
/// `regress | head`), stop at once with status 1: nobody reads the verdict.
/// The temporary folder of the runs (not `--work`), removed on every way out.
static TEMP_WORK: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();

macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write;
        if writeln!(std::io::stdout(), $($t)*).is_err() {
            if let Some(w) = TEMP_WORK.get() {
                let _ = std::fs::remove_dir_all(w);
            }
            std::process::exit(1);
        }
    }};
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let args = match parse(&argv) {
        Ok(a) => a,
        Err(e) => {
            if !e.is_empty() {
                eprintln!("regress: {e}");
            }
            eprintln!("{USAGE}");
            return ExitCode::from(if e.is_empty() { 0 } else { 2 });
        }
    };
    let inputs = args
        .inputs
        .clone()
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("inputs"));
    let (work, temporary) = match &args.work {
        Some(w) => (w.clone(), false),
        None => (
            std::env::temp_dir().join(format!("sphc-regress-{}", std::process::id())),
            true,
        ),
    };
    if temporary {
        let _ = TEMP_WORK.set(work.clone());
    }
    out!(
        "| deck | figure | value | reference | source | deviation | tolerance | result | wall s | grind µs |"
    );
    out!("|---|---|---:|---:|---|---:|---:|---|---:|---:|");
    let (mut passed, mut failed) = (0usize, 0usize);
    let mut total_wall = 0.0;
    for (name, check) in DECKS {
        if args
            .only
            .as_ref()
            .is_some_and(|o| !o.iter().any(|n| n == name))
        {
            continue;
        }
        let dir = work.join(name);
        let _ = std::fs::remove_dir_all(&dir);
        let outcome = run_deck(&inputs, name, &dir).and_then(|run| {
            let rows = check(&run)?;
            let last = run.last_dump()?;
            let steps = meta_num(&last, "step").unwrap_or(f64::NAN);
            let grind = 1e6 * run.wall / (steps.max(1.0) * last.particles.len() as f64);
            Ok((rows, run.wall, grind))
        });
        match outcome {
            Ok((rows, wall, grind)) => {
                total_wall += wall;
                for (k, row) in rows.iter().enumerate() {
                    let ok = row.passes(args.factor);
                    if ok {
                        passed += 1;
                    } else {
                        failed += 1;
                    }
                    let (w, g) = if k == 0 {
                        (format!("{wall:.2}"), format!("{grind:.2}"))
                    } else {
                        (String::new(), String::new())
                    };
                    out!(
                        "| {} | {} | {} | {} | {} | {} | {} | {} | {w} | {g} |",
                        if k == 0 {
                            format!("{name}.inp")
                        } else {
                            String::new()
                        },
                        row.figure.replace('|', "\\|"),
                        num(row.value),
                        num(row.reference),
                        row.source,
                        row.dev_text(),
                        row.tol_text(args.factor),
                        if ok { "pass" } else { "**FAIL**" },
                    );
                }
            }
            Err(Fail(e)) => {
                failed += 1;
                out!(
                    "| {name}.inp | the run | {} | | | | | **FAIL** | | |",
                    e.replace('|', "\\|")
                );
            }
        }
        if temporary {
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
    if temporary {
        let _ = std::fs::remove_dir(&work);
    }
    out!();
    out!("{passed} passed, {failed} failed (runs {total_wall:.1} s of wall time)");
    if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
