//! Test support shared by the integration tests (`mod common;`): exact
//! solutions (Riemann problem, planar Noh) and helpers that compare particle
//! data with them (L1 error, shock position, plateau mean).
//!
//! Each test crate uses only part of this module, hence the allow below.
#![allow(dead_code)]

pub mod noh;
pub mod riemann;
pub mod runs;
pub mod shock41;

/// Mean absolute error of `values` at `xs` against `exact`, optionally
/// weighted (e.g. by particle volume m/ρ): Σ w|v − exact(x)| / Σ w.
/// Panics (fails the calling test) on mismatched lengths or empty input.
pub fn l1_error(
    xs: &[f64],
    values: &[f64],
    exact: impl Fn(f64) -> f64,
    weights: Option<&[f64]>,
) -> f64 {
    assert_eq!(
        xs.len(),
        values.len(),
        "l1_error: xs and values differ in length"
    );
    assert!(!xs.is_empty(), "l1_error: no samples");
    match weights {
        None => {
            xs.iter()
                .zip(values)
                .map(|(&x, &v)| (v - exact(x)).abs())
                .sum::<f64>()
                / xs.len() as f64
        }
        Some(w) => {
            assert_eq!(w.len(), xs.len(), "l1_error: weights differ in length");
            let total: f64 = w.iter().sum();
            assert!(total > 0.0, "l1_error: weights sum to {total}");
            xs.iter()
                .zip(values)
                .zip(w)
                .map(|((&x, &v), &wi)| wi * (v - exact(x)).abs())
                .sum::<f64>()
                / total
        }
    }
}

/// Which end of the sample the unshocked gas is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Left,
    Right,
}

/// Indices of `xs` in increasing x (ties kept in input order: deterministic).
fn order_by_x(xs: &[f64]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..xs.len()).collect();
    idx.sort_by(|&a, &b| xs[a].total_cmp(&xs[b]));
    idx
}

/// Position where the density first crosses ½(ρ_pre + ρ_post), scanning from
/// the unshocked side: the end whose density is nearer ρ_pre (the right end on
/// a tie, as in the usual left-to-right shock tube). Linear interpolation
/// between the two bracketing particles. `None` if there is no crossing,
/// fewer than two samples, mismatched lengths or ρ_pre = ρ_post.
pub fn shock_position(xs: &[f64], rho: &[f64], rho_pre: f64, rho_post: f64) -> Option<f64> {
    if xs.len() != rho.len() || xs.len() < 2 {
        return None;
    }
    let idx = order_by_x(xs);
    let first = rho[idx[0]];
    let last = rho[idx[idx.len() - 1]];
    let side = if (first - rho_pre).abs() < (last - rho_pre).abs() {
        Side::Left
    } else {
        Side::Right
    };
    shock_position_from(xs, rho, rho_pre, rho_post, side)
}

/// [`shock_position`] with the unshocked side given explicitly.
pub fn shock_position_from(
    xs: &[f64],
    rho: &[f64],
    rho_pre: f64,
    rho_post: f64,
    unshocked: Side,
) -> Option<f64> {
    if xs.len() != rho.len() || xs.len() < 2 || rho_pre == rho_post {
        return None;
    }
    let threshold = 0.5 * (rho_pre + rho_post);
    // Signed so that unshocked gas is negative and shocked gas is ≥ 0.
    let sign = if rho_post > rho_pre { 1.0 } else { -1.0 };
    let level = |i: usize| sign * (rho[i] - threshold);
    let mut idx = order_by_x(xs);
    if unshocked == Side::Right {
        idx.reverse();
    }
    idx.windows(2).find_map(|w| {
        let (a, b) = (w[0], w[1]);
        let (la, lb) = (level(a), level(b));
        (la < 0.0 && lb >= 0.0).then(|| xs[a] + (xs[b] - xs[a]) * (-la) / (lb - la))
    })
}

/// The blast front of a dump: the density binned in `n_bins` spherical
/// shells of width `bin` about the origin, and the radius where it falls
/// from its peak to half-way between the peak and ρ0 = 1, scanning in from
/// outside. Returns (radius, peak shell density).
pub fn blast_radius(d: &sphc::dump::LoadedDump, bin: f64, n_bins: usize) -> (f64, f64) {
    let q = &d.particles;
    let shells = sphc::exact::Shells::of(
        (0..q.len()).map(|i| (q.s.x[i].norm(), q.rho[i])),
        bin,
        n_bins,
    );
    let (ipk, peak) = shells.peak();
    let (r, rho) = (&shells.r, &shells.rho);
    let rs = shock_position_from(&r[ipk..], &rho[ipk..], 1.0, peak, Side::Right).expect("front");
    (rs, peak)
}

/// Mean of `vals` over the samples with x in [xa, xb]. Panics (fails the
/// calling test) if the window holds no sample or the lengths differ.
pub fn plateau_mean(xs: &[f64], vals: &[f64], xa: f64, xb: f64) -> f64 {
    assert_eq!(
        xs.len(),
        vals.len(),
        "plateau_mean: xs and vals differ in length"
    );
    let inside: Vec<f64> = xs
        .iter()
        .zip(vals)
        .filter(|(&x, _)| x >= xa && x <= xb)
        .map(|(_, &v)| v)
        .collect();
    assert!(
        !inside.is_empty(),
        "plateau_mean: no sample in [{xa}, {xb}]"
    );
    inside.iter().sum::<f64>() / inside.len() as f64
}

/// A tag unique within this test process (its id and a counter): every test
/// runs in one process, so a temporary folder named by the process id alone
/// could be shared by two tests that run at once.
pub fn uid() -> String {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    format!(
        "{}-{}",
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    )
}
