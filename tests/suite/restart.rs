//! Restarts continue bit for bit (issue 4, manual §2.5): run a deck to the
//! end; separately copy dump k to rs / rs.par and restart; every later dump,
//! history row and the final status must equal the uninterrupted run's.

use crate::common;

use common::runs::TempDir;
use std::path::{Path, PathBuf};
use std::process::Command;

fn inputs() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("inputs")
}

fn sphc(dir: &Path, args: &[&str], threads: &str) -> std::process::Output {
    let o = Command::new(env!("CARGO_BIN_EXE_sphc"))
        .args(args)
        .arg(dir)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "sphc {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Run `deck` uninterrupted, then restart from each dump in `ks` and compare.
fn check_restarts(deck: &Path, n_dumps: usize, ks: &[usize], threads: &str) {
    // tests run in parallel: name the folders by deck and thread count
    let stem = deck.file_stem().unwrap().to_string_lossy().to_string();
    let full = TempDir::new(&format!("{stem}-full-{threads}"));
    sphc(&full.0, &["-q", "i", deck.to_str().unwrap()], threads);
    for &k in ks {
        let d = TempDir::new(&format!("{stem}-k{k}-{threads}"));
        // what a user has after a run killed just after dump k
        common::runs::stage_restart(&full.0, &d.0, k);
        sphc(&d.0, &["-q", "r", "i", deck.to_str().unwrap()], threads);
        for j in k..=n_dumps {
            for ext in ["", ".par"] {
                let name = format!("s.{j:02}{ext}");
                assert!(
                    read(&full.0.join(&name)) == read(&d.0.join(&name)),
                    "restart from s.{k:02}: {name} differs"
                );
            }
        }
        for name in ["history", "history_final", "status_final.txt"] {
            assert!(
                read(&full.0.join(name)) == read(&d.0.join(name)),
                "restart from s.{k:02}: {name} differs"
            );
        }
    }
}

#[test]
fn shock_tube_restarts_bit_for_bit() {
    check_restarts(&inputs().join("shock.inp"), 15, &[0, 7, 14], "1");
}

#[test]
fn shock_tube_restarts_bit_for_bit_on_two_threads() {
    check_restarts(&inputs().join("shock.inp"), 15, &[3, 11], "2");
}

/// Bogacki–Shampine's first-same-as-last rates are those of the propagated
/// state, as Fehlberg's are: a restart evaluates them again from rs.
#[test]
fn shock_tube_bs32_restarts_bit_for_bit() {
    let dir = TempDir::new("bs32-deck");
    let deck = dir.0.join("shock_bs32.inp");
    let text = common::runs::edited_deck(
        "shock.inp",
        &[("err_tol = 1.e-4", "err_tol = 1.e-4\ntime_integrator = bs32")],
    );
    std::fs::write(&deck, text).unwrap();
    check_restarts(&deck, 15, &[0, 7, 14], "1");
    check_restarts(&deck, 15, &[3, 11], "2");
}

#[test]
fn sod2d_restarts_bit_for_bit_on_two_threads() {
    check_restarts(&inputs().join("sod2d.inp"), 3, &[0, 1, 2], "2");
}

/// rs.nbr (the bonds of a strength run, §2.5) is read and checked against rs
/// when present and carried by the continued run: each later dump gets its
/// .nbr, and with no family changing bond state, the bonds are unchanged bit
/// for bit and the particles continue bit for bit. A bond to a particle that
/// rs does not have is an error naming rs.nbr.
#[test]
fn rs_nbr_is_read_checked_and_carried() {
    use sphc::bonds::Bonds;
    let deck = inputs().join("shock.inp");
    let full = TempDir::new("nbr-full");
    sphc(&full.0, &["-q", "i", deck.to_str().unwrap()], "2");
    let d = TempDir::new("nbr");
    for name in ["s.00", "s.00.par", "history"] {
        std::fs::copy(full.0.join(name), d.0.join(name)).unwrap();
    }
    for j in 1..=7 {
        for ext in ["", ".par"] {
            let name = format!("s.{j:02}{ext}");
            std::fs::copy(full.0.join(&name), d.0.join(&name)).unwrap();
        }
    }
    std::fs::copy(full.0.join("s.07"), d.0.join("rs")).unwrap();
    std::fs::copy(full.0.join("s.07.par"), d.0.join("rs.par")).unwrap();
    let good = Bonds {
        i: vec![1, 2],
        j: vec![2, 3],
        state: vec![("r0".into(), "cm".into(), vec![0.002, 0.1 + 0.2])],
    };
    good.write(&d.0.join("rs.nbr"), vec![]).unwrap();
    sphc(&d.0, &["-q", "r", "i", deck.to_str().unwrap()], "2");
    assert!(
        read(&full.0.join("s.15")) == read(&d.0.join("s.15")),
        "continued bit for bit"
    );
    assert!(!full.0.join("s.15.nbr").exists(), "no bonds, no .nbr");
    let pnum: Vec<u64> = (1..=500).collect();
    let back = sphc::bonds::BondStore::read(&d.0.join("s.15.nbr"), &pnum, None).unwrap();
    assert_eq!(back.len(), 2);
    assert_eq!(back.state().r0[1].to_bits(), (0.1f64 + 0.2).to_bits());
    let bad = Bonds {
        i: vec![1],
        j: vec![501],
        state: vec![],
    };
    bad.write(&d.0.join("rs.nbr"), vec![]).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_sphc"))
        .args(["-q", "r", "i", deck.to_str().unwrap()])
        .arg(&d.0)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("rs.nbr") && err.contains("501"),
        "{err}"
    );
}

