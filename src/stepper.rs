//! The global Runge–Kutta step of manual §2.4: an embedded pair, first same
//! as last, with the accept/retry rule of the manual.
//!
//! Two pairs (`time_integrator`), each of four stages whose 4th is evaluated
//! at the propagated solution, so it is the next step's first stage: three
//! new evaluations per accepted step.
//!
//! Fehlberg 2(3), NASA TR-R-315 (1969) — the manual's scheme, the default:
//! ```text
//!  c     a
//!  0
//!  1/4   1/4
//!  27/40 -189/800  729/800
//!  1     214/891   1/33    650/891
//!  b  (2nd order, propagated) 214/891  1/33  650/891  0
//!  b* (3rd order, estimate)   533/2106 0     800/1053 -1/78
//! ```
//! Bogacki & Shampine 3(2), Appl. Math. Lett. 2 (1989) 321 (sphc extension):
//! ```text
//!  c     a
//!  0
//!  1/2   1/2
//!  3/4   0     3/4
//!  1     2/9   1/3   4/9
//!  b  (3rd order, propagated) 2/9   1/3   4/9   0
//!  b* (2nd order, estimate)   7/24  1/4   1/3   1/8
//! ```
//! The error estimate is dt·Σ e_k k_k with e = b* − b (the difference of the
//! pair's two solutions), measured by the system in its own relative norm
//! ([`System::error_norm`]). In both pairs it is the local error of the
//! 2nd-order solution, of order dt³, so the step factor's exponent is 1/3 for
//! both; Bogacki–Shampine propagates the 3rd-order solution (local
//! extrapolation), whose own error is below the estimate.
//!
//! The step rule (§2.4), with r = error / err_tol:
//! * r < 0.5: accept, grow by the Runge–Kutta factor, at most 50%;
//! * 0.5 ≤ r < 0.7: accept, keep dt;
//! * 0.7 ≤ r ≤ 1.5: accept, shrink;
//! * r > 1.5: reject and redo the step smaller (a retry).
//!
//! No growth follows a shrink or a retry. The step is capped at
//! `max_cou_mult` physics steps; the first step is 0.1 physics step. With
//! `error_control = false` every step is `courant` × the physics step, never
//! retried, and the error is still reported.
//!
//! The stepper is generic over the evolved state: it never sees pressure.

/// An embedded four-stage pair whose 4th stage is at the propagated solution
/// (first same as last): a₄ⱼ = bⱼ, c₄ = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tableau {
    pub a21: f64,
    pub a31: f64,
    pub a32: f64,
    /// The propagated solution's weights of k1..k3 (b4 = 0).
    pub b: [f64; 3],
    pub c2: f64,
    pub c3: f64,
    /// b* − b: the error weights of k1..k4.
    pub e: [f64; 4],
}

/// Fehlberg 2(3), the 2nd-order solution propagated.
pub const RKF23: Tableau = Tableau {
    a21: 1.0 / 4.0,
    a31: -189.0 / 800.0,
    a32: 729.0 / 800.0,
    b: [214.0 / 891.0, 1.0 / 33.0, 650.0 / 891.0],
    c2: 1.0 / 4.0,
    c3: 27.0 / 40.0,
    e: [
        533.0 / 2106.0 - 214.0 / 891.0,
        0.0 - 1.0 / 33.0,
        800.0 / 1053.0 - 650.0 / 891.0,
        -1.0 / 78.0,
    ],
};

/// Bogacki–Shampine 3(2), the 3rd-order solution propagated.
pub const BS32: Tableau = Tableau {
    a21: 1.0 / 2.0,
    a31: 0.0,
    a32: 3.0 / 4.0,
    b: [2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0],
    c2: 1.0 / 2.0,
    c3: 3.0 / 4.0,
    e: [
        7.0 / 24.0 - 2.0 / 9.0,
        1.0 / 4.0 - 1.0 / 3.0,
        1.0 / 3.0 - 4.0 / 9.0,
        1.0 / 8.0,
    ],
};

