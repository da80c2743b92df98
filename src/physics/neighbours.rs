//! Ghosts, tree and neighbour lists of one evaluation, and the one pair
//! loop every phase uses.
//!
//! Candidate lists are built for pairs within (1 + SKIN)(h_i + h_j) and
//! reused while every particle has moved, plus grown in h, by less than
//! SKIN·h since the build: no pair within h_i + h_j can then be missing
//! (docs/physics.md). Every sum filters the candidates by the exact pair
//! rule ([`in_reach`]) and adds them in index order, and ghosts keep their
//! relative order, so results do not depend on when the lists were built
//! nor on the number of threads.
//!
//! In an MPI run (docs/mpi.md) the lists are rank-owned: every rank builds
//! the tree over every particle but queries and keeps the lists of its
//! share of the real particles only ([`Scratch::share`]), a contiguous
//! index range fixed from one list build to the next and used by every
//! pass over the lists in between. The share of a build is balanced by the
//! candidate counts of the build before (gathered then; the first build
//! shares the particles in equal counts). The skin test is each rank's test
//! of its share, and-ed over the ranks: the test over every particle.

use rayon::prelude::*;

use crate::boundary::{Boundaries, Ghosts};
use crate::fields::MIN_CHUNK;
use crate::kernel::{Kernel, KernelChoice};
use crate::parallel::Split;
use crate::particles::{Evolved, Vec3};
use crate::timers::{Phase as T, Timers};
use crate::tree::{neighbour_lists_of, NeighbourList, Tree};

use super::PairGeom;

/// The skin of the reused neighbour lists, in units of h.
pub const SKIN: f64 = 0.2;

/// Scratch kept between evaluations: ghosts, the combined (real then ghost)
/// arrays, the candidate lists and the state they were built at.
#[derive(Debug, Default)]
pub struct Scratch {
    pub(crate) ghosts: Ghosts,
    pub(crate) pos: Vec<Vec3>,
    pub(crate) h: Vec<f64>,
    pub(crate) nl: NeighbourList,
    /// The real particles whose lists this rank holds (all of them on one
    /// rank); None before the first build.
    pub(crate) share: Option<Split>,
    /// The share of the next build, balanced by this build's candidate
    /// counts (None on one rank).
    next_share: Option<Split>,
    /// Positions and smoothing lengths of the share when the lists were built.
    x_ref: Vec<Vec3>,
    h_ref: Vec<f64>,
    /// Number of list builds (diagnostic).
    pub builds: u64,
}

/// Ghosts, tree and neighbour lists for state `s`, left in `scratch`.
pub fn build(
    boundaries: &Boundaries,
    kernel: &KernelChoice,
    dim: usize,
    s: &Evolved,
    scratch: &mut Scratch,
    timers: &mut Timers,
) {
    timers.start(T::BuildTree);
    let n = s.len();
    // the same answer on every rank: the first two terms are, and the
    // third is every rank's test of its share and-ed over the ranks
    let reuse = !boundaries.fresh_ghosts()
        && scratch.share.as_ref().is_some_and(|sh| sh.n() == n)
        && all_ranks(within_skin(s, scratch));
    if reuse {
        boundaries.update_ghosts(&s.x, &s.v, &s.h, &mut scratch.ghosts);
    } else {
        boundaries.make_ghosts(&s.x, &s.v, &s.h, SKIN, &mut scratch.ghosts);
    }
    let g = &scratch.ghosts;
    // exact room: a doubled capacity would be held for the whole run
    let entries = n + g.len();
    scratch.pos.clear();
    scratch.pos.reserve_exact(entries);
    scratch.h.clear();
    scratch.h.reserve_exact(entries);
    scratch.pos.extend_from_slice(&s.x);
    scratch.pos.extend_from_slice(&g.x);
    scratch.h.extend_from_slice(&s.h);
    scratch.h.extend_from_slice(&g.h);
    if !reuse {
        rebuild(kernel, dim, s, scratch);
    }
}

/// Whether every particle of this rank's share has moved, plus grown in h,
/// by at most SKIN·h since the lists were built.
fn within_skin(s: &Evolved, scratch: &Scratch) -> bool {
    let Some(share) = &scratch.share else {
        return false;
    };
    let first = share.mine().start;
    share
        .mine()
        .into_par_iter()
        .with_min_len(MIN_CHUNK)
        .all(|i| {
            let k = i - first;
            (s.x[i] - scratch.x_ref[k]).norm() + (s.h[i] - scratch.h_ref[k]).max(0.0)
                <= SKIN * scratch.h_ref[k]
        })
}

