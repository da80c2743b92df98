//! The particle-level yield of the bond ensemble (`yield_ensemble`, an
//! sphc extension of manual §3.7–3.8; docs/strength.md "The ensemble's
//! flow stress, and large strain").
//!
//! The manual's rule yields every pair on its own at |τ| = c_d Y. The bond
//! ensemble of a particle is then a von Mises solid only at small plastic
//! strain: beyond ε̄ ≈ 0.1 the neutral direction of the pair strains moves
//! through the reference lattice and the stretched bonds carry their yield
//! stress on longer levers (the lattice test: 0.90 Y at ε̄ = 0.3 and 1.59 Y
//! at 1.0 in uniaxial stress). With `yield_ensemble` a particle's bonds
//! yield together, as the continuum's radial return (Wilkins 1964; Simo &
//! Hughes, Computational Inelasticity, §3.3) does on the stress tensor:
//!
//! 1. Every bond's elastic trial τ_b = c_b k G (e_b − ε_p,b) (no per-pair
//!    yield).
//! 2. Particle i's stress, the virial of its bonds' forces per unit volume,
//!    normalised by the kernel sum (exact for a homogeneous field at a free
//!    surface too, the lattice factors making the fourth moment isotropic):
//!    σ_i = d Σ_b w_b (r_b/r0_b) τ_b n_b⊗n_b / Σ_b w_b, w_b = V_j r0 |W'(r0, h̄)|,
//!    with the current direction n_b and lever r_b. Its in-plane part is the
//!    in-plane part of the 3D deviator; the rest is completed (`complete`):
//!    3D the deviator of σ_i, 2D Cartesian σ_zz = −(σ_xx + σ_yy), 1D
//!    σ_yy = σ_zz = −σ_xx/2, 2D cylindrical σ_θθ = the ring's hoop trial
//!    S_θθ. σ_vm = √(3/2 σ′:σ′).
//! 3. The particle's equivalent plastic strain ε̄_i is the mean committed
//!    `yield_state` of its bonds, its rate the von Mises equivalent
//!    √(2/3 D′:D′) of the bonds' rate tensor: with ṡ_b = n_b·v_ij/r_b and
//!    the isotropic fourth moment, X = d(d+2) Σ w c ṡ n⊗n / Σ w c equals
//!    2D + tr D I, so D = (X − tr X/(d+2) I)/2 (D_θθ = v_r/R̃ in RZ). Y_i
//!    is the bonds' law (the w-weighted mean over the bonds whose law
//!    yields, each with its Weibull strength factor) at (ε̄_i, ε̇_i, T_i).
//! 4. f_i = min(1, Y_i/σ_vm,i). The plastic strain is work-conjugate:
//!    the return dissipates f(1 − f) W per unit volume, W = σ_trial:ε_el,trial
//!    (the bonds' d Σ w (r/r0) τ_b (e_b − ε_p,b)/Σ w, plus S_θθ²/(2G) of
//!    the ring in RZ), so Δε̄_i = (1 − f_i) W/σ_vm,i, that work over Y_i.
//!    On an isotropic set W = σ_vm²/(3G) and this is the continuum's
//!    (σ_vm − Y)/(3G); on a lattice distorted by the flow the ensemble's
//!    shear stiffness is not 3G and the work form follows it.
//! 5. A bond takes f_ij = min(f_i, f_j) (symmetric in i and j, so its force
//!    is still one central number for both ends: momentum and angular
//!    momentum stay exact); τ_b = f_ij τ_b, its plastic offset takes the
//!    rest, ε_p,b += (1 − f_ij)(e_b − ε_p,b), and its `yield_state` the
//!    increment Δε̄ of the end whose factor it took. In RZ the ring's hoop
//!    trial is scaled by f_i and ε_p,θ += (1 − f_i) S_θθ/(2G).
//!
//! For a homogeneous deformation every particle has the same f, and the
//! particle's stress lands on the von Mises surface exactly; unloading runs
//! down the elastic line of every bond, and reverse yield comes after a
//! stress change of 2Y (§3.7's Bauschinger rule, that of von Mises with
//! isotropic hardening). The elastic calibration ((d + 2) G, β_d, c_b) is
//! not touched: below yield the bonds are those of the manual's rule.

