//! The bond store (issue 8 item 3; manual §2.2/§2.5 `.nbr`, §3.7–3.12):
//! `.nbr` write → read bit for bit, `remap` against a brute-force rebuild
//! (permutation, removal, both), a deterministic CSR, construction from
//! neighbour lists against an O(N²) pair search, and every corrupt `.nbr`
//! giving an error that names the file.

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use sphc::bonds::{BondFixed, BondGroups, BondRule, BondStore, Bonds, Link};
use sphc::cdat::MetaValue;
use sphc::particles::Vec3;
use sphc::tree::{interacts, neighbour_lists, Tree};

use crate::common::runs::TempDir;

/// Support of the cubic spline in units of h (the pair rule of tree.rs).
const SUPPORT: f64 = 2.0;

use sphc::setup::SplitMix64 as Rng;

/// Test-only draws on top of the setup's generator.
trait RngExt {
    fn below(&mut self, n: usize) -> usize;
    fn shuffle<T>(&mut self, v: &mut [T]);
}

impl RngExt for Rng {
    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    fn shuffle<T>(&mut self, v: &mut [T]) {
        for k in (1..v.len()).rev() {
            v.swap(k, self.below(k + 1));
        }
    }
}

/// Values that must survive a file bit for bit: signed zero, subnormals,
/// extremes and a shortest-round-trip case.
const SPECIAL: [f64; 8] = [
    -0.0,
    1e-300,
    5e-324,
    2.5e-310,
    f64::MIN_POSITIVE,
    1.7976931348623157e308,
    0.1 + 0.2,
    -123.456e-7,
];

/// Random positions in the unit cube (active dims only).
fn points(rng: &mut Rng, n: usize, dim: usize) -> Vec<Vec3> {
    (0..n)
        .map(|_| {
            let mut x = Vec3::zeros();
            for a in 0..dim {
                x[a] = rng.unit();
            }
            x
        })
        .collect()
}

/// A store over `n` random particles with `pairs`, every group on and
/// random (including special) state values.
fn filled(n: usize, pairs: &[(u32, u32)], seed: u64) -> BondStore {
    let mut rng = Rng(seed);
    let x = points(&mut rng, n, 3);
    let mut s = BondStore::from_pairs(n, pairs, &x, BondGroups::ALL).unwrap();
    let m = s.len();
    let pick = |rng: &mut Rng| {
        if rng.below(3) == 0 {
            SPECIAL[rng.below(SPECIAL.len())]
        } else {
            rng.unit() * 2.0 - 1.0
        }
    };
    let st = s.state_mut();
    for b in 0..m {
        let r = pick(&mut rng).abs();
        if r > 0.0 {
            st.r0[b] = r;
        }
        let p = st.plasticity.as_mut().unwrap();
        p.eps_p[b] = pick(&mut rng);
        p.yield_state[b] = pick(&mut rng);
        st.fracture.as_mut().unwrap().broken[b] = rng.below(2) == 1;
    }
    s
}

/// Distinct random pairs among n particles.
fn random_pairs(rng: &mut Rng, n: usize, m: usize) -> Vec<(u32, u32)> {
    let mut seen = std::collections::BTreeSet::new();
    let mut out = Vec::new();
    if n < 2 {
        return out;
    }
    for _ in 0..m {
        let (i, j) = (rng.below(n) as u32, rng.below(n) as u32);
        if i != j && seen.insert((i.min(j), i.max(j))) {
            out.push((i, j));
        }
    }
    out
}

/// pnums that are not index + 1, so the pnum ↔ index mapping is exercised.
fn scrambled_pnums(n: usize, seed: u64) -> Vec<u64> {
    let mut p: Vec<u64> = (0..n as u64).map(|k| 7 + 3 * k).collect();
    Rng(seed).shuffle(&mut p);
    p
}

// ---------------------------------------------------------------- round trip