/// A run with a synthetic bonded state (every neighbour pair within the
/// kernel support bonded, plastic and fracture groups on, values that
/// exercise the bits): every s.## has its .nbr, and a restart from a middle
/// dump with rs.nbr reproduces every later dump, .nbr, history and status
/// byte for byte.
#[test]
fn a_bonded_run_restarts_bit_for_bit() {
    use sphc::bonds::{BondGroups, BondStore};
    let deck = inputs().join("shock.inp");
    let pr = sphc::problem::load(&deck, Some(&inputs())).unwrap();
    let full = TempDir::new("bonded-full");
    let attach = |p: &mut sphc::particles::Particles| {
        let pairs: Vec<(u32, u32)> = (0..p.len() as u32 - 1).map(|i| (i, i + 1)).collect();
        let mut b = BondStore::from_pairs(p.len(), &pairs, &p.s.x, BondGroups::ALL).unwrap();
        let st = b.state_mut();
        if let Some(pl) = st.plasticity.as_mut() {
            for (k, e) in pl.eps_p.iter_mut().enumerate() {
                *e = (k as f64).sin() * 1e-3 - 0.0;
            }
            pl.yield_state[0] = -0.0;
        }
        if let Some(fr) = st.fracture.as_mut() {
            for k in (0..fr.broken.len()).step_by(7) {
                fr.broken[k] = true;
            }
        }
        p.bonds = Some(b);
    };
    sphc::driver::run_problem_attached(&pr, &full.0, sphc::output::ScreenMode::Quiet, &attach)
        .unwrap();
    for k in 0..=15 {
        assert!(
            full.0.join(format!("s.{k:02}.nbr")).is_file(),
            "s.{k:02}.nbr"
        );
    }
    let d = TempDir::new("bonded-restart");
    for name in ["s.00", "s.00.par", "history"] {
        std::fs::copy(full.0.join(name), d.0.join(name)).unwrap();
    }
    std::fs::copy(full.0.join("s.06"), d.0.join("rs")).unwrap();
    std::fs::copy(full.0.join("s.06.par"), d.0.join("rs.par")).unwrap();
    std::fs::copy(full.0.join("s.06.nbr"), d.0.join("rs.nbr")).unwrap();
    sphc(&d.0, &["-q", "r"], "2");
    for k in 7..=15 {
        for ext in ["", ".nbr", ".par"] {
            let name = format!("s.{k:02}{ext}");
            assert!(
                read(&full.0.join(&name)) == read(&d.0.join(&name)),
                "{name} differs"
            );
        }
    }
    for name in ["history_final", "status_final.txt"] {
        assert!(
            read(&full.0.join(name)) == read(&d.0.join(name)),
            "{name} differs"
        );
    }
}

