//! The halo volume of the Morton-curve partition (issue 17 stage (b),
//! docs/performance.md "MPI"): on a 2D and a 3D lattice of about 1e5
//! particles with the shipped decks' smoothing lengths (sod2d's 1.25
//! spacings, sedov3d's 1.2), the particles each rank would receive per
//! evaluation for 2 to 64 ranks, from the real neighbour lists.
//!
//!     cargo bench --bench halo_volume
//!
//! Geometry only (no MPI): the counts are those of the lists, exact.

use nalgebra::Vector3;
use sphc::parallel::decomp::{halo, Partition};
use sphc::tree::{neighbour_lists, Tree};

/// The cubic spline's support in smoothing lengths.
const SUPPORT: f64 = 2.0;
/// Words of a halo entry per evaluation: position 3, velocity 3, h, m,
/// ρ, p, c and the hydro side's switch factor (docs/mpi.md).
const HALO_WORDS: usize = 12;

fn lattice(dim: usize, side: usize, h_over_dx: f64) -> (Vec<Vector3<f64>>, Vec<f64>) {
    let n = side.pow(dim as u32);
    let x: Vec<Vector3<f64>> = (0..n)
        .map(|k| {
            let mut p = Vector3::zeros();
            let mut q = k;
            for a in 0..dim {
                p[a] = (q % side) as f64 + 0.5;
                q /= side;
            }
            p
        })
        .collect();
    (x, vec![h_over_dx; n])
}

fn main() {
    for (dim, side, hdx) in [(2usize, 316usize, 1.25), (3, 46, 1.2)] {
        let (x, h) = lattice(dim, side, hdx);
        let tree = Tree::build(&x, &h, dim);
        let lists = neighbour_lists(&tree, &x, &h, x.len(), SUPPORT);
        let lists: Vec<Vec<u32>> = (0..x.len()).map(|i| lists.list(i)).collect();
        println!("{dim}D lattice, {} particles, h = {hdx} spacings:", x.len());
        for parts in [2usize, 4, 8, 16, 64] {
            let p = Partition::of(&x, dim, parts, |i| lists[i].len());
            let owner = p.owners();
            let halos: Vec<usize> = (0..parts)
                .map(|r| halo(&p, &owner, r, |i| &lists[i][..]).len())
                .collect();
            let max = *halos.iter().max().unwrap_or(&0);
            let owned = x.len() / parts;
            println!(
                "  {parts:>3} ranks: owned {owned:>6}, halo max {max:>6} ({:.1} % of owned), {:.0} kB per evaluation per rank",
                100.0 * max as f64 / owned as f64,
                (max * HALO_WORDS * 8) as f64 / 1e3
            );
        }
    }
}
