//! The physics-family contract: how a family of pair physics (hydro with
//! its viscosity today; strength, XSPH, heat conduction, gravity later)
//! plugs into the one fused neighbour loop, in the spirit of SWIFT's one
//! folder per scheme.
//!
//! A family is built from the validated problem as `Option<Self>` (so "is
//! this on?" is decided once, and a family that is off is not in the loop
//! at all) and says, per evaluation:
//! * [`Family::sides`]: what each entry (real or ghost) brings to its pairs,
//!   built once (a family may run its own pre-pass here, as the Balsara
//!   switch does);
//! * [`Family::pair`]: a pure pair function adding the pair's terms to
//!   particle i's sums, with the pair geometry the loop built once;
//! * [`Family::finish`]: folds i's sums into its [`Row`] (rates,
//!   diagnostics, its time-step limit).
//!
//! Families compose as tuples, `(A, B)`, monomorphised: the loop for a deck
//! with hydro only is the hydro loop.

use rayon::prelude::*;

use crate::fields::MIN_CHUNK;
use crate::parallel::Split;
use crate::particles::{Derived, Evolved, Vec3};

use super::geometry::Geometry;
use super::neighbours::{GradBatch, GradVisit, Neighbourhood};
use super::{Consts, PairGeom};

/// What one evaluation offers a family: the state, what the density and
/// EOS phases derived from it, and the neighbourhood.
#[derive(Clone, Copy)]
pub struct Ctx<'a> {
    pub geometry: Geometry,
    pub c: Consts<'a>,
    pub s: &'a Evolved,
    pub d: &'a Derived,
    pub nb: Neighbourhood<'a>,
    pub boundaries: &'a crate::boundary::Boundaries,
    /// Cullen & Dehnen's α_loc and v_sig of every real particle
    /// (hydro/cd.rs); empty unless `visc_switch_kind = cd`.
    pub cd: &'a [super::hydro::cd::Local],
}

impl Ctx<'_> {
    /// The density, pressure and sound speed entry `j` brings to its pairs:
    /// a real particle its own, a ghost its source's as its boundaries give
    /// them (from the source's state and the ghost's own velocity).
    pub fn state(&self, j: usize) -> crate::boundary::GhostState {
        let (nb, d) = (&self.nb, self.d);
        let q = nb.source(j);
        let own = crate::boundary::GhostState {
            rho: d.rho[q],
            p: d.p[q],
            cs: d.cs[q],
            v: nb.velocity(self.s, j),
        };
        if j < nb.n {
            own
        } else {
            self.boundaries.ghost_state(nb.ghosts, j - nb.n, own)
        }
    }
}

/// One particle's assembled terms. The first family of a composition (hydro)
/// sets dv, de and drho; later families add to them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// dv/dt, cm/s².
    pub dv: Vec3,
    /// de/dt, erg/g/s.
    pub de: f64,
    /// Σ m_j v_ij·∇_i W_ij (the continuity rate; −ρ∇·v).
    pub drho: f64,
    /// dh/dt, cm/s.
    pub dh: f64,
    /// Largest viscous signal |μ_ij| (enters the Courant step h/(c + μ)).
    pub mu_max: f64,
    /// Largest dimensionless viscosity and the real particle it was with.
    pub visc: f64,
    pub visc_j: usize,
    /// The smallest step limit a family imposes beyond the Courant and
    /// flow steps, s (infinite: none).
    pub dt: f64,
    /// Added to the position rate: v̂ − v of XSPH (zero without it).
    pub xsph: Vec3,
    /// dα/dt of the viscosity switch (zero without it).
    pub dalpha: f64,
}

impl Default for Row {
    fn default() -> Self {
        Row {
            dv: Vec3::zeros(),
            de: 0.0,
            drho: 0.0,
            dh: 0.0,
            mu_max: 0.0,
            visc: 0.0,
            visc_j: 0,
            dt: f64::INFINITY,
            xsph: Vec3::zeros(),
            dalpha: 0.0,
        }
    }
}

