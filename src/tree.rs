//! Neighbour search by a spatial tree (manual §1.3 "Neighbors": rebuilt each
//! timestep with an octree, O(N log N)).
//!
//! The tree splits only the active dimensions: a binary tree in 1D, a
//! quadtree in 2D and an octree in 3D. Each node is cut at the centre of the
//! tight bounding box of its own particles into up to 2^d non-empty
//! children, stored contiguously in Morton order, so clusters refine
//! adaptively and tree order is spatially local. A node becomes a leaf when
//! it holds at most [`LEAF_SIZE`]`[d-1]` particles, when its box is degenerate (all
//! particles coincident along every active axis) or at [`MAX_DEPTH`]; many
//! coincident particles therefore end in one leaf and cannot recurse
//! forever. The build is iterative and permutes indices; the tree keeps its
//! own packed copy of (x, h) in tree order so leaf scans are sequential
//! (the caller's arrays are never reordered).
//!
//! [`neighbour_lists`] works leaf by leaf: one walk per leaf, pruned with
//! the leaf's box and max h, gathers the leaves within reach; each query
//! particle of the leaf then tests those leaves' boxes and particles. Fixed
//! groups of leaves run in parallel and each list is sorted by j, so the
//! output does not depend on the thread count.
//!
//! # Pair rule
//! Particles i and j (i ≠ j) interact when
//!
//! ```text
//! |x_i − x_j| < support · h̄_ij,   h̄_ij = (h_i + h_j)/2,
//! ```
//!
//! evaluated as `|x_i − x_j|² < (0.5·support·(h_i + h_j))²` in that exact
//! order of operations by [`interacts`]. The rule is symmetric bit for bit,
//! so j ∈ list(i) ⇔ i ∈ list(j), and the force loop evaluates the kernel
//! with h̄_ij so both members of a pair agree and pair forces are
//! antisymmetric. Each node stores its bounding box and the largest h in
//! its subtree; a node is skipped when the distance from x_i (or from the
//! querying leaf's box, with that leaf's max h) to its box is already at
//! least `0.5·support·(h_i + h_max)`. Rounding is monotone, so
//! this prune never drops a pair that [`interacts`] accepts: the tree gives
//! exactly the brute-force lists.
//!
//! Code names: `pos` = x, `h` = h, `support` = the kernel support in units
//! of h (2 for the cubic spline), `hmax` = max h in a subtree.

use rayon::prelude::*;

use crate::fields::Vec3;

/// Largest number of particles in a leaf, by dimension (1D, 2D, 3D). A
/// split into 2^d children leaves about LEAF_SIZE/2^(d-1) particles per
/// leaf, so higher dimensions get larger limits; these values measured
/// fastest in `benches/neighbours.rs`.
pub const LEAF_SIZE: [usize; 3] = [12, 24, 48];

/// Depth at which splitting stops whatever the leaf holds: 2^-60 of the root
/// box is below f64 resolution, so deeper cuts separate nothing.
pub const MAX_DEPTH: usize = 60;

/// A leaf with at least this many query particles of a masked build
/// ([`neighbour_lists_masked`]) sorts its near leaves' particles once
/// instead of each list (about 500–1000 candidates against 80 neighbours
/// in 3D): below it the one sort costs more than the sorts it saves. The
/// full builds keep one sort per list (their lists carry the skin, and
/// `benches/neighbours.rs` measured them so).
const UNION_MIN: usize = 8;

/// Leaves per parallel work item in [`neighbour_lists`]; fixed, so the work
/// split never depends on the thread count.
const LEAVES_PER_TASK: usize = 32;

/// A node holding more particles than this is split on its own and its
/// children are built in parallel; smaller ones are built serially. Fixed,
/// so the work split never depends on the thread count (and the tree does
/// not depend on it at all: see [`build_range`]).
const PARALLEL_SPLIT: usize = 4096;

/// Slots per work item when one node's box or partition is computed in
/// parallel (nodes of at least twice this many, i.e. the top levels, where
/// the children's parallel builds have not started yet). Fixed, and the
/// partition is a stable counting sort, so the result is the serial one.
const PARTITION_CHUNK: usize = 1 << 15;

/// The pair rule of the module header; the single definition that the tree
/// and the brute-force reference both use.
#[inline]
pub fn interacts(xi: &Vec3, xj: &Vec3, hi: f64, hj: f64, support: f64) -> bool {
    pair_within(xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2], hi, hj, support)
}

/// [`interacts`] on the separation components, for the packed hot loop.
#[inline(always)]
fn pair_within(dx: f64, dy: f64, dz: f64, hi: f64, hj: f64, support: f64) -> bool {
    let reach = 0.5 * support * (hi + hj);
    dx * dx + dy * dy + dz * dz < reach * reach
}

/// One tree node: tight bounding box, max h, a range of the permutation and
/// a contiguous run of children (none for a leaf).
#[derive(Debug, Clone)]
struct Node {
    lo: [f64; 3],
    hi: [f64; 3],
    hmax: f64,
    start: u32,
    end: u32,
    first_child: u32,
    n_child: u32,
}

impl Node {
    /// Squared distance from `x` to the box (0 inside).
    #[inline]
    fn dist2(&self, x: &[f64; 3]) -> f64 {
        let mut d2 = 0.0;
        for ((&x, &lo), &hi) in x.iter().zip(&self.lo).zip(&self.hi) {
            let d = if x < lo {
                lo - x
            } else if x > hi {
                x - hi
            } else {
                0.0
            };
            d2 += d * d;
        }
        d2
    }
}

impl Node {
    /// The largest side of the box along the active axes.
    #[inline]
    fn side(&self, dim: usize) -> f64 {
        (0..dim).fold(0.0f64, |m, a| m.max(self.hi[a] - self.lo[a]))
    }

    /// Squared gap between two boxes (0 if they overlap).
    #[inline]
    fn box_dist2(&self, other: &Node) -> f64 {
        let mut d2 = 0.0;
        for a in 0..3 {
            let d = if other.hi[a] < self.lo[a] {
                self.lo[a] - other.hi[a]
            } else if other.lo[a] > self.hi[a] {
                other.lo[a] - self.hi[a]
            } else {
                0.0
            };
            d2 += d * d;
        }
        d2
    }
}

/// A spatial tree over a set of particles; see the module header.
#[derive(Debug, Clone)]
pub struct Tree {
    dim: usize,
    nodes: Vec<Node>,
    /// Particle index at each tree slot.
    perm: Vec<u32>,
    /// (x, y, z, h) at each tree slot, packed for sequential leaf scans.
    packed: Vec<[f64; 4]>,
    /// Leaf node ids in slot (Morton) order.
    leaves: Vec<u32>,
    /// Each leaf's largest box side when the tree was built (the measure
    /// of [`Tree::refit`]'s growth).
    side0: Vec<f64>,
}

impl Tree {
    /// Build over `pos[..]` (real particles first, then ghosts if any) with
    /// smoothing lengths `h`. Only the first `dim` coordinates are split;
    /// the others still enter distances, so they should be equal (zero).
    pub fn build(pos: &[Vec3], h: &[f64], dim: usize) -> Tree {
        Tree::build_with_split(pos, h, dim, PARALLEL_SPLIT)
    }

