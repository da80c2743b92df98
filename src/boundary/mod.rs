//! Boundaries by ghost particles (manual §2.7): the boundary-kind contract
//! and the machinery every kind shares.
//!
//! A boundary kind says four things ([`BoundaryKind`]): how far a point is
//! inside the domain (negative beyond), the image of a particle across it
//! (a mirror for `reflect`, a translation for `periodic`), the state a ghost
//! carries into its pairs (`reflect` copies its source's density, pressure
//! and sound speed; `ambient` gives the characteristic far-field state),
//! and what
//! happens to a particle found beyond it after a step (bounce, wrap,
//! remove). A kind may instead make its ghosts as a layer from all the
//! points near it, several images per source (`layer_images`: `ambient`).
//! Each kind is one file beside this one; `reflect.rs` (with `symmetry`, a
//! reflect boundary at 0) is the template.
//!
//! Ghosts are made boundary by boundary, for the real particles *and* the
//! ghosts already made, by the same test, so that box corners get their
//! diagonal images and every pair with a ghost has its mirror pair (walls
//! then do no work). A ghost's identity is its source and the set of
//! boundaries whose images made it (a bit mask, in boundary order), so reused
//! neighbour lists stay valid while the ghosts move with their sources.
//!
//! A ghost j' of particle j interacts with a real i when |x_i − x_j'| <
//! h_i + h_j (support 2 with the pair length h̄); since |x_i − x_j'| ≥ d_i +
//! d_j (distances to the wall), a particle needs a ghost only when d_j <
//! h_j + h_max.
//!
//! Particles that do not move (fixed or glued walls, frozen regions) are a
//! per-particle mobility (the `mobility` group of the particle store): the
//! `fixed` and `glued` kinds (`wall_layer.rs`) only say which particles of
//! the setup are the wall.
//!
//! Kinds that let particles in or out without ghosts (`inflow`, `outflow`)
//! are *zones* ([`BoundaryKind::zone`]): their buffers are real particles
//! with a mobility code, kept by the events (`events::zones`); the ghost
//! and crossing machinery here passes them by. A ghost kind whose
//! crossings are [`Crossing::Removed`] has its crossers removed by the
//! events too (accounted as outflow).

pub mod ambient;
pub mod inflow;
pub mod outflow;
pub mod periodic;
pub mod reflect;
pub mod soft_reflect;
pub mod wall_layer;

use std::fmt::Debug;
use std::sync::Arc;

use rayon::prelude::*;

use crate::fields::MIN_CHUNK;
use crate::particles::Vec3;

pub use ambient::{Ambient, FarField};
pub use inflow::Inflow;
pub use outflow::Outflow;
pub use periodic::Periodic;
pub use reflect::{Reflect, Side, Wall};
pub use soft_reflect::SoftReflect;
pub use wall_layer::WallLayer;

impl Zone {
    /// The buffer's depth beyond the plane, cm, and the displacement from
    /// the inside to the buffer (one depth against the inward normal).
    pub fn depth(&self) -> (f64, Vec3) {
        let (axis, side, depth) = match self {
            Zone::Inflow(f) => (f.axis, f.side, f.depth),
            Zone::Outflow(o) => (o.axis, o.side, o.depth),
        };
        let mut d = Vec3::zeros();
        d[axis] = match side {
            Side::Lo => -depth,
            Side::Hi => depth,
        };
        (depth, d)
    }
    /// The mobility code of the zone's buffer particles.
    pub fn code(&self) -> u8 {
        match self {
            Zone::Inflow(_) => crate::particles::INFLOW,
            Zone::Outflow(_) => crate::particles::OUTFLOW,
        }
    }
}

/// A boundary that keeps a buffer of real particles instead of ghosts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Zone {
    /// Particles enter (the buffer is filled at setup and refilled).
    Inflow(Inflow),
    /// Particles leave (crossers become buffer particles, then go).
    Outflow(Outflow),
}

/// What happened to a particle found beyond a boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossing {
    /// Sent back inside (reflect).
    Bounced,
    /// Moved to the opposite side (periodic).
    Wrapped,
    /// To be removed from the run (outflow).
    Removed,
    /// To be removed through an open face whose ghosts push on the domain
    /// (`ambient`): the particle takes its enthalpy m (e + v²/2 + p/ρ) out
    /// with it, the energy plus the flow work p/ρ per unit mass the domain
    /// does against the far field while it leaves (accounted as outflow).
    Vented,
}

impl Crossing {
    /// Is the particle removed from the run?
    pub fn removes(self) -> bool {
        matches!(self, Crossing::Removed | Crossing::Vented)
    }
}