/// `ok` of every rank, and-ed (exact; `ok` itself on one rank).
fn all_ranks(ok: bool) -> bool {
    crate::parallel::all_parts(ok as usize)
        .iter()
        .all(|&b| b != 0)
}

/// The tree over every entry and the lists of this rank's new share.
fn rebuild(kernel: &KernelChoice, dim: usize, s: &Evolved, scratch: &mut Scratch) {
    let n = s.len();
    let share = match scratch.next_share.take() {
        Some(next) if next.n() == n => next,
        _ => Split::even(n),
    };
    // the old lists go first, so old and new never coexist in memory
    scratch.nl = NeighbourList::default();
    let tree = Tree::build(&scratch.pos, &scratch.h, dim);
    scratch.nl = neighbour_lists_of(
        &tree,
        &scratch.pos,
        &scratch.h,
        share.mine(),
        (1.0 + SKIN) * kernel.support(),
    );
    drop(tree);
    scratch.x_ref = s.x[share.mine()].to_vec();
    scratch.h_ref = s.h[share.mine()].to_vec();
    scratch.next_share = (share.parts() > 1).then(|| {
        let counts = share.gather(share.mine().map(|i| scratch.nl.count(i)).collect());
        Split::of(n, |i| counts[i])
    });
    scratch.share = Some(share);
    scratch.builds += 1;
}

/// Candidates per batch of the pair loops (their stack buffers) in 2D and
/// 3D (about 28 and 104 candidates per particle at the default h).
pub const BATCH: usize = 32;

/// The pairs in reach of one batch of a particle's candidates (j ≠ i,
/// r > 0), in list order: field by field, so that a family's terms can be
/// computed for the whole batch in one loop the compiler vectorises.
#[derive(Clone, Copy)]
pub struct GradBatch {
    /// Number of pairs (the first `n` slots of each array).
    pub n: usize,
    /// Entry index j (real or ghost).
    pub j: [u32; BATCH],
    /// dx = x_i − x_j by component.
    pub dx: [f64; BATCH],
    pub dy: [f64; BATCH],
    pub dz: [f64; BATCH],
    /// r = |dx|.
    pub r: [f64; BATCH],
    /// h̄ = ½(h_i + h_j).
    pub h: [f64; BATCH],
    /// dW/dr / r at (r, h̄): ∇_i W = dx · scale.
    pub scale: [f64; BATCH],
}

impl Default for GradBatch {
    fn default() -> Self {
        GradBatch {
            n: 0,
            j: [0; BATCH],
            dx: [0.0; BATCH],
            dy: [0.0; BATCH],
            dz: [0.0; BATCH],
            r: [0.0; BATCH],
            h: [0.0; BATCH],
            scale: [0.0; BATCH],
        }
    }
}

impl GradBatch {
    /// The pairs of the batch.
    #[inline(always)]
    pub fn len(&self) -> usize {
        self.n.min(BATCH)
    }
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The geometry of pair `q` (the one the per-pair loop builds).
    #[inline(always)]
    pub fn geom(&self, q: usize) -> PairGeom {
        let dx = Vec3::new(self.dx[q], self.dy[q], self.dz[q]);
        PairGeom {
            dx,
            r: self.r[q],
            h: self.h[q],
            grad: dx * self.scale[q],
        }
    }
}

/// What a gradient loop does with its pairs ([`Neighbourhood::visit_grad`]):
/// one pair at a time (1D), or a batch at a time (2D, 3D; by default each
/// pair of the batch in order).
pub trait GradVisit {
    fn pair(&mut self, j: usize, g: &PairGeom);
    #[inline(always)]
    fn batch(&mut self, b: &GradBatch) {
        for q in 0..b.len() {
            self.pair(b.j[q] as usize, &b.geom(q));
        }
    }
}

