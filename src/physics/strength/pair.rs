//! The pair mechanics of the VSP strength family (manual §1.2 eq. 6, §3.7):
//! pure functions of one bond, so that the family is a loop around them.
//!
//! Symbols (docs/strength.md has the derivation):
//! * `s` — the pair's (logarithmic) strain along the line of centres,
//!   s = ln(r/r0) with r0 the bond's reference separation;
//! * `theta` — the pair's volumetric strain θ_ij = (θ_i + θ_j)/2, the mean
//!   of its two ends' dilatations (`mod.rs`: θ_i = d·Σ w s / Σ w over i's
//!   bonds);
//! * `e` — the deviatoric pair strain e = s − β_d θ, β_d = 5/(3(d+2))
//!   (β_3 = 1/3: "the current strain minus the volumetric strain", §1.2);
//! * `tau` — the pair stress τ = c_b k_d G (e − eps_p), k_d = d + 2, tension > 0,
//!   c_b the bond's lattice factor (`calibrate.rs`; 1 on an isotropic set);
//! * `eps_p` — the plastic offset of the elastic line (bond field);
//! * `eps_bar` — the accumulated plastic strain ε̄ (bond field `yield_state`).
//!
//! Calibration (derived in docs/strength.md, measured in
//! tests/suite/strength.rs): with the kernel identity
//! Σ_j V_j r|W'| n⊗n = I and the isotropic fourth moment of the neighbour
//! directions, the pair field τ = k G (s − βθ) has the continuum stress
//! σ = 2kG ε/(d+2) + kGθ (1/(d+2) − β) I, which is the 3D deviator
//! 2G(ε − θ/3 I) for k = d + 2 and β = 5/(3(d+2)) in every dimension
//! (1D: τ = 4G s/3, so c_L² = c0² + 4G/(3ρ)).
//!
//! Yield per pair (§3.8): |τ| ≤ c_d·Y with c_1 = 2/3 (exact in 1D: the
//! deviator of uniaxial strain is σ′_xx = 2Y/3 at yield), c_2 = 0.8824 and
//! c_3 = 0.8660 = √3/2 (every pair at its yield stress reproduces the von
//! Mises stress Y in uniaxial strain; `yield_factor`). Beyond it, the
//! elastic line is shifted (eps_p changes) so that |τ| = c_d Y: recovery
//! runs down the elastic line and reverses the stress sign until −c_d Y,
//! a decrease of twice the yield stress (the Bauschinger behaviour of
//! §3.7); compression mirrors tension. ε̄ grows by |Δτ|/(2G) (the plastic
//! strain of uniaxial strain in 1D).
//!
//! Force (SPH form of eq. 6 with the pair stress at the virtual stress point):
//! dv_i/dt += m_j · 2τ W'(r0, h̄)/(ρ_i ρ_j) · n_ij, n_ij = (x_i − x_j)/r,
//! along the line of centres (W' < 0: tension pulls i toward j), and the
//! work split half and half (eq. 7): de_i/dt −= m_j τ W'/(ρ_i ρ_j) (n_ij·v_ij).

use super::model::FlowLaw;
use crate::particles::Vec3;

/// The dimension constants of the pair law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Calibration {
    /// k_d = d + 2: τ = k_d G e.
    pub k: f64,
    /// β_d = 5/(3(d + 2)): e = s − β_d θ.
    pub beta: f64,
    /// c_d: the pair yields at |τ| = c_d Y.
    pub yield_factor: f64,
}

/// c_2 of the module header: 1/√(3 J2) of the saturated uniaxial-strain
/// pair field in 2D (numerical quadrature, `yield_factors_reproduce_von_mises`).
pub const YIELD_FACTOR_2D: f64 = 0.882383;

impl Calibration {
    pub fn of(dim: usize) -> Calibration {
        let d = dim as f64;
        Calibration {
            k: d + 2.0,
            beta: 5.0 / (3.0 * (d + 2.0)),
            yield_factor: match dim {
                1 => 2.0 / 3.0,
                2 => YIELD_FACTOR_2D,
                _ => 0.75_f64.sqrt(),
            },
        }
    }
}