use nalgebra::Matrix3;
use rayon::prelude::*;

use super::{BondOut, FlawKind, Strength, View};
use crate::bonds::BondStore;
use crate::fields::MIN_CHUNK;
use crate::kernel::{Kernel, KernelChoice};
use crate::parallel::Split;

/// The components of a particle's deviator that its in-plane bonds do not
/// carry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Third {
    /// Cartesian: tracelessness (3D: the deviator of the tensor).
    Traceless,
    /// 2D cylindrical: the θθ component (the ring's hoop value).
    Hoop(f64),
}

/// The 3D deviator of a particle tensor whose first `dim` rows and
/// columns are the in-plane part of a deviator (module header, item 2).
pub fn complete(dim: usize, m: &Matrix3<f64>, third: Third) -> Matrix3<f64> {
    let mut out = Matrix3::zeros();
    for a in 0..dim {
        for b in 0..dim {
            out[(a, b)] = m[(a, b)];
        }
    }
    match (dim, third) {
        (3, _) => out - Matrix3::identity() * (out.trace() / 3.0),
        (_, Third::Hoop(x)) => {
            out[(2, 2)] = x;
            out
        }
        (2, Third::Traceless) => {
            out[(2, 2)] = -(out[(0, 0)] + out[(1, 1)]);
            out
        }
        _ => {
            out[(1, 1)] = -0.5 * out[(0, 0)];
            out[(2, 2)] = -0.5 * out[(0, 0)];
            out
        }
    }
}

/// √(3/2 s:s) of a deviator s.
pub fn von_mises(s: &Matrix3<f64>) -> f64 {
    (1.5 * s.component_mul(s).sum()).sqrt()
}

/// The full rate tensor of a particle from X = d(d+2) Σ w c ṡ n⊗n / Σ w c
/// (in-plane) and the out-of-plane diagonal `third` (RZ: v_r/R̃; 0 in
/// Cartesian 2D; both 0 in 1D): D = (X − tr X/(d+2) I)/2 in plane.
pub fn rate_tensor(dim: usize, x: &Matrix3<f64>, third: f64) -> Matrix3<f64> {
    let tr: f64 = (0..dim).map(|a| x[(a, a)]).sum();
    let mut d = Matrix3::zeros();
    for a in 0..dim {
        for b in 0..dim {
            let iso = if a == b { tr / (dim as f64 + 2.0) } else { 0.0 };
            d[(a, b)] = 0.5 * (x[(a, b)] - iso);
        }
    }
    if dim == 2 {
        d[(2, 2)] = third;
    }
    d
}

/// The von Mises equivalent rate √(2/3 D′:D′) of a rate tensor.
pub fn equivalent_rate(d: &Matrix3<f64>) -> f64 {
    let dev = d - Matrix3::identity() * (d.trace() / 3.0);
    (2.0 / 3.0 * dev.component_mul(&dev).sum()).sqrt()
}

/// One particle's yield: its factor f_i and plastic increment Δε̄_i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Yielding {
    pub f: f64,
    pub dbar: f64,
}

impl Yielding {
    const ELASTIC: Yielding = Yielding { f: 1.0, dbar: 0.0 };
}

/// The radial return of a particle with trial stress σ_vm against Y
/// (item 4): `work` = σ_trial:ε_el,trial, the trial's elastic strain
/// energy density times 2 (`pair_work`), so that Δε̄ = (1 − f) work/σ_vm
/// is the plastic work of the return over Y.
pub fn radial_return(vm: f64, y: f64, work: f64) -> Yielding {
    if vm > y && vm > 0.0 {
        let f = y / vm;
        Yielding {
            f,
            dbar: (1.0 - f) * work / vm,
        }
    } else {
        Yielding::ELASTIC
    }
}