    /// [`Tree::build`] with nodes above `parallel_split` particles split in
    /// parallel (the tests compare split sizes).
    fn build_with_split(pos: &[Vec3], h: &[f64], dim: usize, parallel_split: usize) -> Tree {
        debug_assert_eq!(pos.len(), h.len());
        debug_assert!((1..=3).contains(&dim));
        debug_assert!(pos.len() < u32::MAX as usize);
        let n = pos.len();
        let dim = dim.clamp(1, 3);
        let packed: Vec<[f64; 4]> = pos
            .par_iter()
            .zip(h)
            .map(|(x, &hh)| [x[0], x[1], x[2], hh])
            .collect();
        let perm: Vec<u32> = (0..n as u32).collect();
        if n == 0 {
            return Tree {
                dim,
                nodes: Vec::new(),
                perm,
                packed,
                leaves: Vec::new(),
                side0: Vec::new(),
            };
        }
        let (nodes, perm, packed) = build_nodes(dim, packed, perm, parallel_split);
        let mut leaves: Vec<u32> = (0..nodes.len() as u32)
            .filter(|&id| nodes[id as usize].n_child == 0)
            .collect();
        leaves.sort_unstable_by_key(|&id| nodes[id as usize].start);
        let side0 = leaves
            .iter()
            .map(|&id| nodes[id as usize].side(dim))
            .collect();
        Tree {
            dim,
            nodes,
            perm,
            packed,
            leaves,
            side0,
        }
    }

    /// Refit the tree to moved particles (the same entries, `pos` and `h`
    /// of every one): each node keeps its particles, its box and hmax are
    /// recomputed bottom-up — a leaf's from its particles, a parent's from
    /// its children — so every box is again the tight box of its particles
    /// and every query gives the lists of the moved particles exactly (the
    /// prune needs boxes that hold their particles, not boxes cut at the
    /// centres). O(N), without the partition of a build; the boxes may
    /// overlap more than a build's, which costs the queries time only.
    /// Returns the largest growth of a leaf's largest box side since the
    /// build, in units of the leaf's hmax: the caller's measure of when a
    /// rebuild pays.
    pub fn refit(&mut self, pos: &[Vec3], h: &[f64]) -> f64 {
        debug_assert_eq!(pos.len(), self.len());
        debug_assert_eq!(h.len(), self.len());
        self.packed
            .par_iter_mut()
            .zip(self.perm.par_iter())
            .with_min_len(PARTITION_CHUNK)
            .for_each(|(p, &i)| {
                let (x, hh) = (pos[i as usize], h[i as usize]);
                *p = [x[0], x[1], x[2], hh];
            });
        let packed = &self.packed;
        let nodes = &self.nodes;
        let boxes: Vec<NodeBox> = self
            .leaves
            .par_iter()
            .with_min_len(LEAVES_PER_TASK)
            .map(|&id| {
                let nd = &nodes[id as usize];
                node_box(&packed[nd.start as usize..nd.end as usize])
            })
            .collect();
        let mut growth = 0.0f64;
        for ((&id, (lo, hi, hmax)), &side0) in self.leaves.iter().zip(boxes).zip(&self.side0) {
            let nd = &mut self.nodes[id as usize];
            (nd.lo, nd.hi, nd.hmax) = (lo, hi, hmax);
            growth = growth.max((nd.side(self.dim) - side0) / hmax);
        }
        // children come after their parent (both builds number them so)
        for id in (0..self.nodes.len()).rev() {
            let nd = &self.nodes[id];
            if nd.n_child == 0 {
                continue;
            }
            debug_assert!(nd.first_child as usize > id);
            let kids = nd.first_child as usize..(nd.first_child + nd.n_child) as usize;
            let merged = self.nodes[kids]
                .iter()
                .map(|k| (k.lo, k.hi, k.hmax))
                .fold(empty_box(), merge_box);
            let nd = &mut self.nodes[id];
            (nd.lo, nd.hi, nd.hmax) = merged;
        }
        growth
    }

    /// Active dimensions of the tree.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of particles in the tree.
    pub fn len(&self) -> usize {
        self.perm.len()
    }

    pub fn is_empty(&self) -> bool {
        self.perm.is_empty()
    }

    /// Calls `f(j)` for every j != i with |x_i - x_j| < support * (h_i + h_j)/2
    /// (the rule of [`interacts`]); the order is tree order, not sorted.
    pub fn for_each_neighbour(
        &self,
        pos: &[Vec3],
        h: &[f64],
        i: usize,
        support: f64,
        mut f: impl FnMut(usize),
    ) {
        let xi = pos[i];
        let hi = h[i];
        let xa = [xi[0], xi[1], xi[2]];
        let half = 0.5 * support;
        self.walk(
            |node| {
                let reach = half * (hi + node.hmax);
                node.dist2(&xa) < reach * reach
            },
            |slot| {
                let [x, y, z, hj] = self.packed[slot];
                let j = self.perm[slot] as usize;
                if j != i && pair_within(xi[0] - x, xi[1] - y, xi[2] - z, hi, hj, support) {
                    f(j);
                }
            },
        );
    }

    /// All particles j with |x − x_j| < r, appended to `out` after clearing
    /// it, in ascending index order (for probes and bonds).
    pub fn within(&self, pos: &[Vec3], x: Vec3, r: f64, out: &mut Vec<usize>) {
        debug_assert_eq!(pos.len(), self.len());
        out.clear();
        let xa = [x[0], x[1], x[2]];
        let r2 = r * r;
        self.walk(
            |node| node.dist2(&xa) < r2,
            |slot| {
                let [px, py, pz, _] = self.packed[slot];
                if (x - Vec3::new(px, py, pz)).norm_squared() < r2 {
                    out.push(self.perm[slot] as usize);
                }
            },
        );
        out.sort_unstable();
    }

    /// The k nearest particles to particle i (excluding i), nearest first,
    /// ties by index. Fewer than k when the tree holds fewer others.
    pub fn nearest(&self, pos: &[Vec3], i: usize, k: usize) -> Vec<usize> {
        debug_assert_eq!(pos.len(), self.len());
        if k == 0 {
            return Vec::new();
        }
        let xi = pos[i];
        let xa = [xi[0], xi[1], xi[2]];
        // Best candidates so far, kept sorted by (d², j); k is small for bonds.
        let mut best: Vec<(f64, usize)> = Vec::with_capacity(k + 1);
        let mut stack = vec![0u32];
        while let Some(id) = stack.pop() {
            let node = &self.nodes[id as usize];
            // Keep a box at equal distance: it may hold a tie of lower index.
            if best.len() == k && node.dist2(&xa) > best[k - 1].0 {
                continue;
            }
            if node.n_child == 0 {
                for slot in node.start as usize..node.end as usize {
                    let j = self.perm[slot] as usize;
                    if j == i {
                        continue;
                    }
                    let [x, y, z, _] = self.packed[slot];
                    let cand = ((xi - Vec3::new(x, y, z)).norm_squared(), j);
                    if best.len() == k && !lex_less(cand, best[k - 1]) {
                        continue;
                    }
                    let at = best.partition_point(|&b| lex_less(b, cand));
                    best.insert(at, cand);
                    best.truncate(k);
                }
            } else {
                // Visit the nearest child first so the bound tightens early.
                let kids = node.first_child..node.first_child + node.n_child;
                let mut order: Vec<(f64, u32)> = kids
                    .map(|c| (self.nodes[c as usize].dist2(&xa), c))
                    .collect();
                order.sort_unstable_by(|a, b| b.0.total_cmp(&a.0));
                stack.extend(order.into_iter().map(|(_, c)| c));
            }
        }
        best.into_iter().map(|(_, j)| j).collect()
    }

