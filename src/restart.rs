//! Restarts (manual §2.5): continue a run from `rs`, `rs.par` and `s.00` in
//! the data folder, bit for bit.
//!
//! * `rs.par` holds every parameter and is what the continued run uses (a
//!   user may edit it); `max_time`, `debug` and `debug_part` may be overridden
//!   by the input file of `sphc r i FILE` (only if that file sets them).
//! * `rs` is a restart dump s.##: the particles in full precision and, in its
//!   header, the run state (time, step, the stepper's dt, dt_fact, no-grow
//!   flag and retries, dump counters, E₀ of Echeck).
//! * `s.00` gives the initial frame: walls are placed from it exactly as in
//!   the original run, and `rs` must describe the same particles.
//! * The history file is cut back to the rows written up to the dump, then
//!   continued; the dump restarted from is rewritten as read.
//!
//! Before anything is written, everything is checked, alone and against
//! each other (docs/restart.md, "What is checked"): rs.par loads and
//! defines regions; rs and s.00 load strictly and hold the same particles;
//! every region and material index of rs exists in rs.par; the run state is
//! complete; rs.nbr (if present) joins particles of rs; every particle's
//! state is one rs.par's EOS can evaluate; the history is a strict CDAT
//! table of this run whose rows match the dump's counters. The folder is
//! locked for the restart ([`crate::lock`]).
//!
//! Nothing is recomputed differently: the rates at the restored state are a
//! pure function of that state, so every later step, dump and history row is
//! identical to the uninterrupted run's.

use std::path::{Path, PathBuf};

use crate::cdat::MetaValue;
use crate::cli::Invocation;
use crate::dump::{self, LoadedDump};
use crate::error::DriverError;
use crate::health::Ending;
use crate::output::{Output, ScreenMode};
use crate::problem::Problem;
use crate::runtime::inputs_dir;
use crate::state::{RunState, Totals};
use crate::stepper::StepperState;
use crate::timers::{Phase as T, Timers};

/// The parameters an input file may override on restart (§2.5).
pub const OVERRIDABLE: [&str; 3] = ["max_time", "debug", "debug_part"];

fn err(path: &Path, msg: impl Into<String>) -> DriverError {
    DriverError::Restart {
        path: path.to_path_buf(),
        msg: msg.into(),
    }
}

fn meta<'a>(d: &'a LoadedDump, path: &Path, key: &str) -> Result<&'a MetaValue, DriverError> {
    d.meta
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v)
        .ok_or_else(|| err(path, format!("missing run-state key `{key}` in the header (is this a restart dump s.## of sphc?)")))
}

fn meta_f64(d: &LoadedDump, path: &Path, key: &str) -> Result<f64, DriverError> {
    match meta(d, path, key)? {
        MetaValue::Num(x) => Ok(*x),
        MetaValue::Int(i) => Ok(*i as f64),
        other => Err(err(
            path,
            format!("`{key}` should be a number, found {other:?}"),
        )),
    }
}

fn meta_i64(d: &LoadedDump, path: &Path, key: &str) -> Result<i64, DriverError> {
    match meta(d, path, key)? {
        MetaValue::Int(i) => Ok(*i),
        other => Err(err(
            path,
            format!("`{key}` should be an integer, found {other:?}"),
        )),
    }
}

fn meta_bool(d: &LoadedDump, path: &Path, key: &str) -> Result<bool, DriverError> {
    match meta(d, path, key)? {
        MetaValue::Bool(b) => Ok(*b),
        other => Err(err(
            path,
            format!("`{key}` should be true or false, found {other:?}"),
        )),
    }
}