impl Strength {
    /// Particle i's yield from its bonds' elastic trials `outs` (module
    /// header, items 2–4); `hoop` the ring's (S_θθ trial, v_r/R̃) in RZ.
    fn particle_yield(
        &self,
        i: usize,
        v: &View,
        bonds: &BondStore,
        outs: &[BondOut],
        kernel: &KernelChoice,
        hoop: Option<(f64, f64)>,
    ) -> Yielding {
        let st = bonds.state();
        let broken = st.fracture.as_ref().map(|g| &g.broken[..]);
        let stiff = st.vsp.as_ref().map(|g| &g.stiff[..]);
        let plast = st.plasticity.as_ref();
        let dim = self.dim;
        let (mut sig, mut x) = (Matrix3::zeros(), Matrix3::zeros());
        let (mut ws, mut wc, mut bar, mut nb, mut work) = (0.0, 0.0, 0.0, 0usize, 0.0);
        let mut used = Vec::with_capacity(bonds.of(i).len());
        for l in bonds.of(i) {
            let (j, b) = (l.other as usize, l.bond as usize);
            let Some(law) = self.law(v.region[i], v.region[j]) else {
                continue;
            };
            if broken.is_some_and(|f| f[b]) {
                continue;
            }
            let (xj, vj) = self.far(v, bonds, l);
            let dx = v.x[i] - xj;
            let r = dx.norm();
            let n = dx / r;
            let r0 = st.r0[b];
            let wb = v.m[j] / v.rho[j] * r0 * kernel.dw(r0, 0.5 * (v.h[i] + v.h[j])).abs();
            let c = stiff.map_or(1.0, |s| s[b]);
            let nn = n * n.transpose();
            sig += (wb * (r / r0) * outs[b].tau) * nn;
            work += wb * (r / r0) * outs[b].tau * (outs[b].e - outs[b].state.eps_p);
            x += (wb * c * n.dot(&(v.v[i] - vj)) / r) * nn;
            ws += wb;
            wc += wb * c;
            if let Some(p) = plast {
                bar += p.yield_state[b];
                nb += 1;
            }
            if law.flow.model.yields() {
                used.push((wb, law, self.pair_flaw(v, i, j, FlawKind::Strength)));
            }
        }
        if used.is_empty() || ws <= 0.0 {
            return Yielding::ELASTIC;
        }
        let d = dim as f64;
        let (third, rate_third) = match hoop {
            Some((s, vr)) => (Third::Hoop(s), vr),
            None => (Third::Traceless, 0.0),
        };
        let vm = von_mises(&complete(dim, &(sig * (d / ws)), third));
        let rate = equivalent_rate(&rate_tensor(dim, &(x * (d * (d + 2.0) / wc)), rate_third));
        let eps_bar = if nb > 0 { bar / nb as f64 } else { 0.0 };
        let (mut y, mut g, mut wy) = (0.0, 0.0, 0.0);
        for (wb, law, flaw) in used {
            let flow = if flaw == 1.0 {
                law.flow
            } else {
                super::fracture::scale_strength(&law.flow, flaw)
            };
            y += wb * flow.flow_stress(eps_bar, rate, v.t[i]);
            g += wb * law.g;
            wy += wb;
        }
        let hoop_work = hoop.map_or(0.0, |(s, _)| s * s * wy / (2.0 * g));
        radial_return(vm, y / wy, work * (d / ws) + hoop_work)
    }