    /// Depth-first walk: descend into nodes `open` accepts and call `leaf`
    /// on every slot of each accepted leaf.
    #[inline]
    fn walk(&self, open: impl Fn(&Node) -> bool, mut leaf: impl FnMut(usize)) {
        self.walk_leaves(open, |node| {
            for slot in node.start as usize..node.end as usize {
                leaf(slot);
            }
        });
    }

    /// Depth-first walk: descend into nodes `open` accepts and call `leaf`
    /// on each accepted leaf node, in slot order.
    #[inline]
    fn walk_leaves<'a>(&'a self, open: impl Fn(&Node) -> bool, mut leaf: impl FnMut(&'a Node)) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = [0u32; 8 * MAX_DEPTH + 8];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if !open(node) {
                continue;
            }
            if node.n_child == 0 {
                leaf(node);
            } else {
                // Reverse push so children pop in Morton order. At most
                // MAX_DEPTH + 1 levels each leave ≤ 7 pending, so it fits.
                debug_assert!(top + node.n_child as usize <= stack.len());
                for c in (node.first_child..node.first_child + node.n_child).rev() {
                    stack[top] = c;
                    top += 1;
                }
            }
        }
    }

    /// Neighbour lists of the query particles (index in `query`) in leaf
    /// `id`: one tree walk for the whole leaf collects the leaves within
    /// reach of its box, then each particle scans those. Each list is
    /// sorted in `list` and appended, encoded ([`encode_list`]), to `flat`;
    /// its (i, length, words) to `heads`. A leaf with at least `union_min`
    /// query particles sorts the near leaves' particles by index once
    /// (in `cand`), and each of its lists is that scan filtered, already in
    /// order: one sort of the leaf's candidates in place of one per list.
    #[allow(clippy::too_many_arguments)]
    fn leaf_lists<'a, Q: Query>(
        &'a self,
        id: u32,
        near: &mut Vec<&'a Node>,
        query: &Q,
        support: f64,
        union_min: usize,
        bufs: &mut LeafBufs,
    ) {
        let leaf = &self.nodes[id as usize];
        let members = &self.perm[leaf.start as usize..leaf.end as usize];
        let queried = members.iter().filter(|&&i| query.has(i as usize)).count();
        if queried == 0 {
            return;
        }
        let half = 0.5 * support;
        // the box and largest h of the leaf's query particles: where only
        // some are queried (the due particles of a substep) it prunes
        // tighter than the leaf's own
        let qbox = if queried == members.len() {
            leaf.clone()
        } else {
            let slots = (leaf.start as usize..leaf.end as usize)
                .filter(|&s| query.has(self.perm[s] as usize))
                .map(|s| self.packed[s]);
            let (lo, hi, hmax) = slots.fold(empty_box(), |b, p| {
                merge_box(b, ([p[0], p[1], p[2]], [p[0], p[1], p[2]], p[3]))
            });
            Node {
                lo,
                hi,
                hmax,
                ..leaf.clone()
            }
        };
        near.clear();
        self.walk_leaves(
            |node| {
                let reach = half * (qbox.hmax + node.hmax);
                qbox.box_dist2(node) < reach * reach
            },
            |node| near.push(node),
        );
        let LeafBufs {
            list,
            cand,
            soa,
            inside,
            heads,
            flat,
        } = bufs;
        let by_union = queried >= union_min;
        if by_union {
            // (index, slot) in one word: a sort of plain integers; then the
            // candidates' (x, y, z, h, index) in that order, column by
            // column, so each particle's test is one loop without branches
            // (only the particles in reach of the query box: no query
            // particle's test would pass on the others)
            cand.clear();
            for node in near.iter() {
                for slot in node.start..node.end {
                    let p = &self.packed[slot as usize];
                    let reach = half * (qbox.hmax + p[3]);
                    if qbox.dist2(&[p[0], p[1], p[2]]) < reach * reach {
                        cand.push(u64::from(self.perm[slot as usize]) << 32 | u64::from(slot));
                    }
                }
            }
            cand.sort_unstable();
            soa.clear();
            for &c in cand.iter() {
                let p = &self.packed[(c & u64::from(u32::MAX)) as usize];
                soa.x.push(p[0]);
                soa.y.push(p[1]);
                soa.z.push(p[2]);
                soa.h.push(p[3]);
                soa.j.push((c >> 32) as u32);
            }
            inside.resize(cand.len(), false);
        }
        for s in leaf.start as usize..leaf.end as usize {
            let i = self.perm[s];
            if !query.has(i as usize) {
                continue;
            }
            let [x, y, z, hi] = self.packed[s];
            list.clear();
            if by_union {
                for ((((t, &cx), &cy), &cz), &ch) in inside
                    .iter_mut()
                    .zip(&soa.x)
                    .zip(&soa.y)
                    .zip(&soa.z)
                    .zip(&soa.h)
                {
                    *t = pair_within(x - cx, y - cy, z - cz, hi, ch, support);
                }
                list.resize(cand.len(), 0);
                let k = compact(list, 0, inside.iter().copied().zip(&soa.j), i);
                list.truncate(k);
            } else {
                let xa = [x, y, z];
                for node in near.iter() {
                    let reach = half * (hi + node.hmax);
                    if node.dist2(&xa) >= reach * reach {
                        continue;
                    }
                    let range = node.start as usize..node.end as usize;
                    let at = list.len();
                    list.resize(at + range.len(), 0);
                    let tests = self.packed[range.clone()]
                        .iter()
                        .map(|p| pair_within(x - p[0], y - p[1], z - p[2], hi, p[3], support));
                    let k = compact(list, at, tests.zip(&self.perm[range]), i);
                    list.truncate(k);
                }
                list.sort_unstable();
            }
            let before = flat.len();
            encode_list(list, flat);
            heads.push((i, list.len() as u32, (flat.len() - before) as u32));
        }
    }
}

/// Writes the candidates j ≠ i whose test passed to `out[at..]`, in their
/// order, and returns the end of what it wrote. Every candidate is written
/// and only a passing one advances the end: no branch on the test, whose
/// outcome (about one candidate in ten passes) a branch would mispredict.
#[inline(always)]
fn compact<'c, T>(out: &mut [u32], at: usize, tests: T, i: u32) -> usize
where
    T: Iterator<Item = (bool, &'c u32)>,
{
    let mut k = at;
    for (t, &j) in tests {
        out[k] = j;
        k += usize::from(t & (j != i));
    }
    k
}

/// The working buffers of one work item of [`lists_with`]: a list, the
/// candidates of a leaf (index << 32 | slot) and their columns, the pair
/// tests of one particle, the heads and encoded lists.
#[derive(Default)]
struct LeafBufs {
    list: Vec<u32>,
    cand: Vec<u64>,
    soa: Columns,
    inside: Vec<bool>,
    heads: Vec<(u32, u32, u32)>,
    flat: Vec<u16>,
}

/// Candidates as columns: positions, smoothing lengths, indices.
#[derive(Default)]
struct Columns {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    h: Vec<f64>,
    j: Vec<u32>,
}

impl Columns {
    fn clear(&mut self) {
        self.x.clear();
        self.y.clear();
        self.z.clear();
        self.h.clear();
        self.j.clear();
    }
}

/// Strict lexicographic order on (d², index).
#[inline]
fn lex_less(a: (f64, usize), b: (f64, usize)) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
}