/// The run state saved in a restart dump's header.
pub fn run_state(d: &LoadedDump, path: &Path) -> Result<RunState, DriverError> {
    match meta(d, path, "kind")? {
        MetaValue::Str(k) if k == "restart" => {}
        other => return Err(err(path, format!("not a restart dump (kind = {other:?})"))),
    }
    let nonneg = |key: &str| -> Result<u64, DriverError> {
        let v = meta_i64(d, path, key)?;
        u64::try_from(v).map_err(|_| err(path, format!("`{key}` = {v} is negative")))
    };
    Ok(RunState {
        time: meta_f64(d, path, "time")?,
        step: nonneg("step")?,
        stepper: StepperState {
            dt: meta_f64(d, path, "dt")?,
            dt_fact: meta_f64(d, path, "dt_fact")?,
            no_grow: meta_bool(d, path, "no_grow")?,
            retries: nonneg("retries")?,
            max_cou_mult: meta_f64(d, path, "max_cou_mult")?,
        },
        // counters: a negative one would name no dump and no history row
        n_restart: nonneg("n_restart")? as i64,
        n_plot: nonneg("n_plot")? as i64,
        n_hist: nonneg("n_hist")? as i64,
        e0: meta_f64(d, path, "e0")?,
        last_error: meta_f64(d, path, "last_error")?,
        last_cou_mult: meta_f64(d, path, "last_cou_mult")?,
        drops: drops(d, path)?,
        growth: growth(d, path)?,
        flows: flows(d, path)?,
    })
}

/// A non-negative count among the keys a dump writes only when not zero
/// (a missing key is 0).
fn optional_count(d: &LoadedDump, path: &Path, key: &str) -> Result<u64, DriverError> {
    if !d.meta.iter().any(|(k, _)| k == key) {
        return Ok(0);
    }
    let v = meta_i64(d, path, key)?;
    u64::try_from(v).map_err(|_| err(path, format!("`{key}` = {v} is negative")))
}

/// A number among the keys a dump writes only when not zero (missing: 0).
fn optional_real(d: &LoadedDump, path: &Path, key: &str) -> Result<f64, DriverError> {
    if d.meta.iter().any(|(k, _)| k == key) {
        meta_f64(d, path, key)
    } else {
        Ok(0.0)
    }
}

/// What the boundaries let in and out (§2.7): keys written only when not
/// zero, so a missing key is 0.
fn flows(d: &LoadedDump, path: &Path) -> Result<crate::state::Flows, DriverError> {
    let count = |key: &str| optional_count(d, path, key);
    let real = |key: &str| optional_real(d, path, key);
    let vec = |k: &str| -> Result<crate::particles::Vec3, DriverError> {
        Ok(crate::particles::Vec3::new(
            real(&format!("{k}_x"))?,
            real(&format!("{k}_y"))?,
            real(&format!("{k}_z"))?,
        ))
    };
    Ok(crate::state::Flows {
        next_pnum: count("next_pnum")?,
        injected: count("injected")?,
        mass_in: real("mass_in")?,
        energy_in: real("energy_in")?,
        mom_in: vec("mom_in")?,
        removed: count("removed")?,
        mass_out: real("mass_out")?,
        energy_out: real("energy_out")?,
        mom_out: vec("mom_out")?,
    })
}

/// The hot-particle state of a dump (§1.4): its keys are written only when
/// not zero, so a missing key is 0.
fn drops(d: &LoadedDump, path: &Path) -> Result<crate::state::Drops, DriverError> {
    let count = |key: &str| optional_count(d, path, key);
    let real = |key: &str| optional_real(d, path, key);
    Ok(crate::state::Drops {
        watch_pnum: count("hot_watch_pnum")?,
        watch_steps: count("hot_watch_steps")?,
        count: count("dropped")?,
        mass: real("dropped_mass")?,
        energy: real("dropped_energy")?,
    })
}

/// The division state of a dump (§2.9): written once a particle has
/// divided, so a missing key is 0.
fn growth(d: &LoadedDump, path: &Path) -> Result<crate::division::Growth, DriverError> {
    let count = |key: &str| optional_count(d, path, key);
    Ok(crate::division::Growth {
        divisions: count("divisions")?,
        born: count("born")?,
    })
}

