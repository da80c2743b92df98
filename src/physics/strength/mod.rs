//! The VSP strength family (manual §1.2 eq. 6 "Virtual Stress Point",
//! §3.7 strength of materials, §3.8 yielding, §3.9 strain rate, §3.10
//! temperature softening): deviatoric stress carried by persistent bonds
//! between particles, one virtual stress point per bond, the force along
//! the line of centres (so angular momentum is conserved to round-off).
//!
//! Rooms: `model.rs` (the strength laws as flow-stress functions), `pair.rs`
//! (the pure pair mechanics: strain, stress with return to the yield
//! surface, force and work; the calibration), this file (the family: which
//! pairs are bonded, the three passes of an evaluation, the dump
//! diagnostics). docs/strength.md derives and measures the calibration.
//!
//! # The neighbour set and the reference separation
//! The manual says both "only the nearest neighbours" (§1.2) and "all
//! neighbours, up to 80" (§3.7). We bond **every pair of real particles
//! within the kernel support at setup** (|x_i − x_j| < 2 h̄, the pair rule
//! of the neighbour lists; `BondRule::All`), after the initialisation, with
//! the setup separation as the bond's reference r0 (bond field `r0`).
//! Pairs whose region pair has no strength law are not bonded. A bond's force is weighted by the kernel
//! gradient at its reference separation, W'(r0, h̄), the weight its
//! calibration uses: a bond is a spring of the reference lattice, so it
//! keeps carrying when a large deformation stretches it beyond the kernel
//! support (only fracture ends it). With W'(r, h̄) at the current separation
//! the bonds of a body at h_inp = 1 lost their force at 40 % (diagonal) to
//! 100 % stretch and the §4.3 tennis ball broke up instead of bouncing
//! (docs/strength.md).
//!
//! # Mirror bonds (symmetry planes and reflecting walls)
//! A plane boundary whose image is a mirror (`reflect`, `symmetry`; the
//! boundary kind's `mirror_plane`) stands for material continued by
//! symmetry: the mirror image of the body. The particles within the kernel
//! support of their neighbours' images are bonded to them at setup as to
//! any neighbour, so a particle next to the plane has its full set of
//! bonds (without them it is a free surface for the deviatoric stress: the
//! ghosts carry only the pressure). A mirror bond joins i to T x_j, T the
//! composition of the reflections in its image mask (planes on distinct
//! axes, which commute, so T² = 1): the bond (i, T j) and the bond (j, T i)
//! have the same length at all times, are one physical pair seen from its
//! two ends and share one stored state (`bonds/`: `lo ≤ hi`, a particle may
//! be bonded to its own image). Its strain, rate, force and work are those
//! of an ordinary bond with the far end's position and velocity imaged:
//! i gets m_j f n, n = (x_i − T x_j)/r, and j gets m_i f n' with
//! n' = (x_j − T x_i)/r; both ends lose m q of energy with
//! q ∝ n·(v_i − T v_j), so the pair's work is exactly the internal energy
//! it makes, and the wall does none (T keeps the tangential velocity:
//! sliding along a frictionless wall is free). Periodic boundaries are not
//! mirrors (a translation is not an involution): no bonds through them.
//! A frictionless wall is the same mirror condition as a symmetry plane
//! (the image keeps the tangential velocity): a body bonded to a wall at
//! setup is held by it in tension as by a symmetry plane and cannot leave
//! it; a body that reaches a wall later is not bonded to it (bonds are made
//! at setup) and rebounds. (A contact rule, a wall bond acting only while
//! compressed, was tried: it flickered on and off in a wave along the wall
//! and a 4 × 4 section ran 5.7 % slow.)
//!
//! # One evaluation: three passes, gathered per particle in index order
//! 1. Dilatation θ_i = d·Σ_b w_b s_b / Σ_b w_b over i's bonds, with
//!    s_b = ln(r/r0) and w_b = V_j r0 |W'(r0, h̄)|. For a homogeneous strain
//!    ε the weights' second moment is isotropic (Σ w n⊗n ∝ I; a flat free
//!    surface keeps this, as n⊗n is even in n), so θ_i = tr ε, the
//!    volumetric strain "given by the change in density at the particle"
//!    (§1.2) measured by the bonds themselves, as LPS peridynamics does.
//! 2. Per bond (parallel over bond ids): the pair stress τ from the
//!    committed bond state (`pair::pair_stress`), the force and work
//!    factors, and the bond's trial state.
//! 3. Per particle (parallel over particles, each gathering over its links
//!    sorted by the other end): dv_i += m_j f n_ij, de_i −= m_j q.
//!
//! Nothing is scattered, so the result is the same for any thread count.
//!
//! # Ranks (docs/mpi.md)
//! An MPI run shares the three passes ([`Share`]): passes 1 and 3 (and the
//! ensemble's yields) by the neighbour lists' share of the particles, so
//! the rows join the rank's pair rows; pass 2 by the owner of each bond's
//! lower end (the canonical order is sorted by it, so a rank's bonds are
//! consecutive ids), and the halo bonds — from a lower rank's particle to
//! one of the rank's — by both ranks (the same closure, the same bits:
//! the rows need their forces; a bond's output is 8 words, more than its
//! recomputation costs where ranks meet). θ, the yields and the owned
//! bonds' trial state (`eps_p`, `yield_state`, `broken`, the groups that
//! are on) are gathered in index order, bit for bit, so every rank builds
//! the serial trial.
//!
//! # Where strength acts
//! A bond carries stress when its region pair has a law: within a region
//! the region's `strength_model` (else the global one), between two regions
//! the global `strength_model` with the two materials' constants averaged
//! and tension scaled by the slip multiplier (§3.7: `slip_regions`, a
//! region's `slip` replacing it for that region's edges, the mean of two
//! local values). A pair with an end at or above the melting phase carries
//! nothing (a liquid or gas has no strength).
//!
//! # Fracture (§3.11) and flaws (§3.12)
//! `fracture.rs` holds the pure parts: a bond of a fracturing region pair
//! (`Strength::fracture`) whose elongation exceeds Em (times the weaker end's
//! `weibull` factor) is flagged broken in the trial; a committed broken bond
//! carries no deviatoric force and drops out of θ. `weibull2` scales the
//! pair's Sy and St. The fragments of the output are also computed there.
//!
//! Code names → symbols: `theta` θ, `cal.k` k_d, `cal.beta` β_d,
//! `cal.yield_factor` c_d, `law.g` G (the manual's Sm), `law.tension` the
//! slip multiplier.