/// The constants of the bonds between two regions (or within one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairLaw {
    /// Shear modulus G = Ey/(2(1 + Pr)), dyn/cm² (§3.7 Sm).
    pub g: f64,
    pub flow: FlowLaw,
    /// Multiplier of tension (1 within a region; slip_regions / slip
    /// between regions, §3.7).
    pub tension: f64,
}

/// The per-bond plastic state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairState {
    pub eps_p: f64,
    pub eps_bar: f64,
}

/// What the pair stress depends on besides its state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairStrain {
    /// s = ln(r/r0).
    pub s: f64,
    /// θ_ij.
    pub theta: f64,
    /// |ds/dt|, 1/s.
    pub rate: f64,
    /// Pair temperature (T_i + T_j)/2, K.
    pub t: f64,
}

/// The pair stress and the state it leaves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairStress {
    pub tau: f64,
    pub state: PairState,
    /// The deviatoric strain e − eps_p seen by the elastic line.
    pub e_el: f64,
    /// The yield stress c_d·Y the pair was tested against (∞: elastic).
    pub y: f64,
}

/// The pair's stress from its committed state and current strain (a
/// closest-point return to |τ| ≤ c_d Y; pure: the same inputs give the same
/// bits).
pub fn pair_stress(
    cal: &Calibration,
    law: &PairLaw,
    stiff: f64,
    st: PairState,
    x: &PairStrain,
) -> PairStress {
    let k = stiff * cal.k * law.g;
    let e = x.s - cal.beta * x.theta;
    let trial = k * (e - st.eps_p);
    let mut out = PairStress {
        tau: trial,
        state: st,
        e_el: e - st.eps_p,
        y: f64::INFINITY,
    };
    if law.flow.model.yields() {
        let y = cal.yield_factor * law.flow.flow_stress(st.eps_bar, x.rate, x.t);
        out.y = y;
        let over = trial.abs() - y;
        if over > 0.0 {
            let sign = trial.signum();
            out.tau = sign * y;
            out.state.eps_p = st.eps_p + sign * over / k;
            out.state.eps_bar = st.eps_bar + over / (2.0 * law.g);
            out.e_el = e - out.state.eps_p;
        }
    }
    if out.tau > 0.0 {
        out.tau *= law.tension;
    }
    out
}

/// The pair's elastic trial from its committed state, without the per-pair
/// yield (the trial of the particle-level return, `ensemble.rs`); tension
/// scaled by the law's multiplier.
pub fn pair_elastic(
    cal: &Calibration,
    law: &PairLaw,
    stiff: f64,
    st: PairState,
    x: &PairStrain,
) -> PairStress {
    let e = x.s - cal.beta * x.theta;
    let mut tau = stiff * cal.k * law.g * (e - st.eps_p);
    if tau > 0.0 {
        tau *= law.tension;
    }
    PairStress {
        tau,
        state: st,
        e_el: e - st.eps_p,
        y: f64::INFINITY,
    }
}

/// The pair's force and work factors: `f` with dv_i = m_j f n_ij and
/// dv_j = −m_i f n_ij; `q` with de_i = −m_j q and de_j = −m_i q.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairForce {
    pub f: f64,
    pub q: f64,
}

/// `dw` = W'(r0, h̄) (the bond's reference separation) (≤ 0), `n` = (x_i − x_j)/r, `vij` = v_i − v_j.
#[inline]
pub fn pair_force(tau: f64, rho_i: f64, rho_j: f64, dw: f64, n: &Vec3, vij: &Vec3) -> PairForce {
    let c = tau * dw / (rho_i * rho_j);
    PairForce {
        f: 2.0 * c,
        q: c * n.dot(vij),
    }
}

#[cfg(test)]
mod tests {
    use super::super::model::{FlowLaw, Model};
    use super::*;

    fn law(model: Model) -> PairLaw {
        PairLaw {
            g: 2.7e11,
            flow: FlowLaw {
                model,
                sy: 2.7e9,
                st: 3.1e9,
                em: 0.12,
                ey: 7.4e11,
                jc: None,
                c: None,
                m: None,
                tmelt: 925.0,
            },
            tension: 1.0,
        }
    }

    fn strain(s: f64) -> PairStrain {
        PairStrain {
            s,
            theta: 0.0,
            rate: 0.0,
            t: 300.0,
        }
    }