/// `rs` must hold the particles of `s.00` (same numbers, masses and
/// regions, in order), less any the run has dropped (§1.4).
fn check_matches(
    rs: &LoadedDump,
    s00: &LoadedDump,
    rs_path: &Path,
    injected: u64,
) -> Result<(), DriverError> {
    let (a, b) = (&rs.particles, &s00.particles);
    if rs.dim != s00.dim {
        return Err(err(
            rs_path,
            format!(
                "rs is {}D but s.00 is {}D: they are not from the same run",
                rs.dim, s00.dim
            ),
        ));
    }
    // particles numbered beyond s.00's entered later: born by division
    // (§2.9, rs with its ndiv column) or injected by an inflow (§2.7)
    let newest = b.pnum.iter().copied().max().unwrap_or(0);
    let later = !a.ndiv.is_empty() || injected > 0;
    let old: Vec<usize> = (0..a.len())
        .filter(|&i| !later || a.pnum[i] <= newest)
        .collect();
    if old.len() > b.len() {
        return Err(err(
            rs_path,
            format!(
                "rs has {} particles but s.00 has {}: they are not from the same run",
                old.len(),
                b.len()
            ),
        ));
    }
    // the particles of s.00 that rs keeps (dropped ones are gone), in order
    let mut kept = Vec::with_capacity(old.len());
    let mut j = 0;
    for &i in &old {
        while j < b.len() && b.pnum[j] != a.pnum[i] {
            j += 1;
        }
        kept.push((i, j.min(b.len() - 1)));
        j += 1;
    }
    let children = rs.dim as f64 + 1.0;
    for &(i, k) in &kept {
        // a divided particle's mass is its ancestor's, divided as the run did
        let generations = a.ndiv.get(i).copied().unwrap_or(0);
        let m = (0..generations).fold(b.m[k], |m, _| m / children);
        let what = if a.pnum[i] != b.pnum[k] {
            format!("pnum {} in rs, not in s.00 in this order", a.pnum[i])
        } else if a.m[i].to_bits() != m.to_bits() {
            if generations == 0 {
                format!("mass {:e} g in rs, {:e} g in s.00", a.m[i], m)
            } else {
                format!(
                    "mass {:e} g in rs, {:e} g expected from s.00 after {generations} divisions",
                    a.m[i], m
                )
            }
        } else if a.region[i] != b.region[k] {
            format!(
                "region {} in rs, {} in s.00",
                a.region[i] + 1,
                b.region[k] + 1
            )
        } else {
            continue;
        };
        return Err(err(
            rs_path,
            format!(
                "particle {} of rs does not match s.00 ({what}): they are not from the same run",
                i + 1
            ),
        ));
    }
    Ok(())
}

/// The restart's problem: rs.par, with the overridable parameters the input
/// file sets (`sphc r i FILE`; for `sphc r` the module run's input.inp).
fn problem(dir: &Path, input: Option<&Path>) -> Result<Problem, DriverError> {
    let inputs = inputs_dir();
    let par = dir.join("rs.par");
    if !par.is_file() {
        return Err(err(&par, "missing: copy the parameter file of the dump to restart from (s.NN.par) to rs.par (docs/restart.md)"));
    }
    let mut pr = crate::problem::load(&par, inputs.as_deref())?;
    // the input file: `i FILE`, or for a module run the data folder's input.inp
    let module_input = dir.join("input.inp");
    let deck = match input {
        Some(input) => Some(crate::problem::load(input, inputs.as_deref())?),
        None if module_input.is_file() => Some(crate::modules::load_module_run(
            &module_input,
            inputs.as_deref(),
        )?),
        None => None,
    };
    if let Some(deck) = deck {
        for name in OVERRIDABLE {
            if deck.spans.contains_key(name) {
                match name {
                    "max_time" => pr.params.max_time = deck.params.max_time,
                    "debug" => pr.params.debug = deck.params.debug,
                    _ => pr.params.debug_part = deck.params.debug_part,
                }
            }
        }
    }
    Ok(pr)
}

/// The data folder of a restart must be a folder we can write in (the
/// continued run rewrites the dump and the history there); checked first so
/// a PATH that is a file is not reported as a missing rs.par inside it.
fn check_dir(dir: &Path) -> Result<(), DriverError> {
    let fail = |msg: String| {
        Err(DriverError::DataDir {
            path: dir.to_path_buf(),
            msg,
        })
    };
    if !dir.is_dir() {
        return fail(if dir.exists() {
            "not a folder (expected the folder of the run to restart, holding rs, rs.par and s.00)"
                .into()
        } else {
            "no such folder (expected the folder of the run to restart, holding rs, rs.par and s.00)".into()
        });
    }
    match crate::fsutil::write_probe(dir) {
        Ok(()) => Ok(()),
        Err(e) => fail(format!(
            "cannot write here (a restart rewrites the dump and the history): {e}"
        )),
    }
}

