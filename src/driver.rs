//! From a command line to a finished run: load the deck, set up the
//! particles, initialise, write s.00, run, finish. `main` only maps the
//! errors of this module to a message and an exit code.

use std::path::{Path, PathBuf};

use crate::cli::{Invocation, Mode, USAGE};
pub use crate::config::{boundaries, dump_options, spec_from_problem};
pub use crate::error::DriverError;
use crate::health::Ending;
use crate::output::{Output, ScreenMode};
use crate::problem::Problem;
pub use crate::runtime::{in_pool, inputs_dir};
use crate::script::Span;
use crate::sim;
use crate::state::{RunState, Totals};
use crate::stepper::StepperState;
use crate::timers::{Phase as T, Timers};

/// Options from the command line beyond the positional words.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    pub quiet: bool,
}

/// Carry out one invocation. A run returns how it ended (`?`, `sphc s`,
/// `plot` and `vtk` count as finished); `main` maps it to the exit status.
pub fn execute(inv: &Invocation, opts: Options) -> Result<Ending, DriverError> {
    if inv.mode == Mode::Help {
        println!("{USAGE}");
        return Ok(Ending::Finished);
    }
    if inv.mode == Mode::Vtk {
        return vtk_command(inv, opts).map(|()| Ending::Finished);
    }
    if inv.mode == Mode::Plot {
        return plot_command(inv, opts).map(|()| Ending::Finished);
    }
    // in an MPI run rank 0 alone speaks (docs/mpi.md)
    let opts = Options {
        quiet: opts.quiet || !crate::parallel::is_root(),
    };
    if inv.mode == Mode::Restart {
        let screen = if opts.quiet {
            ScreenMode::Quiet
        } else {
            ScreenMode::Normal
        };
        return crate::restart::restart(inv, screen);
    }
    let inputs = inputs_dir();
    let problem = match (&inv.input, inv.mode) {
        (Some(file), _) => {
            // checked here so the message is about the input file, not a deck line
            if !file.is_file() {
                let what = crate::script::not_a_file(file).unwrap_or("missing");
                return Err(DriverError::Input {
                    path: file.clone(),
                    msg: format!(
                        "cannot read the input file: it is {what}; expected a deck file (sphc i FILE)"
                    ),
                });
            }
            crate::problem::load(file, inputs.as_deref())?
        }
        (None, _) => {
            let dir = inv.path.clone().unwrap_or_else(|| PathBuf::from("."));
            crate::modules::load_module_run(&dir.join("input.inp"), inputs.as_deref())?
        }
    };
    if problem.print_eos_table && crate::parallel::is_root() {
        let mut out = std::io::stdout().lock();
        problem
            .materials
            .print_csv(&mut out)
            .map_err(|e| DriverError::Module(format!("print_eos_table: {e}")))?;
    }
    if inv.mode == Mode::Debug {
        // before the data folder is made: a refused run leaves nothing behind
        refuse_debug(&problem)?;
    }
    let data_dir = data_dir(inv, &problem)?;
    // `sphc d` (§2.2 debug run) shows the status block at every step
    let screen = match (opts.quiet, inv.mode) {
        (true, _) => ScreenMode::Quiet,
        (false, Mode::Debug) => ScreenMode::EveryStep,
        (false, _) => ScreenMode::Normal,
    };
    for w in problem
        .warnings
        .iter()
        .filter(|_| crate::parallel::is_root())
    {
        eprintln!("{}: warning: {}", w.span, w.message);
    }
    let setup_only = inv.mode == Mode::Setup;
    run_problem_with(
        &problem,
        &data_dir,
        screen,
        setup_only,
        inv.mode == Mode::Debug,
    )
}

/// `sphc vtk [PATH]`: VTK files for the dumps of a folder (or one dump).
fn vtk_command(inv: &Invocation, opts: Options) -> Result<(), DriverError> {
    let path = inv.path.clone().unwrap_or_else(|| PathBuf::from("."));
    let done = crate::vtk::convert(&path)?;
    if !opts.quiet {
        let names = |v: &[PathBuf]| -> String {
            v.iter()
                .filter_map(|p| p.file_name())
                .map(|n| n.to_string_lossy().to_string())
                .collect::<Vec<_>>()
                .join(" ")
        };
        println!(
            "wrote {} .vtu file(s) and {} in {} (open the .pvd in ParaView or VisIt)",
            done.vtu.len(),
            names(&done.pvd),
            path.display()
        );
    }
    Ok(())
}

/// `sphc plot FILE VAR... [options]`: one figure.
fn plot_command(inv: &Invocation, opts: Options) -> Result<(), DriverError> {
    let req = crate::plot::PlotRequest::parse(&inv.args)?;
    if req.help {
        println!("{}", crate::plot::HELP);
        return Ok(());
    }
    if req.list {
        print!("{}", crate::plot::list(&req.file)?);
        return Ok(());
    }
    let summary = crate::plot::plot(&req)?;
    if !opts.quiet {
        println!("{summary}");
    }
    Ok(())
}