pub mod calibrate;
pub mod debris;
pub mod ensemble;
pub mod fracture;
pub mod model;
pub mod pair;
pub mod rz;

use rayon::prelude::*;

use crate::bonds::{BondGroups, BondStore, BondTrial, BondsError};
use crate::eos::Phase;
use crate::fields::MIN_CHUNK;
use crate::kernel::{Kernel, KernelChoice};
use crate::parallel::Split;
use crate::particles::Vec3;

pub use fracture::{FlawKind, Weibull};
pub use model::{FlowLaw, JcParams, Model};
pub use pair::{Calibration, PairLaw, PairState, PairStrain};

/// The phase code of a particle with at least `dim` broken bonds (§3.11, −10).
pub const FRACTURED_PHASE: i32 = Phase::Fractured as i32;

/// The strength family of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Strength {
    pub dim: usize,
    pub cal: Calibration,
    pub n_regions: usize,
    /// The law of the bonds between regions a and b at `a * n_regions + b`
    /// (symmetric); None: no strength between them.
    pub laws: Vec<Option<PairLaw>>,
    /// Per region: the largest G of its laws (the step limit).
    pub g_max: Vec<f64>,
    /// Some law yields: the bonds carry the plasticity group.
    pub plastic: bool,
    /// The quiet-start correction decays with plastic strain (§2.6:
    /// `quiet_decay`, and some law yields).
    pub quiet_decay: bool,
    /// Some law has a strain-rate factor / a softening factor (dump columns).
    pub rate_on: bool,
    pub temp_on: bool,
    /// Per region pair (indexed as `laws`): its bonds fracture (§3.11:
    /// within a region its `fracture`, else the global one; between regions
    /// the global one). Empty: no fracture anywhere (no `broken` flags, no
    /// cost).
    pub fracture: Vec<bool>,
    /// Per region: its Weibull flaws (§3.12). Empty when no region has any.
    pub flaws: Vec<Option<Weibull>>,
    /// The run's `seed` (the flaw draw).
    pub seed: i64,
    /// Per boundary (in boundary order, the bits of a bond's image mask):
    /// its mirror plane (axis, coordinate), None if it is not a mirror.
    /// Empty: no mirror bonds.
    pub mirrors: Vec<Option<(usize, f64)>>,
    /// The bonds of a particle yield together (`yield_ensemble`,
    /// `ensemble.rs`) instead of each pair on its own (§3.8).
    pub ensemble: bool,
}