#[test]
fn nbr_round_trip_is_bit_for_bit() {
    let d = TempDir::new("bonds-rt");
    let n = 60;
    let mut rng = Rng(11);
    let pairs = random_pairs(&mut rng, n, 300);
    let s = filled(n, &pairs, 12);
    // Make sure every special value is in the file.
    let mut s = s;
    for (b, &v) in SPECIAL.iter().enumerate() {
        s.state_mut().plasticity.as_mut().unwrap().eps_p[b] = v;
        if v > 0.0 {
            s.state_mut().r0[b] = v;
        }
    }
    let pnum = scrambled_pnums(n, 13);
    let path = d.path().join("s.03.nbr");
    let meta = vec![
        ("time".to_string(), MetaValue::Num(1.25e-6)),
        ("step".to_string(), MetaValue::Int(42)),
    ];
    s.write(&path, &pnum, meta).unwrap();
    for groups in [Some(BondGroups::ALL), None] {
        let r = BondStore::read(&path, &pnum, groups).unwrap();
        assert!(r.bits_eq(&s), "read back differs (groups {groups:?})");
        assert_eq!(r.groups(), BondGroups::ALL);
    }
    // Writing what was read gives the same bytes.
    let text = std::fs::read_to_string(&path).unwrap();
    let r = BondStore::read(&path, &pnum, None).unwrap();
    let again = d.path().join("again.nbr");
    r.write(
        &again,
        &pnum,
        vec![
            ("time".to_string(), MetaValue::Num(1.25e-6)),
            ("step".to_string(), MetaValue::Int(42)),
        ],
    )
    .unwrap();
    assert_eq!(std::fs::read_to_string(&again).unwrap(), text);
    // The header: the column line, then kind and the caller's keys.
    let first = text.lines().next().unwrap();
    assert_eq!(first, "i j r0 eps_p yield_state stiff broken");
    assert!(text.contains("# kind = \"bonds\""));
    assert!(text.contains("# units = 1 1 cm 1 1 1"));
    assert!(text.contains("# step = 42"));
    assert!(text.contains("-0 ") && text.contains("5e-324"));
}

#[test]
fn nbr_round_trip_without_groups_and_without_bonds() {
    let d = TempDir::new("bonds-rt0");
    let x: Vec<Vec3> = (0..4)
        .map(|k| Vec3::new(k as f64 * 0.1, 0.0, 0.0))
        .collect();
    let s = BondStore::from_pairs(4, &[(2, 1), (3, 0)], &x, BondGroups::NONE).unwrap();
    let pnum = [4, 3, 2, 1];
    let p = d.path().join("a.nbr");
    s.write(&p, &pnum, vec![]).unwrap();
    assert_eq!(
        std::fs::read_to_string(&p).unwrap().lines().next().unwrap(),
        "i j r0"
    );
    let r = BondStore::read(&p, &pnum, None).unwrap();
    assert!(r.bits_eq(&s) && r.groups() == BondGroups::NONE);
    let r = BondStore::read(&p, &pnum, Some(BondGroups::NONE)).unwrap();
    assert!(r.bits_eq(&s));
    // The pnum of the dump decides which particle an end is.
    let other = BondStore::read(&p, &[2, 1, 3, 4], None).unwrap();
    assert!(!other.bits_eq(&s));
    assert_eq!(other.all_ends(), &[[0, 2], [1, 3]]);

    let empty = BondStore::new(3, BondGroups::ALL);
    let q = d.path().join("e.nbr");
    empty.write(&q, &[1, 2, 3], vec![]).unwrap();
    let r = BondStore::read(&q, &[1, 2, 3], None).unwrap();
    assert!(r.bits_eq(&empty) && r.groups() == BondGroups::ALL && r.is_empty());
}

#[test]
fn writing_refuses_nan_and_a_wrong_pnum_count() {
    let d = TempDir::new("bonds-w");
    let mut s = filled(5, &[(0, 1), (1, 2)], 3);
    let p = d.path().join("s.01.nbr");
    let e = s.write(&p, &[1, 2, 3], vec![]).unwrap_err().to_string();
    assert!(
        e.contains("s.01.nbr") && e.contains("3 particle numbers for 5"),
        "{e}"
    );
    s.state_mut().plasticity.as_mut().unwrap().eps_p[1] = f64::NAN;
    let e = s
        .write(&p, &[1, 2, 3, 4, 5], vec![])
        .unwrap_err()
        .to_string();
    assert!(e.contains("s.01.nbr") && e.contains("eps_p"), "{e}");
    assert!(!p.exists(), "nothing written");
}

// ---------------------------------------------------------------- remap