/// The data folder: command-line PATH, else the deck's `path`, else `.`; it
/// must be a writable folder. A PATH given on the command line with a deck
/// (`i FILE`) that does not exist yet is created (one level: its parent must
/// exist), with a note on stderr.
fn data_dir(inv: &Invocation, pr: &Problem) -> Result<PathBuf, DriverError> {
    let dir = match (&inv.path, pr.params.path.as_str()) {
        (Some(p), _) => p.clone(),
        (None, "") => PathBuf::from("."),
        (None, p) => PathBuf::from(p),
    };
    if !crate::parallel::is_root() {
        // rank 0 makes and checks the folder; the others never write there
        return Ok(dir);
    }
    let named_here = inv.path.is_some() && inv.input.is_some();
    if named_here && dir.symlink_metadata().is_err() {
        match std::fs::create_dir(&dir) {
            Ok(()) => eprintln!("sphc: created the data folder {}", dir.display()),
            Err(e) => {
                return Err(DriverError::DataDir {
                    path: dir,
                    msg: format!("no such folder, and it cannot be created: {e}"),
                })
            }
        }
    }
    if !dir.is_dir() {
        let msg = if dir.exists() {
            "not a folder (expected a folder for the dumps, found a file)"
        } else {
            "no such folder (expected an existing folder for the dumps)"
        };
        return Err(DriverError::DataDir {
            path: dir,
            msg: msg.into(),
        });
    }
    match crate::fsutil::write_probe(&dir) {
        Ok(()) => Ok(dir),
        Err(e) => Err(DriverError::DataDir {
            path: dir,
            msg: format!("cannot write here: {e}"),
        }),
    }
}

/// Set up, initialise and (unless `setup_only`) run a validated problem,
/// writing everything into `dir`, which is locked for the run
/// ([`crate::lock`]). Returns how the run ended (a setup-only run counts as
/// finished).
pub fn run_problem(
    pr: &Problem,
    dir: &Path,
    screen: ScreenMode,
    setup_only: bool,
) -> Result<Ending, DriverError> {
    run_problem_with(pr, dir, screen, setup_only, false)
}

/// As [`run_problem`]; `debug` turns the debug traces on whatever the deck says (`sphc d`).
pub fn run_problem_with(
    pr: &Problem,
    dir: &Path,
    screen: ScreenMode,
    setup_only: bool,
    debug: bool,
) -> Result<Ending, DriverError> {
    if debug {
        refuse_debug(pr)?;
    }
    let _lock = crate::lock::acquire(dir)?;
    warn_of_earlier_dumps(dir);
    in_pool(|| run_problem_in_pool(pr, dir, screen, setup_only, debug, None))
}

/// What `sphc d` does not run: the individual time steps, whose debug
/// traces would be those of the RKF stages (`debug = true` in the deck is
/// refused with its line by config.rs).
fn refuse_debug(pr: &Problem) -> Result<(), DriverError> {
    if pr.params.time_steps != "individual" {
        return Ok(());
    }
    let at = pr
        .spans
        .get("time_steps")
        .map_or_else(|| "the deck".to_string(), |s| s.to_string());
    Err(DriverError::Module(format!(
        "{at}: `sphc d` with `time_steps = individual`: not implemented in this version (the debug traces are those of the RKF stages; docs/physics.md, \"Individual time steps\"); run it with `sphc i`"
    )))
}

/// A new run (not a restart) in a folder that already holds numbered dumps
/// (s.##, p.##, their .par and .nbr files, f.##, d.##): this run rewrites
/// those it reaches, and the others stay beside its own, where "the last
/// dump" of the folder would be the earlier run's. Said once on stderr,
/// with the range found; nothing is deleted.
fn warn_of_earlier_dumps(dir: &Path) {
    if !crate::parallel::is_root() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let found: Vec<String> = entries
        .filter_map(|e| e.ok())
        .filter_map(|e| e.file_name().into_string().ok())
        .filter(|n| is_numbered_dump(n))
        .collect();
    let mut dumps: Vec<&str> = found.iter().map(|n| dump_stem(n)).collect();
    dumps.sort_unstable();
    dumps.dedup();
    let (Some(first), Some(last)) = (dumps.first(), dumps.last()) else {
        return;
    };
    eprintln!(
        "sphc: warning: the data folder {} already holds dumps of an earlier run ({first} … {last}, {} files); this run rewrites those it reaches and leaves the others (use an empty folder to keep runs apart)",
        dir.display(),
        found.len()
    );
}

/// A dump file's name without its `.par` / `.nbr` suffix.
fn dump_stem(name: &str) -> &str {
    name.strip_suffix(".par")
        .or_else(|| name.strip_suffix(".nbr"))
        .unwrap_or(name)
}

/// `s.07`, `p.123`, `s.07.par`, `s.07.nbr`, `f.02`, `d.02`: a numbered dump.
fn is_numbered_dump(name: &str) -> bool {
    let Some((prefix, digits)) = dump_stem(name).split_once('.') else {
        return false;
    };
    matches!(prefix, "s" | "p" | "f" | "d")
        && (2..=3).contains(&digits.len())
        && digits.bytes().all(|b| b.is_ascii_digit())
}