    /// Momentum and energy of one bond, from both ends' formulas.
    #[test]
    fn pair_conserves_momentum_energy_and_is_central() {
        let (mi, mj, ri, rj) = (1.3, 0.7, 2.7, 2.6);
        let n = Vec3::new(0.6, 0.8, 0.0);
        let (vi, vj) = (Vec3::new(1.0, -2.0, 0.5), Vec3::new(-0.3, 0.2, 0.1));
        let pf = pair_force(3.0e9, ri, rj, -5.0, &n, &(vi - vj));
        let dvi = mj * pf.f * n;
        let dvj = -mi * pf.f * n;
        let p = mi * dvi + mj * dvj;
        assert!(p.norm() <= 1e-15 * (mi * dvi).norm());
        // torque about any point: forces along n through the two centres
        let (xi, xj) = (Vec3::new(1.0, 2.0, 0.0), Vec3::new(1.0, 2.0, 0.0) - 0.1 * n);
        let l = xi.cross(&(mi * dvi)) + xj.cross(&(mj * dvj));
        assert!(l.norm() <= 1e-14 * (mi * dvi).norm());
        let work = mi * vi.dot(&dvi) + mj * vj.dot(&dvj) - mi * mj * pf.q - mj * mi * pf.q;
        assert!(work.abs() <= 1e-14 * (mi * vi.dot(&dvi)).abs());
    }

    #[test]
    fn elastic_pair_follows_its_line_in_tension_and_compression() {
        let cal = Calibration::of(3);
        let l = law(Model::Elastic);
        for s in [-1e-3, 1e-3] {
            let out = pair_stress(&cal, &l, 1.0, PairState::default(), &strain(s));
            assert_eq!(out.tau, 5.0 * l.g * s);
            assert_eq!(out.state, PairState::default());
        }
    }

    /// Load past yield, unload: the stress runs down the elastic line and
    /// reverses, yielding again only at −c_d Y (a drop of twice the yield).
    #[test]
    fn bauschinger_reverse_yield_after_twice_the_yield_stress() {
        let cal = Calibration::of(1);
        let l = law(Model::ElasPerfPlas);
        let k = cal.k * l.g;
        let y = cal.yield_factor * l.flow.sy;
        let e_y = y / k;
        // 1D: θ = s, e = (1 − β) s
        let at = |s: f64, st: PairState| {
            pair_stress(
                &cal,
                &l,
                1.0,
                st,
                &PairStrain {
                    theta: s,
                    ..strain(s)
                },
            )
        };
        let s1 = 3.0 * e_y / (1.0 - cal.beta);
        let a = at(s1, PairState::default());
        assert_eq!(a.tau, y);
        assert!((a.state.eps_p - 2.0 * e_y).abs() < 1e-12 * e_y);
        // unload by 1.5 × (2 e_y): elastic down to −y/2... then reverse yield
        let s2 = s1 - 1.5 * e_y / (1.0 - cal.beta);
        let b = at(s2, a.state);
        assert!((b.tau - (-0.5 * y)).abs() < 1e-9 * y, "{}", b.tau);
        assert_eq!(b.state, a.state);
        let s3 = s1 - 2.5 * e_y / (1.0 - cal.beta);
        let c = at(s3, a.state);
        assert_eq!(c.tau, -y);
        assert!(c.state.eps_bar > a.state.eps_bar);
    }

    #[test]
    fn tension_multiplier_scales_tension_only() {
        let cal = Calibration::of(2);
        let l = PairLaw {
            tension: 0.25,
            ..law(Model::Elastic)
        };
        let t = pair_stress(&cal, &l, 1.0, PairState::default(), &strain(1e-4)).tau;
        let c = pair_stress(&cal, &l, 1.0, PairState::default(), &strain(-1e-4)).tau;
        assert_eq!(t, 0.25 * 4.0 * l.g * 1e-4);
        assert_eq!(c, -4.0 * l.g * 1e-4);
    }

