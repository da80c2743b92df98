//! The VSP strength family in 2D cylindrical (r, z) geometry (manual §2.7
//! "cylindrical", §3.7–3.8; issue 12). docs/strength.md "Cylindrical (RZ)
//! strength" derives it; docs/physics.md "Cylindrical geometry" the hydro
//! it sits beside (`hydro/rz.rs`).
//!
//! A particle is a ring. Its bonds lie in the (r, z) plane and carry the
//! in-plane deviatoric stress as in Cartesian 2D, with three changes:
//!
//! 1. **Planar volumes.** Every weight that is a volume in the Cartesian
//!    family (the dilatation θ, the lattice factors, the virial) uses the
//!    planar mass μ_j = m_j/(2π R̃_j) (`geometry::planar_mass`): μ_j/ρ_j is
//!    the particle's area in the (r, z) plane, so the weights of a uniform
//!    lattice are the same at every radius.
//! 2. **The 3D dilatation.** The in-plane deviator must subtract a third of
//!    the 3D volumetric strain θ₃ = θ + ε_θθ, with θ the bonds' planar
//!    dilatation and ε_θθ = ln(R̃/R̃₀) the ring's hoop strain (R̃₀ its
//!    radius at setup, particle field `r_axis0`). The pair stress
//!    τ = c_b k G (s − β θ_ij − ε_p) has k β = 5/3 in every dimension, so
//!    replacing θ_i by θ_i + γ ε_θθ,i with γ = 2/5 adds −(2/3) G ε_θθ to
//!    every bond, the in-plane stress 2G(ε − θ₃/3 I) exactly.
//! 3. **Ring weights and the hoop stress.** The pair force on i is
//!    weighted by φ_ij μ_j, φ_ij = R̂_ij/R̃_i, R̂_ij = (R̃_i + R̃_j)/2, as in
//!    the hydro: m_i φ_ij μ_j = 2π μ_i μ_j R̂_ij is symmetric, so the pair
//!    forces are equal and opposite (z-momentum exact) and the pair work
//!    is split half and half (energy exact). The φ − 1 part of the sum is
//!    σ·ê_r/(ρR̃), the (1/r)∂_r(r σ_rr) and σ_rz/r terms of the
//!    axisymmetric divergence. The remaining term, −σ_θθ/r, comes from a
//!    per-particle hoop deviator S_θθ:
//!    dv_r,i/dt −= D_i S_θθ,i/(ρ_i R̃_i), de_i/dt += D_i S_θθ,i v_r,i/(ρ_i R̃_i),
//!    the hoop force's work as heating, exact per particle. D_i =
//!    Σ_b V_j (R̃_j − R̃_i) W'(r0, h̄) n_r over the intact bonds (V_j = μ_j/ρ_j)
//!    is 1 in the interior (R̃_j − R̃_i = −r n_r and the kernel identity
//!    Σ V r|W'| n⊗n = I) and is the same discrete sum the φ − 1 part makes,
//!    so a uniform isotropic bond stress with S_θθ = τ has no radial force
//!    next to the axis too (the bonds through the axis reach the mirror
//!    image of a ring, whose R̃ is the ring's own), the hoop term of the
//!    hydro (`hydro/rz.rs`) built the same way; a particle whose bonds are
//!    all broken carries no hoop force either.
//!
//! **The hoop deviator** is of the same total-strain form as a bond:
//! S_θθ = 2G(ε_θθ − θ₃/3 − ε_p,θ), with ε_p,θ the ring's plastic hoop
//! strain (particle field `eps_p_hoop`, committed when a step is accepted,
//! as the bonds' state). Its yield test is von Mises with the in-plane
//! stress the bonds carry at the particle, σ₂ = 2 Σ_b w_b τ_b n_b⊗n_b /
//! Σ_b w_b (w_b = μ_j r0 |W'(r0, h̄)|/ρ_j, the weights of θ):
//! σ_vm² = Q + (S_θθ − m)² with Q = ¾(σ_rr − σ_zz)² + 3σ_rz² and
//! m = (σ_rr + σ_zz)/2. When the elastic trial is beyond Y, S_θθ returns
//! along its own axis to m ± √(max(Y² − Q, 0)) (the closest point on the
//! yield surface with the in-plane stress held: the bonds yield on their
//! own), and ε_p,θ takes the difference over 2G. Y is the region's law at
//! the mean committed `yield_state` of the particle's bonds, the hoop rate
//! |v_r|/R̃ and the particle's temperature, times its Weibull strength
//! factor. A molten particle carries no hoop stress (ε_p,θ kept).
//!
//! Angular momentum about the axis: the rings carry no swirl (v_θ = 0, the
//! `spin` option is refused in RZ), so it is zero and stays zero. Symbols:
//! `mu` μ, `rt` R̃, `phi` φ, `x` S_θθ, `ep` ε_p,θ, `q`/`mid` Q and m.

