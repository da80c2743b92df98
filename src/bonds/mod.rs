//! Persistent bonds between particles and their per-bond state: the home of
//! the VSP strength model's pair state (manual §3.7–3.8: a virtual stress
//! point between every pair, yield hysteresis and the Bauschinger effect per
//! pair; §3.11 fracture per particle connection; STRENGTH-NOTES §1.6
//! option (a), a stored bond family built at setup) and the `.nbr` files of
//! §2.2 and §2.5 (`s.##.nbr` beside each dump of a run with bonds, `rs.nbr`
//! on restart).
//!
//! * [`BondStore`] keys bonds by particle **index** (u32). Each bond is
//!   stored once, as its two ends `lo < hi`, with one bond id that both
//!   directions share. Bond ids are positions in the *canonical order*, the
//!   bonds sorted by `(lo, hi)`; every change of the bond set (remap, push)
//!   renumbers them and moves the state along.
//! * A CSR adjacency gives, for particle i, its [`Link`]s (bond id, other
//!   end) sorted by the other end's index: a gather loop over i's bonds is a
//!   slice walk, and its order depends only on the bond set, never on the
//!   thread count. Because ids are canonical, the bonds whose lower end is i
//!   (the links of i with `other > i`, a suffix of [`BondStore::of`]) have
//!   consecutive ids, [`BondStore::owned`]: a parallel loop over particles
//!   can write each bond exactly once, from its lower end, into disjoint
//!   ranges.
//! * The per-bond state is declared once in `fields.rs` ([`BOND_FIELDS`]):
//!   fixed fields (`r0`) and optional groups (`plasticity`, `fracture`)
//!   that exist only when a run turns them on.
//! * Stages of a step read the committed state ([`BondStore::state`]) and
//!   fill a [`BondTrial`]; [`BondStore::commit`] applies it when the step is
//!   accepted and says whether anything changed (so whether rates computed
//!   from the old state went stale). `broken` never reverts.
//! * [`BondStore::remap`] follows a permutation and/or removal of
//!   particles; [`BondStore::grow`] and [`BondStore::push_bond`] follow
//!   particle division.
//! * `.nbr` files (`nbr.rs`, docs/cdat.md §5.5): a CDAT table, one row per
//!   bond, `i j` the particles' pnum, then one column per state field.
//!
//! # Which pairs are bonded
//! The manual says both "only the nearest neighbours are used" (§1.2) and
//! "all neighbors are included, not just the nearest" (§3.7, up to 80 per
//! particle). [`BondStore::from_neighbours`] therefore takes the rule as a
//! parameter ([`BondRule`]): every pair of the setup's neighbour lists
//! (kernel support, the pair rule of `crate::tree`), or the k nearest of
//! each particle among them (union of both ends' choices). Ghosts (list
//! entries j ≥ n) are never bonded.
//!
//! # Mirror bonds
//! A bond may join particle i to the mirror image of particle j through
//! one or more plane boundaries (symmetry planes, reflecting walls), coded
//! by its `image`, a mask of boundaries in boundary order (0: an ordinary
//! bond). Each mirror image is an involution (reflections about orthogonal
//! planes commute), so the bond (i, T j) and the bond (j, T i) are the same
//! physical pair seen from its two ends: it is stored once, as `lo ≤ hi`,
//! and a particle may be bonded to its own image (`lo = hi`, one link). The
//! canonical order sorts by `(lo, hi, image)`; a link list by `(other,
//! image)`. What the mask means (which plane, how to image a point) is the
//! strength family's (docs/strength.md); the store only keeps it. A store
//! without mirror bonds keeps no image array and writes no `image` column.
//!
//! No f32 anywhere; vectors are `crate::particles::Vec3`.

mod fields;
mod nbr;

use std::ops::Range;
use std::path::Path;

use crate::cdat::{CdatError, MetaValue};
use crate::fields::Vec3;
use crate::fsutil::IoError;
use crate::tree::NeighbourList;

pub use fields::{
    field_spec, BondFixed, BondGroups, BondState, BondTrial, BondValue, Check, Commit, FieldSpec,
    Fracture, Plasticity, BOND_FIELDS, BOND_GROUPS,
};
pub use nbr::Bonds;