/// Builds the nodes over `packed` and `perm` (sorted in place into tree
/// order). Nodes larger than `parallel_split` are split one at a time with
/// their children built in parallel ([`build_range`]).
fn build_nodes(
    dim: usize,
    mut packed: Vec<[f64; 4]>,
    mut perm: Vec<u32>,
    parallel_split: usize,
) -> (Vec<Node>, Vec<u32>, Vec<[f64; 4]>) {
    let n = perm.len();
    // Scratch is written before it is read (zeroed pages cost nothing until
    // touched, where a clone copies).
    let mut scratch_packed = vec![[0.0; 4]; n];
    let mut scratch_perm = vec![0u32; n];
    let mut codes = vec![0u8; n];
    let slices = Slices {
        packed: &mut packed,
        perm: &mut perm,
        scratch_packed: &mut scratch_packed,
        scratch_perm: &mut scratch_perm,
        codes: &mut codes,
    };
    let nodes = build_range(dim, slices, 0, parallel_split);
    (nodes, perm, packed)
}

/// The working arrays of one range of slots: the packed (x, h) and the
/// permutation are sorted together, so every pass reads memory
/// sequentially. Node `start`/`end` are relative to the range.
struct Slices<'a> {
    packed: &'a mut [[f64; 4]],
    perm: &'a mut [u32],
    scratch_packed: &'a mut [[f64; 4]],
    scratch_perm: &'a mut [u32],
    codes: &'a mut [u8],
}

/// The subtree over one range, root first, with range-relative slots.
///
/// A range of at most `parallel_split` slots is built serially
/// ([`Slices::split_serial`]). A larger one is split here and each child
/// range built by a recursive call in parallel; the children's node lists
/// are then joined in child order. Every split depends only on the
/// particles of its own range, so the permutation, the packed copy and
/// every node's box are those of a serial build, and the node numbering is
/// a fixed function of the tree: the output is the same for any thread
/// count.
fn build_range(dim: usize, mut s: Slices<'_>, depth: usize, parallel_split: usize) -> Vec<Node> {
    let n = s.perm.len();
    let root = s.make_node(0, n);
    if n <= parallel_split {
        let mut nodes = vec![root];
        s.split_serial(dim, &mut nodes, depth);
        return nodes;
    }
    let Some(counts) = s.split(dim, &root, depth) else {
        return vec![root];
    };
    if counts.iter().filter(|&&c| c > 0).count() == 1 {
        // All in one child: its box is smaller, so split it again in place
        // rather than add a level with one branch (as the serial build).
        return build_range(dim, s, depth + 1, parallel_split);
    }
    let mut pieces = Vec::new();
    let mut rest = s;
    let mut bases = Vec::new();
    let mut base = 0;
    for &c in counts.iter().filter(|&&c| c > 0) {
        let (head, tail) = rest.split_at(c);
        pieces.push(head);
        bases.push(base);
        base += c;
        rest = tail;
    }
    let subs: Vec<Vec<Node>> = pieces
        .into_par_iter()
        .map(|piece| build_range(dim, piece, depth + 1, parallel_split))
        .collect();
    let k = subs.len();
    let total: usize = subs.iter().map(Vec::len).sum();
    let mut nodes = Vec::with_capacity(1 + total);
    nodes.push(Node {
        first_child: 1,
        n_child: k as u32,
        ..root
    });
    // Child c's own subtree (without its root) goes at offsets[c].
    let mut offsets = Vec::with_capacity(k);
    let mut next = 1 + k;
    for sub in &subs {
        offsets.push(next);
        next += sub.len() - 1;
    }
    let shift = |node: &Node, base: usize, off: usize| Node {
        start: node.start + base as u32,
        end: node.end + base as u32,
        first_child: if node.n_child == 0 {
            0
        } else {
            (off + node.first_child as usize - 1) as u32
        },
        ..node.clone()
    };
    for (c, sub) in subs.iter().enumerate() {
        nodes.push(shift(&sub[0], bases[c], offsets[c]));
    }
    for (c, sub) in subs.iter().enumerate() {
        nodes.extend(
            sub[1..]
                .iter()
                .map(|node| shift(node, bases[c], offsets[c])),
        );
    }
    debug_assert_eq!(nodes.len(), 1 + total);
    nodes
}

impl<'a> Slices<'a> {
    /// The first `at` slots and the rest.
    fn split_at(self, at: usize) -> (Slices<'a>, Slices<'a>) {
        let (p0, p1) = self.packed.split_at_mut(at);
        let (q0, q1) = self.perm.split_at_mut(at);
        let (sp0, sp1) = self.scratch_packed.split_at_mut(at);
        let (sq0, sq1) = self.scratch_perm.split_at_mut(at);
        let (c0, c1) = self.codes.split_at_mut(at);
        (
            Slices {
                packed: p0,
                perm: q0,
                scratch_packed: sp0,
                scratch_perm: sq0,
                codes: c0,
            },
            Slices {
                packed: p1,
                perm: q1,
                scratch_packed: sp1,
                scratch_perm: sq1,
                codes: c1,
            },
        )
    }

    /// Partition `node`'s slots into its 2^dim children and return their
    /// counts in Morton order, or None when the node stays a leaf (few
    /// particles, [`MAX_DEPTH`], or a degenerate box).
    fn split(&mut self, dim: usize, node: &Node, depth: usize) -> Option<[usize; 8]> {
        let (start, end) = (node.start as usize, node.end as usize);
        if end - start <= LEAF_SIZE[dim - 1] || depth >= MAX_DEPTH {
            return None;
        }
        let (lo, hi) = (node.lo, node.hi);
        // Degenerate box: all particles coincide on the active axes.
        if (0..dim).all(|a| lo[a] == hi[a]) {
            return None;
        }
        let mid: [f64; 3] = std::array::from_fn(|a| 0.5 * (lo[a] + hi[a]));
        Some(self.partition(dim, start, end, &mid))
    }

    /// Serial build below `nodes[0]` (the range's root): nodes are created
    /// when their parent is split, so siblings sit together; a work stack
    /// of (node, depth) replaces recursion.
    fn split_serial(&mut self, dim: usize, nodes: &mut Vec<Node>, depth0: usize) {
        let mut work = vec![(0usize, depth0)];
        while let Some((id, depth)) = work.pop() {
            let Some(counts) = self.split(dim, &nodes[id], depth) else {
                continue;
            };
            let first = nodes.len();
            let mut s = nodes[id].start as usize;
            for &c in counts.iter().filter(|&&c| c > 0) {
                nodes.push(self.make_node(s, s + c));
                s += c;
            }
            let n_child = nodes.len() - first;
            if n_child == 1 {
                // All in one child: its box is smaller, so split it again
                // in place rather than add a level with one branch.
                let only = nodes.pop().expect("one child was pushed");
                nodes[id] = only;
                work.push((id, depth + 1));
                continue;
            }
            nodes[id].first_child = first as u32;
            nodes[id].n_child = n_child as u32;
            // Push in reverse so the first child is built first (locality).
            work.extend((first..nodes.len()).rev().map(|c| (c, depth + 1)));
        }
    }