/// How one strength evaluation is shared among the ranks (module header):
/// the per-particle passes by `particles`; the stress points by `bonds`,
/// the bonds whose lower end is one of the rank's particles (its owned
/// bonds, whose trial state it gives the others), and the rank's `halo`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Share {
    pub particles: Split,
    pub bonds: Split,
    /// The ids of the bonds from a particle of a lower rank to one of this
    /// rank's, increasing: evaluated here too, by the same closure as by
    /// their owner, since this rank's rows need their forces.
    pub halo: Vec<usize>,
}

impl Share {
    /// The share that follows the particles' `particles` (the rows' split).
    pub fn of(particles: &Split, bonds: &BondStore) -> Share {
        let mine = particles.mine();
        let mut halo: Vec<usize> = mine
            .clone()
            .flat_map(|i| bonds.of(i).iter())
            .filter(|l| (l.other as usize) < mine.start)
            .map(|l| l.bond as usize)
            .collect();
        halo.sort_unstable();
        Share {
            particles: particles.clone(),
            bonds: particles.map_bounds(|b| bonds.owned_from(b)),
            halo,
        }
    }

    /// Every particle and bond on this rank, no gather (the dump
    /// diagnostics, which every rank computes whole; tests).
    pub fn whole(bonds: &BondStore) -> Share {
        Share::of(&Split::whole(bonds.n()), bonds)
    }
}

/// The particle state a strength pass reads (reals only).
#[derive(Clone, Copy)]
pub struct View<'a> {
    pub x: &'a [Vec3],
    pub v: &'a [Vec3],
    pub h: &'a [f64],
    pub m: &'a [f64],
    pub region: &'a [u32],
    pub rho: &'a [f64],
    pub t: &'a [f64],
    pub phase: &'a [i32],
    /// Weibull flaw factors (§3.12); empty when no region has flaws.
    pub flaw: &'a [f64],
}

/// What a bond's virtual stress point computed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BondOut {
    pub force: pair::PairForce,
    pub tau: f64,
    /// Deviatoric pair strain s − βθ.
    pub e: f64,
    pub state: PairState,
    /// The strain-rate factor minus 1 (0 when off or no law).
    pub rate_term: f64,
    /// The bond is broken in the trial: committed broken, or its elongation
    /// exceeds its Em now (§3.11).
    pub broken: bool,
}

/// One particle's strength terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrengthRow {
    pub dv: Vec3,
    pub de: f64,
    /// Step limit h/√(c² + 4G/(3ρ)), s.
    pub dt: f64,
    /// The particle's permanent distortion: the largest |ε_p| (plastic
    /// pair strain, trial of this state) over its intact bonds; what the
    /// quiet-start correction decays with (§2.6).
    pub eps: f64,
}