/// Errors of building, reading or writing bonds. Every file error names the
/// file.
#[derive(Debug, thiserror::Error)]
pub enum BondsError {
    #[error(transparent)]
    Cdat(#[from] CdatError),
    #[error(transparent)]
    Io(#[from] IoError),
    #[error("{}: {msg}", path.display())]
    Bad {
        path: std::path::PathBuf,
        msg: String,
    },
    /// A bond set given by code (from_pairs, push_bond) that is not one.
    #[error("invalid bonds: {0}")]
    Invalid(String),
}

/// One entry of a particle's adjacency: the bond and the particle at its
/// other end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Link {
    pub bond: u32,
    pub other: u32,
}

/// Which neighbour pairs [`BondStore::from_neighbours`] bonds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BondRule {
    /// Every pair (i, j) of real particles in the neighbour lists, i.e.
    /// |x_i − x_j| < support·h̄_ij as the lists were built (§3.7 "all
    /// neighbours"; with the cubic spline's support 2 that is up to ~80
    /// bonds per particle in 3D at 1.2 h/Δx). For a tighter radius, build the
    /// lists with a smaller `support`.
    All,
    /// Each particle picks its `k` nearest real neighbours in its list, by
    /// (distance², index) so ties go to the lower index; i and j are bonded
    /// when either picks the other (so every particle has at least
    /// min(k, list length) bonds). §1.2 "nearest neighbours".
    Nearest(usize),
}

/// Bonds between particle indices with their per-bond state; see the
/// module header.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BondStore {
    /// Number of particles (the CSR has n + 1 offsets).
    n: usize,
    /// The two ends of each bond, `lo < hi` (`lo ≤ hi` for a mirror
    /// bond), sorted with the images (canonical order).
    ends: Vec<[u32; 2]>,
    /// The image mask of each bond (module header); empty: none is a
    /// mirror bond.
    image: Vec<u8>,
    /// Links of particle i are `links[start[i]..start[i + 1]]`.
    start: Vec<u32>,
    links: Vec<Link>,
    state: BondState,
    /// Bumped by every change of the bond numbering; a trial carries it.
    generation: u64,
}

impl BondStore {
    /// No bonds among `n` particles, with the groups of `groups` on.
    pub fn new(n: usize, groups: BondGroups) -> BondStore {
        let mut b = BondStore {
            n,
            state: BondState::with_len(0, groups),
            ..Default::default()
        };
        b.rebuild_csr();
        b
    }

    /// Bonds for the given pairs of particle indices among the first `n`
    /// (`x[..n]` their positions; x may be longer, e.g. with ghosts), with
    /// r0 = |x_i − x_j| and the groups of `groups` at their defaults. Each
    /// pair may be given in either direction, in any order; the result is
    /// the same. A pair given twice (either direction), a self pair, an end
    /// ≥ n or a zero separation is an error.
    pub fn from_pairs(
        n: usize,
        pairs: &[(u32, u32)],
        x: &[Vec3],
        groups: BondGroups,
    ) -> Result<BondStore, BondsError> {
        if x.len() < n {
            return Err(BondsError::Invalid(format!(
                "{} positions for {n} particles",
                x.len()
            )));
        }
        let mut ends = Vec::with_capacity(pairs.len());
        for &(i, j) in pairs {
            if i == j {
                return Err(BondsError::Invalid(format!("self bond of particle {i}")));
            }
            if i as usize >= n || j as usize >= n {
                return Err(BondsError::Invalid(format!(
                    "bond ({i}, {j}) joins a particle beyond the {n} particles"
                )));
            }
            ends.push([i.min(j), i.max(j)]);
        }
        ends.sort_unstable();
        if let Some(w) = ends.windows(2).find(|w| w[0] == w[1]) {
            return Err(BondsError::Invalid(format!(
                "bond ({}, {}) given twice",
                w[0][0], w[0][1]
            )));
        }
        Self::from_canonical(n, ends, x, groups)
    }

    /// Bonds at setup from the neighbour lists of the real particles
    /// (`nl.len()` of them; entries j ≥ nl.len() are ghosts and are
    /// skipped), chosen by `rule`, with r0 = |x_i − x_j|. Deterministic: the
    /// same lists give the same store whatever the thread count.
    pub fn from_neighbours(
        nl: &NeighbourList,
        x: &[Vec3],
        rule: BondRule,
        groups: BondGroups,
    ) -> Result<BondStore, BondsError> {
        let n = nl.len();
        if x.len() < n {
            return Err(BondsError::Invalid(format!(
                "{} positions for {n} particles",
                x.len()
            )));
        }
        let mut ends: Vec<[u32; 2]> = Vec::new();
        let mut cand: Vec<(f64, u32)> = Vec::new();
        for i in 0..n {
            let real = nl.of(i).filter(|&j| (j as usize) < n && j as usize != i);
            match rule {
                BondRule::All => ends.extend(real.map(|j| [(i as u32).min(j), (i as u32).max(j)])),
                BondRule::Nearest(k) => {
                    cand.clear();
                    cand.extend(real.map(|j| ((x[i] - x[j as usize]).norm_squared(), j)));
                    cand.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                    ends.extend(
                        cand.iter()
                            .take(k)
                            .map(|&(_, j)| [(i as u32).min(j), (i as u32).max(j)]),
                    );
                }
            }
        }
        ends.sort_unstable();
        ends.dedup();
        Self::from_canonical(n, ends, x, groups)
    }