/// `f()` compiled for AVX2 when the CPU has it (detected at run time, the
/// answer cached by the standard library), else as the build's baseline
/// (SSE2). The pair loops' batch loops run through it: their arithmetic is
/// vectorised four doubles wide instead of two. The operations are the
/// same IEEE operations in the same order — no fused multiply-add is
/// enabled or formed — so the results are the same bits on either path.
/// `f` should be marked `#[inline(always)]`, so that its body is compiled
/// within the AVX2 function.
#[inline(always)]
pub fn wide<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (just detected)
        return unsafe { avx2(f) };
    }
    f()
}

/// `f()` compiled with AVX2 enabled ([`wide`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// A closure visiting pair by pair.
struct PerPair<'f, F>(&'f mut F);

impl<F: FnMut(usize, &PairGeom)> GradVisit for PerPair<'_, F> {
    #[inline(always)]
    fn pair(&mut self, j: usize, g: &PairGeom) {
        (self.0)(j, g)
    }
}

/// r² = |dx|² and whether the pair is in reach ([`reach2`] without the
/// branch).
#[inline(always)]
fn pair_r2(dx: &Vec3, hi: f64, hj: f64, support: f64) -> (f64, bool) {
    let reach = 0.5 * support * (hi + hj);
    let r2 = dx.x * dx.x + dx.y * dx.y + dx.z * dx.z;
    (r2, r2 < reach * reach)
}

/// The exact pair rule (the tree's, r < support·h̄) applied to a candidate
/// pair with separation dx = x_i − x_j, giving r² = |dx|² when the pair is
/// in reach; every pair loop uses this one test. It is the sum `Vector3::norm_squared` forms (0 + x² + y² + z²,
/// and 0 + s = s), so its square root is `dx.norm()` bit for bit and the
/// loops take r from it instead of summing the squares again.
#[inline(always)]
pub fn reach2(dx: &Vec3, hi: f64, hj: f64, support: f64) -> Option<f64> {
    let reach = 0.5 * support * (hi + hj);
    let r2 = dx.x * dx.x + dx.y * dx.y + dx.z * dx.z;
    (r2 < reach * reach).then_some(r2)
}

/// A read-only view of one evaluation's neighbourhood: real particles
/// 0..n, then ghosts.
#[derive(Clone, Copy)]
pub struct Neighbourhood<'a> {
    /// Number of real particles.
    pub n: usize,
    /// Positions and smoothing lengths of reals then ghosts.
    pub pos: &'a [Vec3],
    pub h: &'a [f64],
    pub ghosts: &'a Ghosts,
    nl: &'a NeighbourList,
    share: &'a Split,
    kernel: &'a KernelChoice,
    support: f64,
}

impl<'a> Neighbourhood<'a> {
    /// The neighbourhood of the last [`build`] (which must have run).
    pub fn of(scratch: &'a Scratch, n: usize, kernel: &'a KernelChoice) -> Self {
        let share = scratch
            .share
            .as_ref()
            .expect("Neighbourhood::of before neighbours::build");
        debug_assert_eq!(share.n(), n);
        Neighbourhood {
            n,
            pos: &scratch.pos,
            h: &scratch.h,
            ghosts: &scratch.ghosts,
            nl: &scratch.nl,
            share,
            kernel,
            support: kernel.support(),
        }
    }

    /// The number of candidate neighbours of real particle i of this
    /// rank's share (the work of its sums).
    pub fn candidates(&self, i: usize) -> usize {
        self.nl.count(i)
    }