/// `sphc r` for a module run (§2.5 step 3): max_time in the data folder's
/// input.inp overrides rs.par, so raising it there extends the run.
#[test]
fn module_run_restart_takes_max_time_from_input_inp() {
    let d = TempDir::new("module");
    std::fs::write(d.0.join("input.inp"), "shock_mod\nmax_time = 1.e-7\n").unwrap();
    sphc(&d.0, &["-q", "b"], "2");
    std::fs::copy(d.0.join("s.15"), d.0.join("rs")).unwrap();
    std::fs::copy(d.0.join("s.15.par"), d.0.join("rs.par")).unwrap();
    std::fs::write(d.0.join("input.inp"), "shock_mod\nmax_time = 2.e-7\n").unwrap();
    sphc(&d.0, &["-q", "r"], "2");
    let status = String::from_utf8(read(&d.0.join("status_final.txt"))).unwrap();
    assert!(status.contains("time = 2e-7"), "{status}");
}

/// A run with the gas options of issue 14 on — the viscosity switch (whose
/// per-particle α is evolved state, dumped as visc_alpha), thermal
/// diffusion, Price conductivity, XSPH and the total-energy form (etot is
/// evolved state, dumped as etot) — restarts bit for bit.
#[test]
fn gas_options_restart_bit_for_bit() {
    let d = TempDir::new("gasopt-deck");
    let text = std::fs::read_to_string(inputs().join("shock.inp")).unwrap().replace(
        "    smooth_vars = 1",
        "    smooth_vars = 1\n    visc_switch = true\n    balsara = true\n    av_g1 = 0.5\n    av_cond = 1\n    x_sph = true\n    total_energy = true",
    );
    let deck = d.0.join("gasopt.inp");
    std::fs::write(&deck, text).unwrap();
    check_restarts(&deck, 15, &[4, 12], "2");
}

/// Cullen & Dehnen's switch (`visc_switch_kind = cd`): α is evolved state
/// (visc_alpha) and α_loc is recomputed from the state (two passes, the
/// wall ghosts' accelerations imaged), so a restart continues bit for bit.
#[test]
fn cd_switch_restart_bit_for_bit() {
    let d = TempDir::new("cd-deck");
    let text = std::fs::read_to_string(inputs().join("shock.inp")).unwrap().replace(
        "    smooth_vars = 1",
        "    smooth_vars = 1\n    visc_switch = true\n    visc_switch_kind = cd\n    av_g1 = 1\n    av_g2 = 1\n    visc_shear_limiter = true",
    );
    let deck = d.0.join("cd.inp");
    std::fs::write(&deck, text).unwrap();
    check_restarts(&deck, 15, &[4, 12], "2");
}

/// A run with a frozen region (§2.10) restarts bit for bit before and after
/// its defrost: the frozen flags and the constraint work are in the dumps.
#[test]
fn piston_restarts_bit_for_bit_across_the_defrost() {
    check_restarts(&inputs().join("piston.inp"), 5, &[2, 4], "2");
}

/// A deck with initial fields (expressions of position) restarts bit for
/// bit: rs.par carries the fields as deck text that reads back exactly.
#[test]
fn initial_fields_restart_bit_for_bit() {
    check_restarts(&inputs().join("periodic_wave.inp"), 4, &[2], "2");
}

/// A cylindrical run (1D radial Noh) restarts bit for bit: the geometry is
/// a global of rs.par, and the rings' masses are in the dumps.
#[test]
fn cylindrical_restarts_bit_for_bit() {
    check_restarts(&inputs().join("noh_cyl.inp"), 3, &[1, 2], "2");
}
