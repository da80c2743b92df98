//! Unit tests of the store itself: CSR, owned ranges, trial/commit, push,
//! groups. File round trips, remap properties, neighbour-list construction
//! and corrupt files are in tests/suite/bonds.rs.

use super::*;

/// Particles on a line at x = 0, 1, 2, ... (so r0 = |i − j|).
fn line(n: usize) -> Vec<Vec3> {
    (0..n).map(|k| Vec3::new(k as f64, 0.0, 0.0)).collect()
}

fn store(n: usize, pairs: &[(u32, u32)], g: BondGroups) -> BondStore {
    BondStore::from_pairs(n, pairs, &line(n), g).unwrap()
}

#[test]
fn csr_lists_each_bond_at_both_ends_sorted_by_other() {
    let s = store(
        5,
        &[(3, 1), (0, 4), (1, 0), (4, 1), (2, 3)],
        BondGroups::NONE,
    );
    assert_eq!(s.len(), 5);
    assert_eq!(s.all_ends(), &[[0, 1], [0, 4], [1, 3], [1, 4], [2, 3]]);
    let others = |i: usize| s.of(i).iter().map(|l| l.other).collect::<Vec<_>>();
    assert_eq!(others(0), [1, 4]);
    assert_eq!(others(1), [0, 3, 4]);
    assert_eq!(others(2), [3]);
    assert_eq!(others(3), [1, 2]);
    assert_eq!(others(4), [0, 1]);
    for i in 0..5 {
        for l in s.of(i) {
            let (a, b) = s.ends(l.bond as usize);
            assert!(a < b && (a as usize == i || b as usize == i));
            assert_eq!(if a as usize == i { b } else { a }, l.other);
            // The other end lists the same bond id.
            assert!(s.of(l.other as usize).contains(&Link {
                bond: l.bond,
                other: i as u32
            }));
        }
    }
    assert_eq!(s.state().r0, [1.0, 4.0, 2.0, 3.0, 1.0]);
    assert_eq!(s.find(4, 1), Some(3));
    assert_eq!(s.find(1, 4), Some(3));
    assert_eq!(s.find(2, 4), None);
}

#[test]
fn owned_ranges_are_the_bonds_of_the_lower_end() {
    let s = store(
        6,
        &[(3, 1), (0, 4), (1, 0), (4, 1), (2, 3), (5, 4)],
        BondGroups::NONE,
    );
    let mut covered = Vec::new();
    for i in 0..6 {
        let r = s.owned(i);
        for b in r.clone() {
            assert_eq!(s.ends(b).0 as usize, i, "bond {b} in owned({i})");
        }
        let above: Vec<usize> = s
            .of(i)
            .iter()
            .filter(|l| l.other as usize > i)
            .map(|l| l.bond as usize)
            .collect();
        assert_eq!(above, r.clone().collect::<Vec<_>>());
        covered.extend(r);
    }
    assert_eq!(covered, (0..s.len()).collect::<Vec<_>>());
    // a range of particles owns the union of their ranges (a rank's bonds)
    for a in 0..=6 {
        for b in a..=6 {
            let union: Vec<usize> = (a..b).flat_map(|i| s.owned(i)).collect();
            let range: Vec<usize> = (s.owned_from(a)..s.owned_from(b)).collect();
            assert_eq!(range, union, "particles {a}..{b}");
        }
    }
    assert_eq!(s.owned_from(0), 0);
    assert_eq!(s.owned_from(6), s.len());
}

#[test]
fn bad_pairs_are_errors() {
    let x = line(3);
    let g = BondGroups::NONE;
    let e = |p: &[(u32, u32)]| BondStore::from_pairs(3, p, &x, g).unwrap_err().to_string();
    assert!(e(&[(1, 1)]).contains("self bond"));
    assert!(e(&[(0, 3)]).contains("beyond"));
    assert!(e(&[(0, 1), (1, 0)]).contains("twice"));
    let same = vec![Vec3::zeros(); 2];
    let z = BondStore::from_pairs(2, &[(0, 1)], &same, g)
        .unwrap_err()
        .to_string();
    assert!(z.contains("separation is 0"), "{z}");
}

#[test]
fn groups_that_are_off_have_no_arrays_and_an_empty_trial() {
    let s = store(3, &[(0, 1), (1, 2)], BondGroups::NONE);
    assert!(s.state().plasticity.is_none() && s.state().fracture.is_none());
    let t = s.trial();
    assert!(t.is_empty() && t.groups() == BondGroups::NONE);
    let mut s2 = s.clone();
    assert!(!s2.commit(&t));
    let s = store(3, &[(0, 1), (1, 2)], BondGroups::ALL);
    let p = s.state().plasticity.as_ref().unwrap();
    assert_eq!(p.eps_p, [0.0, 0.0]);
    assert_eq!(s.state().fracture.as_ref().unwrap().broken, [false, false]);
    assert_eq!(s.trial().len(), 2);
}