/// The pair of the global step (`time_integrator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Fehlberg 2(3), the manual's.
    #[default]
    Rkf23,
    /// Bogacki–Shampine 3(2) (sphc extension).
    Bs32,
}

impl Integrator {
    /// The names `time_integrator` takes, in the order of the variants.
    pub const NAMES: &'static [&'static str] = &["rkf23", "bs32"];

    /// The integrator a `time_integrator` value names.
    pub fn from_name(name: &str) -> Option<Integrator> {
        match name {
            "rkf23" => Some(Integrator::Rkf23),
            "bs32" => Some(Integrator::Bs32),
            _ => None,
        }
    }

    pub fn tableau(self) -> &'static Tableau {
        match self {
            Integrator::Rkf23 => &RKF23,
            Integrator::Bs32 => &BS32,
        }
    }
}

/// What the stepper integrates. `rates` is the physics; the rest is algebra.
pub trait System {
    type State;
    type Rates;
    type Error;
    /// Evaluate the time derivatives at (t, y).
    fn rates(&mut self, t: f64, y: &Self::State) -> Result<Self::Rates, Self::Error>;
    /// y + dt Σ c_k r_k, written into `out`.
    fn combine(
        &self,
        y: &Self::State,
        dt: f64,
        terms: &[(f64, &Self::Rates)],
        out: &mut Self::State,
    );
    /// Relative size of the error dt Σ e_k r_k for a step from y (dimensionless;
    /// compared with err_tol).
    fn error_norm(&self, y: &Self::State, dt: f64, terms: &[(f64, &Self::Rates)]) -> f64;
    /// The physics (Courant-type) step limit carried by a rate evaluation.
    fn physics_dt(&self, r: &Self::Rates) -> f64;
}

/// Stepper settings (§2.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepperConfig {
    pub err_tol: f64,
    pub error_control: bool,
    /// Cap on dt in physics steps.
    pub max_cou_mult: f64,
    /// dt in physics steps when error control is off.
    pub courant: f64,
    /// First step in physics steps.
    pub first_step: f64,
    /// The embedded pair.
    pub integrator: Integrator,
}

/// Stepper state: everything needed to continue a run exactly (saved in restart dumps).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepperState {
    /// Step to try next (0 = not yet chosen: the first step uses `first_step`).
    pub dt: f64,
    /// Ratio of the last accepted step to the one before.
    pub dt_fact: f64,
    /// The last step shrank or was retried: no growth on the next.
    pub no_grow: bool,
    /// Retries so far in the run.
    pub retries: u64,
    /// Largest dt / physics step of the run.
    pub max_cou_mult: f64,
}

impl Default for StepperState {
    fn default() -> Self {
        StepperState {
            dt: 0.0,
            dt_fact: 1.0,
            no_grow: false,
            retries: 0,
            max_cou_mult: 0.0,
        }
    }
}

/// Result of one accepted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// The step taken.
    pub dt: f64,
    /// Its error / err_tol... the error itself (relative norm).
    pub error: f64,
    /// dt / physics step at the start of the step.
    pub cou_mult: f64,
    /// Retries spent on this step.
    pub retries: u32,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError<E> {
    #[error(transparent)]
    System(E),
    #[error(
        "time step fell to {dt:.3e} s after {retries} retries at t = {t:.6e} s (error {error:.3e})"
    )]
    TooSmall {
        dt: f64,
        t: f64,
        retries: u32,
        error: f64,
    },
    /// The retries ran out because a stage kept failing: the last failure.
    #[error("time step fell to {dt:.3e} s after {retries} retries at t = {t:.6e} s: {cause}")]
    StageFailed {
        dt: f64,
        t: f64,
        retries: u32,
        cause: E,
    },
}

/// The terms of a combination Σ w_k r_k with the zero weights left out (an
/// absent term costs nothing; Fehlberg's weights are all non-zero).
fn nonzero<'r, R>(terms: &[(f64, &'r R)]) -> Vec<(f64, &'r R)> {
    terms.iter().copied().filter(|(w, _)| *w != 0.0).collect()
}