use rayon::prelude::*;

use super::{BondOut, Share, Strength, StrengthRow, View};
use crate::bonds::{BondStore, BondTrial, BondsError};
use crate::eos::Phase;
use crate::fields::MIN_CHUNK;
use crate::kernel::{Kernel, KernelChoice};
use crate::particles::Vec3;
use crate::physics::geometry::{axis_radius, planar_mass};

/// γ: the share of the hoop strain added to a particle's dilatation so that
/// the bonds subtract a third of the 3D volumetric strain (k β = 5/3, so
/// k β γ = 2/3).
pub const HOOP_THETA_SHARE: f64 = 0.4;

/// The committed hoop state of the rings.
#[derive(Debug, Clone, Copy)]
pub struct HoopState<'a> {
    /// R̃₀, the regularised radius at setup, cm.
    pub r0: &'a [f64],
    /// ε_p,θ, the plastic hoop strain.
    pub eps_p: &'a [f64],
}

/// What one RZ strength evaluation gives.
#[derive(Debug, Clone)]
pub struct RzEvaluation {
    /// The rows of the rank's particles (`Share::particles`).
    pub rows: Vec<StrengthRow>,
    /// The bonds' trial state (None: elastic laws only, no fracture).
    pub bonds: Option<BondTrial>,
    /// The trial plastic hoop strain of every particle, gathered (None: no
    /// law yields).
    pub hoop: Option<Vec<f64>>,
    /// S_θθ of the rank's particles, dyn/cm².
    pub s_hoop: Vec<f64>,
}

/// The planar masses μ = m/(2π R̃) of every particle.
pub fn planar_masses(m: &[f64], x: &[Vec3], h: &[f64]) -> Vec<f64> {
    (0..m.len())
        .map(|i| planar_mass(m[i], x[i].x, h[i]))
        .collect()
}

/// R̃₀ of every particle: the regularised radius of the setup.
pub fn setup_radii(x: &[Vec3], h: &[f64]) -> Vec<f64> {
    x.iter().zip(h).map(|(x, &h)| axis_radius(x.x, h)).collect()
}

/// The closest point of the von Mises surface along S_θθ with the in-plane
/// stress held: the returned S_θθ for the trial `x` (itself when within
/// yield), with σ₂ = (σ_rr, σ_zz, σ_rz) and the flow stress `y`.
pub fn hoop_return(x: f64, sigma: (f64, f64, f64), y: f64) -> f64 {
    let (a, b, t) = sigma;
    let q = 0.75 * (a - b) * (a - b) + 3.0 * t * t;
    let mid = 0.5 * (a + b);
    if q + (x - mid) * (x - mid) <= y * y {
        x
    } else {
        mid + (x - mid).signum() * (y * y - q).max(0.0).sqrt()
    }
}

/// The von Mises stress of the deviator with in-plane part σ₂ and hoop
/// component `x` (the invariant the return keeps at Y).
pub fn von_mises(x: f64, sigma: (f64, f64, f64)) -> f64 {
    let (a, b, t) = sigma;
    let mid = 0.5 * (a + b);
    (0.75 * (a - b) * (a - b) + 3.0 * t * t + (x - mid) * (x - mid)).sqrt()
}