/// `a.b.c` as numbers (pre-release or build suffixes of the last part dropped).
fn parse_version(v: &str) -> Option<(u64, u64, u64)> {
    let mut it = v.split('.');
    let mut num = |last: bool| -> Option<u64> {
        let w = it.next()?;
        let w = if last {
            w.split(['-', '+']).next().unwrap_or(w)
        } else {
            w
        };
        w.parse().ok()
    };
    let v = (num(false)?, num(false)?, num(true)?);
    it.next().is_none().then_some(v)
}

/// A dump of the same CDAT format written by a newer (or unrecognised) code
/// version is read, since the format version is the compatibility contract
/// (docs/cdat.md §6), but the user is warned: its run may hold physics this
/// code does not have. A newer *format* version is refused by the reader.
fn version_warning(d: &LoadedDump, path: &Path) -> Option<String> {
    let ours = env!("CARGO_PKG_VERSION");
    let theirs = match d.meta.iter().find(|(k, _)| k == "code_version") {
        Some((_, MetaValue::Str(s))) => s.as_str(),
        // earlier versions wrote no code_version: nothing to warn about
        None => return None,
        Some((_, other)) => {
            return Some(format!(
                "{}: code_version {other:?} is not a version string; reading the dump as this sphc {ours}",
                path.display()
            ))
        }
    };
    match (parse_version(theirs), parse_version(ours)) {
        (Some(t), Some(o)) if t <= o => None,
        (Some(_), Some(_)) => Some(format!(
            "{}: written by sphc {theirs}, newer than this sphc {ours}; reading it as CDAT {} (columns this version does not know are skipped)",
            path.display(),
            crate::cdat::FORMAT_VERSION
        )),
        _ => Some(format!(
            "{}: unrecognised code_version {theirs:?}; reading the dump as this sphc {ours}",
            path.display()
        )),
    }
}

/// `sphc r [i FILE] [PATH]`.
pub fn restart(inv: &Invocation, screen: ScreenMode) -> Result<Ending, DriverError> {
    crate::runtime::in_pool(|| restart_in_pool(inv, screen))
}