    /// The continuum stress of the pair field: for an isotropic set of
    /// directions (quadrature), τ = k G (n·ε·n − βθ) gives 2G(ε − θ/3 I) in
    /// 1D, 2D and 3D.
    #[test]
    fn calibration_gives_the_3d_deviator_in_every_dimension() {
        let g = 1.0;
        for dim in 1..=3usize {
            let cal = Calibration::of(dim);
            let dirs = directions(dim);
            let w = dim as f64 / dirs.len() as f64;
            let mut eps = nalgebra::Matrix3::<f64>::zeros();
            let vals = [[0.3, 0.1, 0.0], [0.1, -0.2, 0.0], [0.0, 0.0, 0.05]];
            for a in 0..dim {
                for b in 0..dim {
                    eps[(a, b)] = vals[a][b];
                }
            }
            let theta = eps.trace();
            let mut sig = nalgebra::Matrix3::<f64>::zeros();
            for n in &dirs {
                let s = (n.transpose() * eps * n)[(0, 0)];
                let tau = cal.k * g * (s - cal.beta * theta);
                sig += w * tau * n * n.transpose();
            }
            for a in 0..dim {
                for b in 0..dim {
                    let want = 2.0 * g * (eps[(a, b)] - if a == b { theta / 3.0 } else { 0.0 });
                    assert!(
                        (sig[(a, b)] - want).abs() < 1e-6,
                        "{dim}D ({a},{b}): {} vs {want}",
                        sig[(a, b)]
                    );
                }
            }
        }
    }

    fn directions(dim: usize) -> Vec<Vec3> {
        match dim {
            1 => vec![Vec3::x(), -Vec3::x()],
            2 => (0..3600)
                .map(|k| {
                    let p = (k as f64 + 0.5) * std::f64::consts::TAU / 3600.0;
                    Vec3::new(p.cos(), p.sin(), 0.0)
                })
                .collect(),
            _ => {
                // Fibonacci sphere
                let n = 40000;
                let ga = std::f64::consts::PI * (3.0 - 5f64.sqrt());
                (0..n)
                    .map(|k| {
                        let z = 1.0 - (2.0 * k as f64 + 1.0) / n as f64;
                        let r = (1.0 - z * z).sqrt();
                        let p = ga * k as f64;
                        Vec3::new(r * p.cos(), r * p.sin(), z)
                    })
                    .collect()
            }
        }
    }

    /// Every pair at its yield stress in uniaxial strain along x (the
    /// saturated plastic state) reproduces the von Mises stress Y.
    #[test]
    fn yield_factors_reproduce_von_mises() {
        for dim in 1..=3usize {
            let cal = Calibration::of(dim);
            let dirs = directions(dim);
            let w = dim as f64 / dirs.len() as f64;
            let mut sig = nalgebra::Matrix3::<f64>::zeros();
            for n in &dirs {
                // sign of the deviatoric pair strain of uniaxial strain ε_xx = 1
                let e = n.x * n.x - cal.beta;
                sig += w * cal.yield_factor * e.signum() * n * n.transpose();
            }
            // the in-plane pair field is the deviator: s_zz = −(s_xx + s_yy) below 3D
            let (sx, sy) = (sig[(0, 0)], sig[(1, 1)]);
            let vm = match dim {
                1 => 1.5 * sx,
                2 => {
                    let sz = -(sx + sy);
                    (1.5 * (sx * sx + sy * sy + sz * sz)).sqrt()
                }
                _ => sx - sy,
            };
            // quadrature of a sign function on 3600 / 40000 directions
            assert!((vm - 1.0).abs() < 1e-3, "{dim}D: σ_vm/Y = {vm}");
        }
    }