/// Each particle's bonds as (other, r0, eps_p, yield_state, broken) bits,
/// sorted: the brute-force picture of a store after `map`, computed from
/// the old store's bonds one by one.
type Picture = Vec<Vec<(u32, u64, u64, u64, bool)>>;

fn brute_remap(old: &BondStore, map: &[u32], n_new: usize) -> Picture {
    let st = old.state();
    let p = st.plasticity.as_ref().unwrap();
    let f = st.fracture.as_ref().unwrap();
    let mut pic: Picture = vec![Vec::new(); n_new];
    for (i, list) in pic.iter_mut().enumerate() {
        for b in 0..old.len() {
            let (a, c) = old.ends(b);
            let (na, nc) = (map[a as usize], map[c as usize]);
            if na == u32::MAX || nc == u32::MAX {
                continue;
            }
            let other = if na as usize == i {
                nc
            } else if nc as usize == i {
                na
            } else {
                continue;
            };
            list.push((
                other,
                st.r0[b].to_bits(),
                p.eps_p[b].to_bits(),
                p.yield_state[b].to_bits(),
                f.broken[b],
            ));
        }
        list.sort_unstable();
    }
    pic
}

fn picture(s: &BondStore) -> Picture {
    let st = s.state();
    let p = st.plasticity.as_ref().unwrap();
    let f = st.fracture.as_ref().unwrap();
    (0..s.n())
        .map(|i| {
            s.of(i)
                .iter()
                .map(|&Link { bond, other }| {
                    let b = bond as usize;
                    (
                        other,
                        st.r0[b].to_bits(),
                        p.eps_p[b].to_bits(),
                        p.yield_state[b].to_bits(),
                        f.broken[b],
                    )
                })
                .collect()
        })
        .collect()
}

/// Remap a copy of `s` and check it against the brute force, the store's
/// invariants and the returned bond map.
fn check_remap(s: &BondStore, map: &[u32], n_new: usize) -> Result<(), TestCaseError> {
    let mut r = s.clone();
    let bond_map = r.remap(map, n_new);
    prop_assert_eq!(r.n(), n_new);
    // Same bonds and state at every particle; lists sorted by other end.
    let got = picture(&r);
    for (i, l) in got.iter().enumerate() {
        prop_assert!(l.windows(2).all(|w| w[0].0 < w[1].0), "list {} unsorted", i);
    }
    prop_assert_eq!(&got, &brute_remap(s, map, n_new));
    // Canonical ids: ends sorted, lo < hi.
    prop_assert!(r.all_ends().windows(2).all(|w| w[0] < w[1]));
    prop_assert!(r.all_ends().iter().all(|e| e[0] < e[1]));
    // The bond map: dropped exactly when an end is removed, else the bond
    // with the mapped ends; every new id hit once.
    let mut hit = vec![false; r.len()];
    for (b, &nb) in bond_map.iter().enumerate() {
        let (a, c) = s.ends(b);
        let (na, nc) = (map[a as usize], map[c as usize]);
        if na == u32::MAX || nc == u32::MAX {
            prop_assert_eq!(nb, u32::MAX);
        } else {
            prop_assert_eq!(r.ends(nb as usize), (na.min(nc), na.max(nc)));
            prop_assert_eq!(
                r.state().r0[nb as usize].to_bits(),
                s.state().r0[b].to_bits()
            );
            prop_assert!(!hit[nb as usize]);
            hit[nb as usize] = true;
        }
    }
    prop_assert!(hit.iter().all(|&h| h));
    Ok(())
}

/// n particles, random bonds and state, a keep mask, a shuffle seed and a
/// number of extra (new, unbonded) particles.
fn remap_case() -> impl Strategy<Value = (usize, u64, Vec<bool>, usize)> {
    (1usize..40).prop_flat_map(|n| {
        (
            Just(n),
            any::<u64>(),
            prop::collection::vec(prop::bool::weighted(0.75), n),
            0usize..4,
        )
    })
}