fn restart_in_pool(inv: &Invocation, screen: ScreenMode) -> Result<Ending, DriverError> {
    let dir: PathBuf = inv.path.clone().unwrap_or_else(|| PathBuf::from("."));
    check_dir(&dir)?;
    let _lock = crate::lock::acquire(&dir)?;
    let mut timers = Timers::new();
    timers.start(T::Setup);
    // Every check first (docs/restart.md, "What is checked"): nothing is
    // written until the last has passed.
    let pr = problem(&dir, inv.input.as_deref())?;
    let par_path = dir.join("rs.par");
    if pr.regions.is_empty() {
        return Err(err(
            &par_path,
            "defines no region (no set_region block): it is empty or cut short; copy the dump's s.NN.par to rs.par again",
        ));
    }
    let rs_path = dir.join("rs");
    let s00_path = dir.join("s.00");
    for (p, what) in [
        (&rs_path, "the dump to restart from (copy s.NN to rs)"),
        (&s00_path, "the initial dump of the run"),
    ] {
        if !p.is_file() {
            return Err(err(p, format!("missing: {what}")));
        }
    }
    // the reader's messages name the file and line already
    let rs = dump::read_dump(&rs_path)?;
    let s00 = dump::read_dump(&s00_path)?;
    for (d, p) in [(&rs, &rs_path), (&s00, &s00_path)] {
        if let Some(w) = version_warning(d, p).filter(|_| crate::parallel::is_root()) {
            eprintln!("sphc: warning: {w}");
        }
    }
    // particles injected by an inflow (a bad key is reported by run_state)
    let injected = if rs.meta.iter().any(|(k, _)| k == "injected") {
        meta_i64(&rs, &rs_path, "injected").map_or(0, |v| v.max(0) as u64)
    } else {
        0
    };
    check_matches(&rs, &s00, &rs_path, injected)?;
    if rs.dim != pr.params.dimension as usize {
        return Err(err(
            &rs_path,
            format!(
                "rs is {}D but rs.par says dimension = {}",
                rs.dim, pr.params.dimension
            ),
        ));
    }
    check_indices(&rs, &pr, &rs_path)?;
    let mut st = run_state(&rs, &rs_path)?;
    let f = &st.flows;
    let born = st.growth.born;
    if rs.particles.len() as u64 + st.drops.count + f.removed
        != s00.particles.len() as u64 + f.injected + born
    {
        let mut through = if f.removed + f.injected > 0 {
            format!(", {} removed and {} injected", f.removed, f.injected)
        } else {
            String::new()
        };
        if born > 0 {
            through += &format!(" and {born} born by division");
        }
        return Err(err(
            &rs_path,
            format!(
                "rs has {} particles and says {} were dropped{through}, but s.00 has {}: they are not from the same run",
                rs.particles.len(),
                st.drops.count,
                s00.particles.len()
            ),
        ));
    }
    // Bonds of a strength run (rs.nbr): read and checked against rs, with
    // the groups the file carries; the run continues with them.
    let nbr = dir.join("rs.nbr");
    let bonds = if nbr.is_file() {
        Some(
            crate::bonds::BondStore::read(&nbr, &rs.particles.pnum, None)
                .map_err(|e| err(&nbr, e.to_string()))?,
        )
    } else {
        None
    };
    let mut p = rs.particles;
    p.bonds = bonds;
    let mut spec = crate::config::spec_from_problem(&pr, &s00.particles, &dir, screen)?;
    crate::config::settle_ambient(
        &mut spec.physics.boundaries,
        &s00.particles,
        pr.params.h_factor(),
    );
    if spec.physics.continuity && p.s.rho.len() != p.len() {
        return Err(err(
            &rs_path,
            "continuity = true in rs.par, but rs has no rho_evolved column",
        ));
    }
    if !spec.physics.continuity {
        p.set_continuity(false);
    }
    if spec.physics.total_energy && p.s.etot.len() != p.len() {
        return Err(err(
            &rs_path,
            "total_energy = true in rs.par, but rs has no etot column",
        ));
    }
    if !spec.physics.total_energy {
        p.set_total_energy(false);
    }
    match &spec.physics.hydro.switch {
        Some(_) if p.s.alpha.len() != p.len() => {
            return Err(err(
                &rs_path,
                "visc_switch = true in rs.par, but rs has no visc_alpha column",
            ))
        }
        Some(_) => {}
        None => p.set_visc_switch(false, 0.0),
    }
    match (&spec.division, p.groups.division) {
        (Some(_), false) => {
            return Err(err(
                &rs_path,
                "particle_division = true in rs.par, but rs has no h_trig and ndiv columns",
            ))
        }
        (None, true) => return Err(err(
            &rs_path,
            "rs has the division columns h_trig and ndiv, but rs.par has particle_division = false",
        )),
        _ => {}
    }
    check_states(&spec, &p, &rs_path)?;
    if let Some(f) = &spec.physics.strength {
        // a strength run continues from its bonds, with the state its laws carry
        match &p.bonds {
            None => {
                return Err(err(
                    &nbr,
                    "missing: the bonds of this strength run (rs.nbr, the s.##.nbr beside rs)",
                ))
            }
            Some(b) if b.groups() != f.bond_groups() => {
                return Err(err(
                    &nbr,
                    format!(
                        "carries the bond groups {:?}, but the strength models of rs.par need {:?}",
                        b.groups().names(),
                        f.bond_groups().names()
                    ),
                ))
            }
            Some(b) if b.n() != p.len() => {
                return Err(err(
                    &nbr,
                    format!("spans {} particles, rs has {}", b.n(), p.len()),
                ))
            }
            Some(_) => {}
        }
        if f.quiet_decay && !p.groups.quiet_decay && p.r0.iter().any(|&f| f != 1.0) {
            return Err(err(
                &rs_path,
                "this strength run has quiet-start corrections (r0), but rs has no r0_setup and qs_strain columns (their decay with strain, §2.6)",
            ));
        }
        if !f.flaws.is_empty() && !p.groups.weibull {
            return Err(err(
                &rs_path,
                "rs.par sets `weibull` or `weibull2`, but rs has no weibull column (the flaw factors, §3.12)",
            ));
        }
    }
    let q = &pr.params;
    let dump_opts = crate::config::dump_options(&pr, &spec);
    let mut out = Output::new(
        dir.clone(),
        screen,
        dump_opts,
        q.dump_digits == 3,
        crate::par::write_par(&pr),
        p.len(),
    );
    out.vtk_dumps = q.vtk_dumps;
    // the rows up to the dump: the initial entry and n_hist more
    let history = if spec.hist_dumps > 0 {
        Some(out.check_history(&spec, &st)?)
    } else {
        None
    };

    // All checked: from here on the folder is written.
    if let Some(kept) = history {
        out.resume_history(&kept)?;
    }
    if screen != ScreenMode::Quiet {
        println!(
            ">>>RESTART from {} at STEP {}, TIME={}",
            rs_path.display(),
            st.step,
            crate::fmt::fmt_e(st.time, 3)
        );
    }
    timers.start(T::Io);
    out.restart_dump(&spec, &p, &st)?;
    out.banner(&spec);
    out.end_step();
    let ending = crate::sim::run_to_end(
        &spec,
        &mut p,
        &mut st,
        &mut out,
        &mut timers,
        pr.params.eos_test,
    )?;
    timers.stop();
    let totals = Totals::of_run(&spec, &p);
    out.finish(&spec, &st, &totals, &timers, ending)?;
    Ok(ending)
}