    /// A node over slots `start..end` with its tight box and max h (min and
    /// max are exact, so a parallel reduction over chunks gives the same
    /// box).
    fn make_node(&self, start: usize, end: usize) -> Node {
        let slots = &self.packed[start..end];
        let (lo, hi, hmax) = if slots.len() >= 2 * PARTITION_CHUNK {
            slots
                .par_chunks(PARTITION_CHUNK)
                .map(node_box)
                .reduce(empty_box, merge_box)
        } else {
            node_box(slots)
        };
        Node {
            lo,
            hi,
            hmax,
            start: start as u32,
            end: end as u32,
            first_child: 0,
            n_child: 0,
        }
    }

    /// Stable counting sort of slots `start..end` into the 2^dim children
    /// around `mid`; returns the child counts in Morton order.
    fn partition(&mut self, dim: usize, start: usize, end: usize, mid: &[f64; 3]) -> [usize; 8] {
        if end - start >= 2 * PARTITION_CHUNK {
            return self.partition_chunked(dim, start, end, mid, PARTITION_CHUNK);
        }
        let mut counts = [0usize; 8];
        let packed = &mut self.packed[start..end];
        let perm = &mut self.perm[start..end];
        let codes = &mut self.codes[start..end];
        for (c, p) in codes.iter_mut().zip(packed.iter()) {
            *c = child_code(dim, p, mid);
            counts[*c as usize] += 1;
        }
        let mut offset = [0usize; 8];
        for k in 1..8 {
            offset[k] = offset[k - 1] + counts[k - 1];
        }
        let sp = &mut self.scratch_packed[start..end];
        let sq = &mut self.scratch_perm[start..end];
        for (k, &c) in codes.iter().enumerate() {
            let o = &mut offset[c as usize];
            sp[*o] = packed[k];
            sq[*o] = perm[k];
            *o += 1;
        }
        packed.copy_from_slice(sp);
        perm.copy_from_slice(sq);
        counts
    }

    /// [`Slices::partition`] in parallel over chunks of `chunk` slots: each
    /// chunk codes and counts its slots, the destination of (child k,
    /// chunk c) is child k's start plus the counts of k in the chunks
    /// before c, and each chunk scatters into its own disjoint pieces. The
    /// order within a child is the slots' order, as in the serial sort.
    fn partition_chunked(
        &mut self,
        dim: usize,
        start: usize,
        end: usize,
        mid: &[f64; 3],
        chunk: usize,
    ) -> [usize; 8] {
        let packed = &mut self.packed[start..end];
        let perm = &mut self.perm[start..end];
        let codes = &mut self.codes[start..end];
        let chunk_counts: Vec<[usize; 8]> = codes
            .par_chunks_mut(chunk)
            .zip(packed.par_chunks(chunk))
            .map(|(cs, ps)| {
                let mut counts = [0usize; 8];
                for (c, p) in cs.iter_mut().zip(ps) {
                    *c = child_code(dim, p, mid);
                    counts[*c as usize] += 1;
                }
                counts
            })
            .collect();
        let mut counts = [0usize; 8];
        for cc in &chunk_counts {
            for k in 0..8 {
                counts[k] += cc[k];
            }
        }
        // Cut the scratch arrays into the (child, chunk) pieces, child-major.
        let n_chunks = chunk_counts.len();
        let mut pieces: Vec<Vec<ChildPiece>> =
            (0..n_chunks).map(|_| Vec::with_capacity(8)).collect();
        let mut sp = &mut self.scratch_packed[start..end];
        let mut sq = &mut self.scratch_perm[start..end];
        for k in 0..8 {
            for (c, cc) in chunk_counts.iter().enumerate() {
                let (a, rest_p) = std::mem::take(&mut sp).split_at_mut(cc[k]);
                let (b, rest_q) = std::mem::take(&mut sq).split_at_mut(cc[k]);
                sp = rest_p;
                sq = rest_q;
                pieces[c].push((a, b));
            }
        }
        pieces
            .into_par_iter()
            .zip(codes.par_chunks(chunk))
            .zip(packed.par_chunks(chunk).zip(perm.par_chunks(chunk)))
            .for_each(|((mut dest, cs), (ps, qs))| {
                let mut fill = [0usize; 8];
                for ((&c, p), q) in cs.iter().zip(ps).zip(qs) {
                    let k = c as usize;
                    dest[k].0[fill[k]] = *p;
                    dest[k].1[fill[k]] = *q;
                    fill[k] += 1;
                }
            });
        let sp = &self.scratch_packed[start..end];
        let sq = &self.scratch_perm[start..end];
        packed
            .par_chunks_mut(chunk)
            .zip(sp.par_chunks(chunk))
            .for_each(|(d, s)| d.copy_from_slice(s));
        perm.par_chunks_mut(chunk)
            .zip(sq.par_chunks(chunk))
            .for_each(|(d, s)| d.copy_from_slice(s));
        counts
    }
}

/// The child (Morton code) of a packed point around `mid`.
#[inline]
fn child_code(dim: usize, p: &[f64; 4], mid: &[f64; 3]) -> u8 {
    let mut code = 0u8;
    for a in 0..dim {
        code |= u8::from(p[a] >= mid[a]) << a;
    }
    code
}

type NodeBox = ([f64; 3], [f64; 3], f64);

/// One chunk's destination for one child: its packed points and indices.
type ChildPiece<'a> = (&'a mut [[f64; 4]], &'a mut [u32]);

fn empty_box() -> NodeBox {
    (
        [f64::INFINITY; 3],
        [f64::NEG_INFINITY; 3],
        f64::NEG_INFINITY,
    )
}

/// The tight box and largest h of some packed points.
fn node_box(slots: &[[f64; 4]]) -> NodeBox {
    let (mut lo, mut hi, mut hmax) = empty_box();
    for p in slots {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
        hmax = hmax.max(p[3]);
    }
    (lo, hi, hmax)
}

fn merge_box(a: NodeBox, b: NodeBox) -> NodeBox {
    (
        std::array::from_fn(|k| a.0[k].min(b.0[k])),
        std::array::from_fn(|k| a.1[k].max(b.1[k])),
        a.2.max(b.2),
    )
}

/// Neighbour lists of a range of query particles (the real ones, or an MPI
/// rank's share of them), each sorted by j ascending — deterministic
/// regardless of thread count and of the range.
///
/// The lists stay in the blocks the parallel build wrote them in (one per
/// work item, lists in visit order) and each particle records where its
/// list is: no list is copied into a combined array, so building the lists
/// needs their memory once, not twice. A list is held encoded
/// ([`encode_list`]): its first index in two 16-bit words, then the gaps
/// to the next index, one word each (three for a gap of 2^16 − 1 or more).
/// Particles that are near in space are near in index in the decks'
/// lattices (filled row by row), so almost every gap takes one word: 2
/// bytes per candidate instead of 4.
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    blocks: Vec<Vec<u16>>,
    /// Particle i's list is `len` indices encoded from `blocks[b][o..]`
    /// for `at[i - first] = (b, o, len)`.
    at: Vec<(u32, u32, u32)>,
    /// The first query particle.
    first: usize,
}

/// The word that announces a gap written in the two words after it.
const LONG_GAP: u16 = u16::MAX;