fn case_store(n: usize, seed: u64) -> BondStore {
    let mut rng = Rng(seed);
    let m = rng.below(4 * n + 1);
    let pairs = random_pairs(&mut rng, n, m);
    filled(n, &pairs, seed ^ 0xABCD)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Permutation only: every bond survives, renumbered.
    #[test]
    fn remap_permutation_matches_brute_force((n, seed, _keep, _extra) in remap_case()) {
        let s = case_store(n, seed);
        let mut map: Vec<u32> = (0..n as u32).collect();
        Rng(seed ^ 1).shuffle(&mut map);
        check_remap(&s, &map, n)?;
        // And the inverse permutation gives back the original store.
        let mut r = s.clone();
        r.remap(&map, n);
        let mut inv = vec![0u32; n];
        for (old, &new) in map.iter().enumerate() {
            inv[new as usize] = old as u32;
        }
        r.remap(&inv, n);
        prop_assert!(r.bits_eq(&s));
    }

    /// Removal only (order kept, the survivors compacted).
    #[test]
    fn remap_removal_matches_brute_force((n, seed, keep, _extra) in remap_case()) {
        let s = case_store(n, seed);
        let mut next = 0u32;
        let map: Vec<u32> = keep
            .iter()
            .map(|&k| if k { next += 1; next - 1 } else { u32::MAX })
            .collect();
        check_remap(&s, &map, next as usize)?;
    }

    /// Removal, permutation of the survivors and new particles after.
    #[test]
    fn remap_removal_and_permutation_match_brute_force((n, seed, keep, extra) in remap_case()) {
        let s = case_store(n, seed);
        let kept = keep.iter().filter(|&&k| k).count();
        let n_new = kept + extra;
        let mut slots: Vec<u32> = (0..n_new as u32).collect();
        Rng(seed ^ 2).shuffle(&mut slots);
        let mut it = slots.into_iter();
        let map: Vec<u32> = keep
            .iter()
            .map(|&k| if k { it.next().unwrap() } else { u32::MAX })
            .collect();
        check_remap(&s, &map, n_new)?;
    }
}

#[test]
#[should_panic(expected = "two particles map to")]
fn remap_refuses_a_map_that_is_not_one_to_one() {
    let mut s = case_store(4, 5);
    s.remap(&[0, 1, 1, 2], 3);
}

// ---------------------------------------------------------------- CSR order

/// The same bond set given in any order and direction is the same store,
/// bit for bit (ids, adjacency, state).
#[test]
fn csr_order_does_not_depend_on_the_input_order() {
    let mut rng = Rng(21);
    let n = 50;
    let x = points(&mut rng, n, 3);
    let pairs = random_pairs(&mut rng, n, 400);
    let base = BondStore::from_pairs(n, &pairs, &x, BondGroups::ALL).unwrap();
    for seed in 0..8 {
        let mut p = pairs.clone();
        let mut r = Rng(seed);
        r.shuffle(&mut p);
        for q in p.iter_mut() {
            if r.below(2) == 1 {
                *q = (q.1, q.0);
            }
        }
        let s = BondStore::from_pairs(n, &p, &x, BondGroups::ALL).unwrap();
        assert!(s.bits_eq(&base), "input order {seed} changed the store");
    }
    // Bond ids follow the sorted ends; each list is sorted by other end.
    assert!(base.all_ends().windows(2).all(|w| w[0] < w[1]));
    for i in 0..n {
        assert!(base.of(i).windows(2).all(|w| w[0].other < w[1].other));
    }
    // Built bond by bond through push_bond: the same store.
    let mut pushed = BondStore::new(n, BondGroups::ALL);
    for &(i, j) in pairs.iter().rev() {
        let r0 = (x[i.min(j) as usize] - x[i.max(j) as usize]).norm();
        pushed.push_bond(i, j, BondFixed::with_r0(r0)).unwrap();
    }
    assert!(pushed.bits_eq(&base));
}

// ---------------------------------------------------------------- neighbour lists

/// Random particles with variable h, plus mirror ghosts of those near the
/// plane x = 0 (indices ≥ n), as the boundary code appends them.
fn with_ghosts(seed: u64, n: usize, dim: usize) -> (Vec<Vec3>, Vec<f64>) {
    let mut rng = Rng(seed);
    let mut x = points(&mut rng, n, dim);
    x[0][0] = 1e-3; // at least one ghost
    let spacing = (1.0 / n as f64).powf(1.0 / dim as f64);
    let mut h: Vec<f64> = (0..n)
        .map(|_| 1.2 * spacing * (0.7 + 0.6 * rng.unit()))
        .collect();
    for i in 0..n {
        if x[i][0] < SUPPORT * h[i] {
            let mut g = x[i];
            g[0] = -g[0];
            x.push(g);
            h.push(h[i]);
        }
    }
    (x, h)
}