/// Something a library caller attaches to the initialised particles before
/// s.00 is written (a test's synthetic bond store, before strength builds
/// its own).
pub type Attach<'a> = &'a (dyn Fn(&mut crate::particles::Particles) + Sync);

/// As [`run_problem`], with `attach` applied to the initialised particles.
pub fn run_problem_attached(
    pr: &Problem,
    dir: &Path,
    screen: ScreenMode,
    attach: Attach,
) -> Result<Ending, DriverError> {
    let _lock = crate::lock::acquire(dir)?;
    in_pool(|| run_problem_in_pool(pr, dir, screen, false, false, Some(attach)))
}

/// The initial total energy must be a number: a deck whose velocities or
/// temperatures overflow it is refused, naming the region.
fn check_initial_energy(pr: &Problem, totals: &Totals) -> Result<(), DriverError> {
    if totals.total().is_finite() {
        return Ok(());
    }
    let bad = totals
        .regions
        .iter()
        .position(|(ke, te)| !(ke.is_finite() && te.is_finite() && (ke + te).is_finite()));
    let (span, region) = match bad.and_then(|r| pr.regions.get(r)) {
        Some(r) => (r.span.clone(), format!(" of region '{}'", r.name)),
        None => (Span::builtin(), String::new()),
    };
    Err(DriverError::Energy {
        span,
        msg: format!(
            "the initial energy{region} is not a finite number (kinetic {} erg, thermal {} erg): the velocities or temperatures are beyond what a double holds (about 1.8e308)",
            crate::fmt::fmt_e(totals.ke, 3),
            crate::fmt::fmt_e(totals.te, 3)
        ),
    })
}

fn run_problem_in_pool(
    pr: &Problem,
    dir: &Path,
    screen: ScreenMode,
    setup_only: bool,
    debug: bool,
    attach: Option<Attach>,
) -> Result<Ending, DriverError> {
    // every refused option is reported before any work
    crate::config::check_supported(pr)?;
    let mut timers = Timers::new();
    timers.start(T::Setup);
    let (mut p, summary) = crate::setup::make_particles(pr)?;
    if screen != ScreenMode::Quiet {
        println!("{summary}");
    }
    let mut spec = spec_from_problem(pr, &p, dir, screen)?;
    spec.debug |= debug;
    sim::initialise(&spec, &mut p, &mut timers)?;
    crate::config::settle_ambient(&mut spec.physics.boundaries, &p, pr.params.h_factor());
    if let Some(f) = attach {
        f(&mut p);
    }
    sim::attach_bonds(&spec, &mut p)?;
    let q = &pr.params;
    let dump_opts = dump_options(pr, &spec);
    let mut out = Output::new(
        dir.to_path_buf(),
        screen,
        dump_opts,
        q.dump_digits == 3,
        crate::par::write_par(pr),
        p.len(),
    );
    out.vtk_dumps = q.vtk_dumps;
    let totals = Totals::of_run(&spec, &p);
    check_initial_energy(pr, &totals)?;
    let mut st = RunState {
        time: 0.0,
        step: 0,
        stepper: StepperState::default(),
        n_restart: 0,
        n_plot: 0,
        n_hist: 0,
        e0: totals.total(),
        last_error: 0.0,
        last_cou_mult: 0.0,
        drops: Default::default(),
        growth: Default::default(),
        flows: crate::state::Flows {
            // new particles of an inflow or a division are numbered on
            // from the setup's
            next_pnum: if spec.physics.boundaries.zones().is_empty() && spec.division.is_none() {
                0
            } else {
                p.pnum.iter().copied().max().unwrap_or(0) + 1
            },
            ..Default::default()
        },
    };
    timers.start(T::Io);
    if screen != ScreenMode::Quiet {
        println!(">>>STEP 0, N={}, TIME=0, DT=0", p.len());
    }
    if spec.hist_dumps > 0 {
        out.history(&spec, &st, &totals, &p)?;
    }
    out.restart_dump(&spec, &p, &st)?;
    if spec.plot_dumps > 0 {
        out.plot_dump(&spec, &p, &st)?;
    }
    out.banner(&spec);
    out.end_step();
    if setup_only {
        out.status(&spec, &st, &totals, false)?;
        return Ok(Ending::Finished);
    }
    let ending = sim::run_to_end(&spec, &mut p, &mut st, &mut out, &mut timers, q.eos_test)?;
    timers.stop();
    let totals = Totals::of_run(&spec, &p);
    out.finish(&spec, &st, &totals, &timers, ending)?;
    Ok(ending)
}

#[cfg(test)]
mod tests {
    use super::is_numbered_dump;

    #[test]
    fn numbered_dumps_are_told_from_other_files() {
        for name in ["s.00", "s.07.par", "s.07.nbr", "p.123", "f.02", "d.15"] {
            assert!(is_numbered_dump(name), "{name}");
        }
        for name in [
            "history",
            "status.txt",
            "status_final.txt",
            "s.0",
            "s.1234",
            "s.ab",
            "rs",
            "rs.par",
            "x.00",
            "s.00.vtu",
            "input.inp",
        ] {
            assert!(!is_numbered_dump(name), "{name}");
        }
    }
}