/// Per-particle dump diagnostics (§3.7–3.10).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Diagnostics {
    /// Largest |s − βθ| over the particle's bonds.
    pub eps: Vec<f64>,
    /// Largest |τ|, dyn/cm².
    pub stress: Vec<f64>,
    /// Mean |eps_p| over its bonds.
    pub eps_yield: Vec<f64>,
    /// Mean strain-rate correction (factor − 1) over its bonds.
    pub strain_rate: Vec<f64>,
    /// The softening factor 1 − T*ᵐ at the particle's temperature.
    pub temp_var: Vec<f64>,
    /// Broken bonds per particle (§3.11); empty without fracture.
    pub nfrac: Vec<u32>,
}

impl Strength {
    /// The image of a point and a velocity through the mirror planes of
    /// `mask` (bits without a mirror plane are skipped; 0: themselves).
    #[inline]
    pub fn image(&self, mask: u8, x: Vec3, v: Vec3) -> (Vec3, Vec3) {
        let (mut x, mut v) = (x, v);
        if mask != 0 {
            for (k, m) in self.mirrors.iter().enumerate() {
                if let (true, Some((a, at))) = (mask & (1 << k) != 0, m) {
                    x[*a] = 2.0 * at - x[*a];
                    v[*a] = -v[*a];
                }
            }
        }
        (x, v)
    }

    /// The far end of link `l` of particle i as i sees it: position and
    /// velocity of the other particle, imaged through the bond's mirrors.
    #[inline]
    fn far(&self, v: &View, bonds: &BondStore, l: &crate::bonds::Link) -> (Vec3, Vec3) {
        let j = l.other as usize;
        self.image(bonds.image(l.bond as usize), v.x[j], v.v[j])
    }

    /// The image masks a mirror bond may have: the non-empty sets of mirror
    /// planes on distinct axes (their compositions are involutions), in
    /// increasing order.
    fn image_masks(&self) -> Vec<u8> {
        let n = self.mirrors.len().min(8);
        (1..(1u16 << n))
            .map(|m| m as u8)
            .filter(|&m| {
                let mut axes = [false; 3];
                (0..n)
                    .filter(|k| m & (1 << k) != 0)
                    .all(|k| match self.mirrors[k] {
                        Some((a, _)) if !axes[a] => {
                            axes[a] = true;
                            true
                        }
                        _ => false,
                    })
            })
            .collect()
    }

    /// The mirror bonds at setup (module header): every (i, j, mask), i ≤ j,
    /// with |x_i − T x_j| < support·h̄ and a law between their regions, with
    /// that separation as r0. Only particles within support·h_max of each
    /// plane of the mask can be bonded through it.
    fn mirror_pairs(&self, view: &View, support: f64) -> Vec<(u32, u32, u8, f64)> {
        let n = view.x.len();
        let h_max = view.h.iter().copied().fold(0.0, f64::max);
        let reach = support * h_max;
        let mut out = Vec::new();
        for mask in self.image_masks() {
            let near: Vec<usize> = (0..n)
                .filter(|&i| {
                    self.mirrors.iter().enumerate().all(|(k, m)| match m {
                        Some((a, at)) if mask & (1 << k) != 0 => (view.x[i][*a] - at).abs() < reach,
                        _ => true,
                    })
                })
                .collect();
            for (p, &i) in near.iter().enumerate() {
                for &j in &near[p..] {
                    if self.law(view.region[i], view.region[j]).is_none() {
                        continue;
                    }
                    let (xj, _) = self.image(mask, view.x[j], view.v[j]);
                    let r = (view.x[i] - xj).norm();
                    if r < support * 0.5 * (view.h[i] + view.h[j]) && r > 0.0 {
                        out.push((i as u32, j as u32, mask, r));
                    }
                }
            }
        }
        out
    }

    /// The law of the bonds between regions a and b.
    #[inline]
    pub fn law(&self, a: u32, b: u32) -> Option<&PairLaw> {
        self.laws[a as usize * self.n_regions + b as usize].as_ref()
    }