/// A family of pair physics; see the module documentation.
pub trait Family: Sync {
    /// What one entry (real or ghost) brings to this family's pairs.
    type Side: Copy + Send + Sync + 'static;
    /// Per-particle sums of the family's pair terms.
    type Sum: Copy + Default + Send + Sync;
    /// Buffers of [`Family::pairs`], made once per worker and reused for
    /// every particle it computes (not zeroed per batch); `()` for a family
    /// that computes pair by pair.
    type Scratch: Default + Send;
    /// The sides of every entry of the neighbourhood (reals then ghosts).
    fn sides(&self, ctx: &Ctx) -> Vec<Self::Side>;
    /// Add the terms of pair (i, j) to i's sums; `a` is i's side, `b` j's,
    /// `j` the entry index (a ghost's source is `ctx.nb.source(j)`).
    fn pair(&self, a: &Self::Side, b: &Self::Side, g: &PairGeom, j: usize, sum: &mut Self::Sum);
    /// Add the terms of the pairs of batch `b` (2D, 3D) in its order, `side(j)`
    /// being entry j's side: by default [`Family::pair`] for each. A family
    /// may compute the batch's terms in one vectorised loop instead, if it
    /// adds the same terms in the same order.
    #[inline(always)]
    fn pairs<'s>(
        &self,
        a: &Self::Side,
        side: impl Fn(usize) -> &'s Self::Side,
        b: &GradBatch,
        _scratch: &mut Self::Scratch,
        sum: &mut Self::Sum,
    ) {
        for q in 0..b.len() {
            let j = b.j[q] as usize;
            self.pair(a, side(j), &b.geom(q), j, sum);
        }
    }
    /// Fold real particle i's sums into its row.
    fn finish(&self, i: usize, sum: &Self::Sum, ctx: &Ctx, row: &mut Row);
}

impl<A: Family, B: Family> Family for (A, B) {
    type Side = (A::Side, B::Side);
    type Sum = (A::Sum, B::Sum);
    type Scratch = (A::Scratch, B::Scratch);
    fn sides(&self, ctx: &Ctx) -> Vec<Self::Side> {
        self.0
            .sides(ctx)
            .into_iter()
            .zip(self.1.sides(ctx))
            .collect()
    }
    #[inline(always)]
    fn pair(&self, a: &Self::Side, b: &Self::Side, g: &PairGeom, j: usize, sum: &mut Self::Sum) {
        self.0.pair(&a.0, &b.0, g, j, &mut sum.0);
        self.1.pair(&a.1, &b.1, g, j, &mut sum.1);
    }
    /// Each family over the whole batch in turn: their sums are apart, so
    /// each still adds its terms in the batch's order.
    #[inline(always)]
    fn pairs<'s>(
        &self,
        a: &Self::Side,
        side: impl Fn(usize) -> &'s Self::Side,
        b: &GradBatch,
        scratch: &mut Self::Scratch,
        sum: &mut Self::Sum,
    ) {
        self.0
            .pairs(&a.0, |j| &side(j).0, b, &mut scratch.0, &mut sum.0);
        self.1
            .pairs(&a.1, |j| &side(j).1, b, &mut scratch.1, &mut sum.1);
    }
    fn finish(&self, i: usize, sum: &Self::Sum, ctx: &Ctx, row: &mut Row) {
        self.0.finish(i, &sum.0, ctx, row);
        self.1.finish(i, &sum.1, ctx, row);
    }
}

/// A family by reference is the family (so a family holding a kernel table
/// composes without a copy).
impl<F: Family> Family for &F {
    type Side = F::Side;
    type Sum = F::Sum;
    type Scratch = F::Scratch;
    fn sides(&self, ctx: &Ctx) -> Vec<Self::Side> {
        (**self).sides(ctx)
    }
    #[inline(always)]
    fn pair(&self, a: &Self::Side, b: &Self::Side, g: &PairGeom, j: usize, sum: &mut Self::Sum) {
        (**self).pair(a, b, g, j, sum)
    }
    #[inline(always)]
    fn pairs<'s>(
        &self,
        a: &Self::Side,
        side: impl Fn(usize) -> &'s Self::Side,
        b: &GradBatch,
        scratch: &mut Self::Scratch,
        sum: &mut Self::Sum,
    ) {
        (**self).pairs(a, side, b, scratch, sum)
    }
    fn finish(&self, i: usize, sum: &Self::Sum, ctx: &Ctx, row: &mut Row) {
        (**self).finish(i, sum, ctx, row)
    }
}