    /// The flow stress of the bond ensemble of one particle of a simple
    /// cubic lattice (h = 1.3 Δx, its bonds within the support, their
    /// lattice factors) under a prescribed homogeneous deformation, the
    /// pair states carried from increment to increment: the von Mises
    /// stress of the deviator of σ = Σ_b V r |W'(r0)| τ_b n_b⊗n_b (the
    /// virial of the bond forces) against Y(ε̄) of the continuum at the
    /// equivalent plastic strain ε̄ of the path. Returns (ε̄, σ_vm/Y) at the
    /// strains `at`.
    fn lattice_flow_ratio(
        law: &PairLaw,
        uniaxial_stress: bool,
        ensemble: bool,
        at: &[f64],
    ) -> Vec<(f64, f64)> {
        use super::super::ensemble::{complete, radial_return, von_mises, Third};
        use crate::kernel::Kernel;
        let kernel = crate::kernel::KernelChoice::analytic(3).unwrap();
        let h = 1.3;
        let mut r0s = Vec::new();
        for a in -3i32..=3 {
            for b in -3i32..=3 {
                for c in -3i32..=3 {
                    let x = Vec3::new(a as f64, b as f64, c as f64);
                    if x.norm() > 0.0 && x.norm() < kernel.support() * h {
                        r0s.push(x);
                    }
                }
            }
        }
        let w: Vec<f64> = r0s
            .iter()
            .map(|x| x.norm() * kernel.dw(x.norm(), h).abs())
            .collect();
        let n0: Vec<Vec3> = r0s.iter().map(|x| x / x.norm()).collect();
        let cb = super::super::calibrate::factors(3, &w, &n0);
        let wsum: f64 = w.iter().sum();
        let cal = Calibration::of(3);
        let mut st = vec![PairState::default(); r0s.len()];
        let steps = 12000;
        let e_max = at.iter().copied().fold(0.0, f64::max);
        let mut out = Vec::new();
        let mut next = 0;
        for k in 1..=steps {
            // compression along z by the log strain e
            let e = e_max * k as f64 / steps as f64;
            let lat = if uniaxial_stress {
                (0.5 * e).exp()
            } else {
                1.0
            };
            let f = Vec3::new(lat, lat, (-e).exp());
            let mut sig = nalgebra::Matrix3::<f64>::zeros();
            let strains: Vec<f64> = r0s
                .iter()
                .map(|x| (x.component_mul(&f).norm() / x.norm()).ln())
                .collect();
            let theta = 3.0 * w.iter().zip(&strains).map(|(a, b)| a * b).sum::<f64>() / wsum;
            let mut taus: Vec<PairStress> = (0..r0s.len())
                .map(|b| {
                    let x = PairStrain {
                        s: strains[b],
                        theta,
                        rate: 0.0,
                        t: 300.0,
                    };
                    if ensemble {
                        pair_elastic(&cal, law, cb[b], st[b], &x)
                    } else {
                        pair_stress(&cal, law, cb[b], st[b], &x)
                    }
                })
                .collect();
            if ensemble {
                // the family's particle return (ensemble.rs) on one
                // particle of a homogeneous lattice: every f_ij = f_i
                let mut s = nalgebra::Matrix3::<f64>::zeros();
                let mut work = 0.0;
                for (b, ps) in taus.iter().enumerate() {
                    let y = r0s[b].component_mul(&f);
                    let n = y / y.norm();
                    let lever = y.norm() / r0s[b].norm();
                    s += (w[b] * lever * ps.tau) * n * n.transpose();
                    work += w[b] * lever * ps.tau * ps.e_el * 3.0 / wsum;
                }
                let vm = von_mises(&complete(3, &(s * (3.0 / wsum)), Third::Traceless));
                let bar = st.iter().map(|p| p.eps_bar).sum::<f64>() / st.len() as f64;
                let ret = radial_return(vm, law.flow.flow_stress(bar, 0.0, 300.0), work);
                for ps in taus.iter_mut() {
                    ps.state.eps_p += (1.0 - ret.f) * ps.e_el;
                    ps.state.eps_bar += ret.dbar;
                    ps.tau *= ret.f;
                }
            }
            for b in 0..r0s.len() {
                let y = r0s[b].component_mul(&f);
                let r = y.norm();
                st[b] = taus[b].state;
                let n = y / r;
                sig += (r * kernel.dw(r0s[b].norm(), h).abs() * taus[b].tau) * n * n.transpose();
            }
            if next < at.len() && e >= at[next] - 1e-12 {
                let dev = sig - nalgebra::Matrix3::identity() * (sig.trace() / 3.0);
                let vm = (1.5 * dev.component_mul(&dev).sum()).sqrt();
                // equivalent plastic strain: the deviatoric log strain less
                // the elastic strain at the flow stress
                let eq = if uniaxial_stress { e } else { 2.0 * e / 3.0 };
                let mut eb = eq;
                for _ in 0..50 {
                    eb = eq - law.flow.base(eb.max(0.0)) / (3.0 * law.g);
                }
                out.push((eb, vm / law.flow.base(eb.max(0.0))));
                next += 1;
            }
        }
        out
    }