    /// The bond groups a run of this family carries.
    pub fn bond_groups(&self) -> BondGroups {
        BondGroups {
            plasticity: self.plastic,
            vsp: true,
            fracture: self.fracture_on(),
        }
    }

    /// Some bond can fracture (§3.11).
    pub fn fracture_on(&self) -> bool {
        self.fracture.iter().any(|&f| f)
    }

    /// The bonds between regions a and b fracture.
    #[inline]
    fn fractures(&self, a: u32, b: u32) -> bool {
        !self.fracture.is_empty() && self.fracture[a as usize * self.n_regions + b as usize]
    }

    /// Particle i's factor of `kind` (1 unless its region's flaws are of
    /// that kind).
    #[inline]
    fn flaw_of(&self, v: &View, i: usize, kind: FlawKind) -> f64 {
        match self.flaws.get(v.region[i] as usize) {
            Some(Some(w)) if w.kind == kind && !v.flaw.is_empty() => v.flaw[i],
            _ => 1.0,
        }
    }

    /// A bond's factor of `kind`: the smaller of its ends' (weakest flaw).
    #[inline]
    fn pair_flaw(&self, v: &View, i: usize, j: usize, kind: FlawKind) -> f64 {
        if self.flaws.is_empty() {
            1.0
        } else {
            self.flaw_of(v, i, kind).min(self.flaw_of(v, j, kind))
        }
    }

    /// The flaw factor of every particle (§3.12), from the run's `seed` and
    /// the particle numbers; 1 in regions without flaws. Empty when no
    /// region has flaws.
    pub fn draw_flaws(&self, seed: i64, region: &[u32], pnum: &[u64]) -> Vec<f64> {
        if self.flaws.is_empty() {
            return Vec::new();
        }
        region
            .iter()
            .zip(pnum)
            .map(|(&r, &q)| match &self.flaws[r as usize] {
                Some(w) => fracture::flaw_factor(seed, q, w),
                None => 1.0,
            })
            .collect()
    }

    /// The bonds at setup: every pair of real particles within the kernel
    /// support whose region pair has a law, r0 their current separation.
    pub fn build_bonds(&self, view: &View, kernel: &KernelChoice) -> Result<BondStore, BondsError> {
        use crate::tree::{neighbour_lists, Tree};
        let n = view.x.len();
        let tree = Tree::build(view.x, view.h, self.dim);
        let nl = neighbour_lists(&tree, view.x, view.h, n, kernel.support());
        let mut pairs = Vec::new();
        for i in 0..n {
            for j in nl.of(i) {
                let j = j as usize;
                if j > i && j < n && self.law(view.region[i], view.region[j]).is_some() {
                    pairs.push((i as u32, j as u32));
                }
            }
        }
        let mut store = if self.mirrors.iter().any(|m| m.is_some()) {
            let mut all: Vec<(u32, u32, u8, f64)> = pairs
                .iter()
                .map(|&(i, j)| (i, j, 0, (view.x[i as usize] - view.x[j as usize]).norm()))
                .collect();
            all.extend(self.mirror_pairs(view, kernel.support()));
            BondStore::from_image_pairs(n, &all, self.bond_groups())?
        } else {
            BondStore::from_pairs(n, &pairs, view.x, self.bond_groups())?
        };
        self.calibrate(view, &mut store, kernel);
        Ok(store)
    }