/// Appends the encoding of `list` (ascending, unique) to `out`: the first
/// index as (low, high) 16-bit words, then each gap j_k − j_(k−1) ≥ 1 as
/// one word if it is below [`LONG_GAP`], else as [`LONG_GAP`], low, high.
pub fn encode_list(list: &[u32], out: &mut Vec<u16>) {
    let Some((&first, rest)) = list.split_first() else {
        return;
    };
    out.extend_from_slice(&[first as u16, (first >> 16) as u16]);
    let mut prev = first;
    for &j in rest {
        debug_assert!(j > prev, "a list is ascending and unique");
        let gap = j - prev;
        if gap < u32::from(LONG_GAP) {
            out.push(gap as u16);
        } else {
            out.extend_from_slice(&[LONG_GAP, gap as u16, (gap >> 16) as u16]);
        }
        prev = j;
    }
}

/// The neighbours of one particle, decoded in ascending order.
#[derive(Debug, Clone)]
pub struct Neighbours<'a> {
    words: &'a [u16],
    left: usize,
    next: u32,
}

impl Iterator for Neighbours<'_> {
    type Item = u32;
    #[inline(always)]
    fn next(&mut self) -> Option<u32> {
        if self.left == 0 {
            return None;
        }
        let j = self.next;
        self.left -= 1;
        if self.left > 0 {
            let (gap, used) = match self.words {
                [LONG_GAP, lo, hi, ..] => (u32::from(*lo) | u32::from(*hi) << 16, 3),
                [g, ..] => (u32::from(*g), 1),
                [] => unreachable!("a list holds the words of its length"),
            };
            self.words = &self.words[used..];
            self.next = j + gap;
        }
        Some(j)
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        (self.left, Some(self.left))
    }
}

impl ExactSizeIterator for Neighbours<'_> {}

impl NeighbourList {
    /// Neighbours of particle i, ascending.
    #[inline]
    pub fn of(&self, i: usize) -> Neighbours<'_> {
        let (b, o, len) = self.at[i - self.first];
        let words = &self.blocks[b as usize][o as usize..];
        if len == 0 {
            return Neighbours {
                words,
                left: 0,
                next: 0,
            };
        }
        Neighbours {
            words: &words[2..],
            left: len as usize,
            next: u32::from(words[0]) | u32::from(words[1]) << 16,
        }
    }

    /// Neighbours of particle i, ascending, as a vector.
    pub fn list(&self, i: usize) -> Vec<u32> {
        self.of(i).collect()
    }

    /// The number of neighbours of particle i.
    #[inline]
    pub fn count(&self, i: usize) -> usize {
        self.at[i - self.first].2 as usize
    }

    /// Calls `f` on particle i's neighbours in ascending order, `B` (or,
    /// last, fewer) at a time: the batches of the pair loops, decoded into
    /// a buffer on the stack.
    #[inline(always)]
    pub fn for_each_batch<const B: usize>(&self, i: usize, mut f: impl FnMut(&[u32])) {
        let (b, o, len) = self.at[i - self.first];
        if len == 0 {
            return;
        }
        let words = &self.blocks[b as usize][o as usize..];
        let mut js = [0u32; B];
        let mut j = u32::from(words[0]) | u32::from(words[1]) << 16;
        let mut w = 2;
        js[0] = j;
        let mut n = 1;
        let mut left = len as usize - 1;
        loop {
            while n < B && left > 0 {
                let gap = if words[w] == LONG_GAP {
                    w += 3;
                    u32::from(words[w - 2]) | u32::from(words[w - 1]) << 16
                } else {
                    w += 1;
                    u32::from(words[w - 1])
                };
                j += gap;
                js[n] = j;
                n += 1;
                left -= 1;
            }
            f(&js[..n]);
            if left == 0 {
                return;
            }
            n = 0;
        }
    }

    /// Total number of (i, j) entries (each symmetric pair between two
    /// query particles counts twice).
    pub fn n_pairs(&self) -> usize {
        self.at.iter().map(|&(_, _, len)| len as usize).sum()
    }

    /// Number of query particles.
    pub fn len(&self) -> usize {
        self.at.len()
    }

    /// The query particles: the lists held are those of `queries()`.
    pub fn queries(&self) -> std::ops::Range<usize> {
        self.first..self.first + self.at.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Bytes held by the lists and their index.
    pub fn bytes(&self) -> usize {
        self.blocks.iter().map(|b| 2 * b.capacity()).sum::<usize>() + 12 * self.at.capacity()
    }
}

/// Lists are equal when every particle has the same neighbours (however
/// they are stored).
impl PartialEq for NeighbourList {
    fn eq(&self, other: &Self) -> bool {
        self.queries() == other.queries() && self.queries().all(|i| self.of(i).eq(other.of(i)))
    }
}
impl Eq for NeighbourList {}

/// One work item's output: (i, list length, words) in visit order, and the
/// encoded lists.
type TaskLists = (Vec<(u32, u32, u32)>, Vec<u16>);

/// Parallel (rayon) construction; identical output for any thread count.
/// Work runs leaf by leaf in tree order, in fixed groups of
/// [`LEAVES_PER_TASK`] leaves; each group's sorted lists form one block of
/// the result, so the result does not depend on scheduling.
pub fn neighbour_lists(
    tree: &Tree,
    pos: &[Vec3],
    h: &[f64],
    n_query: usize,
    support: f64,
) -> NeighbourList {
    neighbour_lists_of(tree, pos, h, 0..n_query, support)
}

/// The lists of the query particles `query` only (an MPI rank's share,
/// docs/mpi.md): each list is the one [`neighbour_lists`] gives that
/// particle, and leaves without a query particle are not walked.
pub fn neighbour_lists_of(
    tree: &Tree,
    pos: &[Vec3],
    h: &[f64],
    query: std::ops::Range<usize>,
    support: f64,
) -> NeighbourList {
    debug_assert!(query.end <= pos.len());
    debug_assert_eq!(pos.len(), tree.len());
    debug_assert_eq!(h.len(), tree.len());
    lists_with(tree, &query, query.start, query.len(), support, usize::MAX)
}

/// The particles a list build queries: a range (the reals, an MPI rank's
/// share) or a [`Mask`].
pub trait Query: Sync {
    fn has(&self, i: usize) -> bool;
}

impl Query for std::ops::Range<usize> {
    #[inline(always)]
    fn has(&self, i: usize) -> bool {
        self.contains(&i)
    }
}

/// The particles whose flag is set (individual time steps: the due ones).
pub struct Mask<'a>(pub &'a [bool]);

impl Query for Mask<'_> {
    #[inline(always)]
    fn has(&self, i: usize) -> bool {
        i < self.0.len() && self.0[i]
    }
}

/// The lists of the particles i < mask.len() with mask[i] set, each the one
/// [`neighbour_lists`] gives it; the other particles' lists are empty.
pub fn neighbour_lists_masked(
    tree: &Tree,
    pos: &[Vec3],
    h: &[f64],
    mask: &[bool],
    support: f64,
) -> NeighbourList {
    debug_assert!(mask.len() <= pos.len());
    debug_assert_eq!(pos.len(), tree.len());
    debug_assert_eq!(h.len(), tree.len());
    lists_with(tree, &Mask(mask), 0, mask.len(), support, UNION_MIN)
}