/// The state a ghost brings to its pairs besides position and velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GhostState {
    pub rho: f64,
    pub p: f64,
    pub cs: f64,
    /// The velocity the entry moves with (a ghost's image velocity); read
    /// by a kind whose state depends on the flow through it (`ambient`).
    pub v: Vec3,
}

/// One kind of boundary; see the module documentation.
pub trait BoundaryKind: Send + Sync + Debug {
    /// The name after `boundary FACE` in a deck.
    fn name(&self) -> &'static str;
    /// The axis the boundary is normal to. A ghost is not imaged again by
    /// a boundary on an axis that already imaged it (a periodic partner
    /// would put it back on its source).
    fn axis(&self) -> usize;
    /// Signed distance of `x` inside the domain from this boundary
    /// (negative beyond it).
    fn distance(&self, x: &Vec3) -> f64;
    /// Does a particle at `x` need an image, when images within `reach`
    /// of the boundary (beyond it) interact with the domain? A mirror's
    /// images lie as far beyond as their sources inside (the default); a
    /// translated layer (`soft_reflect`) images a band further in.
    fn wants_image(&self, x: &Vec3, reach: f64) -> bool {
        self.distance(x) < reach
    }
    /// The ghost image of a particle at (x, v).
    fn image(&self, x: Vec3, v: Vec3) -> (Vec3, Vec3);
    /// A kind whose ghosts are a layer built from all the points near it
    /// (several images of one source, `ambient`) appends, per image, the
    /// index of the point it copies and its translation, and returns true;
    /// the image moves with its point's velocity. `reach` is how far beyond
    /// the face images still interact with the domain. Such a kind must
    /// make its ghosts afresh ([`BoundaryKind::fresh_ghosts`]): the
    /// translations are not kept. The default (false): one image per
    /// source by [`BoundaryKind::wants_image`] and [`BoundaryKind::image`].
    fn layer_images(&self, _points: &[Vec3], _reach: f64, _out: &mut Vec<(usize, Vec3)>) -> bool {
        false
    }
    /// The state a ghost made by this boundary carries, from its source's.
    fn ghost_state(&self, source: GhostState) -> GhostState {
        source
    }
    /// Act on a particle found beyond the boundary after a step.
    fn cross(&self, x: &mut Vec3, v: &mut Vec3) -> Crossing;
    /// The plane (axis, coordinate) when the image is a plain mirror
    /// through it (an involution that keeps tangential motion): the
    /// strength family bonds a body to its mirror image through it
    /// (docs/strength.md, "Mirror bonds"). None: not a mirror.
    fn mirror_plane(&self) -> Option<(usize, f64)> {
        None
    }
    /// A zone (inflow, outflow) makes no ghosts and acts on no crossings
    /// here: the events keep its buffer.
    fn zone(&self) -> Option<Zone> {
        None
    }
    /// Does the kind image particles? (Zones and wall layers do not.)
    fn makes_ghosts(&self) -> bool {
        self.zone().is_none()
    }
    /// Must its ghosts be made afresh at every evaluation? A translated
    /// layer's sources are a band whose members change as particles move
    /// through it (a source that moved past the band's inner edge would put
    /// its ghost inside the domain), so the set may not be reused.
    fn fresh_ghosts(&self) -> bool {
        false
    }
    /// Are particles that cross it removed (`soft_reflect`)? The events
    /// then account them as outflow.
    fn removes(&self) -> bool {
        false
    }
    /// A wall of the setup's own particles (`fixed`, `glued`).
    fn layer(&self) -> Option<WallLayer> {
        None
    }
    /// A far-field face (`ambient`), whose default state is settled from
    /// the particles at t = 0 (`config::settle_ambient`).
    fn ambient(&self) -> Option<Ambient> {
        None
    }
}

/// The boundaries of a run, in the order their images are applied.
#[derive(Debug, Clone, Default)]
pub struct Boundaries {
    pub kinds: Vec<Arc<dyn BoundaryKind>>,
}

/// Ghost particles for one evaluation: appended after the real particles.
#[derive(Debug, Clone, Default)]
pub struct Ghosts {
    pub x: Vec<Vec3>,
    pub v: Vec<Vec3>,
    pub h: Vec<f64>,
    /// Index of the real particle each ghost images.
    pub src: Vec<u32>,
    /// The boundaries (bits, in boundary order) whose images make the ghost.
    pub mask: Vec<u8>,
}

