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

/// Exit codes: 0 success, 1 a run or input error, 2 a command-line error.
fn main() {
    let args = Args::parse();
    if let Some(n) = args.threads {
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
        {
            eprintln!("sphc: cannot start {n} threads: {e}");
            std::process::exit(2);
        }
    }
    let inv = match sphc::cli::parse(&args.words) {
        Ok(inv) => inv,
        Err(e) => {
            eprintln!("sphc: {e}");
            std::process::exit(2);
        }
    };
    if let Err(e) = sphc::driver::execute(&inv, sphc::driver::Options { quiet: args.quiet }) {
        eprintln!("sphc: error: {e}");
        std::process::exit(1);
    }
}