    /// The real particles whose lists this rank holds: every pass over the
    /// lists computes these and gathers the rest (one rank: all of them).
    pub fn share(&self) -> &'a Split {
        self.share
    }

    /// Entries of the combined arrays (reals then ghosts).
    pub fn len(&self) -> usize {
        self.pos.len()
    }
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Index of the real particle behind entry j of the combined arrays.
    #[inline]
    pub fn source(&self, j: usize) -> usize {
        if j < self.n {
            j
        } else {
            self.ghosts.src[j - self.n] as usize
        }
    }

    /// Velocity of entry j (a ghost moves with its own image velocity).
    #[inline]
    pub fn velocity(&self, s: &Evolved, j: usize) -> Vec3 {
        if j < self.n {
            s.v[j]
        } else {
            self.ghosts.v[j - self.n]
        }
    }

    /// Visit every neighbour j of real particle i (of this rank's share)
    /// within the exact pair rule, in index order, with (j, r, h̄) — the
    /// loop of value sums (the density), which count coincident pairs too.
    #[inline]
    pub fn for_each_pair(&self, i: usize, mut f: impl FnMut(usize, f64, f64)) {
        let (xi, hi) = (self.pos[i], self.h[i]);
        for j in self.nl.of(i) {
            let j = j as usize;
            let hj = self.h[j];
            let Some(r2) = reach2(&(xi - self.pos[j]), hi, hj, self.support) else {
                continue;
            };
            f(j, r2.sqrt(), 0.5 * (hi + hj));
        }
    }

    /// Σ_j m_j W(r_ij, h̄_ij) over the neighbours j of real particle i
    /// (coincident pairs included), in index order, after the self term
    /// m_i W(0, h_i): the density sum of eq. (2). `m` holds every entry's
    /// mass (reals then ghosts), so the loop has no branch on ghosts, and
    /// the kernel is chosen once per particle, not per pair; the terms and
    /// their order are those of [`Neighbourhood::for_each_pair`].
    pub fn density_sum(&self, i: usize, m: &[f64]) -> f64 {
        match self.kernel {
            KernelChoice::Analytic(k) => match k.dim() {
                1 => self.density_sum_plain(&k.fixed::<1>(), i, m),
                2 => self.density_sum_with::<_, BATCH>(&k.fixed::<2>(), i, m),
                _ => self.density_sum_with::<_, BATCH>(&k.fixed::<3>(), i, m),
            },
            KernelChoice::Table(k) => self.density_sum_with::<_, BATCH>(k, i, m),
        }
    }

    /// The density sum one candidate at a time: 1D, whose lists hold about
    /// 6 candidates, where the batches' buffers cost more than the branches
    /// they save (callgrind, 1D box of 20,000 particles, 20 steps: 2.89e9
    /// instructions in the run loop this way, 3.34e9 in batches of 32,
    /// 3.18e9 in batches of 8). The same terms in the same order.
    #[inline(always)]
    fn density_sum_plain<K: Kernel>(&self, k: &K, i: usize, m: &[f64]) -> f64 {
        let (xi, hi) = (self.pos[i], self.h[i]);
        let mut sum = m[i] * k.w(0.0, hi);
        for j in self.nl.of(i) {
            let j = j as usize;
            let hj = self.h[j];
            let (r2, inside) = pair_r2(&(xi - self.pos[j]), hi, hj, self.support);
            if inside {
                sum += m[j] * k.w(r2.sqrt(), 0.5 * (hi + hj));
            }
        }
        sum
    }

    /// The gradient pairs one candidate at a time (1D; as
    /// [`Neighbourhood::density_sum_plain`]).
    #[inline(always)]
    fn grad_pairs_plain<K: Kernel, V: GradVisit>(&self, k: &K, i: usize, v: &mut V) {
        let (xi, hi) = (self.pos[i], self.h[i]);
        for j in self.nl.of(i) {
            let dx = xi - self.pos[j as usize];
            let hj = self.h[j as usize];
            let (r2, inside) = pair_r2(&dx, hi, hj, self.support);
            if !inside || r2 == 0.0 {
                continue;
            }
            let r = r2.sqrt();
            let h = 0.5 * (hi + hj);
            let geom = PairGeom {
                dx,
                r,
                h,
                grad: dx * (k.dw(r, h) / r),
            };
            v.pair(j as usize, &geom);
        }
    }

    /// The density sum in batches of `B` candidates: the pairs in
    /// reach are packed (no branch: every candidate is written, the count
    /// advances by the test), their kernel terms computed in a loop without
    /// branches (vectorisable), then added in order — the same terms in the
    /// same order as one pass over the list.
    #[inline(always)]
    fn density_sum_with<K: Kernel, const B: usize>(&self, k: &K, i: usize, m: &[f64]) -> f64 {
        let (xi, hi) = (self.pos[i], self.h[i]);
        let mut sum = m[i] * k.w(0.0, hi);
        let mut r2s = [0.0; B];
        let mut hs = [0.0; B];
        let mut ms = [0.0; B];
        let mut terms = [0.0; B];
        self.nl.for_each_batch::<B>(i, |chunk| {
            let mut n = 0;
            for &j in chunk {
                let j = j as usize;
                let hj = self.h[j];
                let (r2, inside) = pair_r2(&(xi - self.pos[j]), hi, hj, self.support);
                // n < B here (n ≤ the candidate's place in its chunk)
                let slot = n % B;
                r2s[slot] = r2;
                hs[slot] = 0.5 * (hi + hj);
                ms[slot] = m[j];
                n += usize::from(inside);
            }
            wide(
                #[inline(always)]
                || {
                    for (t, ((&r2, &h), &mj)) in
                        terms.iter_mut().zip(r2s.iter().zip(&hs).zip(&ms)).take(n)
                    {
                        *t = mj * k.w(r2.sqrt(), h);
                    }
                },
            );
            for &t in &terms[..n] {
                sum += t;
            }
        });
        sum
    }

    /// Visit every neighbour j ≠ i of real particle i (of this rank's share) within the exact pair
    /// rule, in index order, with its pair geometry (dx, r, h̄, ∇_i W) built
    /// once — the loop of gradient sums (forces, velocity derivatives). The
    /// kernel is chosen once per particle, not per pair.
    #[inline]
    pub fn for_each_grad_pair(&self, i: usize, mut f: impl FnMut(usize, &PairGeom)) {
        self.visit_grad(i, &mut GradBatch::default(), &mut PerPair(&mut f));
    }

    /// [`Neighbourhood::for_each_grad_pair`] handing the pairs to `v`: in 1D
    /// one at a time ([`GradVisit::pair`]), in 2D and 3D a batch at a time
    /// ([`GradVisit::batch`], the pairs of up to [`BATCH`] candidates, made
    /// in `b`, whose earlier contents do not matter); the same pairs in the
    /// same order either way.
    #[inline(always)]
    pub fn visit_grad<V: GradVisit>(&self, i: usize, b: &mut GradBatch, v: &mut V) {
        match self.kernel {
            KernelChoice::Analytic(k) => match k.dim() {
                1 => self.grad_pairs_plain(&k.fixed::<1>(), i, v),
                2 => self.grad_batches(&k.fixed::<2>(), i, b, v),
                _ => self.grad_batches(&k.fixed::<3>(), i, b, v),
            },
            KernelChoice::Table(k) => self.grad_batches(k, i, b, v),
        }
    }

    /// The gradient pairs in batches of [`BATCH`] candidates, as
    /// [`Neighbourhood::density_sum_with`]: the pairs in reach (r > 0)
    /// packed, r and dW/dr / r computed in a loop without branches, then
    /// the batch handed to `v`.
    #[inline(always)]
    fn grad_batches<K: Kernel, V: GradVisit>(&self, k: &K, i: usize, b: &mut GradBatch, v: &mut V) {
        let (xi, hi) = (self.pos[i], self.h[i]);
        self.nl.for_each_batch::<BATCH>(i, |chunk| {
            let mut n = 0;
            for &j in chunk {
                let dx = xi - self.pos[j as usize];
                let hj = self.h[j as usize];
                let (r2, inside) = pair_r2(&dx, hi, hj, self.support);
                // n < BATCH here (n ≤ the candidate's place in its chunk)
                let slot = n % BATCH;
                b.j[slot] = j;
                b.dx[slot] = dx.x;
                b.dy[slot] = dx.y;
                b.dz[slot] = dx.z;
                b.r[slot] = r2;
                b.h[slot] = 0.5 * (hi + hj);
                n += usize::from(inside & (r2 != 0.0));
            }
            b.n = n;
            wide(
                #[inline(always)]
                || {
                    for ((r, s), &h) in b.r.iter_mut().zip(b.scale.iter_mut()).zip(&b.h).take(n) {
                        *r = r.sqrt();
                        *s = k.dw(*r, h) / *r;
                    }
                },
            );
            v.batch(b);
        });
    }

    /// W(0, h_i): the self term of a density sum.
    #[inline]
    pub fn w_self(&self, i: usize) -> f64 {
        self.kernel.w(0.0, self.h[i])
    }

    /// W(r, h̄).
    #[inline]
    pub fn w(&self, r: f64, h: f64) -> f64 {
        self.kernel.w(r, h)
    }

    /// The kernel's support radius in smoothing lengths (2 for the cubic
    /// B-spline).
    #[inline]
    pub fn support(&self) -> f64 {
        self.support
    }
}