impl Ghosts {
    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    pub fn clear(&mut self) {
        self.x.clear();
        self.v.clear();
        self.h.clear();
        self.src.clear();
        self.mask.clear();
    }
    /// Room for `more` ghosts, exactly (no doubling: the ghosts are held
    /// for many evaluations).
    fn reserve_exact(&mut self, more: usize) {
        self.x.reserve_exact(more);
        self.v.reserve_exact(more);
        self.h.reserve_exact(more);
        self.src.reserve_exact(more);
        self.mask.reserve_exact(more);
    }
    fn push(&mut self, x: Vec3, v: Vec3, h: f64, src: u32, mask: u8) {
        self.x.push(x);
        self.v.push(v);
        self.h.push(h);
        self.src.push(src);
        self.mask.push(mask);
    }
}

/// The most boundaries a ghost's mask can name.
pub const MAX_BOUNDARIES: usize = 8;

impl Boundaries {
    pub fn new(kinds: Vec<Arc<dyn BoundaryKind>>) -> Self {
        debug_assert!(
            kinds.len() <= MAX_BOUNDARIES,
            "a ghost's boundaries fit in a u8 mask"
        );
        Boundaries { kinds }
    }

    /// Reflect walls (the kinds of today's decks).
    pub fn reflect(walls: &[Reflect]) -> Self {
        Boundaries::new(
            walls
                .iter()
                .map(|w| Arc::new(*w) as Arc<dyn BoundaryKind>)
                .collect(),
        )
    }

    pub fn is_empty(&self) -> bool {
        self.kinds.is_empty()
    }

    /// Make the ghosts for real particles (x, v, h). Deterministic: ghosts
    /// appear in boundary order, then particle order, so any two ghosts keep
    /// their relative order whatever others are made.
    ///
    /// With `skin` > 0 the set is made for reuse while particles move (see
    /// `physics`): a particle gets a ghost when d < (1 + skin)(h + h_max) + c,
    /// c being how far any particle lies beyond the boundary.
    pub fn make_ghosts(&self, x: &[Vec3], v: &[Vec3], h: &[f64], skin: f64, out: &mut Ghosts) {
        out.clear();
        if self.kinds.is_empty() {
            return;
        }
        // maxima are exact, so the parallel reductions are the serial folds
        let hmax = h
            .par_iter()
            .with_min_len(MIN_CHUNK)
            .cloned()
            .reduce(|| 0.0, f64::max);
        for (w, b) in self.kinds.iter().enumerate() {
            if !b.makes_ghosts() {
                continue;
            }
            // the earlier boundaries on this one's axis
            let same_axis = self.kinds[..w]
                .iter()
                .enumerate()
                .filter(|(_, k)| k.axis() == b.axis())
                .fold(0u8, |m, (k, _)| m | (1 << k));
            let crossing = x
                .par_iter()
                .with_min_len(MIN_CHUNK)
                .map(|p| -b.distance(p))
                .reduce(|| 0.0, f64::max);
            let reach = |hi: f64| (1.0 + skin) * (hi + hmax) + crossing;
            let n_prev = out.len();
            if self.layer(w, b.as_ref(), same_axis, x, v, h, reach(hmax), out) {
                continue;
            }
            // image real particles, then the ghosts made by earlier
            // boundaries, by the same test; tested in parallel, collected
            // in index order (so in the order of a serial scan)
            let reals: Vec<(Vec3, Vec3, u32)> = (0..x.len())
                .into_par_iter()
                .with_min_len(MIN_CHUNK)
                .filter(|&i| b.wants_image(&x[i], reach(h[i])))
                .map(|i| {
                    let (gx, gv) = b.image(x[i], v[i]);
                    (gx, gv, i as u32)
                })
                .collect();
            let earlier: Vec<(Vec3, Vec3, usize)> = (0..n_prev)
                .into_par_iter()
                .with_min_len(MIN_CHUNK)
                .filter(|&g| {
                    out.mask[g] & same_axis == 0 && b.wants_image(&out.x[g], reach(out.h[g]))
                })
                .map(|g| {
                    let (ix, iv) = b.image(out.x[g], out.v[g]);
                    (ix, iv, g)
                })
                .collect();
            out.reserve_exact(reals.len() + earlier.len());
            for (gx, gv, i) in reals {
                out.push(gx, gv, h[i as usize], i, 1 << w);
            }
            for (ix, iv, g) in earlier {
                let (gh, gs, gm) = (out.h[g], out.src[g], out.mask[g]);
                out.push(ix, iv, gh, gs, gm | (1 << w));
            }
        }
    }

