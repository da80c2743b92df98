//! The error of a finished Sedov run against the exact similarity solution
//! (`sphc::exact::sedov`): `sedov_l1 RUN_DIR [octant]`.
//!
//! Reads RUN_DIR/s.00 (the blast energy E = Σ m (e − e_cold) + Σ m v²/2,
//! e_cold the smallest specific energy; × 8 with `octant`) and the last
//! restart dump, and prints its time, E, the Sedov–Taylor radius R and the
//! volume-weighted L1 error of the density over r < 1.5 R,
//! Σ (m/ρ)|ρ − ρ_exact(r)| / Σ (m/ρ) (ρ0 the largest density of s.00's
//! coldest particles), the measure of docs/validation.md ("Individual time
//! steps") and of issue 15's SWIFT comparison.
use std::path::{Path, PathBuf};

fn fail(msg: String) -> ! {
    eprintln!("sedov_l1: {msg}");
    std::process::exit(2)
}

fn read(path: &Path) -> sphc::dump::LoadedDump {
    sphc::dump::read_dump(path).unwrap_or_else(|e| fail(e.to_string()))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(dir) = args.first().map(PathBuf::from) else {
        fail("usage: sedov_l1 RUN_DIR [octant]".into())
    };
    let octant = match args.get(1).map(String::as_str) {
        None => false,
        Some("octant") => true,
        Some(other) => fail(format!("unknown argument `{other}` (expected `octant`)")),
    };
    let start = read(&dir.join("s.00"));
    let mut last = None;
    for k in 1..1000 {
        let p = dir.join(format!("s.{k:02}"));
        if p.exists() {
            last = Some(p);
        } else if k > 1 {
            break;
        }
    }
    let Some(last) = last else {
        fail(format!("{}: no s.01 or later", dir.display()))
    };
    let q = &start.particles;
    let e_cold = q.s.e.iter().copied().fold(f64::INFINITY, f64::min);
    let mut e: f64 = (0..q.len())
        .map(|i| q.m[i] * (q.s.e[i] - e_cold + 0.5 * q.s.v[i].norm_squared()))
        .sum();
    if octant {
        e *= 8.0;
    }
    // the ambient density: that of the cold particles far from the blast
    let rho0 = {
        let mut cold: Vec<f64> = (0..q.len())
            .filter(|&i| q.s.e[i] == e_cold)
            .map(|i| q.rho[i])
            .collect();
        cold.sort_by(f64::total_cmp);
        cold[cold.len() / 2]
    };
    let d = read(&last);
    let t = d
        .meta
        .iter()
        .find_map(|(k, v)| match (k.as_str(), v) {
            ("time", sphc::cdat::MetaValue::Num(t)) => Some(*t),
            _ => None,
        })
        .unwrap_or_else(|| fail(format!("{}: no time", last.display())));
    let g = sphc::exact::sedov::Sedov::new(5.0 / 3.0);
    let r_s = g.radius(e, rho0, t);
    let p = &d.particles;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..p.len() {
        let r = p.s.x[i].norm();
        if r < 1.5 * r_s {
            let vol = p.m[i] / p.rho[i];
            num += vol * (p.rho[i] - g.density(e, rho0, t, r)).abs();
            den += vol;
        }
    }
    println!(
        "dump {} t {t:e} N {} E {e:.6e} rho0 {rho0:.6} R {r_s:.6} L1_rho {:.6}",
        last.display(),
        p.len(),
        num / den
    );
}
