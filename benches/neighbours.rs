//! Neighbour-search benchmark: tree build and list query time against N in
//! 1D, 2D and 3D, on the threads rayon has. Uniform random particles with h
//! set for the manual's typical neighbour counts (§1.3: 4, 24, 64).
//!
//! `cargo bench --bench neighbours` runs N = 1e3 … 1e5; pass `--big` (after
//! `--`) or set `SPHC_BENCH_BIG=1` to add N = 1e6; `SPHC_BENCH_DIM=3` runs
//! one dimension only.
//!
//! Then the candidate lists of a run: a 3D lattice perturbed by 0.1 spacing
//! (the grind decks of `benches/grind.rs`), h = 1.3 spacings, the pair rule
//! with the lists' skin ((1 + 0.2) · 2 h̄: about 127 candidates), 46³ and,
//! with `--big`, 100³ particles.

use std::time::Instant;

use sphc::particles::Vec3;
use sphc::tree::{neighbour_lists, Tree};

/// Kernel support in units of h.
const SUPPORT: f64 = 2.0;

/// SplitMix64, so the benchmark needs no rand crate.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// h such that the mean neighbour count n·V_d(2h) of a uniform unit cube
/// equals `target`.
fn h_for(n: usize, dim: usize, target: f64) -> f64 {
    let unit_ball = [2.0, std::f64::consts::PI, 4.0 / 3.0 * std::f64::consts::PI][dim - 1];
    0.5 * (target / (n as f64 * unit_ball)).powf(1.0 / dim as f64)
}

/// CPU seconds used so far by the whole process (all threads), from
/// /proc/self/stat (utime + stime at 100 Hz), or None off Linux. The machine
/// may be shared, so CPU time is the fairer measure next to wall time.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let after = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = after.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn main() {
    let big =
        std::env::args().any(|a| a == "--big") || std::env::var_os("SPHC_BENCH_BIG").is_some();
    let mut sizes = vec![1_000, 10_000, 100_000];
    if big {
        sizes.push(1_000_000);
    }
    println!("threads: {}", rayon::current_num_threads());
    println!(
        "{:>3} {:>9} {:>10} {:>10} {:>10} {:>12} {:>12}",
        "dim", "N", "build ms", "query ms", "nbrs/part", "wall ns/part", "cpu ns/part"
    );
    let dims: Vec<usize> = match std::env::var("SPHC_BENCH_DIM") {
        Ok(d) => d
            .parse()
            .ok()
            .filter(|d| (1..=3).contains(d))
            .into_iter()
            .collect(),
        Err(_) => vec![1, 2, 3],
    };
    for dim in dims {
        let target = [4.0, 24.0, 64.0][dim - 1];
        for &n in &sizes {
            let mut rng = Rng(n as u64 + dim as u64);
            let pos: Vec<Vec3> = (0..n)
                .map(|_| {
                    let mut x = Vec3::zeros();
                    for a in 0..dim {
                        x[a] = rng.unit();
                    }
                    x
                })
                .collect();
            let h0 = h_for(n, dim, target);
            let h: Vec<f64> = (0..n).map(|_| h0 * (0.9 + 0.2 * rng.unit())).collect();

            let c0 = cpu_seconds();
            let t0 = Instant::now();
            let tree = Tree::build(&pos, &h, dim);
            let build = t0.elapsed();
            let t1 = Instant::now();
            let lists = neighbour_lists(&tree, &pos, &h, n, SUPPORT);
            let query = t1.elapsed();
            let total = build + query;
            let cpu = match (c0, cpu_seconds()) {
                (Some(a), Some(b)) => format!("{:.0}", (b - a) * 1e9 / n as f64),
                _ => "-".to_string(),
            };
            println!(
                "{:>3} {:>9} {:>10.2} {:>10.2} {:>10.1} {:>12.0} {:>12}",
                dim,
                n,
                build.as_secs_f64() * 1e3,
                query.as_secs_f64() * 1e3,
                lists.n_pairs() as f64 / n as f64,
                total.as_secs_f64() * 1e9 / n as f64,
                cpu
            );
        }
    }
    println!("3D lattice, h = 1.3 spacings, support (1 + skin) 2 = 2.4:");
    let mut sides = vec![46];
    if big {
        sides.push(100);
    }
    for side in sides {
        let mut rng = Rng(side as u64);
        let mut pos = Vec::with_capacity(side * side * side);
        for a in 0..side {
            for b in 0..side {
                for c in 0..side {
                    let mut jitter = || 0.1 * (rng.unit() - 0.5);
                    pos.push(Vec3::new(
                        a as f64 + jitter(),
                        b as f64 + jitter(),
                        c as f64 + jitter(),
                    ));
                }
            }
        }
        let n = pos.len();
        let h = vec![1.3; n];
        let c0 = cpu_seconds();
        let t0 = Instant::now();
        let tree = Tree::build(&pos, &h, 3);
        let build = t0.elapsed();
        let t1 = Instant::now();
        let lists = neighbour_lists(&tree, &pos, &h, n, 1.2 * SUPPORT);
        let query = t1.elapsed();
        let cpu = match (c0, cpu_seconds()) {
            (Some(a), Some(b)) => format!("{:.0}", (b - a) * 1e9 / n as f64),
            _ => "-".to_string(),
        };
        println!(
            "{:>3} {:>9} {:>10.2} {:>10.2} {:>10.1} {:>12.0} {:>12}",
            3,
            n,
            build.as_secs_f64() * 1e3,
            query.as_secs_f64() * 1e3,
            lists.n_pairs() as f64 / n as f64,
            (build + query).as_secs_f64() * 1e9 / n as f64,
            cpu
        );
    }
}