    /// Items 2–5 of the module header on the elastic trials of a bond pass
    /// (those of the rank's owned and halo bonds, `Share`; the others are
    /// defaults, τ = 0, left alone): the yield of each particle of `share`
    /// (whose bonds are all among them), gathered, then every bond's
    /// stress, force, work and state scaled by f_ij. `hoop` per particle in
    /// RZ (S_θθ trial, v_r/R̃). Returns every particle's yield.
    pub(super) fn ensemble_return(
        &self,
        v: &View,
        bonds: &BondStore,
        outs: &mut [BondOut],
        kernel: &KernelChoice,
        hoop: Option<&[(f64, f64)]>,
        share: &Split,
    ) -> Vec<Yielding> {
        let mine: Vec<Yielding> = share
            .mine()
            .into_par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|i| self.particle_yield(i, v, bonds, outs, kernel, hoop.map(|h| h[i])))
            .collect();
        let yields = share.gather(mine);
        outs.par_iter_mut()
            .with_min_len(MIN_CHUNK)
            .enumerate()
            .for_each(|(b, o)| {
                let (lo, hi) = (bonds.ends(b).0 as usize, bonds.ends(b).1 as usize);
                let (a, c) = (yields[lo], yields[hi]);
                let end = if c.f < a.f { c } else { a };
                let yields_here = self
                    .law(v.region[lo], v.region[hi])
                    .is_some_and(|l| l.flow.model.yields());
                if end.f < 1.0 && o.tau != 0.0 && yields_here {
                    o.tau *= end.f;
                    o.force.f *= end.f;
                    o.force.q *= end.f;
                    o.state.eps_p += (1.0 - end.f) * (o.e - o.state.eps_p);
                    o.state.eps_bar += end.dbar;
                }
            });
        yields
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off of a few operations on numbers of order 1.
    const ROUNDOFF: f64 = 1e-12;

    /// Uniaxial stress σ_zz = −Y is σ_vm = Y in every completion; the rate
    /// of an isochoric axisymmetric flow is its axial rate.
    #[test]
    fn completion_and_rates_of_uniaxial_stress() {
        let y = 1.0;
        // the deviator of uniaxial stress along the last in-plane axis
        let s3 = Matrix3::from_diagonal(&nalgebra::Vector3::new(y / 3.0, y / 3.0, -2.0 * y / 3.0));
        assert!((von_mises(&complete(3, &s3, Third::Traceless)) - y).abs() < ROUNDOFF);
        // RZ: (r, z) in plane, θ completed by the hoop value y/3
        let s2 = Matrix3::from_diagonal(&nalgebra::Vector3::new(y / 3.0, -2.0 * y / 3.0, 0.0));
        assert!((von_mises(&complete(2, &s2, Third::Hoop(y / 3.0))) - y).abs() < ROUNDOFF);
        // 1D: uniaxial strain's deviator 2Y/3 along x
        let s1 = Matrix3::from_diagonal(&nalgebra::Vector3::new(2.0 * y / 3.0, 0.0, 0.0));
        assert!((von_mises(&complete(1, &s1, Third::Traceless)) - y).abs() < ROUNDOFF);
        // D = diag(½, ½, −1): X = 2D + tr D I = 2D
        let d = Matrix3::from_diagonal(&nalgebra::Vector3::new(0.5, 0.5, -1.0));
        let back = rate_tensor(3, &(2.0 * d), 0.0);
        assert!((back - d).norm() < ROUNDOFF);
        assert!((equivalent_rate(&d) - 1.0).abs() < ROUNDOFF);
        // RZ: D_rr = ½, D_zz = −1 in plane (X = 2D + tr₂D I₂), D_θθ = ½
        let x2 = Matrix3::from_diagonal(&nalgebra::Vector3::new(0.5, -2.5, 0.0));
        let rz = rate_tensor(2, &x2, 0.5);
        let want = Matrix3::from_diagonal(&nalgebra::Vector3::new(0.5, -1.0, 0.5));
        assert!((rz - want).norm() < ROUNDOFF, "{rz}");
    }

    #[test]
    fn radial_return_lands_on_the_surface() {
        // isotropic: work = σ_vm²/(3G), so Δε̄ = (σ_vm − Y)/(3G)
        let (vm, y, g) = (3.0, 2.0, 10.0);
        let r = radial_return(vm, y, vm * vm / (3.0 * g));
        assert!((r.f * vm - y).abs() < ROUNDOFF);
        assert!((r.dbar - (vm - y) / (3.0 * g)).abs() < ROUNDOFF);
        assert_eq!(radial_return(1.0, 2.0, 10.0), Yielding::ELASTIC);
    }
}