/// Every region and material a particle of `rs` names must exist in rs.par
/// (a parameter file of another run, or one cut short, may lack them).
fn check_indices(rs: &LoadedDump, pr: &Problem, rs_path: &Path) -> Result<(), DriverError> {
    let p = &rs.particles;
    let names: Vec<String> = pr.regions.iter().map(|r| format!("'{}'", r.name)).collect();
    let n_mat = pr.materials.materials.len();
    for i in 0..p.len() {
        let r = p.region[i] as usize;
        if r >= pr.regions.len() {
            return Err(err(
                rs_path,
                format!(
                    "particle {} is in region {}, but rs.par defines {} region{} ({}): rs.par is not the parameter file of this dump, or is cut short",
                    p.pnum[i],
                    r + 1,
                    pr.regions.len(),
                    if pr.regions.len() == 1 { "" } else { "s" },
                    names.join(", ")
                ),
            ));
        }
        let m = p.material[i] as usize;
        if m >= n_mat {
            return Err(err(
                rs_path,
                format!(
                    "particle {} has material index {m}, but rs.par's material table holds {n_mat} materials (0..{}): rs.par is not the parameter file of this dump",
                    p.pnum[i],
                    n_mat.saturating_sub(1)
                ),
            ));
        }
    }
    Ok(())
}

/// Every particle's state must be one its region's EOS in rs.par can
/// evaluate (finite pressure, positive sound speed), as the run will.
fn check_states(
    spec: &crate::sim::RunSpec,
    p: &crate::particles::Particles,
    rs_path: &Path,
) -> Result<(), DriverError> {
    for i in 0..p.len() {
        let r = p.region[i] as usize;
        let rho = if spec.physics.continuity {
            p.s.rho[i]
        } else {
            p.rho[i]
        };
        let th = spec.physics.region_eos[r].from_rho_e(rho, p.s.e[i], p.eos_hist[i]);
        if !(th.p.is_finite() && th.cs.is_finite() && th.cs > 0.0) {
            return Err(err(
                rs_path,
                format!(
                    "particle {} (region '{}'): the EOS of rs.par gives pressure {:e} and sound speed {:e} at its density {:e} g/cc and energy {:e} erg/g: rs.par does not describe this dump",
                    p.pnum[i], spec.region_names[r], th.p, th.cs, rho, p.s.e[i]
                ),
            ));
        }
    }
    Ok(())
}
