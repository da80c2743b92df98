//! Neighbour search against brute force and hand-counted lattices: lists,
//! `within`, `nearest`, symmetry and thread-count independence, on uniform,
//! clustered and coincident particle sets with variable h.

use sphc::particles::Vec3;
use sphc::tree::{brute_force_lists, neighbour_lists, neighbour_lists_of, NeighbourList, Tree};

/// Support of the cubic spline in units of h.
const SUPPORT: f64 = 2.0;

use sphc::setup::SplitMix64 as Rng;

/// A point uniform in the unit cube of the active dimensions.
fn point(rng: &mut Rng, dim: usize) -> Vec3 {
    let mut x = Vec3::zeros();
    for a in 0..dim {
        x[a] = rng.unit();
    }
    x
}

/// Mean h for n uniform particles in the unit cube: 1.2 × the spacing.
fn mean_h(n: usize, dim: usize) -> f64 {
    let spacing = (1.0 / n as f64).powf(1.0 / dim as f64);
    1.2 * spacing
}

/// h varying 0.5–2× the mean, log-uniform.
fn variable_h(rng: &mut Rng, n: usize, dim: usize) -> Vec<f64> {
    let m = mean_h(n, dim);
    (0..n).map(|_| m * 0.5 * 4f64.powf(rng.unit())).collect()
}

fn uniform(seed: u64, n: usize, dim: usize) -> (Vec<Vec3>, Vec<f64>) {
    let mut rng = Rng(seed);
    let pos = (0..n).map(|_| point(&mut rng, dim)).collect();
    let h = variable_h(&mut rng, n, dim);
    (pos, h)
}

/// Tight clusters of very different sizes plus exactly coincident points
/// (with differing h) and a sprinkle of uniform background.
fn clustered(seed: u64, n: usize, dim: usize) -> (Vec<Vec3>, Vec<f64>) {
    let mut rng = Rng(seed);
    let mut pos = Vec::with_capacity(n);
    let centres: Vec<Vec3> = (0..5).map(|_| point(&mut rng, dim)).collect();
    while pos.len() < n {
        let r = rng.unit();
        if r < 0.15 {
            pos.push(point(&mut rng, dim));
        } else if r < 0.35 {
            // Coincident with an earlier particle (or the first centre).
            let k = (rng.unit() * pos.len() as f64) as usize;
            pos.push(pos.get(k).copied().unwrap_or(centres[0]));
        } else {
            let c = centres[(rng.unit() * 5.0) as usize];
            let size = [1e-1, 1e-3, 1e-6, 1e-12, 0.0][(rng.unit() * 5.0) as usize];
            let d = point(&mut rng, dim) - point(&mut rng, dim);
            pos.push(c + d * size);
        }
    }
    let h = variable_h(&mut rng, n, dim);
    (pos, h)
}

fn assert_same(tree: &NeighbourList, brute: &NeighbourList, what: &str) {
    assert_eq!(tree.len(), brute.len(), "{what}");
    for i in 0..brute.len() {
        assert_eq!(tree.list(i), brute.list(i), "{what}: particle {i}");
    }
    assert_eq!(tree, brute, "{what}");
}

fn check_against_brute(pos: &[Vec3], h: &[f64], dim: usize, n_query: usize, what: &str) {
    let tree = Tree::build(pos, h, dim);
    assert_eq!(tree.len(), pos.len());
    let got = neighbour_lists(&tree, pos, h, n_query, SUPPORT);
    let want = brute_force_lists(pos, h, n_query, SUPPORT);
    assert!(want.n_pairs() > 0, "{what}: vacuous set");
    assert_same(&got, &want, what);
}

/// An MPI rank's lists (`neighbour_lists_of` a range of the query
/// particles, docs/mpi.md) are, particle by particle, the brute-force lists
/// of the whole set, and hold no other particle's: for ranges at the start,
/// inside, at the end, of one particle and empty, on clustered sets with
/// the unqueried particles (the ghosts) among the queried ones.
#[test]
fn a_range_of_queries_gets_the_whole_sets_lists() {
    for dim in 1..=3 {
        let (pos, h) = clustered(40 + dim as u64, 2000, dim);
        let n_query = 1500;
        let tree = Tree::build(&pos, &h, dim);
        let want = brute_force_lists(&pos, &h, n_query, SUPPORT);
        for range in [0..700, 700..1500, 333..334, 1499..1500, 900..900, 0..1500] {
            let got = neighbour_lists_of(&tree, &pos, &h, range.clone(), SUPPORT);
            assert_eq!(got.queries(), range, "dim {dim}");
            assert!(range.is_empty() || got.n_pairs() > 0, "dim {dim}: vacuous");
            let mut entries = 0;
            for i in range.clone() {
                assert_eq!(
                    got.list(i),
                    want.list(i),
                    "dim {dim} {range:?}: particle {i}"
                );
                entries += want.count(i);
            }
            assert_eq!(got.n_pairs(), entries, "dim {dim} {range:?}: extra lists");
        }
    }
}