    /// Bonds given with their image masks and reference separations:
    /// `(i, j, image, r0)`, i and j < n in either order (image 0: an
    /// ordinary bond, `i ≠ j`; a mirror bond may join a particle to its own
    /// image). A bond given twice (the same ends and image), an end ≥ n, a
    /// self bond without an image or an r0 that is not positive and finite
    /// is an error.
    pub fn from_image_pairs(
        n: usize,
        bonds: &[(u32, u32, u8, f64)],
        groups: BondGroups,
    ) -> Result<BondStore, BondsError> {
        let mut rows: Vec<([u32; 2], u8, f64)> = Vec::with_capacity(bonds.len());
        for &(i, j, img, r0) in bonds {
            if i == j && img == 0 {
                return Err(BondsError::Invalid(format!("self bond of particle {i}")));
            }
            if i as usize >= n || j as usize >= n {
                return Err(BondsError::Invalid(format!(
                    "bond ({i}, {j}) joins a particle beyond the {n} particles"
                )));
            }
            if !(r0 > 0.0 && r0.is_finite()) {
                return Err(BondsError::Invalid(format!(
                    "particles {i} and {j} are bonded but their separation is {r0}"
                )));
            }
            rows.push(([i.min(j), i.max(j)], img, r0));
        }
        rows.sort_unstable_by_key(|r| (r.0, r.1));
        if let Some(w) = rows
            .windows(2)
            .find(|w| (w[0].0, w[0].1) == (w[1].0, w[1].1))
        {
            return Err(BondsError::Invalid(format!(
                "bond ({}, {}) image {} given twice",
                w[0].0[0], w[0].0[1], w[0].1
            )));
        }
        check_count(rows.len())?;
        let mut state = BondState::with_len(0, groups);
        for r in &rows {
            state.push(BondFixed::with_r0(r.2));
        }
        let image: Vec<u8> = if rows.iter().any(|r| r.1 != 0) {
            rows.iter().map(|r| r.1).collect()
        } else {
            Vec::new()
        };
        let mut s = BondStore {
            n,
            ends: rows.iter().map(|r| r.0).collect(),
            image,
            state,
            ..Default::default()
        };
        s.rebuild_csr();
        Ok(s)
    }

    /// From sorted, distinct `lo < hi` ends.
    fn from_canonical(
        n: usize,
        ends: Vec<[u32; 2]>,
        x: &[Vec3],
        groups: BondGroups,
    ) -> Result<BondStore, BondsError> {
        check_count(ends.len())?;
        let mut state = BondState::with_len(0, groups);
        for &[a, b] in &ends {
            let r0 = (x[a as usize] - x[b as usize]).norm();
            if !(r0 > 0.0 && r0.is_finite()) {
                return Err(BondsError::Invalid(format!(
                    "particles {a} and {b} are bonded but their separation is {r0}"
                )));
            }
            state.push(BondFixed::with_r0(r0));
        }
        let mut s = BondStore {
            n,
            ends,
            state,
            ..Default::default()
        };
        s.rebuild_csr();
        Ok(s)
    }