/// The three new stages of one try from (t, y) with step dt; returns the
/// rates at the new state (left in `y_new`) and the error norm.
fn stages<S: System>(
    sys: &mut S,
    tab: &Tableau,
    t: f64,
    dt: f64,
    y: &S::State,
    k1: &S::Rates,
    y_new: &mut S::State,
) -> Result<(S::Rates, f64), S::Error> {
    sys.combine(y, dt, &nonzero(&[(tab.a21, k1)]), y_new);
    let k2 = sys.rates(t + tab.c2 * dt, y_new)?;
    sys.combine(y, dt, &nonzero(&[(tab.a31, k1), (tab.a32, &k2)]), y_new);
    let k3 = sys.rates(t + tab.c3 * dt, y_new)?;
    let [b1, b2, b3] = tab.b;
    sys.combine(y, dt, &nonzero(&[(b1, k1), (b2, &k2), (b3, &k3)]), y_new);
    let k4 = sys.rates(t + dt, y_new)?;
    let [e1, e2, e3, e4] = tab.e;
    let e = sys.error_norm(
        y,
        dt,
        &nonzero(&[(e1, k1), (e2, &k2), (e3, &k3), (e4, &k4)]),
    );
    Ok((k4, e))
}

/// The largest change of dt in one adjustment, and the smallest.
const MAX_GROW: f64 = 1.5;
const MIN_SHRINK: f64 = 0.2;
/// The error the Runge–Kutta factor aims at, in units of err_tol: the middle
/// of the keep band [0.5, 0.7].
const TARGET: f64 = 0.6;
/// A retry that leaves dt below this fraction of the physics step is hopeless.
const MIN_DT_FRACTION: f64 = 1e-8;
/// Retries of one step before giving up.
const MAX_RETRIES: u32 = 40;