#[test]
fn uniform_sets_match_brute_force() {
    for dim in 1..=3 {
        for (seed, n) in [(1, 1), (2, 2), (3, 17), (4, 300), (5, 3000)] {
            let (pos, h) = uniform(seed, n, dim);
            if n == 1 {
                let tree = Tree::build(&pos, &h, dim);
                let l = neighbour_lists(&tree, &pos, &h, 1, SUPPORT);
                assert_eq!((l.len(), l.list(0)), (1, vec![]));
                continue;
            }
            let n_query = n;
            let (pos, h) = if n == 2 {
                // Two particles certainly within reach.
                (
                    vec![Vec3::zeros(), Vec3::new(0.1, 0.0, 0.0)],
                    vec![0.1, 0.2],
                )
            } else {
                (pos, h)
            };
            check_against_brute(&pos, &h, dim, n_query, &format!("uniform {dim}D n={n}"));
        }
    }
}

#[test]
fn clustered_and_coincident_sets_match_brute_force() {
    for dim in 1..=3 {
        for (seed, n) in [(11, 200), (12, 2500)] {
            let (pos, h) = clustered(seed, n, dim);
            check_against_brute(&pos, &h, dim, n, &format!("clustered {dim}D n={n}"));
        }
    }
}

#[test]
fn all_coincident_particles_see_each_other() {
    let n = 500;
    let pos = vec![Vec3::new(0.3, -0.2, 0.9); n];
    let h = vec![0.01; n];
    for dim in 1..=3 {
        let tree = Tree::build(&pos, &h, dim);
        let l = neighbour_lists(&tree, &pos, &h, n, SUPPORT);
        assert_eq!(l.n_pairs(), n * (n - 1));
        let others: Vec<u32> = (1..n as u32).collect();
        assert_eq!(l.list(0), others);
    }
}

#[test]
fn ghosts_are_found_but_not_queried() {
    // Real particles first, then ghosts: only the first n_query get lists.
    for dim in 1..=3 {
        let (pos, h) = uniform(21, 1200, dim);
        check_against_brute(&pos, &h, dim, 800, &format!("ghosts {dim}D"));
    }
}

#[test]
fn one_huge_h_reaches_everyone() {
    // The max-h in each node must keep far boxes open for a wide particle.
    for dim in 1..=3 {
        let (pos, mut h) = uniform(31, 1000, dim);
        h[500] = 10.0;
        check_against_brute(&pos, &h, dim, 1000, &format!("huge h {dim}D"));
        let tree = Tree::build(&pos, &h, dim);
        let l = neighbour_lists(&tree, &pos, &h, 1000, SUPPORT);
        assert_eq!(l.count(500), 999);
        assert!((0..1000)
            .filter(|&i| i != 500)
            .all(|i| l.list(i).contains(&500)));
    }
}

#[test]
fn lattice_counts_match_hand_counts() {
    // Unit lattice, h = 1, reach 2 (strict): offsets with |o|² ∈ {1, 2, 3}.
    // 1D: 2; 2D: 4 + 4 = 8; 3D: 6 + 12 + 8 = 26. With h = 1.25 (reach 2.5)
    // 1D gains the ±2 neighbours: 4.
    let cases: [(usize, f64, usize); 4] = [(1, 1.0, 2), (2, 1.0, 8), (3, 1.0, 26), (1, 1.25, 4)];
    for (dim, hh, want) in cases {
        let side: i32 = 9;
        let mut pos = Vec::new();
        let range = |d: usize| if dim > d { 0..side } else { 0..1 };
        for x in range(0) {
            for y in range(1) {
                for z in range(2) {
                    pos.push(Vec3::new(x as f64, y as f64, z as f64));
                }
            }
        }
        let h = vec![hh; pos.len()];
        let tree = Tree::build(&pos, &h, dim);
        let l = neighbour_lists(&tree, &pos, &h, pos.len(), SUPPORT);
        let centre = pos
            .iter()
            .position(|p| (0..dim).all(|a| p[a] == (side / 2) as f64))
            .unwrap();
        assert_eq!(l.count(centre), want, "dim {dim} h {hh}");
    }
}