/// The lists of the particles `query` holds among `first..first + n`.
fn lists_with<Q: Query>(
    tree: &Tree,
    query: &Q,
    first: usize,
    n: usize,
    support: f64,
    union_min: usize,
) -> NeighbourList {
    let groups: Vec<TaskLists> = tree
        .leaves
        .par_chunks(LEAVES_PER_TASK)
        .map(|ids| {
            let mut bufs = LeafBufs::default();
            let mut near = Vec::new();
            for &id in ids {
                tree.leaf_lists(id, &mut near, query, support, union_min, &mut bufs);
            }
            // the growth slack goes before the next blocks are built
            bufs.flat.shrink_to_fit();
            (bufs.heads, bufs.flat)
        })
        .collect();
    debug_assert!(
        groups.iter().all(|(_, f)| f.len() <= u32::MAX as usize),
        "more neighbour entries in one block than a u32 can index"
    );
    let mut at = vec![(0u32, 0u32, 0u32); n];
    // (an empty block first, so the lists of unqueried particles are empty)
    let mut blocks = Vec::with_capacity(groups.len() + 1);
    blocks.push(Vec::new());
    for (b, (heads, flat)) in groups.into_iter().enumerate() {
        let mut off = 0u32;
        for (i, c, words) in heads {
            at[i as usize - first] = (b as u32 + 1, off, c);
            off += words;
        }
        blocks.push(flat);
    }
    NeighbourList { blocks, at, first }
}