    /// Set every bond's lattice factor (`calibrate.rs`) from the current
    /// (reference) configuration: the mean of its two ends' factors.
    fn calibrate(&self, v: &View, store: &mut BondStore, kernel: &KernelChoice) {
        let r0 = store.state().r0.clone();
        let per_end: Vec<Vec<f64>> = (0..v.x.len())
            .into_par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|i| {
                let links = store.of(i);
                let mut w = Vec::with_capacity(links.len());
                let mut n = Vec::with_capacity(links.len());
                for l in links {
                    let j = l.other as usize;
                    let b0 = r0[l.bond as usize];
                    let hb = 0.5 * (v.h[i] + v.h[j]);
                    w.push(v.m[j] / v.rho[j] * b0 * kernel.dw(b0, hb).abs());
                    n.push((v.x[i] - self.far(v, store, l).0) / b0);
                }
                calibrate::factors(self.dim, &w, &n)
            })
            .collect();
        let mut stiff = vec![0.0; store.len()];
        for (i, cs) in per_end.iter().enumerate() {
            for (l, c) in store.of(i).iter().zip(cs) {
                // a bond to i's own image has i at both ends (one link)
                let share = if l.other as usize == i { 1.0 } else { 0.5 };
                stiff[l.bond as usize] += share * c;
            }
        }
        if let Some(g) = store.state_mut().vsp.as_mut() {
            g.stiff = stiff;
        }
    }

    /// Pass 1: the dilatation θ_i of every particle from its bonds (each
    /// rank its `share`, then gathered).
    fn dilatation(
        &self,
        v: &View,
        bonds: &BondStore,
        kernel: &KernelChoice,
        share: &Split,
    ) -> Vec<f64> {
        let r0 = &bonds.state().r0;
        let broken = bonds.state().fracture.as_ref().map(|g| &g.broken[..]);
        let d = self.dim as f64;
        let mine = share
            .mine()
            .into_par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|i| {
                let (mut ws, mut w) = (0.0, 0.0);
                for l in bonds.of(i) {
                    let j = l.other as usize;
                    if self.law(v.region[i], v.region[j]).is_none()
                        || broken.is_some_and(|f| f[l.bond as usize])
                    {
                        continue;
                    }
                    let b0 = r0[l.bond as usize];
                    let hb = 0.5 * (v.h[i] + v.h[j]);
                    let wb = v.m[j] / v.rho[j] * b0 * kernel.dw(b0, hb).abs();
                    let r = (v.x[i] - self.far(v, bonds, l).0).norm();
                    ws += wb * (r / b0).ln();
                    w += wb;
                }
                if w > 0.0 {
                    d * ws / w
                } else {
                    0.0
                }
            })
            .collect();
        share.gather(mine)
    }

    /// Pass 2: the stress points of the bonds `ids` from the committed state.
    fn bond_pass(
        &self,
        v: &View,
        bonds: &BondStore,
        theta: &[f64],
        kernel: &KernelChoice,
        ids: std::ops::Range<usize>,
    ) -> Vec<BondOut> {
        ids.into_par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|b| self.stress_point(v, bonds, theta, kernel, b))
            .collect()
    }

    /// The stress point of bond `b` from the committed state.
    fn stress_point(
        &self,
        v: &View,
        bonds: &BondStore,
        theta: &[f64],
        kernel: &KernelChoice,
        b: usize,
    ) -> BondOut {
        let st = bonds.state();
        let plast = st.plasticity.as_ref();
        let stiff = st.vsp.as_ref().map(|g| &g.stiff[..]);
        let broken = st.fracture.as_ref().map(|g| &g.broken[..]);
        let melt = Phase::Melting.code();
        let (lo, hi) = bonds.ends(b);
        let (i, j) = (lo as usize, hi as usize);
        let state = plast
            .map(|p| PairState {
                eps_p: p.eps_p[b],
                eps_bar: p.yield_state[b],
            })
            .unwrap_or_default();
        let Some(law) = self.law(v.region[i], v.region[j]) else {
            return BondOut {
                state,
                ..Default::default()
            };
        };
        let (xj, vj) = self.image(bonds.image(b), v.x[j], v.v[j]);
        let dx = v.x[i] - xj;
        let r = dx.norm();
        let n = dx / r;
        let vij = v.v[i] - vj;
        let strain = PairStrain {
            s: (r / st.r0[b]).ln(),
            theta: 0.5 * (theta[i] + theta[j]),
            rate: (n.dot(&vij) / r).abs(),
            t: 0.5 * (v.t[i] + v.t[j]),
        };
        let e = strain.s - self.cal.beta * strain.theta;
        let was_broken = broken.is_some_and(|f| f[b]);
        if was_broken || v.phase[i] >= melt || v.phase[j] >= melt {
            // a broken bond (§3.11) or a fluid end: no deviatoric force
            return BondOut {
                e,
                state,
                broken: was_broken,
                ..Default::default()
            };
        }
        let c = stiff.map_or(1.0, |c| c[b]);
        let scaled;
        let f = self.pair_flaw(v, i, j, FlawKind::Strength);
        let law = if f == 1.0 {
            law
        } else {
            scaled = PairLaw {
                flow: fracture::scale_strength(&law.flow, f),
                ..*law
            };
            &scaled
        };
        let out = if self.ensemble {
            pair::pair_elastic(&self.cal, law, c, state, &strain)
        } else {
            pair::pair_stress(&self.cal, law, c, state, &strain)
        };
        let breaks = self.fractures(v.region[i], v.region[j])
            && fracture::bond_breaks(
                r,
                st.r0[b],
                law.flow.em * self.pair_flaw(v, i, j, FlawKind::Strain),
            );
        let dw = kernel.dw(st.r0[b], 0.5 * (v.h[i] + v.h[j]));
        BondOut {
            force: pair::pair_force(out.tau, v.rho[i], v.rho[j], dw, &n, &vij),
            tau: out.tau,
            e,
            state: out.state,
            rate_term: if law.flow.model.yields() {
                law.flow.rate_factor(strain.rate) - 1.0
            } else {
                0.0
            },
            broken: breaks,
        }
    }

    /// The stress points this rank's rows need, by bond id (the others
    /// default): those of the bonds it owns and of its halo bonds
    /// ([`Share`]; both ranks of a halo bond evaluate it, with the same
    /// bits).
    fn shared_bond_pass(
        &self,
        v: &View,
        bonds: &BondStore,
        theta: &[f64],
        kernel: &KernelChoice,
        share: &Share,
    ) -> Vec<BondOut> {
        let owned = share.bonds.mine();
        if owned.len() == bonds.len() {
            return self.bond_pass(v, bonds, theta, kernel, owned);
        }
        let mut outs = vec![BondOut::default(); bonds.len()];
        outs[owned.clone()].copy_from_slice(&self.bond_pass(v, bonds, theta, kernel, owned));
        let halo: Vec<BondOut> = share
            .halo
            .par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|&b| self.stress_point(v, bonds, theta, kernel, b))
            .collect();
        for (&b, o) in share.halo.iter().zip(halo) {
            outs[b] = o;
        }
        outs
    }

    /// Pass 2 of a Cartesian run: the bond pass, and with `yield_ensemble`
    /// the particle-level return on its elastic trials.
    fn stress_points(
        &self,
        v: &View,
        bonds: &BondStore,
        theta: &[f64],
        kernel: &KernelChoice,
        share: &Share,
    ) -> Vec<BondOut> {
        let mut outs = self.shared_bond_pass(v, bonds, theta, kernel, share);
        if self.ensemble && self.plastic {
            self.ensemble_return(v, bonds, &mut outs, kernel, None, &share.particles);
        }
        outs
    }

    /// The bonds' trial state from one bond pass (None when no bond state
    /// can change: elastic laws without fracture); Cartesian and RZ alike.
    /// Each rank's owned bonds, gathered by bond id: the whole trial on
    /// every rank.
    fn bond_trial(&self, bonds: &BondStore, outs: &[BondOut], share: &Share) -> Option<BondTrial> {
        (self.plastic || self.fracture_on()).then(|| {
            let mut t = bonds.trial();
            let mine = &outs[share.bonds.mine()];
            if let Some(p) = t.plasticity.as_mut() {
                let states = share.bonds.gather(mine.iter().map(|o| o.state).collect());
                for (b, st) in states.iter().enumerate() {
                    p.eps_p[b] = st.eps_p;
                    p.yield_state[b] = st.eps_bar;
                }
            }
            if let Some(f) = t.fracture.as_mut() {
                f.broken = share.bonds.gather(mine.iter().map(|o| o.broken).collect());
            }
            t
        })
    }

    /// The strength terms of the particles of `share.particles.mine()`
    /// and the bonds' trial state, whole on every rank (None when no bond
    /// state can change: elastic laws only).
    pub fn evaluate(
        &self,
        v: &View,
        cs: &[f64],
        bonds: &BondStore,
        kernel: &KernelChoice,
        share: &Share,
    ) -> (Vec<StrengthRow>, Option<BondTrial>) {
        let theta = self.dilatation(v, bonds, kernel, &share.particles);
        let outs = self.stress_points(v, bonds, &theta, kernel, share);
        let broken = bonds.state().fracture.as_ref().map(|g| &g.broken[..]);
        let rows = share
            .particles
            .mine()
            .into_par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|i| {
                let mut dv = Vec3::zeros();
                let mut de = 0.0;
                let mut eps = 0.0_f64;
                for l in bonds.of(i) {
                    let j = l.other as usize;
                    let o = &outs[l.bond as usize];
                    if !broken.is_some_and(|f| f[l.bond as usize]) {
                        eps = eps.max(o.state.eps_p.abs());
                    }
                    if o.force.f == 0.0 && o.force.q == 0.0 {
                        continue;
                    }
                    let dx = v.x[i] - self.far(v, bonds, l).0;
                    let n = dx / dx.norm();
                    dv += (v.m[j] * o.force.f) * n;
                    de -= v.m[j] * o.force.q;
                }
                let g = self.g_max[v.region[i] as usize];
                let c2 = cs[i] * cs[i] + 4.0 * g / (3.0 * v.rho[i]);
                StrengthRow {
                    dv,
                    de,
                    dt: if g > 0.0 {
                        v.h[i] / c2.sqrt()
                    } else {
                        f64::INFINITY
                    },
                    eps,
                }
            })
            .collect();
        let trial = self.bond_trial(bonds, &outs, share);
        (rows, trial)
    }

    /// The dump diagnostics of the committed state.
    pub fn diagnostics(&self, v: &View, bonds: &BondStore, kernel: &KernelChoice) -> Diagnostics {
        // every rank computes them whole (once per dump): no gather
        let share = Share::whole(bonds);
        let theta = self.dilatation(v, bonds, kernel, &share.particles);
        let outs = self.stress_points(v, bonds, &theta, kernel, &share);
        let plast = bonds.state().plasticity.as_ref();
        let broken = bonds.state().fracture.as_ref().map(|g| &g.broken[..]);
        let n = v.x.len();
        let mut d = Diagnostics {
            eps: vec![0.0; n],
            stress: vec![0.0; n],
            eps_yield: vec![0.0; n],
            strain_rate: vec![0.0; n],
            temp_var: vec![1.0; n],
            nfrac: if broken.is_some() {
                vec![0; n]
            } else {
                Vec::new()
            },
        };
        for i in 0..n {
            let links = bonds.of(i);
            for l in links {
                let o = &outs[l.bond as usize];
                if broken.is_some_and(|f| f[l.bond as usize]) {
                    // a broken bond: counted, no strain or stress of its own
                    d.nfrac[i] += 1;
                    if let Some(p) = plast {
                        d.eps_yield[i] += p.eps_p[l.bond as usize].abs();
                    }
                    continue;
                }
                d.eps[i] = d.eps[i].max(o.e.abs());
                d.stress[i] = d.stress[i].max(o.tau.abs());
                if let Some(p) = plast {
                    d.eps_yield[i] += p.eps_p[l.bond as usize].abs();
                }
                d.strain_rate[i] += o.rate_term;
            }
            if !links.is_empty() {
                d.eps_yield[i] /= links.len() as f64;
                d.strain_rate[i] /= links.len() as f64;
            }
            if let Some(law) = self.law(v.region[i], v.region[i]) {
                d.temp_var[i] = law.flow.temp_factor(v.t[i]);
            }
        }
        d
    }
}