#[test]
fn lists_are_symmetric() {
    for dim in 1..=3 {
        let (pos, h) = clustered(41, 1500, dim);
        let tree = Tree::build(&pos, &h, dim);
        let l = neighbour_lists(&tree, &pos, &h, pos.len(), SUPPORT);
        for i in 0..pos.len() {
            for j in l.of(i) {
                assert!(l.list(j as usize).binary_search(&(i as u32)).is_ok());
            }
            assert!(l.list(i).windows(2).all(|w| w[0] < w[1]), "sorted, unique");
        }
    }
}

#[test]
fn for_each_neighbour_visits_each_once() {
    let (pos, h) = clustered(51, 800, 3);
    let tree = Tree::build(&pos, &h, 3);
    let want = brute_force_lists(&pos, &h, pos.len(), SUPPORT);
    for i in (0..pos.len()).step_by(7) {
        let mut got = Vec::new();
        tree.for_each_neighbour(&pos, &h, i, SUPPORT, |j| got.push(j as u32));
        got.sort_unstable();
        assert_eq!(got, want.list(i));
    }
}

#[test]
fn same_lists_on_one_and_two_threads() {
    for dim in 1..=3 {
        let (pos, h) = clustered(61, 4000, dim);
        let run = |k: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(k)
                .build()
                .unwrap()
                .install(|| {
                    let tree = Tree::build(&pos, &h, dim);
                    neighbour_lists(&tree, &pos, &h, pos.len(), SUPPORT)
                })
        };
        assert_eq!(run(1), run(2), "dim {dim}");
    }
}

#[test]
fn within_matches_brute_force() {
    for dim in 1..=3 {
        for (pos, h) in [uniform(71, 2000, dim), clustered(72, 2000, dim)] {
            let tree = Tree::build(&pos, &h, dim);
            let mut rng = Rng(73);
            let mut out = vec![12345];
            for _ in 0..100 {
                let x = point(&mut rng, dim) * 1.2 - Vec3::repeat(0.1);
                let r = 0.3 * rng.unit();
                tree.within(&pos, x, r, &mut out);
                let want: Vec<usize> = (0..pos.len())
                    .filter(|&j| (x - pos[j]).norm_squared() < r * r)
                    .collect();
                assert_eq!(out, want);
            }
            // A point on a particle with radius 0 finds nothing (strict).
            tree.within(&pos, pos[3], 0.0, &mut out);
            assert!(out.is_empty());
        }
    }
}

fn brute_nearest(pos: &[Vec3], i: usize, k: usize) -> Vec<usize> {
    let mut all: Vec<(f64, usize)> = (0..pos.len())
        .filter(|&j| j != i)
        .map(|j| ((pos[i] - pos[j]).norm_squared(), j))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    all.into_iter().take(k).map(|(_, j)| j).collect()
}

#[test]
fn nearest_matches_brute_force_with_ties() {
    for dim in 1..=3 {
        for (pos, h) in [uniform(81, 1500, dim), clustered(82, 1500, dim)] {
            let tree = Tree::build(&pos, &h, dim);
            for i in (0..pos.len()).step_by(13) {
                for k in [0, 1, 6, 40] {
                    assert_eq!(tree.nearest(&pos, i, k), brute_nearest(&pos, i, k));
                }
            }
        }
        // A lattice has many exact ties; they must break by index.
        let pos: Vec<Vec3> = (0..400)
            .map(|s| {
                let mut x = Vec3::zeros();
                x[0] = (s % 20) as f64;
                x[dim.min(2) - 1] += (s / 20) as f64;
                x
            })
            .collect();
        let h = vec![1.0; pos.len()];
        let tree = Tree::build(&pos, &h, dim);
        for i in [0, 21, 210, 399] {
            assert_eq!(tree.nearest(&pos, i, 12), brute_nearest(&pos, i, 12));
        }
    }
}

#[test]
fn nearest_returns_all_when_k_exceeds_n() {
    let (pos, h) = uniform(91, 10, 2);
    let tree = Tree::build(&pos, &h, 2);
    assert_eq!(tree.nearest(&pos, 4, 100), brute_nearest(&pos, 4, 100));
    assert_eq!(tree.nearest(&pos, 4, 100).len(), 9);
}

#[test]
fn empty_set() {
    let tree = Tree::build(&[], &[], 3);
    assert!(tree.is_empty());
    let l = neighbour_lists(&tree, &[], &[], 0, SUPPORT);
    assert!(l.is_empty());
    assert_eq!(l.n_pairs(), 0);
    let mut out = Vec::new();
    tree.within(&[], Vec3::zeros(), 1.0, &mut out);
    assert!(out.is_empty());
}