/// The rows of one rank's share of the real particles: `rows[k]` is the row
/// of particle `split.mine().start + k` (all of them without MPI).
#[derive(Debug, Clone)]
pub struct Rows {
    pub split: Split,
    pub rows: Vec<Row>,
}

/// The split of the real particles a pair pass shares among the ranks:
/// the share whose lists each rank holds (`Neighbourhood::share`, fixed
/// from one list build to the next), the same on every rank and for every
/// pass until the next build.
pub fn pair_split(nb: &Neighbourhood) -> Split {
    nb.share().clone()
}

/// `f(i)` of every real particle (a family's per-particle pre-pass over
/// its neighbours, as Balsara's factors): each rank computes its share
/// ([`pair_split`]) and the gather gives every rank every value.
pub fn per_real<T, F>(nb: &Neighbourhood, f: F) -> Vec<T>
where
    T: crate::parallel::Exchange + Send,
    F: Fn(usize) -> T + Sync + Send,
{
    let split = pair_split(nb);
    let mine = split
        .mine()
        .into_par_iter()
        .with_min_len(MIN_CHUNK)
        .map(f)
        .collect();
    split.gather(mine)
}

/// The fused neighbour loop: every real particle gathers the pair terms of
/// family `fam` over its neighbours in index order (no scatter, so the
/// result does not depend on the number of threads), then its row. In an
/// MPI run each rank computes the rows of its share of the particles
/// ([`pair_split`]); they stay there for `assemble`, whose results are
/// gathered (`physics::assemble`).
pub fn force_pass<F: Family>(fam: &F, ctx: &Ctx) -> Rows {
    let sides = fam.sides(ctx);
    let split = pair_split(&ctx.nb);
    let rows = split
        .mine()
        .into_par_iter()
        .with_min_len(MIN_CHUNK)
        .map_init(Buffers::default, |buf, i| row_of(fam, ctx, &sides, i, buf))
        .collect();
    Rows { split, rows }
}

/// The fused loop of [`force_pass`] for the real particles `due` only (in
/// that order; one rank): `rows[k]` is the row of particle `due[k]`, the
/// same terms in the same order as [`force_pass`] gives it (individual
/// time steps, src/sim/block.rs). `sides` holds the entries' sides, of
/// those the due sums read at least.
pub fn force_pass_of<F: Family>(fam: &F, ctx: &Ctx, sides: &[F::Side], due: &[u32]) -> Vec<Row> {
    due.par_iter()
        .with_min_len(MIN_CHUNK)
        .map_init(Buffers::default, |buf, &i| {
            row_of(fam, ctx, sides, i as usize, buf)
        })
        .collect()
}

/// A worker's buffers of the fused loop: the pair batch and the family's
/// own (their contents never outlive a batch, so results do not depend on
/// how the particles were split among workers).
#[derive(Default)]
struct Buffers<S> {
    batch: GradBatch,
    fam: S,
}

/// Real particle i's row: its pair terms gathered in index order, then finished.
#[inline(always)]
fn row_of<F: Family>(
    fam: &F,
    ctx: &Ctx,
    sides: &[F::Side],
    i: usize,
    buf: &mut Buffers<F::Scratch>,
) -> Row {
    let mut v = Gather {
        fam,
        sides,
        a: &sides[i],
        scratch: &mut buf.fam,
        sum: F::Sum::default(),
    };
    ctx.nb.visit_grad(i, &mut buf.batch, &mut v);
    let mut row = Row::default();
    fam.finish(i, &v.sum, ctx, &mut row);
    row
}

/// One particle's gather: its side, every entry's sides and its sums.
struct Gather<'a, F: Family> {
    fam: &'a F,
    sides: &'a [F::Side],
    a: &'a F::Side,
    scratch: &'a mut F::Scratch,
    sum: F::Sum,
}

impl<F: Family> GradVisit for Gather<'_, F> {
    #[inline(always)]
    fn pair(&mut self, j: usize, g: &PairGeom) {
        self.fam.pair(self.a, &self.sides[j], g, j, &mut self.sum);
    }
    #[inline(always)]
    fn batch(&mut self, b: &GradBatch) {
        let sides = self.sides;
        self.fam
            .pairs(self.a, |j| &sides[j], b, self.scratch, &mut self.sum);
    }
}
