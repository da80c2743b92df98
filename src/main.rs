//! The `sphc` command (manual §2.2). All work is in the library; this maps
//! its errors to one message and an exit code.

use clap::Parser;

/// Smooth particle hydrodynamics for hypervelocity impact (a Rust port of SPHC).
#[derive(Parser, Debug)]
#[command(name = "sphc", version, about, after_help = sphc::cli::USAGE)]
struct Args {
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// No screen output.
    #[arg(long, short)]
    quiet: bool,
    /// Run mode and its arguments, as in the manual: ? | b | i FILE | s [i FILE] | d [i FILE] | r [i FILE], then an optional PATH.
    #[arg(trailing_var_arg = true, allow_hyphen_values = false)]
    words: Vec<String>,
}

/// Exit codes (docs/running.md): 0 finished at max_time (and `?`, `s`,
/// `--help`), 1 an error (deck, data folder, setup, restart, or a run
/// stopped by an error), 2 a wrong command line, 3 stopped by max_steps
/// before max_time.
fn main() {
    // under the feature `mpi` MPI starts first (docs/mpi.md); the universe
    // finalises it when `run` has returned
    #[cfg(feature = "mpi")]
    let universe = match sphc::parallel::ranks::init() {
        Ok(u) => u,
        Err(e) => {
            eprintln!("sphc: cannot start MPI: {e}");
            std::process::exit(sphc::health::EXIT_ERROR);
        }
    };
    #[cfg(feature = "mpi")]
    if sphc::parallel::is_root() && sphc::parallel::size() > 1 {
        eprintln!("sphc: MPI run on {} ranks", sphc::parallel::size());
    }
    let code = run();
    #[cfg(feature = "mpi")]
    {
        if code == sphc::health::EXIT_ERROR && sphc::parallel::size() > 1 {
            // a rank that failed alone (rank 0's files) would leave the
            // others waiting in a collective, and MPI_Finalize waits for
            // them: rank 0 (which has said why) stops the whole run; another
            // rank leaves rank 0 a moment to say it, then exits without
            // finalising, which makes mpirun end the run
            if sphc::parallel::is_root() {
                sphc::parallel::ranks::abort(code);
            }
            std::thread::sleep(std::time::Duration::from_secs(1));
            std::process::exit(code);
        }
        drop(universe);
    }
    std::process::exit(code);
}

/// The invocation; its exit code.
fn run() -> i32 {
    use sphc::health::{Ending, EXIT_ERROR, EXIT_USAGE};
    let root = sphc::parallel::is_root();
    // clap's own exit (help, version, a wrong option) would skip MPI_Finalize
    let args = match Args::try_parse() {
        Ok(a) => a,
        Err(e) => {
            if root {
                let _ = e.print();
            }
            return e.exit_code();
        }
    };
    if let Some(n) = args.threads {
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
        {
            eprintln!("sphc: cannot start {n} threads: {e}");
            return EXIT_USAGE;
        }
    }
    let inv = match sphc::cli::parse(&args.words) {
        Ok(inv) => inv,
        Err(e) => {
            if root {
                eprintln!("sphc: {e}");
            }
            return EXIT_USAGE;
        }
    };
    match sphc::driver::execute(&inv, sphc::driver::Options { quiet: args.quiet }) {
        Ok(Ending::Finished) => 0,
        Ok(e @ Ending::MaxSteps) => {
            if root {
                eprintln!("sphc: the run stopped at max_steps before max_time: it is not finished (status_final.txt: ending = \"max_steps\"); continue it with `sphc r`");
            }
            e.exit_code()
        }
        Err(e) => {
            if root {
                eprintln!("sphc: error: {e}");
            }
            EXIT_ERROR
        }
    }
}