/// One particle's gathered bond sums.
#[derive(Default)]
struct Gather {
    dv: Vec3,
    de: f64,
    /// Σ w τ n⊗n: (rr, zz, rz), and Σ w.
    sig: (f64, f64, f64),
    w: f64,
    /// D_i = Σ V_j (R̃_j − R̃_i) W'(r0, h̄) n_r: the hoop force's discrete factor.
    d: f64,
    /// Σ yield_state and the number of bonds in it.
    bar: f64,
    nbar: usize,
}

impl Strength {
    /// The view with the planar masses in place of the ring masses.
    fn planar<'a>(&self, v: &View<'a>, mu: &'a [f64]) -> View<'a> {
        View { m: mu, ..*v }
    }

    /// The bonds of a cylindrical run at setup (`build_bonds` with the
    /// planar masses as volume weights); `v` carries the ring masses.
    pub fn build_bonds_rz(&self, v: &View, kernel: &KernelChoice) -> Result<BondStore, BondsError> {
        let mu = planar_masses(v.m, v.x, v.h);
        self.build_bonds(&self.planar(v, &mu), kernel)
    }

    /// The dump diagnostics of a cylindrical run (the bond columns, with the
    /// planar volume weights).
    pub fn diagnostics_rz(
        &self,
        v: &View,
        bonds: &BondStore,
        kernel: &KernelChoice,
    ) -> super::Diagnostics {
        let mu = planar_masses(v.m, v.x, v.h);
        self.diagnostics(&self.planar(v, &mu), bonds, kernel)
    }

    /// One particle's ring-weighted bond forces and its in-plane virial.
    fn gather_rz(
        &self,
        i: usize,
        v: &View,
        rt: &[f64],
        bonds: &BondStore,
        outs: &[BondOut],
        kernel: &KernelChoice,
    ) -> Gather {
        let st = bonds.state();
        let plast = st.plasticity.as_ref();
        let mut g = Gather::default();
        for l in bonds.of(i) {
            let (j, b) = (l.other as usize, l.bond as usize);
            let o = &outs[b];
            let broken = st.fracture.as_ref().is_some_and(|f| f.broken[b]);
            if self.law(v.region[i], v.region[j]).is_none() || broken {
                continue;
            }
            let dx = v.x[i] - self.far(v, bonds, l).0;
            let n = dx / dx.norm();
            if o.force.f != 0.0 || o.force.q != 0.0 {
                let w = 0.5 * (rt[i] + rt[j]) / rt[i] * v.m[j];
                g.dv += (w * o.force.f) * n;
                g.de -= w * o.force.q;
            }
            let r0 = st.r0[b];
            let dw = kernel.dw(r0, 0.5 * (v.h[i] + v.h[j]));
            let wb = v.m[j] / v.rho[j] * r0 * dw.abs();
            g.d += v.m[j] / v.rho[j] * (rt[j] - rt[i]) * dw * n.x;
            g.sig.0 += wb * o.tau * n.x * n.x;
            g.sig.1 += wb * o.tau * n.y * n.y;
            g.sig.2 += wb * o.tau * n.x * n.y;
            g.w += wb;
            if let Some(p) = plast {
                g.bar += p.yield_state[b];
                g.nbar += 1;
            }
        }
        g
    }