/// O(N²) reference with the same rule, for tests.
pub fn brute_force_lists(pos: &[Vec3], h: &[f64], n_query: usize, support: f64) -> NeighbourList {
    debug_assert!(n_query <= pos.len());
    let mut at = Vec::with_capacity(n_query);
    let mut words = Vec::new();
    let mut j = Vec::new();
    for i in 0..n_query {
        j.clear();
        for k in 0..pos.len() {
            if k != i && interacts(&pos[i], &pos[k], h[i], h[k], support) {
                j.push(k as u32);
            }
        }
        at.push((0, words.len() as u32, j.len() as u32));
        encode_list(&j, &mut words);
    }
    NeighbourList {
        blocks: vec![words],
        at,
        first: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A canonical form of a tree, independent of node numbering: every
    /// node's (start, end, box, hmax, number of children), depth first in
    /// Morton order.
    /// (start, end, lo, hi, hmax, number of children) of one node.
    type NodeKey = (u32, u32, [f64; 3], [f64; 3], f64, u32);

    fn canonical(tree: &Tree) -> Vec<NodeKey> {
        let mut out = Vec::new();
        let mut stack = vec![0u32];
        while let Some(id) = stack.pop() {
            let nd = &tree.nodes[id as usize];
            out.push((nd.start, nd.end, nd.lo, nd.hi, nd.hmax, nd.n_child));
            stack.extend((nd.first_child..nd.first_child + nd.n_child).rev());
        }
        out
    }

    #[test]
    fn masked_lists_are_the_full_lists_of_the_masked_particles() {
        let mut u = uniform(7);
        let n = 3000;
        let pos: Vec<Vec3> = (0..n).map(|_| Vec3::new(u(), u(), u())).collect();
        let h: Vec<f64> = (0..n).map(|_| 0.03 + 0.04 * u()).collect();
        let tree = Tree::build(&pos, &h, 3);
        let full = neighbour_lists(&tree, &pos, &h, n, 2.4);
        let brute = brute_force_lists(&pos, &h, n, 2.4);
        assert!(full == brute, "the full lists are the brute-force lists");
        // scattered (leaves with a few query particles each) and a block
        // (leaves cut by its face: their query box is smaller than the
        // leaf's box, which prunes the near leaves and candidates tighter)
        let scattered: Vec<bool> = (0..n).map(|i| i % 7 == 3 || i % 11 == 0).collect();
        let block: Vec<bool> = pos.iter().map(|x| x[0] < 0.37 && x[1] < 0.6).collect();
        for mask in [scattered, block] {
            let part = neighbour_lists_masked(&tree, &pos, &h, &mask, 2.4);
            for (i, &due) in mask.iter().enumerate() {
                if due {
                    assert!(full.count(i) > 0, "particle {i} has neighbours");
                    assert_eq!(part.list(i), full.list(i), "particle {i}");
                } else {
                    assert_eq!(part.count(i), 0, "particle {i} was not queried");
                }
            }
        }
    }

    /// A refitted tree is a valid tree of the moved particles: every
    /// particle inside its leaf's box, every node's box the tight box of its
    /// particles and its hmax their largest h (as a fresh build gives
    /// them), and the lists from it are the brute-force lists of the moved
    /// particles; the growth it reports is zero without motion.
    #[test]
    fn refit_tree_gives_the_lists_of_the_moved_particles() {
        let mut u = uniform(99);
        for dim in 1..=3 {
            let n = 2000;
            let mut pos: Vec<Vec3> = (0..n)
                .map(|_| {
                    let mut x = Vec3::zeros();
                    for a in 0..dim {
                        x[a] = u();
                    }
                    x
                })
                .collect();
            let mut h: Vec<f64> = (0..n)
                .map(|_| (0.5 + u()) * (8.0 / n as f64).powf(1.0 / dim as f64))
                .collect();
            let mut tree = Tree::build(&pos, &h, dim);
            assert_eq!(tree.refit(&pos, &h), 0.0, "{dim}D: no motion, no growth");
            // every particle moved by up to a few h, some a long way; h changed
            for (k, (x, hh)) in pos.iter_mut().zip(h.iter_mut()).enumerate() {
                let reach = if k % 50 == 0 { 20.0 } else { 2.0 };
                for a in 0..dim {
                    x[a] += reach * *hh * (u() - 0.5);
                }
                *hh *= 0.7 + 0.6 * u();
            }
            let growth = tree.refit(&pos, &h);
            assert!(growth > 0.0, "{dim}D: the leaves grew");
            for nd in &tree.nodes {
                let slots = &tree.packed[nd.start as usize..nd.end as usize];
                let (lo, hi, hmax) = node_box(slots);
                assert_eq!((nd.lo, nd.hi, nd.hmax), (lo, hi, hmax), "{dim}D node box");
                for (&i, p) in tree.perm[nd.start as usize..nd.end as usize]
                    .iter()
                    .zip(slots)
                {
                    let x = pos[i as usize];
                    assert_eq!(p[..3], [x[0], x[1], x[2]], "{dim}D packed x");
                    assert_eq!(p[3], h[i as usize], "{dim}D packed h");
                    for a in 0..3 {
                        assert!(nd.lo[a] <= x[a] && x[a] <= nd.hi[a], "{dim}D inside");
                    }
                }
            }
            let lists = neighbour_lists(&tree, &pos, &h, n, 2.0);
            let brute = brute_force_lists(&pos, &h, n, 2.0);
            assert!(lists.n_pairs() > 4 * n, "{dim}D: too few pairs to test");
            assert!(lists == brute, "{dim}D: the refit tree's lists differ");
            let mask: Vec<bool> = (0..n).map(|i| i % 3 == 0).collect();
            let part = neighbour_lists_masked(&tree, &pos, &h, &mask, 2.0);
            for i in (0..n).step_by(3) {
                assert_eq!(part.list(i), brute.list(i), "{dim}D masked {i}");
            }
        }
    }

    /// A deterministic uniform generator on [0, 1) (an LCG) for the tests.
    fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The chunked (parallel) partition is the serial stable counting sort:
    /// same slots, same counts, for chunk sizes that divide the range and
    /// that do not, on clustered points with repeats.
    #[test]
    fn chunked_partition_is_the_serial_sort() {
        let mut unit = uniform(777);
        for dim in 1..=3 {
            let n = 3001;
            let packed: Vec<[f64; 4]> = (0..n)
                .map(|k| {
                    let mut p = [0.0; 4];
                    for c in p.iter_mut().take(dim) {
                        *c = if k % 5 == 0 { 0.5 } else { unit() };
                    }
                    p[3] = unit();
                    p
                })
                .collect();
            let mid = [0.5, 0.4, 0.6];
            let run = |chunk: Option<usize>| {
                let mut pk = packed.clone();
                let mut pm: Vec<u32> = (0..n as u32).collect();
                let (mut sp, mut sq, mut cs) = (vec![[0.0; 4]; n], vec![0u32; n], vec![0u8; n]);
                let mut s = Slices {
                    packed: &mut pk,
                    perm: &mut pm,
                    scratch_packed: &mut sp,
                    scratch_perm: &mut sq,
                    codes: &mut cs,
                };
                let counts = match chunk {
                    None => s.partition(dim, 10, n - 10, &mid),
                    Some(c) => s.partition_chunked(dim, 10, n - 10, &mid, c),
                };
                let boxed = s.make_node(10, n - 10);
                (counts, pk, pm, boxed.lo, boxed.hi, boxed.hmax)
            };
            let serial = run(None);
            for chunk in [1, 7, 256, 2981, 5000] {
                assert!(run(Some(chunk)) == serial, "{dim}D chunk {chunk}");
            }
        }
    }

    /// The encoded lists give back their indices, one at a time and in
    /// batches of every size: gaps of one word (up to 2^16 − 2), the gap
    /// equal to the escape word (2^16 − 1) and longer ones, first indices
    /// above 2^16 and up to u32::MAX, empty and one-entry lists.
    #[test]
    fn encoded_lists_decode_to_their_indices() {
        let long = u32::from(LONG_GAP);
        let lists: Vec<Vec<u32>> = vec![
            vec![],
            vec![0],
            vec![u32::MAX],
            vec![70_000, 70_001, 70_001 + long - 1, 70_001 + 2 * long - 1],
            vec![
                3,
                3 + long,
                3 + 2 * long + 1,
                5_000_000,
                u32::MAX - 1,
                u32::MAX,
            ],
            (0..200).map(|k| 17 * k * k + k).collect(),
        ];
        let mut words = Vec::new();
        let mut at = Vec::new();
        for l in &lists {
            at.push((0, words.len() as u32, l.len() as u32));
            encode_list(l, &mut words);
        }
        // one word per short gap, three per long one, two for the first
        assert_eq!(
            words.len(),
            2 + 2 + (2 + 1 + 1 + 3) + (2 + 3 + 3 + 3 + 3 + 1) + (2 + 199)
        );
        let nl = NeighbourList {
            blocks: vec![words],
            at,
            first: 0,
        };
        for (i, l) in lists.iter().enumerate() {
            assert_eq!(&nl.list(i), l, "list {i}");
            assert_eq!(nl.of(i).len(), l.len());
            assert_eq!(nl.count(i), l.len());
            let batched = |b: usize| {
                let mut got = Vec::new();
                let mut sizes = Vec::new();
                let mut take = |c: &[u32]| {
                    sizes.push(c.len());
                    got.extend_from_slice(c);
                };
                match b {
                    1 => nl.for_each_batch::<1>(i, &mut take),
                    3 => nl.for_each_batch::<3>(i, &mut take),
                    _ => nl.for_each_batch::<32>(i, &mut take),
                }
                (got, sizes)
            };
            for b in [1, 3, 32] {
                let (got, sizes) = batched(b);
                assert_eq!(&got, l, "list {i} in batches of {b}");
                // full batches, the last one possibly short, none empty
                assert!(sizes.iter().rev().skip(1).all(|&n| n == b));
                assert!(sizes.iter().all(|&n| (1..=b).contains(&n)));
            }
        }
    }

    /// The tree and the lists are the same in a pool of 1, 2 and 3 threads:
    /// 70,000 points, so the top levels take the chunked partition and box
    /// (nodes of at least 2 · PARTITION_CHUNK slots) and the nodes above
    /// PARALLEL_SPLIT are built in parallel; clustered, with repeats.
    #[test]
    fn tree_and_lists_do_not_depend_on_the_thread_count() {
        let n = 70_000;
        assert!(
            n >= 2 * PARTITION_CHUNK,
            "the top levels take the chunked path"
        );
        let mut unit = uniform(4242);
        for dim in 1..=3 {
            let mut pos = Vec::with_capacity(n);
            let mut h = Vec::with_capacity(n);
            for k in 0..n {
                let mut x = Vec3::zeros();
                for a in 0..dim {
                    x[a] = if k % 4 == 0 {
                        0.3 + 0.05 * unit()
                    } else {
                        unit()
                    };
                }
                if k % 1000 == 0 {
                    x = Vec3::new(0.25, 0.25, 0.0);
                }
                pos.push(x);
                // about 10 neighbours in every dimension
                h.push((0.7 + 0.6 * unit()) * (10.0 / n as f64).powf(1.0 / dim as f64) / 2.0);
            }
            let in_pool = |threads: usize| {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .expect("a test thread pool");
                pool.install(|| {
                    let tree = Tree::build(&pos, &h, dim);
                    let lists = neighbour_lists(&tree, &pos, &h, n, 2.0);
                    (tree, lists)
                })
            };
            let (one, one_lists) = in_pool(1);
            assert!(one_lists.n_pairs() > 5 * n, "{dim}D: too few pairs to test");
            for threads in [2, 3] {
                let (par, par_lists) = in_pool(threads);
                assert_eq!(par.perm, one.perm, "{dim}D {threads} threads");
                assert_eq!(par.packed, one.packed, "{dim}D {threads} threads");
                assert_eq!(canonical(&par), canonical(&one), "{dim}D {threads} threads");
                assert!(
                    par_lists == one_lists,
                    "{dim}D {threads} threads: lists differ"
                );
            }
        }
    }

    /// The parallel split gives the serial build's tree (same slots, same
    /// boxes, same shape) and the same lists; clustered points with
    /// coincident ones exercise the one-child and degenerate-box cases.
    #[test]
    fn parallel_split_builds_the_serial_tree() {
        let mut unit = uniform(12345);
        for dim in 1..=3 {
            let n = 5000;
            let mut pos = Vec::with_capacity(n);
            let mut h = Vec::with_capacity(n);
            for k in 0..n {
                let mut x = Vec3::zeros();
                for a in 0..dim {
                    // a dense cluster in a sparse cloud, and a few repeats
                    x[a] = if k % 3 == 0 { 0.01 * unit() } else { unit() };
                }
                if k % 97 == 0 {
                    x = Vec3::new(0.5, 0.5, 0.0);
                }
                pos.push(x);
                h.push(0.01 + 0.02 * unit());
            }
            let serial = Tree::build_with_split(&pos, &h, dim, usize::MAX);
            for split in [64, 500] {
                let par = Tree::build_with_split(&pos, &h, dim, split);
                assert_eq!(par.perm, serial.perm, "{dim}D split {split}");
                assert_eq!(par.packed, serial.packed, "{dim}D split {split}");
                assert_eq!(par.nodes.len(), serial.nodes.len());
                assert_eq!(canonical(&par), canonical(&serial), "{dim}D split {split}");
                let a = neighbour_lists(&par, &pos, &h, n, 2.0);
                let b = neighbour_lists(&serial, &pos, &h, n, 2.0);
                assert!(a == b, "{dim}D split {split}: lists differ");
            }
        }
    }
}