#[test]
fn commit_applies_the_trial_and_reports_change() {
    let mut s = store(4, &[(0, 1), (1, 2), (2, 3)], BondGroups::ALL);
    let t = s.trial();
    assert!(!s.commit(&t), "an unchanged trial changes nothing");

    let mut t = s.trial();
    t.plasticity.as_mut().unwrap().eps_p[1] = 1e-3;
    t.plasticity.as_mut().unwrap().yield_state[2] = 2e-3;
    assert!(s.commit(&t));
    let p = s.state().plasticity.as_ref().unwrap();
    assert_eq!((p.eps_p[1], p.yield_state[2]), (1e-3, 2e-3));
    assert!(
        !s.commit(&t),
        "committing the same trial again changes nothing"
    );

    // Bit for bit: −0.0 replacing 0.0 is a change.
    let mut t = s.trial();
    t.plasticity.as_mut().unwrap().eps_p[0] = -0.0;
    assert!(s.commit(&t));
    assert!(s.state().plasticity.as_ref().unwrap().eps_p[0].is_sign_negative());
}

#[test]
fn broken_stays_broken() {
    let mut s = store(3, &[(0, 1), (1, 2)], BondGroups::ALL);
    let mut t = s.trial();
    t.fracture.as_mut().unwrap().broken[1] = true;
    assert!(s.commit(&t));
    assert_eq!(s.state().fracture.as_ref().unwrap().broken, [false, true]);
    let mut t = s.trial();
    assert!(
        t.fracture.as_ref().unwrap().broken[1],
        "the trial starts from the committed state"
    );
    t.fracture.as_mut().unwrap().broken[1] = false;
    assert!(!s.commit(&t), "un-breaking is not a change");
    assert_eq!(s.state().fracture.as_ref().unwrap().broken, [false, true]);
}

#[test]
fn reset_trial_reuses_and_matches_a_fresh_trial() {
    let mut s = store(3, &[(0, 1), (1, 2)], BondGroups::ALL);
    let mut t = s.trial();
    t.plasticity.as_mut().unwrap().eps_p[0] = 5.0;
    s.commit(&t);
    t.plasticity.as_mut().unwrap().eps_p[0] = 7.0;
    s.reset_trial(&mut t);
    assert_eq!(t, s.trial());
    assert_eq!(t.plasticity.as_ref().unwrap().eps_p[0], 5.0);
}

#[test]
#[should_panic(expected = "renumbered")]
fn a_trial_from_before_a_remap_is_refused() {
    let mut s = store(3, &[(0, 1), (1, 2)], BondGroups::ALL);
    let t = s.trial();
    s.remap(&[2, 1, 0], 3);
    s.commit(&t);
}

#[test]
fn push_bonds_keeps_the_canonical_order_and_the_state() {
    let mut s = store(4, &[(0, 1), (2, 3)], BondGroups::ALL);
    let mut t = s.trial();
    t.plasticity.as_mut().unwrap().eps_p = vec![1.0, 3.0];
    s.commit(&t);
    s.grow(6);
    assert_eq!(s.n(), 6);
    assert!(s.of(5).is_empty());
    let b = s.push_bond(5, 1, BondFixed::with_r0(0.5)).unwrap();
    assert_eq!(s.ends(b), (1, 5));
    s.push_bonds(&[
        (4, 0, BondFixed::with_r0(0.25)),
        (3, 5, BondFixed::with_r0(1.5)),
    ])
    .unwrap();
    assert_eq!(s.all_ends(), &[[0, 1], [0, 4], [1, 5], [2, 3], [3, 5]]);
    assert_eq!(s.state().r0, [1.0, 0.25, 0.5, 1.0, 1.5]);
    assert_eq!(
        s.state().plasticity.as_ref().unwrap().eps_p,
        [1.0, 0.0, 0.0, 3.0, 0.0]
    );
    // The same set built at once is the same store.
    let mut x = line(6);
    x[4] = Vec3::new(0.25, 0.0, 0.0);
    x[5] = Vec3::new(1.5, 0.0, 0.0);
    let mut direct = BondStore::from_pairs(
        6,
        &[(0, 1), (0, 4), (1, 5), (2, 3), (3, 5)],
        &x,
        BondGroups::ALL,
    )
    .unwrap();
    direct.state_mut().plasticity.as_mut().unwrap().eps_p = vec![1.0, 0.0, 0.0, 3.0, 0.0];
    assert!(direct.bits_eq(&s));
    // Errors leave the store unchanged.
    let before = s.clone();
    assert!(s.push_bond(1, 0, BondFixed::with_r0(1.0)).is_err());
    assert!(s.push_bond(2, 2, BondFixed::with_r0(1.0)).is_err());
    assert!(s.push_bond(2, 6, BondFixed::with_r0(1.0)).is_err());
    assert!(s
        .push_bonds(&[
            (2, 4, BondFixed::with_r0(1.0)),
            (4, 2, BondFixed::with_r0(1.0))
        ])
        .is_err());
    assert!(s.bits_eq(&before));
}

#[test]
fn set_groups_adds_defaults_and_drops() {
    let mut s = store(3, &[(0, 1), (1, 2)], BondGroups::NONE);
    s.set_groups(BondGroups {
        fracture: true,
        ..BondGroups::NONE
    });
    assert_eq!(s.state().fracture.as_ref().unwrap().broken, [false, false]);
    assert!(s.state().plasticity.is_none());
    s.set_groups(BondGroups::NONE);
    assert_eq!(s.groups(), BondGroups::NONE);
}