    /// S_θθ of particle i and its trial plastic hoop strain, from the
    /// gathered virial (module header).
    fn hoop_stress(
        &self,
        i: usize,
        v: &View,
        rt: f64,
        theta: f64,
        hoop: &HoopState,
        g: &Gather,
    ) -> (f64, f64) {
        let ep = hoop.eps_p[i];
        let Some(law) = self.law(v.region[i], v.region[i]) else {
            return (0.0, ep);
        };
        if v.phase[i] >= Phase::Melting.code() {
            return (0.0, ep);
        }
        let eps_tt = (rt / hoop.r0[i]).ln();
        let theta3 = theta + eps_tt;
        let trial = 2.0 * law.g * (eps_tt - theta3 / 3.0 - ep);
        if !law.flow.model.yields() {
            return (trial, ep);
        }
        let d = self.dim as f64;
        let sigma = if g.w > 0.0 {
            (d * g.sig.0 / g.w, d * g.sig.1 / g.w, d * g.sig.2 / g.w)
        } else {
            (0.0, 0.0, 0.0)
        };
        let bar = if g.nbar > 0 {
            g.bar / g.nbar as f64
        } else {
            0.0
        };
        let f = self.flaw_of(v, i, super::FlawKind::Strength);
        let flow = if f == 1.0 {
            law.flow
        } else {
            super::fracture::scale_strength(&law.flow, f)
        };
        let y = flow.flow_stress(bar, (v.v[i].x / rt).abs(), v.t[i]);
        let x = hoop_return(trial, sigma, y);
        (x, ep + (trial - x) / (2.0 * law.g))
    }

    /// S_θθ of particle i and its trial plastic hoop strain with
    /// `yield_ensemble`: the ring's elastic `trial` scaled by the particle's
    /// factor `f` (`ensemble.rs`), the rest plastic; a law that does not
    /// yield keeps the trial.
    fn hoop_ensemble(
        &self,
        i: usize,
        v: &View,
        trial: f64,
        f: f64,
        hoop: &HoopState,
    ) -> (f64, f64) {
        let ep = hoop.eps_p[i];
        match self.law(v.region[i], v.region[i]) {
            Some(law) if law.flow.model.yields() => {
                (f * trial, ep + (1.0 - f) * trial / (2.0 * law.g))
            }
            _ => (trial, ep),
        }
    }