    /// The images of a layered kind (`layer_images`) `w` for the real
    /// particles and the ghosts made so far (those not made on its axis):
    /// appended to `out`; false if the kind is not layered.
    #[allow(clippy::too_many_arguments)]
    fn layer(
        &self,
        w: usize,
        b: &dyn BoundaryKind,
        same_axis: u8,
        x: &[Vec3],
        v: &[Vec3],
        h: &[f64],
        reach: f64,
        out: &mut Ghosts,
    ) -> bool {
        let n_prev = out.len();
        // the points: reals, then the earlier ghosts it may image
        let prev: Vec<usize> = (0..n_prev)
            .filter(|&g| out.mask[g] & same_axis == 0)
            .collect();
        let mut points = x.to_vec();
        points.extend(prev.iter().map(|&g| out.x[g]));
        let mut images = Vec::new();
        if !b.layer_images(&points, reach, &mut images) {
            return false;
        }
        debug_assert!(b.fresh_ghosts(), "a layered kind's ghosts are made afresh");
        for (k, shift) in images {
            let (gx, gv, gh, gs, gm) = if k < x.len() {
                (x[k], v[k], h[k], k as u32, 0)
            } else {
                let g = prev[k - x.len()];
                (out.x[g], out.v[g], out.h[g], out.src[g], out.mask[g])
            };
            out.push(gx + shift, gv, gh, gs, gm | (1 << w));
        }
        true
    }

    /// Move existing ghosts with their sources: the same images, applied in
    /// boundary order, to the sources' current position and velocity.
    pub fn update_ghosts(&self, x: &[Vec3], v: &[Vec3], h: &[f64], g: &mut Ghosts) {
        // each ghost from its own source only: parallel, same values
        g.x.par_iter_mut()
            .zip(g.v.par_iter_mut())
            .zip(g.h.par_iter_mut())
            .zip(g.src.par_iter().zip(g.mask.par_iter()))
            .with_min_len(MIN_CHUNK)
            .for_each(|(((gx, gv), gh), (&src, &mask))| {
                let i = src as usize;
                let (mut px, mut pv) = (x[i], v[i]);
                for (w, b) in self.kinds.iter().enumerate() {
                    if mask & (1 << w) != 0 {
                        (px, pv) = b.image(px, pv);
                    }
                }
                *gx = px;
                *gv = pv;
                *gh = h[i];
            });
    }

    /// The image at ghost `k` of a rate vector `a` of its source at `x`
    /// (an acceleration): the linear part of each image's velocity map,
    /// image(x, a) − image(x, 0), applied in boundary order, so a moving
    /// wall's velocity offset does not enter a rate.
    pub fn ghost_vector(&self, g: &Ghosts, k: usize, x: Vec3, a: Vec3) -> Vec3 {
        let (mut gx, mut ga) = (x, a);
        for (w, b) in self.kinds.iter().enumerate() {
            if g.mask[k] & (1 << w) != 0 {
                let (nx, img) = b.image(gx, ga);
                ga = img - b.image(gx, Vec3::zeros()).1;
                gx = nx;
            }
        }
        ga
    }

    /// The state ghost `k` carries, from its source's: each boundary that
    /// imaged it applies its rule, in boundary order.
    pub fn ghost_state(&self, g: &Ghosts, k: usize, source: GhostState) -> GhostState {
        let mut s = source;
        for (w, b) in self.kinds.iter().enumerate() {
            if g.mask[k] & (1 << w) != 0 {
                s = b.ghost_state(s);
            }
        }
        s
    }

    /// Does any boundary let particles in or out (a zone, or a kind that
    /// removes its crossers)? Then the history has the flow columns.
    pub fn lets_through(&self) -> bool {
        self.kinds.iter().any(|b| b.zone().is_some() || b.removes())
    }

    /// Must the ghosts (and so the neighbour lists) be made afresh at every
    /// evaluation? (Only with a kind that asks for it: `soft_reflect`.)
    pub fn fresh_ghosts(&self) -> bool {
        self.kinds.iter().any(|b| b.fresh_ghosts())
    }

    /// The wall layers (fixed, glued) among the boundaries, in order.
    pub fn layers(&self) -> Vec<WallLayer> {
        self.kinds.iter().filter_map(|b| b.layer()).collect()
    }

    /// The zones (inflow, outflow) among the boundaries, in order.
    pub fn zones(&self) -> Vec<(Zone, Arc<dyn BoundaryKind>)> {
        self.kinds
            .iter()
            .filter_map(|b| b.zone().map(|z| (z, b.clone())))
            .collect()
    }

    /// Act on the particles found beyond each boundary (boundary by
    /// boundary, particle by particle; zones excepted); returns what
    /// happened to whom.
    pub fn act_on_crossings(&self, x: &mut [Vec3], v: &mut [Vec3]) -> Vec<(usize, Crossing)> {
        let mut out = Vec::new();
        for b in self.kinds.iter().filter(|b| b.zone().is_none()) {
            for i in 0..x.len() {
                if b.distance(&x[i]) < 0.0 {
                    out.push((i, b.cross(&mut x[i], &mut v[i])));
                }
            }
        }
        out
    }
}