    /// Number of particles the store spans.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of bonds.
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }

    /// The optional groups that are on.
    pub fn groups(&self) -> BondGroups {
        self.state.groups()
    }

    /// The links of particle i (bond id, other end), sorted by other end.
    #[inline]
    pub fn of(&self, i: usize) -> &[Link] {
        &self.links[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// The two ends of bond `b`, lower index first.
    #[inline]
    pub fn ends(&self, b: usize) -> (u32, u32) {
        let [lo, hi] = self.ends[b];
        (lo, hi)
    }

    /// Every bond's ends, by bond id (sorted: the canonical order).
    pub fn all_ends(&self) -> &[[u32; 2]] {
        &self.ends
    }

    /// The image mask of bond `b` (0: an ordinary bond; module header).
    #[inline]
    pub fn image(&self, b: usize) -> u8 {
        if self.image.is_empty() {
            0
        } else {
            self.image[b]
        }
    }

    /// Some bond is a mirror bond.
    pub fn has_images(&self) -> bool {
        !self.image.is_empty()
    }

    /// The ids of the bonds whose lower end is i: consecutive, and the
    /// bond ids of the links of i with `other ≥ i` (`other = i`: a bond to
    /// its own image).
    pub fn owned(&self, i: usize) -> Range<usize> {
        let l = self.of(i);
        let k = l.partition_point(|x| (x.other as usize) < i);
        debug_assert!(l[k..].windows(2).all(|w| w[0].bond + 1 == w[1].bond));
        match l.get(k) {
            Some(first) => first.bond as usize..first.bond as usize + (l.len() - k),
            None => {
                // No bond above i: the empty range where they would start.
                let at = self.ends.partition_point(|e| (e[0] as usize) <= i);
                at..at
            }
        }
    }

    /// The first bond id whose lower end is i or above (`len()` past the
    /// last particle): the bonds owned by particles a..b, each by its lower
    /// end, are `owned_from(a)..owned_from(b)` (the canonical order is
    /// sorted by the lower end).
    pub fn owned_from(&self, i: usize) -> usize {
        self.ends.partition_point(|e| (e[0] as usize) < i)
    }

    /// The ordinary bond (image 0) between i and j, if any.
    pub fn find(&self, i: usize, j: usize) -> Option<usize> {
        let l = self.of(i);
        l.binary_search_by_key(&(j as u32, 0), |x| (x.other, self.image(x.bond as usize)))
            .ok()
            .map(|k| l[k].bond as usize)
    }

    /// The committed per-bond state (what a stage reads).
    pub fn state(&self) -> &BondState {
        &self.state
    }

    /// The committed state for setup and tests (e.g. the quiet start's r0
    /// correction). During a run, change it through a trial and commit.
    pub fn state_mut(&mut self) -> &mut BondState {
        &mut self.state
    }

    /// Counter of bond renumberings (remap, grow, push_bond, set_groups).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Turn optional groups on (every bond at the defaults: 0, not broken)
    /// or off (their state is dropped), e.g. after reading a file whose
    /// groups differ from the run's.
    pub fn set_groups(&mut self, groups: BondGroups) {
        self.state.set_groups(groups);
        self.generation += 1;
    }

    /// Follow a permutation and/or removal of particles: `map[old] = new`
    /// index, or `u32::MAX` for a removed particle; `n_new` particles after.
    /// Bonds touching a removed particle are dropped, the others keep their
    /// state with renumbered ends, in the canonical order of the new
    /// indices. Returns the old→new bond id map (`u32::MAX` = dropped).
    ///
    /// Panics if `map.len() != n()`, a new index is ≥ `n_new`, or two
    /// particles map to the same index (a bug of the caller, not data).
    pub fn remap(&mut self, map: &[u32], n_new: usize) -> Vec<u32> {
        assert_eq!(
            map.len(),
            self.n,
            "remap: map has {} entries for {} particles",
            map.len(),
            self.n
        );
        let mut seen = vec![false; n_new];
        for &k in map.iter().filter(|&&k| k != u32::MAX) {
            assert!((k as usize) < n_new, "remap: new index {k} ≥ {n_new}");
            assert!(!seen[k as usize], "remap: two particles map to {k}");
            seen[k as usize] = true;
        }
        let mut kept: Vec<([u32; 2], u8, u32)> = Vec::with_capacity(self.ends.len());
        for (b, &[lo, hi]) in self.ends.iter().enumerate() {
            let (a, c) = (map[lo as usize], map[hi as usize]);
            if a != u32::MAX && c != u32::MAX {
                kept.push(([a.min(c), a.max(c)], self.image(b), b as u32));
            }
        }
        kept.sort_unstable_by_key(|&(e, img, _)| (e, img));
        let order: Vec<u32> = kept.iter().map(|&(_, _, b)| b).collect();
        let mut bond_map = vec![u32::MAX; self.ends.len()];
        for (new, &old) in order.iter().enumerate() {
            bond_map[old as usize] = new as u32;
        }
        self.state = self.state.gather(&order);
        if self.has_images() {
            self.image = kept.iter().map(|&(_, img, _)| img).collect();
        }
        self.ends = kept.into_iter().map(|(e, _, _)| e).collect();
        self.n = n_new;
        self.rebuild_csr();
        self.generation += 1;
        bond_map
    }

    /// Append particles: the store spans `n_new ≥ n()` particles, the new
    /// ones without bonds (particle division, inflow).
    pub fn grow(&mut self, n_new: usize) {
        assert!(n_new >= self.n, "grow: {n_new} < {} particles", self.n);
        self.n = n_new;
        self.rebuild_csr();
        self.generation += 1;
    }

    /// Add one bond between particles i and j (< n()) with the given fixed
    /// values and the groups at their defaults; returns its id. Ids of
    /// existing bonds above it shift by one. O(bonds); for many, use
    /// [`Self::push_bonds`].
    pub fn push_bond(&mut self, i: u32, j: u32, fixed: BondFixed) -> Result<usize, BondsError> {
        self.push_bonds(&[(i, j, fixed)])?;
        Ok(self.find(i as usize, j as usize).expect("just added"))
    }

    /// Add several bonds at once (merged into the canonical order, one CSR
    /// rebuild). A bond that exists already, a self bond or an end ≥ n() is
    /// an error and leaves the store unchanged.
    pub fn push_bonds(&mut self, new: &[(u32, u32, BondFixed)]) -> Result<(), BondsError> {
        let mut add: Vec<([u32; 2], BondFixed)> = Vec::with_capacity(new.len());
        for &(i, j, f) in new {
            if i == j || i as usize >= self.n || j as usize >= self.n {
                return Err(BondsError::Invalid(format!(
                    "cannot add bond ({i}, {j}) among {} particles",
                    self.n
                )));
            }
            let e = [i.min(j), i.max(j)];
            if self.find(e[0] as usize, e[1] as usize).is_some() {
                return Err(BondsError::Invalid(format!(
                    "bond ({i}, {j}) exists already"
                )));
            }
            add.push((e, f));
        }
        add.sort_unstable_by_key(|&(e, _)| e);
        if let Some(w) = add.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(BondsError::Invalid(format!(
                "bond ({}, {}) given twice",
                w[0].0[0], w[0].0[1]
            )));
        }
        check_count(self.ends.len() + add.len())?;
        // Append at the end, then restore the canonical order in one gather.
        for &(e, f) in &add {
            self.ends.push(e);
            self.state.push(f);
            if self.has_images() {
                self.image.push(0);
            }
        }
        let mut order: Vec<u32> = (0..self.ends.len() as u32).collect();
        order.sort_unstable_by_key(|&b| (self.ends[b as usize], self.image(b as usize)));
        if order.iter().enumerate().any(|(k, &b)| k != b as usize) {
            self.ends = order.iter().map(|&b| self.ends[b as usize]).collect();
            if self.has_images() {
                self.image = order.iter().map(|&b| self.image[b as usize]).collect();
            }
            self.state = self.state.gather(&order);
        }
        self.rebuild_csr();
        self.generation += 1;
        Ok(())
    }

    /// A trial of the mutable state: a copy of the committed optional
    /// groups (empty when none is on).
    pub fn trial(&self) -> BondTrial {
        self.state.trial(self.generation)
    }

    /// Reset `t` to the committed state, reusing its allocations.
    pub fn reset_trial(&self, t: &mut BondTrial) {
        self.state.reset_trial(t, self.generation);
    }

    /// Apply an accepted step's trial: each field by its commit rule
    /// (replace; `broken` only ever goes false → true). Returns whether any
    /// committed value changed (bit for bit), i.e. whether rates computed
    /// from the old committed state are stale.
    ///
    /// Panics if the trial was made before a renumbering of the bonds
    /// (remap, grow, push, set_groups) or carries other groups.
    pub fn commit(&mut self, trial: &BondTrial) -> bool {
        assert_eq!(
            trial.generation, self.generation,
            "bond trial made before the bonds were renumbered"
        );
        self.state.commit(trial)
    }

    /// Bit-for-bit equality of bonds, adjacency and state (−0.0 ≠ 0.0);
    /// the generation counter is not compared.
    pub fn bits_eq(&self, other: &BondStore) -> bool {
        self.n == other.n
            && self.ends == other.ends
            && self.image == other.image
            && self.start == other.start
            && self.links == other.links
            && self.state.bits_eq(&other.state)
    }

    /// Write `path` (a `.nbr` file, docs/cdat.md §5.5) atomically: `i j` are
    /// `pnum[lo]`, `pnum[hi]` (pnum: the dump's particle numbers, by index),
    /// then one column per state field that is on. `meta` adds header keys
    /// (time, step, ...) after `code`, `code_version` and `kind`.
    pub fn write(
        &self,
        path: &Path,
        pnum: &[u64],
        meta: Vec<(String, MetaValue)>,
    ) -> Result<(), BondsError> {
        if pnum.len() != self.n {
            return Err(BondsError::Bad {
                path: path.to_path_buf(),
                msg: format!("{} particle numbers for {} particles", pnum.len(), self.n),
            });
        }
        self.to_bonds(pnum).write(path, meta)
    }

    /// The bonds as a pnum-keyed table (what [`Self::write`] writes).
    pub fn to_bonds(&self, pnum: &[u64]) -> Bonds {
        let mut state: Vec<(String, String, Vec<f64>)> = Vec::new();
        if self.has_images() {
            state.push((
                nbr::IMAGE_COLUMN.to_string(),
                "1".to_string(),
                self.image.iter().map(|&m| m as f64).collect(),
            ));
        }
        state.extend(
            self.state
                .columns()
                .into_iter()
                .map(|(f, v)| (f.column.to_string(), f.unit.to_string(), v)),
        );
        Bonds {
            i: self.ends.iter().map(|e| pnum[e[0] as usize]).collect(),
            j: self.ends.iter().map(|e| pnum[e[1] as usize]).collect(),
            state,
        }
    }

    /// Read a `.nbr` file that belongs to a dump whose particle numbers, by
    /// index, are `pnum`. With `groups = Some(g)` the file must carry
    /// exactly the columns of the fixed fields and of g's groups; with
    /// `None` the groups are those whose columns the file carries (all of a
    /// group's columns, or none). Every check of docs/cdat.md §5.5 is made;
    /// each error names the file.
    pub fn read(
        path: &Path,
        pnum: &[u64],
        groups: Option<BondGroups>,
    ) -> Result<BondStore, BondsError> {
        nbr::read(path, pnum, groups)
    }

    /// Rebuild the CSR from the canonical `ends`. Filling in bond order puts
    /// each particle's lower neighbours first (bonds sorted by lo), then its
    /// higher ones (its own bonds, sorted by hi): each list comes out sorted
    /// by (other, image). A bond to a particle's own image is one link.
    fn rebuild_csr(&mut self) {
        let n = self.n;
        let mut start = vec![0u32; n + 1];
        for &[a, b] in &self.ends {
            start[a as usize + 1] += 1;
            if b != a {
                start[b as usize + 1] += 1;
            }
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut cursor: Vec<u32> = start[..n].to_vec();
        let mut links = vec![Link { bond: 0, other: 0 }; start[n] as usize];
        for (b, &[lo, hi]) in self.ends.iter().enumerate() {
            let b = b as u32;
            let ends = [(lo, hi), (hi, lo)];
            for &(at, other) in &ends[..if lo == hi { 1 } else { 2 }] {
                let c = &mut cursor[at as usize];
                links[*c as usize] = Link { bond: b, other };
                *c += 1;
            }
        }
        debug_assert!((0..n).all(|i| {
            let l = &links[start[i] as usize..start[i + 1] as usize];
            l.windows(2).all(|w| {
                (w[0].other, self.image(w[0].bond as usize))
                    < (w[1].other, self.image(w[1].bond as usize))
            })
        }));
        self.start = start;
        self.links = links;
    }
}

/// Both directions of every bond must be indexable by the u32 CSR.
fn check_count(m: usize) -> Result<(), BondsError> {
    if m > (u32::MAX / 2) as usize {
        Err(BondsError::Invalid(format!(
            "{m} bonds: more than a u32 adjacency can index"
        )))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests;

impl crate::fields::Attached for BondStore {
    fn permute(&mut self, order: &[u32]) {
        // order is new → old; remap takes old → new
        let mut map = vec![u32::MAX; order.len()];
        for (new, &old) in order.iter().enumerate() {
            map[old as usize] = new as u32;
        }
        self.remap(&map, order.len());
    }
    fn retain(&mut self, keep: &[bool]) {
        let mut map = vec![u32::MAX; keep.len()];
        let mut next = 0u32;
        for (old, &k) in keep.iter().enumerate() {
            if k {
                map[old] = next;
                next += 1;
            }
        }
        self.remap(&map, next as usize);
    }
}