    /// Up to ε̄ = 0.1 the pair rule's flow stress on the lattice is within
    /// this fraction of Y(ε̄) (measured 0.94–1.01: a bond near the neutral
    /// direction yields late, so the ensemble reaches the von Mises surface
    /// from below).
    const LATTICE_FLOW_TOL: f64 = 0.07;

    /// With the particle-level return (`yield_ensemble`) the flow stress is
    /// within this fraction of Y(ε̄) up to ε̄ = 2, in both paths and both
    /// laws. The return puts the normalised virial on Y, so the perfectly
    /// plastic ensemble is at the lattice's kernel sum Σ r0|W'(r0)|/d =
    /// 0.9935 (the test measures the unnormalised virial); with Johnson–Cook
    /// the particle's ε̄ (the return's plastic work over Y) lags the path's
    /// at large distortion, where the bonds' dilatation is not the true one
    /// in isochoric flow and part of the bond work goes through it: measured
    /// 0.99 Y at ε̄ = 0.3, 0.95 at 1.0, 0.90 at 2.0.
    const ENSEMBLE_FLOW_TOL: f64 = 0.11;

    /// The bond ensemble's flow stress on the cubic lattice against the von
    /// Mises stress Y(ε̄) of the continuum, in uniaxial stress (the Taylor
    /// rod's state) and in uniaxial strain, perfectly plastic and with
    /// Johnson–Cook hardening (OFHC Cu). The manual's pair rule: within
    /// LATTICE_FLOW_TOL up to ε̄ = 0.1; beyond, the persistent bonds of the
    /// reference lattice leave von Mises (printed; docs/strength.md): in
    /// uniaxial stress 0.90 Y at ε̄ = 0.3, 1.25 Y at 0.6 and 1.59 Y at 1.0
    /// (perfectly plastic), the stretched lateral bonds carrying their
    /// yield stress on a longer lever. The particle-level return
    /// (`yield_ensemble`): within ENSEMBLE_FLOW_TOL up to ε̄ = 2.
    #[test]
    fn lattice_flow_stress_is_von_mises() {
        let jc = PairLaw {
            g: 4.6e11,
            flow: FlowLaw {
                model: Model::JohnsonCook,
                sy: 9.0e8,
                st: 9.0e8,
                em: 1.0,
                ey: 1.24e12,
                jc: Some(super::super::model::JcParams {
                    a: 9.0e8,
                    b: 2.92e9,
                    n: 0.31,
                }),
                c: None,
                m: None,
                tmelt: 1356.0,
            },
            tension: 1.0,
        };
        let epp = PairLaw {
            flow: FlowLaw {
                model: Model::ElasPerfPlas,
                ..jc.flow
            },
            ..jc
        };
        for ensemble in [false, true] {
            for (name, law) in [("perfectly plastic", &epp), ("Johnson-Cook", &jc)] {
                for us in [true, false] {
                    // the log strains of ε̄ = 0.05 … 2 (×3/2 in uniaxial strain)
                    let scale = if us { 1.0 } else { 1.5 };
                    let at: Vec<f64> = [0.05, 0.0667, 0.1, 0.3, 0.6, 1.0, 1.5, 2.0]
                        .iter()
                        .map(|e| e * scale)
                        .collect();
                    let r = lattice_flow_ratio(law, us, ensemble, &at);
                    println!(
                        "{}, {name}, {}: {}",
                        if ensemble { "ensemble" } else { "pair rule" },
                        if us {
                            "uniaxial stress"
                        } else {
                            "uniaxial strain"
                        },
                        r.iter()
                            .map(|(e, q)| format!("eps {e:.3} -> {q:.4}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    );
                    // the pair rule up to the log strain 0.1 (ε̄ = 0.1 in
                    // uniaxial stress, 0.067 in uniaxial strain)
                    let (tol, upto) = if ensemble {
                        (ENSEMBLE_FLOW_TOL, 2.0)
                    } else {
                        (LATTICE_FLOW_TOL, 0.1 / scale)
                    };
                    for &(e, q) in r.iter().filter(|(e, _)| *e <= upto) {
                        assert!(
                            (q - 1.0).abs() < tol,
                            "{name}, ensemble {ensemble}, uniaxial stress {us}: σ_vm/Y = {q} at ε̄ = {e}"
                        );
                    }
                }
            }
        }
    }
}