/// The bonds `rule` should give, by an O(N²) search with the pair rule.
fn brute_bonds(x: &[Vec3], h: &[f64], n: usize, rule: BondRule) -> Vec<[u32; 2]> {
    let mut ends = Vec::new();
    for i in 0..n {
        let mut cand: Vec<(f64, u32)> = (0..n)
            .filter(|&j| j != i && interacts(&x[i], &x[j], h[i], h[j], SUPPORT))
            .map(|j| ((x[i] - x[j]).norm_squared(), j as u32))
            .collect();
        cand.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let k = match rule {
            BondRule::All => cand.len(),
            BondRule::Nearest(k) => k,
        };
        for &(_, j) in cand.iter().take(k) {
            let i = i as u32;
            ends.push([i.min(j), i.max(j)]);
        }
    }
    ends.sort_unstable();
    ends.dedup();
    ends
}

#[test]
fn from_neighbour_lists_equals_a_brute_force_pair_search() {
    for dim in 1..=3 {
        for (seed, n) in [(1u64, 30usize), (2, 200)] {
            let (x, h) = with_ghosts(seed * 10 + dim as u64, n, dim);
            assert!(x.len() > n, "the case has ghosts");
            let tree = Tree::build(&x, &h, dim);
            let nl = neighbour_lists(&tree, &x, &h, n, SUPPORT);
            assert!(
                (0..n).any(|i| nl.of(i).any(|j| j as usize >= n)),
                "some list holds a ghost, so excluding them is tested"
            );
            for rule in [BondRule::All, BondRule::Nearest(1), BondRule::Nearest(4)] {
                let s = BondStore::from_neighbours(&nl, &x, rule, BondGroups::NONE).unwrap();
                let want = brute_bonds(&x, &h, n, rule);
                assert_eq!(s.n(), n);
                assert_eq!(s.all_ends(), want.as_slice(), "{dim}D n = {n} {rule:?}");
                for (b, e) in want.iter().enumerate() {
                    let r0 = (x[e[0] as usize] - x[e[1] as usize]).norm();
                    assert_eq!(s.state().r0[b].to_bits(), r0.to_bits());
                }
                if let BondRule::Nearest(k) = rule {
                    // Every particle has at least min(k, list of reals) bonds.
                    for i in 0..n {
                        let reals = nl.of(i).filter(|&j| (j as usize) < n).count();
                        assert!(s.of(i).len() >= k.min(reals));
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------- corrupt files

/// A good file: particles with pnum 10, 20, 30, 40 and bonds (10,20),
/// (20,30), (30,40), every group on. Returns its path and text.
fn good_file(d: &Path, name: &str) -> (PathBuf, String) {
    let x: Vec<Vec3> = (0..4).map(|k| Vec3::new(k as f64, 0.0, 0.0)).collect();
    let s = BondStore::from_pairs(4, &[(0, 1), (1, 2), (2, 3)], &x, BondGroups::ALL).unwrap();
    let p = d.join(name);
    s.write(&p, &PNUM, vec![]).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    (p, text)
}

const PNUM: [u64; 4] = [10, 20, 30, 40];

/// Write `text` to `path`, read it with `groups`, and return the error.
fn read_err(path: &Path, text: &str, groups: Option<BondGroups>) -> String {
    std::fs::write(path, text).unwrap();
    match BondStore::read(path, &PNUM, groups) {
        Ok(_) => panic!("{} read without error:\n{text}", path.display()),
        Err(e) => e.to_string(),
    }
}

/// Replace the data row starting with `row` (e.g. "20 30 ") by `new`.
fn edit_row(text: &str, row: &str, new: &str) -> String {
    let mut found = false;
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if l.starts_with(row) {
                found = true;
                new.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(found, "no row {row:?} in\n{text}");
    out.join("\n") + "\n"
}

/// Drop column `name` from a CDAT text (header, units and rows).
fn drop_column(text: &str, name: &str) -> String {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(' ').collect();
    let k = header.iter().position(|&c| c == name).unwrap();
    let mut out = Vec::new();
    let del = |l: &str, skip: usize| {
        let w: Vec<&str> = l.split(' ').collect();
        w.iter()
            .enumerate()
            .filter(|&(i, _)| i != skip)
            .map(|(_, s)| *s)
            .collect::<Vec<_>>()
            .join(" ")
    };
    out.push(del(&header.join(" "), k));
    for l in lines {
        if let Some(u) = l.strip_prefix("# units = ") {
            out.push(format!("# units = {}", del(u, k)));
        } else if l.starts_with('#') {
            out.push(l.to_string());
        } else {
            out.push(del(l, k));
        }
    }
    out.join("\n") + "\n"
}

#[test]
fn the_good_file_reads() {
    let d = TempDir::new("bonds-good");
    let (p, text) = good_file(d.path(), "s.00.nbr");
    let s = BondStore::read(&p, &PNUM, Some(BondGroups::ALL)).unwrap();
    assert_eq!(s.len(), 3);
    assert!(text.contains("\n20 30 1 0 0 0 0\n"), "{text}");
    // Unknown columns are skipped (docs/cdat.md §6).
    let extra = text
        .replacen("broken\n", "broken future\n", 1)
        .replace("# units = 1 1 cm 1 1 1", "# units = 1 1 cm 1 1 1 1")
        .replace(" 0 0 0\n", " 0 0 0 5\n");
    std::fs::write(&p, extra).unwrap();
    assert!(BondStore::read(&p, &PNUM, None).unwrap().bits_eq(&s));
}

#[test]
fn corrupt_nbr_files_name_the_file_and_the_fault() {
    let d = TempDir::new("bonds-bad");
    let (p, text) = good_file(d.path(), "rs.nbr");
    let all = Some(BondGroups::ALL);
    let cases: Vec<(&str, String, Option<BondGroups>, &str)> = vec![
        (
            "duplicate bond",
            edit_row(&text, "30 40 ", "20 30 1 0 0 0 0"),
            all,
            "bonds 2 and 3 join the same particles (20 and 30): a duplicate bond",
        ),
        (
            "duplicate bond, reversed",
            edit_row(&text, "30 40 ", "30 20 1 0 0 0 0"),
            all,
            "duplicate bond",
        ),
        (
            "unknown pnum",
            edit_row(&text, "30 40 ", "30 41 1 0 0 0 0"),
            all,
            "bond 3 joins j = 41, which is not a particle of the dump",
        ),
        (
            "pnum that is not an integer",
            edit_row(&text, "10 20 ", "10.5 20 1 0 0 0 0"),
            all,
            "bond 1 joins i = 10.5, which is not a particle of the dump",
        ),
        (
            "self bond",
            edit_row(&text, "30 40 ", "30 30 1 0 0 0 0"),
            all,
            "bond 3 joins particle 30 to itself",
        ),
        (
            "bad flag",
            edit_row(&text, "20 30 ", "20 30 1 0 0 0 0.5"),
            all,
            "bond 2 (i = 20, j = 30): broken = 0.5 is not a flag (0 or 1)",
        ),
        (
            "flag 2",
            edit_row(&text, "20 30 ", "20 30 1 0 0 0 2"),
            all,
            "broken = 2 is not a flag",
        ),
        (
            "missing column r0",
            drop_column(&text, "r0"),
            all,
            "missing column r0 (Reference length",
        ),
        (
            "half a group",
            drop_column(&text, "yield_state"),
            None,
            "missing column yield_state of the bond group plasticity",
        ),
        (
            "a group the run has on is absent",
            drop_column(&drop_column(&text, "eps_p"), "yield_state"),
            all,
            "missing column eps_p of the bond group plasticity",
        ),
        (
            "a group the run has off is present",
            text.clone(),
            Some(BondGroups {
                fracture: false,
                ..BondGroups::ALL
            }),
            "column broken belongs to the bond group fracture, which is off for this run",
        ),
        (
            "NaN in r0",
            edit_row(&text, "20 30 ", "20 30 NaN 0 0 0 0"),
            all,
            "column \"r0\": non-finite value \"NaN\"",
        ),
        (
            "zero r0",
            edit_row(&text, "20 30 ", "20 30 0 0 0 0 0"),
            all,
            "bond 2 (i = 20, j = 30): r0 = 0 must be positive",
        ),
        (
            "negative r0",
            edit_row(&text, "20 30 ", "20 30 -1 0 0 0 0"),
            all,
            "r0 = -1 must be positive",
        ),
        (
            "r0 in the wrong unit",
            text.replace("# units = 1 1 cm", "# units = 1 1 m"),
            all,
            "column r0 has unit m, expected cm",
        ),
        (
            "wrong kind",
            text.replace("# kind = \"bonds\"", "# kind = \"restart\""),
            all,
            "not a bond file",
        ),
        (
            "no kind",
            text.replace("# kind = \"bonds\"\n", ""),
            all,
            "not a bond file (kind = None",
        ),
        (
            "i j not first",
            text.replacen("i j r0", "j i r0", 1),
            all,
            "the first two columns must be i and j",
        ),
        (
            "truncated",
            text.trim_end().rsplit_once('\n').unwrap().0.to_string() + "\n",
            all,
            "n = 3",
        ),
        (
            "a row too short",
            edit_row(&text, "20 30 ", "20 30 1 0 0"),
            all,
            "rs.nbr",
        ),
    ];
    for (what, bad, groups, want) in &cases {
        let e = read_err(&p, bad, *groups);
        assert!(
            e.contains(&p.display().to_string()) && e.contains(want),
            "{what}: expected the path and {want:?} in\n{e}"
        );
    }
    // A missing file.
    let gone = d.path().join("none.nbr");
    let e = BondStore::read(&gone, &PNUM, None).unwrap_err().to_string();
    assert!(e.contains("none.nbr") && e.contains("cannot read"), "{e}");
    // A dump whose pnums repeat cannot own a bond file.
    std::fs::write(&p, &text).unwrap();
    let e = BondStore::read(&p, &[10, 20, 20, 40], None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("rs.nbr") && e.contains("particle number 20 twice"),
        "{e}"
    );
}

/// `Bonds` (the raw, pnum-keyed table) writes what the checked reader
/// accepts, and the reader applies the same checks to it.
#[test]
fn a_hand_made_table_reads_through_the_checks() {
    let d = TempDir::new("bonds-raw");
    let p = d.path().join("x.nbr");
    let raw = Bonds {
        i: vec![40, 10],
        j: vec![30, 20],
        state: vec![("r0".into(), "cm".into(), vec![0.5, 0.25])],
    };
    raw.write(&p, vec![]).unwrap();
    let s = BondStore::read(&p, &PNUM, None).unwrap();
    assert_eq!(s.all_ends(), &[[0, 1], [2, 3]]);
    assert_eq!(s.state().r0, [0.25, 0.5]);
    assert_eq!(s.to_bonds(&PNUM).i, [10, 30]);
    assert_eq!(s.to_bonds(&PNUM).j, [20, 40]);
}

/// The example of docs/cdat.md §5.5 is a file the reader accepts and the
/// writer writes byte for byte (up to the code version).
#[test]
fn the_documented_example_is_what_the_code_writes() {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cdat.md"))
        .unwrap();
    let sec = &doc[doc.find("### 5.5 Bond files").expect("section 5.5")..];
    let body = &sec[sec.find("```text\n").expect("example") + 8..];
    let example = &body[..body.find("```").unwrap()];
    let d = TempDir::new("bonds-doc");
    let p = d.path().join("s.01.nbr");
    std::fs::write(&p, example).unwrap();
    let pnum = [10, 20, 30];
    let s = BondStore::read(&p, &pnum, Some(BondGroups::ALL)).unwrap();
    assert_eq!(s.state().fracture.as_ref().unwrap().broken, [false, true]);
    assert_eq!(s.state().plasticity.as_ref().unwrap().eps_p, [0.0, -2.5e-4]);
    let q = d.path().join("again.nbr");
    s.write(&q, &pnum, vec![("time".into(), MetaValue::Num(1.25e-6))])
        .unwrap();
    let version = |t: &str| {
        t.lines()
            .filter(|l| !l.starts_with("# code_version"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(
        version(&std::fs::read_to_string(&q).unwrap()),
        version(example)
    );
}
