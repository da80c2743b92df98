//! Writing and reading a restart dump (`s.##`, CDAT text, docs/cdat.md) of
//! a 3D perfect-gas box after setup and the initial density, at 1 and 2
//! threads: the time of writing it as `dump::write_dump` does (columns
//! gathered into a table, formatted, fsynced, renamed)
//! and of `dump::read_dump`.
//!
//! `cargo bench --bench dump` (2e5 particles; `-- --big` for 1e6).
//! Results: docs/performance.md.

use std::time::Instant;

use sphc::output::ScreenMode;

fn deck(n: usize) -> String {
    format!(
        "problem_title \"dump bench\"
dimension = 3
nparticles = {n}
max_time = 1
perturb = 0.1
set_region gas
  material pg
  eos pg
  gamma = 5/3
  mu = 1
  density = 1
  temp = 300
end_region
begin_region gas
  do_block 1 1 1
"
    )
}

fn main() {
    let big =
        std::env::args().any(|a| a == "--big") || std::env::var_os("SPHC_BENCH_BIG").is_some();
    let n = if big { 1_000_000 } else { 200_000 };
    let pr = sphc::problem::load_str(&deck(n), "dump.inp", None).expect("bench deck");
    let dir = std::env::temp_dir().join(format!("sphc-dump-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (mut p, _) = sphc::setup::make_particles(&pr).unwrap();
    let spec = sphc::driver::spec_from_problem(&pr, &p, &dir, ScreenMode::Quiet).unwrap();
    let mut timers = sphc::timers::Timers::new();
    sphc::sim::initialise(&spec, &mut p, &mut timers).unwrap();
    let opts = sphc::dump::DumpOptions {
        dim: 3,
        ..Default::default()
    };
    let path = dir.join("s.00");
    println!(
        "| N | threads | write s (of which columns gathered) | formatting alone s | MB | read s |"
    );
    println!("|---|---|---|---|---|---|");
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let (gather, write, format, read) = pool.install(|| {
            let t0 = Instant::now();
            let table = sphc::dump::to_table(&p, &opts, Vec::new()).unwrap();
            let gather = t0.elapsed().as_secs_f64();
            sphc::fsutil::write_atomic(&path, |w| sphc::cdat::write_table(w, &table)).unwrap();
            let write = t0.elapsed().as_secs_f64();
            // the same rows into a sink: the text alone, no file system
            let t2 = Instant::now();
            sphc::cdat::write_table(&mut std::io::sink(), &table).unwrap();
            let format = t2.elapsed().as_secs_f64();
            let t1 = Instant::now();
            let back = sphc::dump::read_dump(&path).unwrap();
            let read = t1.elapsed().as_secs_f64();
            assert_eq!(back.particles.len(), p.len());
            (gather, write, format, read)
        });
        let mb = std::fs::metadata(&path).unwrap().len() as f64 / 1e6;
        println!(
            "| {} | {threads} | {write:.3} ({gather:.3}) | {format:.3} | {mb:.1} | {read:.3} |",
            p.len()
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