#[test]
fn the_field_table_is_consistent() {
    for f in BOND_FIELDS {
        assert_eq!(
            field_spec(f.column),
            Some(f),
            "column {} declared twice",
            f.column
        );
        assert!(f.column != "i" && f.column != "j");
        assert!(!f.doc.trim().is_empty(), "{} has no doc", f.name);
        assert_eq!(f.commit == Commit::Fixed, f.group.is_none());
        if let Some(g) = f.group {
            assert!(BOND_GROUPS.contains(&g));
        }
    }
    for g in BOND_GROUPS {
        assert!(BOND_FIELDS.iter().any(|f| f.group == Some(g)));
        assert_eq!(BondGroups::ALL.get(g), Some(true));
    }
    let cols: Vec<&str> = BOND_FIELDS.iter().map(|f| f.column).collect();
    assert_eq!(cols, ["r0", "eps_p", "yield_state", "stiff", "broken"]);
    assert_eq!(field_spec("broken").unwrap().commit, Commit::Monotone);
    assert_eq!(field_spec("broken").unwrap().ty, "bool");
}

#[test]
fn value_conversions() {
    assert_eq!(bool::from_f64(1.0), Ok(true));
    assert_eq!(bool::from_f64(0.0), Ok(false));
    assert!(bool::from_f64(0.5).is_err() && bool::from_f64(2.0).is_err());
    assert_eq!(u8::from_f64(255.0), Ok(255));
    assert!(
        u8::from_f64(256.0).is_err() && u8::from_f64(1.5).is_err() && u8::from_f64(-1.0).is_err()
    );
    assert!(!f64::same(0.0, -0.0) && f64::same(f64::NAN, f64::NAN));
    assert!(bool::larger(true, false) && f64::larger(1.0, 2.0) == 2.0);
}

/// Mirror bonds: a self bond through an image is one link, the lists stay
/// sorted by (other, image), remap and the `.nbr` round trip keep the
/// images, and an ordinary self bond or a duplicate is still an error.
#[test]
fn mirror_bonds_in_the_csr_remap_and_the_file() {
    let g = BondGroups {
        plasticity: true,
        ..BondGroups::NONE
    };
    let bonds = [
        (2, 0, 1, 2.5),
        (0, 2, 0, 2.0),
        (1, 1, 1, 0.8),
        (0, 1, 3, 1.7),
        (1, 0, 0, 1.0),
    ];
    let s = BondStore::from_image_pairs(3, &bonds, g).unwrap();
    assert!(s.has_images());
    assert_eq!(s.all_ends(), &[[0, 1], [0, 1], [0, 2], [0, 2], [1, 1]]);
    let imgs: Vec<u8> = (0..s.len()).map(|b| s.image(b)).collect();
    assert_eq!(imgs, [0, 3, 0, 1, 1]);
    assert_eq!(s.state().r0, [1.0, 1.7, 2.0, 2.5, 0.8]);
    let others = |s: &BondStore, i: usize| s.of(i).iter().map(|l| l.other).collect::<Vec<_>>();
    assert_eq!(others(&s, 0), [1, 1, 2, 2]);
    assert_eq!(others(&s, 1), [0, 0, 1]);
    assert_eq!(others(&s, 2), [0, 0]);
    assert_eq!(s.owned(1), 4..5);
    assert_eq!(s.find(0, 2), Some(2));
    // reverse the particle order: images and state follow
    let mut r = s.clone();
    r.remap(&[2, 1, 0], 3);
    assert_eq!(r.all_ends(), &[[0, 2], [0, 2], [1, 1], [1, 2], [1, 2]]);
    let imgs: Vec<u8> = (0..r.len()).map(|b| r.image(b)).collect();
    assert_eq!(imgs, [0, 1, 1, 0, 3]);
    assert_eq!(r.state().r0, [2.0, 2.5, 0.8, 1.0, 1.7]);
    // the file round trip keeps every bit
    let dir = std::env::temp_dir().join(format!("sphc-mirror-nbr-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("s.00.nbr");
    let pnum = [7, 8, 9];
    s.write(&path, &pnum, Vec::new()).unwrap();
    let back = BondStore::read(&path, &pnum, Some(g)).unwrap();
    assert!(back.bits_eq(&s));
    std::fs::remove_dir_all(&dir).unwrap();
    // errors
    assert!(BondStore::from_image_pairs(3, &[(1, 1, 0, 1.0)], g).is_err());
    assert!(BondStore::from_image_pairs(3, &[(1, 2, 1, 1.0), (2, 1, 1, 1.0)], g).is_err());
    assert!(BondStore::from_image_pairs(3, &[(1, 2, 1, 0.0)], g).is_err());
    // without images: no image array, no column
    let plain = BondStore::from_image_pairs(3, &[(0, 1, 0, 1.0)], g).unwrap();
    assert!(!plain.has_images());
    assert!(plain.to_bonds(&pnum).state.iter().all(|c| c.0 != "image"));
}