/// Advance y (with its rates k1 at t) by one accepted step, no longer than
/// `dt_limit` (a dump or end time ahead). On return y holds the new state
/// and k1 the rates there (first same as last).
// The state, its rates and the scratch state are separate borrows of the caller's.
#[allow(clippy::too_many_arguments)]
pub fn step<S: System>(
    sys: &mut S,
    cfg: &StepperConfig,
    st: &mut StepperState,
    t: f64,
    y: &mut S::State,
    k1: &mut S::Rates,
    y_tmp: &mut S::State,
    dt_limit: f64,
) -> Result<StepReport, StepError<S::Error>>
where
    S::State: Clone,
{
    let tab = cfg.integrator.tableau();
    let dt_phys = sys.physics_dt(k1);
    let cap = cfg.max_cou_mult * dt_phys;
    let mut dt = if !cfg.error_control {
        cfg.courant * dt_phys
    } else if st.dt <= 0.0 {
        cfg.first_step * dt_phys
    } else {
        st.dt.min(cap)
    };
    // Clip to land on the next output time; the unclipped dt is remembered.
    let clipped = dt >= dt_limit;
    let mut dt_try = if clipped { dt_limit } else { dt };
    let mut retries = 0u32;
    let mut last_failure = None;
    loop {
        // A stage that fails (e.g. a negative density) is a rejected step
        // under error control: the step is redone smaller.
        let (error, k4) = match stages(sys, tab, t, dt_try, y, k1, y_tmp) {
            Ok((k4, e)) => (e, Some(k4)),
            Err(e) if !cfg.error_control => return Err(StepError::System(e)),
            Err(e) => {
                last_failure = Some(e);
                (f64::INFINITY, None)
            }
        };
        let ratio = error / cfg.err_tol;
        let rk_fact = if error > 0.0 {
            (TARGET / ratio).cbrt()
        } else {
            MAX_GROW
        };
        if cfg.error_control && (ratio.is_nan() || ratio > 1.5) {
            // retry smaller
            retries += 1;
            st.retries += 1;
            st.no_grow = true;
            let f = if rk_fact.is_finite() {
                rk_fact.clamp(MIN_SHRINK, 0.9)
            } else {
                MIN_SHRINK
            };
            dt_try *= f;
            dt = dt_try;
            if dt_try < MIN_DT_FRACTION * dt_phys || retries > MAX_RETRIES {
                return Err(match last_failure.take() {
                    Some(cause) if !error.is_finite() => StepError::StageFailed {
                        dt: dt_try,
                        t,
                        retries,
                        cause,
                    },
                    _ => StepError::TooSmall {
                        dt: dt_try,
                        t,
                        retries,
                        error,
                    },
                });
            }
            continue;
        }
        let k4 = match k4 {
            Some(k) => k,
            None => unreachable!("a failed stage is always retried under error control"),
        };
        // accepted
        std::mem::swap(y, y_tmp);
        *k1 = k4;
        let cou = dt_try / dt_phys;
        if cou > st.max_cou_mult {
            st.max_cou_mult = cou;
        }
        // A step shortened to land on an output time says nothing about the
        // planned one: that is kept for the next step, rules and all.
        let shortened = clipped && retries == 0;
        let base = if shortened { dt } else { dt_try };
        let next = if !cfg.error_control || shortened {
            base
        } else if ratio < 0.5 {
            if st.no_grow {
                base
            } else {
                base * rk_fact.min(MAX_GROW)
            }
        } else if ratio < 0.7 {
            base
        } else {
            base * rk_fact.clamp(MIN_SHRINK, 1.0)
        };
        if !shortened {
            st.no_grow = cfg.error_control && (retries > 0 || ratio >= 0.7);
        }
        st.dt_fact = if st.dt > 0.0 { next / st.dt } else { 1.0 };
        st.dt = next;
        return Ok(StepReport {
            dt: dt_try,
            error,
            cou_mult: cou,
            retries,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact rational arithmetic is not available; these sums are of a few
    /// terms of order one.
    const ORDER_TOL: f64 = 1e-14;

    /// The residuals of the order conditions of orders 1, 2 and 3 (the last
    /// the larger of its two trees') of the solution with weights `w` of k1..k4.
    fn order_residuals(tab: &Tableau, w: [f64; 4]) -> [f64; 3] {
        let c = [0.0, tab.c2, tab.c3, 1.0];
        let [b1, b2, b3] = tab.b;
        let a = [
            [0.0; 4],
            [tab.a21, 0.0, 0.0, 0.0],
            [tab.a31, tab.a32, 0.0, 0.0],
            [b1, b2, b3, 0.0],
        ];
        for (i, row) in a.iter().enumerate() {
            let s: f64 = row.iter().sum();
            assert!((s - c[i]).abs() < ORDER_TOL, "row sum {i}");
        }
        let dot = |u: &[f64; 4], v: &[f64; 4]| u.iter().zip(v).map(|(x, y)| x * y).sum::<f64>();
        let c2: [f64; 4] = std::array::from_fn(|i| c[i] * c[i]);
        let ac: [f64; 4] = std::array::from_fn(|i| dot(&a[i], &c));
        [
            (w.iter().sum::<f64>() - 1.0).abs(),
            (dot(&w, &c) - 0.5).abs(),
            (dot(&w, &c2) - 1.0 / 3.0)
                .abs()
                .max((dot(&w, &ac) - 1.0 / 6.0).abs()),
        ]
    }

    /// The propagated solution's weights and the estimate's (b + e).
    fn weights(tab: &Tableau) -> ([f64; 4], [f64; 4]) {
        let [b1, b2, b3] = tab.b;
        let b = [b1, b2, b3, 0.0];
        (b, std::array::from_fn(|i| b[i] + tab.e[i]))
    }

    #[test]
    fn order_conditions() {
        // Fehlberg: 2nd order propagated, 3rd order for the estimate
        let (b, bs) = weights(&RKF23);
        let [r1, r2, r3] = order_residuals(&RKF23, b);
        assert!(r1 < ORDER_TOL && r2 < ORDER_TOL && r3 > 1e-4, "{r3}");
        assert!(order_residuals(&RKF23, bs).iter().all(|r| *r < ORDER_TOL));
        // error weights sum to zero
        assert!(RKF23.e.iter().sum::<f64>().abs() < ORDER_TOL);
    }

    #[test]
    fn bogacki_shampine_order_conditions() {
        // 3rd order propagated; the embedded solution 2nd order, not 3rd
        // (else the estimate would vanish)
        let (b, bs) = weights(&BS32);
        assert!(order_residuals(&BS32, b).iter().all(|r| *r < ORDER_TOL));
        let [r1, r2, r3] = order_residuals(&BS32, bs);
        assert!(r1 < ORDER_TOL && r2 < ORDER_TOL && r3 > 1e-2, "{r3}");
        assert!(BS32.e.iter().sum::<f64>().abs() < ORDER_TOL);
        // the paper's embedded weights
        let paper = [7.0 / 24.0, 1.0 / 4.0, 1.0 / 3.0, 1.0 / 8.0];
        assert!(bs.iter().zip(paper).all(|(x, y)| (x - y).abs() < ORDER_TOL));
    }

    #[test]
    fn integrator_names_follow_the_variants() {
        for (k, name) in Integrator::NAMES.iter().enumerate() {
            let i = Integrator::from_name(name).unwrap();
            assert_eq!(Integrator::NAMES[i as usize], *name, "{k}");
        }
        assert_eq!(Integrator::default(), Integrator::Rkf23);
        assert_eq!(Integrator::from_name("rk4"), None);
    }

    /// y' = λ y, scalar.
    struct Decay {
        lambda: f64,
        evals: usize,
    }
    impl System for Decay {
        type State = f64;
        type Rates = f64;
        type Error = ();
        fn rates(&mut self, _t: f64, y: &f64) -> Result<f64, ()> {
            self.evals += 1;
            Ok(self.lambda * y)
        }
        fn combine(&self, y: &f64, dt: f64, terms: &[(f64, &f64)], out: &mut f64) {
            *out = y + dt * terms.iter().map(|(c, r)| c * **r).sum::<f64>();
        }
        fn error_norm(&self, y: &f64, dt: f64, terms: &[(f64, &f64)]) -> f64 {
            (dt * terms.iter().map(|(c, r)| c * **r).sum::<f64>()).abs() / y.abs()
        }
        fn physics_dt(&self, _r: &f64) -> f64 {
            1.0 / self.lambda.abs()
        }
    }

    fn integrate(tol: f64, t_end: f64, integrator: Integrator) -> (f64, u64, usize, usize, f64) {
        let mut sys = Decay {
            lambda: -1.0,
            evals: 0,
        };
        // a cap far above the steps the tolerance allows, so only the error rules
        let cfg = StepperConfig {
            err_tol: tol,
            error_control: true,
            max_cou_mult: 100.0,
            courant: 0.5,
            first_step: 0.1,
            integrator,
        };
        let mut st = StepperState::default();
        let (mut t, mut y, mut tmp) = (0.0, 1.0, 0.0);
        let mut k = sys.rates(0.0, &y).unwrap();
        let mut steps = 0;
        while t < t_end {
            let r = step(
                &mut sys,
                &cfg,
                &mut st,
                t,
                &mut y,
                &mut k,
                &mut tmp,
                t_end - t,
            )
            .unwrap();
            t += r.dt;
            steps += 1;
        }
        assert!((t - t_end).abs() < 1e-12, "lands on the end time");
        (y, st.retries, sys.evals, steps, st.dt)
    }

    #[test]
    fn global_error_follows_tolerance() {
        let exact = (-2.0f64).exp();
        let (y3, _, _, _, dt3) = integrate(1e-3, 2.0, Integrator::Rkf23);
        let (y5, _, _, _, dt5) = integrate(1e-5, 2.0, Integrator::Rkf23);
        let e3 = (y3 - exact).abs() / exact;
        let e5 = (y5 - exact).abs() / exact;
        // The local error estimate is held near 0.6 tol. On a linear problem
        // this pair's 2nd-order solution gets the z³ term nearly right
        // (Σ b a c = 0.16622 vs 1/6), so its true error is the z⁴ term that
        // the estimate barely sees: the global error runs tens of tol.
        const GLOBAL_ERR_FACTOR: f64 = 100.0;
        assert!(
            e3 < GLOBAL_ERR_FACTOR * 1e-3 && e5 < GLOBAL_ERR_FACTOR * 1e-5,
            "{e3} {e5}"
        );
        assert!(e5 < e3 / 10.0);
        // an estimate of order dt³–dt⁴ means steps scale as tol^(1/3)…tol^(1/4)
        let ratio = dt3 / dt5;
        assert!(ratio > 2.5 && ratio < 6.0, "steps {dt3} -> {dt5}");
    }

    #[test]
    fn bogacki_shampine_global_error_is_within_its_steps_tolerances() {
        let exact = (-2.0f64).exp();
        for tol in [1e-3, 1e-5] {
            let (y, _, _, steps, _) = integrate(tol, 2.0, Integrator::Bs32);
            let e = (y - exact).abs() / exact;
            let (y_rkf, _, _, _, _) = integrate(tol, 2.0, Integrator::Rkf23);
            let e_rkf = (y_rkf - exact).abs() / exact;
            // The estimate (the embedded 2nd-order solution's local error) is
            // held below tol, and the propagated 3rd-order solution's local
            // error is below the estimate; on a decaying problem the global
            // error is at most the sum of the local errors.
            assert!(
                e < steps as f64 * tol,
                "tol {tol}: error {e}, {steps} steps"
            );
            // Fehlberg's estimate barely sees its own solution's error (see
            // global_error_follows_tolerance): at the same tol its error is
            // larger (measured: 7× at 1e-3, 22× at 1e-5).
            const ACCURACY_GAIN: f64 = 3.0;
            assert!(e < e_rkf / ACCURACY_GAIN, "tol {tol}: {e} vs {e_rkf}");
        }
    }

    #[test]
    fn first_same_as_last_uses_three_evaluations_per_step() {
        for integrator in [Integrator::Rkf23, Integrator::Bs32] {
            let (_, retries, evals, steps, _) = integrate(1e-4, 1.0, integrator);
            assert_eq!(retries, 0);
            assert_eq!(evals, 1 + 3 * steps, "{integrator:?}");
        }
    }

    /// y' = −y², y(0) = 1: y = 1/(1 + t). Nonlinear, so both trees of
    /// order 3 (f''(f, f) and f'f'f) enter the error.
    struct Riccati;
    impl System for Riccati {
        type State = f64;
        type Rates = f64;
        type Error = ();
        fn rates(&mut self, _t: f64, y: &f64) -> Result<f64, ()> {
            Ok(-y * y)
        }
        fn combine(&self, y: &f64, dt: f64, terms: &[(f64, &f64)], out: &mut f64) {
            *out = y + dt * terms.iter().map(|(c, r)| c * **r).sum::<f64>();
        }
        fn error_norm(&self, y: &f64, dt: f64, terms: &[(f64, &f64)]) -> f64 {
            (dt * terms.iter().map(|(c, r)| c * **r).sum::<f64>()).abs() / y.abs()
        }
        fn physics_dt(&self, _r: &f64) -> f64 {
            1.0
        }
    }

    /// The error at t = 2 of fixed steps dt (error control off).
    fn riccati_error(dt: f64, integrator: Integrator) -> f64 {
        let cfg = StepperConfig {
            err_tol: 1e-4,
            error_control: false,
            max_cou_mult: 5.0,
            courant: dt,
            first_step: 0.1,
            integrator,
        };
        let (t_end, mut t, mut y, mut tmp) = (2.0, 0.0, 1.0, 0.0);
        let mut st = StepperState::default();
        let mut k = Riccati.rates(0.0, &y).unwrap();
        while t_end - t > 1e-12 {
            let r = step(
                &mut Riccati,
                &cfg,
                &mut st,
                t,
                &mut y,
                &mut k,
                &mut tmp,
                t_end - t,
            )
            .unwrap();
            t += r.dt;
        }
        (y - 1.0 / (1.0 + t_end)).abs()
    }

    #[test]
    fn bogacki_shampine_global_error_falls_as_dt_cubed() {
        // log2 of the error ratio at halved steps; at these steps the next
        // order's terms move it by about 0.02–0.08
        // (the same recursion in Python floats: 3.08, 3.04, 3.02 from dt = 0.1 down)
        const SLOPE_TOL: f64 = 0.15;
        let e: Vec<f64> = [0.1, 0.05, 0.025, 0.0125]
            .iter()
            .map(|&dt| riccati_error(dt, Integrator::Bs32))
            .collect();
        for w in e.windows(2) {
            let slope = (w[0] / w[1]).log2();
            assert!((slope - 3.0).abs() < SLOPE_TOL, "{e:?}");
        }
    }

    #[test]
    fn bogacki_shampine_estimate_is_of_order_dt_cubed() {
        // the step factor's exponent 1/3 assumes an estimate ∝ dt³: one step
        // from y = 1 at dt and dt/2 (the ratio 8, up to the next order's
        // share, about dt)
        const RATIO_TOL: f64 = 0.1;
        let est = |dt: f64| {
            let mut y_new = 0.0;
            let k1 = Riccati.rates(0.0, &1.0).unwrap();
            stages(&mut Riccati, &BS32, 0.0, dt, &1.0, &k1, &mut y_new)
                .unwrap()
                .1
        };
        for dt in [0.02, 0.01] {
            let ratio = (est(dt) / est(dt / 2.0)).log2();
            assert!((ratio - 3.0).abs() < RATIO_TOL, "dt {dt}: {ratio}");
        }
    }

    #[test]
    fn a_step_shortened_for_output_keeps_the_planned_step() {
        let mut sys = Decay {
            lambda: -1.0,
            evals: 0,
        };
        let cfg = StepperConfig {
            err_tol: 1e-4,
            error_control: true,
            max_cou_mult: 100.0,
            courant: 0.5,
            first_step: 0.1,
            integrator: Integrator::Rkf23,
        };
        let mut st = StepperState {
            dt: 0.2,
            ..Default::default()
        };
        let (mut y, mut tmp) = (1.0, 0.0);
        let mut k = sys.rates(0.0, &y).unwrap();
        // an output time 1e-3 ahead: the step is cut to it, its error is tiny
        let r = step(&mut sys, &cfg, &mut st, 0.0, &mut y, &mut k, &mut tmp, 1e-3).unwrap();
        assert_eq!(r.dt, 1e-3);
        assert_eq!(st.dt, 0.2, "the planned step is neither grown nor shrunk");
        assert!(!st.no_grow);
    }

    #[test]
    fn stiff_start_is_retried_not_accepted() {
        // a first step far too large must be redone, and the retry counted
        let mut sys = Decay {
            lambda: -1.0,
            evals: 0,
        };
        let cfg = StepperConfig {
            err_tol: 1e-6,
            error_control: true,
            max_cou_mult: 5.0,
            courant: 0.5,
            first_step: 5.0,
            integrator: Integrator::Rkf23,
        };
        let mut st = StepperState::default();
        let (mut y, mut tmp) = (1.0, 0.0);
        let mut k = sys.rates(0.0, &y).unwrap();
        let r = step(&mut sys, &cfg, &mut st, 0.0, &mut y, &mut k, &mut tmp, 10.0).unwrap();
        assert!(r.retries > 0 && st.retries == r.retries as u64);
        assert!(r.error <= 1.5 * cfg.err_tol);
        assert!(st.no_grow);
    }
}