    /// The strength terms of a cylindrical run (module header): `v` carries
    /// the ring masses; the rows of the rank's particles, the bonds' and the
    /// rings' trial states (shared as `Strength::evaluate`; the planar
    /// masses, radii and the ensemble's hoop trials, a few operations per
    /// particle, on every rank).
    pub fn evaluate_rz(
        &self,
        v: &View,
        cs: &[f64],
        bonds: &BondStore,
        kernel: &KernelChoice,
        hoop: &HoopState,
        share: &Share,
    ) -> RzEvaluation {
        let mu = planar_masses(v.m, v.x, v.h);
        let pv = self.planar(v, &mu);
        let rt: Vec<f64> = (0..v.x.len())
            .map(|i| axis_radius(v.x[i].x, v.h[i]))
            .collect();
        let mut theta = self.dilatation(&pv, bonds, kernel, &share.particles);
        let theta2 = theta.clone();
        for (i, th) in theta.iter_mut().enumerate() {
            *th += HOOP_THETA_SHARE * (rt[i] / hoop.r0[i]).ln();
        }
        let mut outs = self.shared_bond_pass(&pv, bonds, &theta, kernel, share);
        let factors = (self.ensemble && self.plastic).then(|| {
            // the rings' elastic hoop trials and hoop rates, then the return
            let trials: Vec<(f64, f64)> = (0..v.x.len())
                .map(|i| {
                    let mut x = 0.0;
                    if let Some(law) = self.law(v.region[i], v.region[i]) {
                        if v.phase[i] < Phase::Melting.code() {
                            let eps_tt = (rt[i] / hoop.r0[i]).ln();
                            let theta3 = theta2[i] + eps_tt;
                            x = 2.0 * law.g * (eps_tt - theta3 / 3.0 - hoop.eps_p[i]);
                        }
                    }
                    (x, v.v[i].x / rt[i])
                })
                .collect();
            let y = self.ensemble_return(
                &pv,
                bonds,
                &mut outs,
                kernel,
                Some(&trials),
                &share.particles,
            );
            (y, trials)
        });
        let broken = bonds.state().fracture.as_ref().map(|g| &g.broken[..]);
        let per: Vec<(StrengthRow, f64, f64)> = share
            .particles
            .mine()
            .into_par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|i| {
                let g = self.gather_rz(i, &pv, &rt, bonds, &outs, kernel);
                let (x, ep) = match &factors {
                    Some((y, trials)) => self.hoop_ensemble(i, v, trials[i].0, y[i].f, hoop),
                    None => self.hoop_stress(i, &pv, rt[i], theta2[i], hoop, &g),
                };
                let a = x * g.d / (v.rho[i] * rt[i]);
                let gm = self.g_max[v.region[i] as usize];
                let c2 = cs[i] * cs[i] + 4.0 * gm / (3.0 * v.rho[i]);
                let row = StrengthRow {
                    dv: g.dv - Vec3::new(a, 0.0, 0.0),
                    de: g.de + a * v.v[i].x,
                    dt: if gm > 0.0 {
                        v.h[i] / c2.sqrt()
                    } else {
                        f64::INFINITY
                    },
                    // the distortion the quiet start decays with (§2.6):
                    // the largest plastic strain of its intact bonds or ring
                    eps: bonds
                        .of(i)
                        .iter()
                        .filter(|l| !broken.is_some_and(|f| f[l.bond as usize]))
                        .map(|l| outs[l.bond as usize].state.eps_p.abs())
                        .fold(ep.abs(), f64::max),
                };
                (row, x, ep)
            })
            .collect();
        let trial = self.bond_trial(bonds, &outs, share);
        RzEvaluation {
            rows: per.iter().map(|p| p.0).collect(),
            bonds: trial,
            hoop: self
                .plastic
                .then(|| share.particles.gather(per.iter().map(|p| p.2).collect())),
            s_hoop: per.iter().map(|p| p.1).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off allowance of a few operations on numbers of order Y.
    const ROUNDOFF: f64 = 1e-12;

    /// The returned hoop stress lies on the yield surface, on the trial's
    /// side of the in-plane mean, and a trial within yield is kept.
    #[test]
    fn hoop_return_lands_on_the_von_mises_surface() {
        let y = 1.0;
        // uniaxial stress along z at yield in-plane: S_zz = −2Y/3, S_rr = Y/3;
        // the hoop must come back to +Y/3 from any large tensile trial
        let sigma = (y / 3.0, -2.0 * y / 3.0, 0.0);
        let x = hoop_return(5.0, sigma, y);
        assert!((x - y / 3.0).abs() < ROUNDOFF, "x = {x}");
        assert!((von_mises(x, sigma) - y).abs() < ROUNDOFF);
        // within yield: unchanged
        assert_eq!(hoop_return(0.1, (0.1, -0.1, 0.0), y), 0.1);
        // a compressive trial with shear returns below the mean, onto Y
        let s = (0.2, -0.1, 0.3);
        let x = hoop_return(-4.0, s, y);
        assert!(
            x < 0.05 && (von_mises(x, s) - y).abs() < ROUNDOFF,
            "x = {x}"
        );
        // in-plane stress alone beyond yield: the hoop goes to the mean
        let s = (1.0, -1.0, 0.0);
        assert!((hoop_return(3.0, s, y) - 0.0).abs() < ROUNDOFF);
    }

    use crate::physics::strength::model::{FlowLaw, Model};
    use crate::physics::strength::pair::{Calibration, PairLaw};

    const DX: f64 = 0.1;
    const RHO: f64 = 2.7;
    const G: f64 = 2.7e11;
    const NR: usize = 12;
    const NZ: usize = 12;

    fn family() -> Strength {
        let law = PairLaw {
            g: G,
            flow: FlowLaw {
                model: Model::Elastic,
                sy: 2.76e9,
                st: 3.1e9,
                em: 0.12,
                ey: 7.2e11,
                jc: None,
                c: None,
                m: None,
                tmelt: 925.0,
            },
            tension: 1.0,
        };
        Strength {
            dim: 2,
            cal: Calibration::of(2),
            n_regions: 1,
            laws: vec![Some(law)],
            g_max: vec![G],
            plastic: false,
            quiet_decay: false,
            rate_on: false,
            temp_on: false,
            fracture: Vec::new(),
            flaws: Vec::new(),
            seed: 1,
            // the axis: a mirror at r = 0 (config.rs adds it to every RZ run)
            mirrors: vec![Some((0, 0.0))],
            ensemble: false,
        }
    }

    /// A square (r, z) lattice of rings of aluminium, NR × NZ, its ring masses.
    fn lattice() -> (Vec<Vec3>, Vec<f64>) {
        let mut x = Vec::new();
        let mut m = Vec::new();
        for b in 0..NZ {
            for a in 0..NR {
                let r = (a as f64 + 0.5) * DX;
                x.push(Vec3::new(r, (b as f64 + 0.5) * DX, 0.0));
                m.push(2.0 * std::f64::consts::PI * r * DX * DX * RHO);
            }
        }
        (x, m)
    }

    struct Deformed {
        ev: RzEvaluation,
        m: Vec<f64>,
        rho: Vec<f64>,
        x: Vec<Vec3>,
        v: Vec<Vec3>,
    }

    /// The lattice's bonds at setup, then the map r → (1 + er) r,
    /// z → (1 + ez) z with velocities `vel(x)`, evaluated.
    fn deform(er: f64, ez: f64, vel: impl Fn(&Vec3) -> Vec3) -> Deformed {
        let f = family();
        let (x0, m) = lattice();
        let n = x0.len();
        let h = vec![1.25 * DX; n];
        let kernel = KernelChoice::analytic(2).unwrap();
        let zero = vec![Vec3::zeros(); n];
        let (reg, t, ph) = (vec![0u32; n], vec![300.0; n], vec![0i32; n]);
        let rho0 = vec![RHO; n];
        let view = |x: &'_ [Vec3], v: &'_ [Vec3], rho: &'_ [f64]| -> View<'static> {
            // the tests' arrays outlive the view: leak them (a test only)
            View {
                x: Box::leak(x.to_vec().into_boxed_slice()),
                v: Box::leak(v.to_vec().into_boxed_slice()),
                h: Box::leak(h.clone().into_boxed_slice()),
                m: Box::leak(m.clone().into_boxed_slice()),
                region: Box::leak(reg.clone().into_boxed_slice()),
                rho: Box::leak(rho.to_vec().into_boxed_slice()),
                t: Box::leak(t.clone().into_boxed_slice()),
                phase: Box::leak(ph.clone().into_boxed_slice()),
                flaw: &[],
            }
        };
        let bonds = f.build_bonds_rz(&view(&x0, &zero, &rho0), &kernel).unwrap();
        assert!(bonds.has_images(), "bonds through the axis");
        let r0 = setup_radii(&x0, &h);
        let x: Vec<Vec3> = x0
            .iter()
            .map(|p| Vec3::new((1.0 + er) * p.x, (1.0 + ez) * p.y, 0.0))
            .collect();
        let v: Vec<Vec3> = x.iter().map(vel).collect();
        let rho = vec![RHO / ((1.0 + er) * (1.0 + er) * (1.0 + ez)); n];
        let ep = vec![0.0; n];
        let hoop = HoopState {
            r0: &r0,
            eps_p: &ep,
        };
        let share = Share::whole(&bonds);
        let ev = f.evaluate_rz(
            &view(&x, &v, &rho),
            &vec![5.3e5; n],
            &bonds,
            &kernel,
            &hoop,
            &share,
        );
        Deformed { ev, m, rho, x, v }
    }

    /// The hoop deviator of a homogeneous strain is 2G(ε_θθ − θ₃/3)
    /// (small strain: the log strain's second order, e ~ 1e-4, is the error).
    const HOOP_TOL: f64 = 2e-3;
    /// Interior rings in a uniform stress with σ_rr = σ_θθ feel no strength
    /// force: the residual over the hoop term's size S_θθ/(ρR̃) (measured
    /// 1.0e-5 to 1.6e-5: the lattice sums at h = 1.25 Δ).
    const FORCE_TOL: f64 = 1e-4;
    /// The two rings next to the axis, bonded to mirror images whose R̃ is
    /// their source's: D_i cancels an isotropic bond stress exactly there,
    /// an anisotropic one (τ_b varying with n) to 3.7 % of S_θθ/(ρR̃)
    /// (measured for all three strains).
    const AXIS_FORCE_TOL: f64 = 5e-2;

    #[test]
    fn homogeneous_strain_gives_the_analytic_hoop_stress_and_no_interior_force() {
        for (er, ez) in [(1e-4, 0.0), (0.0, -1e-4), (-5e-5, 1e-4)] {
            let d = deform(er, ez, |_| Vec3::zeros());
            let (e_r, e_z) = ((1.0f64 + er).ln(), (1.0f64 + ez).ln());
            let want = 2.0 * G * (e_r - (2.0 * e_r + e_z) / 3.0);
            // rings within the interior (a lattice support, 2.5 Δ, from the
            // outer radius and both ends), including those next to the axis
            for b in 4..NZ - 4 {
                for a in 0..NR - 4 {
                    let i = b * NR + a;
                    let got = d.ev.s_hoop[i];
                    assert!(
                        (got - want).abs() < HOOP_TOL * want.abs(),
                        "({er}, {ez}) ring ({a}, {b}): S_θθ {got:e}, want {want:e}"
                    );
                    let rt = d.x[i].x;
                    let scale = want.abs() / (d.rho[i] * rt);
                    let acc = d.ev.rows[i].dv.norm();
                    let tol = if a < 2 { AXIS_FORCE_TOL } else { FORCE_TOL };
                    assert!(
                        acc < tol * scale,
                        "({er}, {ez}) ring ({a}, {b}): |a| {acc:e} vs hoop term {scale:e}"
                    );
                }
            }
        }
    }

    /// Round-off of sums of ~30 bond terms per ring over 144 rings.
    const SUM_ROUNDOFF: f64 = 1e-11;

    /// Whatever the motion, the strength terms do no net work (the pair work
    /// is the pairs' heating, the hoop force's work is the hoop heating) and
    /// exert no net axial force (the ring weights are symmetric).
    #[test]
    fn strength_terms_conserve_energy_and_axial_momentum() {
        let d = deform(3e-3, -2e-3, |x| {
            Vec3::new(1e3 * (3.0 * x.y).sin(), 2e3 * (2.0 * x.x + x.y).cos(), 0.0)
        });
        let (mut power, mut scale, mut pz, mut fz) = (0.0, 0.0, 0.0, 0.0);
        for (i, row) in d.ev.rows.iter().enumerate() {
            let ke = d.m[i] * d.v[i].dot(&row.dv);
            power += ke + d.m[i] * row.de;
            scale += ke.abs();
            pz += d.m[i] * row.dv.y;
            fz += (d.m[i] * row.dv.y).abs();
        }
        assert!(
            power.abs() < SUM_ROUNDOFF * scale,
            "net power {power:e} of {scale:e}"
        );
        assert!(
            pz.abs() < SUM_ROUNDOFF * fz,
            "net axial force {pz:e} of {fz:e}"
        );
    }

    /// The ranks' shares of a bond pass (`Share::of` of a split of the
    /// particles into 1–4 uneven parts): each part's owned bonds are
    /// consecutive ids whose lower end is one of its particles, the parts
    /// cover every bond in order, its owned and halo bonds are exactly the
    /// bonds touching its particles, and their stress points (put together
    /// in rank order: what the gather of an MPI run assembles) are bit for
    /// bit those of one pass over every bond.
    #[test]
    fn the_ranks_bond_shares_make_the_whole_pass() {
        let f = family();
        let (x0, m) = lattice();
        let n = x0.len();
        let kernel = KernelChoice::analytic(2).unwrap();
        let leak = |v: Vec<f64>| -> &'static [f64] { Box::leak(v.into_boxed_slice()) };
        let x: &'static [Vec3] = Box::leak(
            x0.iter()
                .map(|p| Vec3::new(1.002 * p.x, 0.999 * p.y + 1e-3 * p.x * p.x, 0.0))
                .collect::<Vec<_>>()
                .into_boxed_slice(),
        );
        let v: &'static [Vec3] = Box::leak(
            x0.iter()
                .map(|p| Vec3::new(1e3 * p.y, -2e3 * p.x, 0.0))
                .collect::<Vec<_>>()
                .into_boxed_slice(),
        );
        let region: &'static [u32] = Box::leak(vec![0u32; n].into_boxed_slice());
        let phase: &'static [i32] = Box::leak(vec![0i32; n].into_boxed_slice());
        let at = |x: &'static [Vec3], v: &'static [Vec3]| View {
            x,
            v,
            h: leak(vec![1.25 * DX; n]),
            m: leak(m.clone()),
            region,
            rho: leak(vec![RHO; n]),
            t: leak(vec![300.0; n]),
            phase,
            flaw: &[],
        };
        let x_setup: &'static [Vec3] = Box::leak(x0.clone().into_boxed_slice());
        let bonds = f
            .build_bonds_rz(&at(x_setup, leak_zero(n)), &kernel)
            .unwrap();
        let view = at(x, v);
        let theta: Vec<f64> = (0..n).map(|i| 1e-4 * (i % 7) as f64).collect();
        let whole = f.bond_pass(&view, &bonds, &theta, &kernel, 0..bonds.len());
        // every field's bits (−0 and NaN payloads compared too)
        let bits = |o: &[BondOut]| -> Vec<u64> {
            o.iter()
                .flat_map(|b| {
                    [
                        b.force.f,
                        b.force.q,
                        b.tau,
                        b.e,
                        b.state.eps_p,
                        b.state.eps_bar,
                        b.rate_term,
                    ]
                    .map(f64::to_bits)
                    .into_iter()
                    .chain([b.broken as u64])
                })
                .collect()
        };
        for parts in 1..=4 {
            let bounds = crate::parallel::balanced_bounds(n, parts, |i| 3 * (i % 5 == 0) as usize);
            let mut joined = Vec::new();
            let mut next = 0;
            for r in 0..parts {
                let share = Share::of(
                    &crate::parallel::Split::with_bounds(bounds.clone(), r),
                    &bonds,
                );
                let ids = share.bonds.mine();
                assert_eq!(
                    ids.start,
                    next,
                    "{parts} parts: rank {r} starts where {} ended",
                    r.max(1) - 1
                );
                next = ids.end;
                for b in ids.clone() {
                    let lo = bonds.ends(b).0 as usize;
                    assert!(
                        share.particles.mine().contains(&lo),
                        "bond {b}'s lower end {lo}"
                    );
                }
                // owned and halo: exactly the bonds touching the part's
                // particles, each evaluated as in the whole pass
                let mut held: Vec<usize> = ids.clone().chain(share.halo.iter().copied()).collect();
                held.sort_unstable();
                let touching: Vec<usize> = (0..bonds.len())
                    .filter(|&b| {
                        let (lo, hi) = bonds.ends(b);
                        let p = share.particles.mine();
                        p.contains(&(lo as usize)) || p.contains(&(hi as usize))
                    })
                    .collect();
                assert_eq!(held, touching, "{parts} parts, rank {r}");
                for &b in &share.halo {
                    let o = f.stress_point(&view, &bonds, &theta, &kernel, b);
                    assert_eq!(bits(&[o]), bits(&whole[b..b + 1]), "halo bond {b}");
                }
                joined.extend(f.bond_pass(&view, &bonds, &theta, &kernel, ids));
            }
            assert_eq!(next, bonds.len(), "{parts} parts cover the bonds");
            assert_eq!(bits(&joined), bits(&whole), "{parts} parts");
        }
    }

    fn leak_zero(n: usize) -> &'static [Vec3] {
        Box::leak(vec![Vec3::zeros(); n].into_boxed_slice())
    }
}
