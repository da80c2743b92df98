//! The MPI transport of [`super`] (cargo feature `mpi`; rsmpi, the standard
//! Rust binding of MPI): initialisation, the world's rank and size, the
//! ordered all-gather, and the abort of a failed run.
//!
//! MPI is called only from the thread that runs the simulation, between
//! parallel loops, never inside one: `Threading::Serialized` suffices (the
//! run's thread is a rayon worker, not the main thread).

use std::sync::OnceLock;

use mpi::datatype::{MutView, PartitionMut, UserDatatype, View};
use mpi::environment::Universe;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use mpi::{Count, Threading};

use super::{Exchange, Split};

/// Rank and size of the world, fixed at [`init`].
#[derive(Debug, Clone, Copy)]
pub struct World {
    pub rank: usize,
    pub size: usize,
}

static WORLD: OnceLock<World> = OnceLock::new();

/// The world of this process: one rank until [`init`] ran (library tests,
/// `sphc` commands that never start MPI).
pub fn world() -> World {
    WORLD.get().copied().unwrap_or(World { rank: 0, size: 1 })
}

/// Why MPI could not be started.
#[derive(Debug, thiserror::Error)]
pub enum MpiError {
    #[error("MPI was already initialised in this process")]
    Twice,
    #[error("the MPI library offers threading level {got:?}; sphc needs at least Serialized (MPI_THREAD_SERIALIZED)")]
    Threading { got: Threading },
}

/// Start MPI; the returned universe finalises it when dropped.
pub fn init() -> Result<Universe, MpiError> {
    let (universe, got) =
        mpi::initialize_with_threading(Threading::Serialized).ok_or(MpiError::Twice)?;
    if got < Threading::Serialized {
        return Err(MpiError::Threading { got });
    }
    let w = universe.world();
    let _ = WORLD.set(World {
        rank: w.rank() as usize,
        size: w.size() as usize,
    });
    Ok(universe)
}

/// Stop every rank of the run with `code` (a rank that failed alone would
/// otherwise leave the others waiting in the next collective).
pub fn abort(code: i32) -> ! {
    SimpleCommunicator::world().abort(code)
}

fn count(x: usize) -> Count {
    // a rank's particle count fits: stage (a) holds every particle on every
    // rank, and 2^31 particles are far beyond one node's memory
    Count::try_from(x).unwrap_or(Count::MAX)
}

/// All ranks' values of `split` in index order: rank r sends its
/// `split.range(r).len()` values, every rank receives all of them.
pub fn all_gather<T: Exchange>(split: &Split, local: Vec<T>) -> Vec<T> {
    let world = SimpleCommunicator::world();
    let n: usize = (0..split.parts()).map(|r| split.range(r).len()).sum();
    let mut send = Vec::with_capacity(local.len() * T::WORDS);
    for x in &local {
        x.pack(&mut send);
    }
    let mut recv = vec![0u64; n * T::WORDS];
    let counts: Vec<Count> = (0..split.parts())
        .map(|r| count(split.range(r).len()))
        .collect();
    let displs: Vec<Count> = (0..split.parts())
        .map(|r| count(split.range(r).start))
        .collect();
    // one value is T::WORDS contiguous u64 words: counts are in values
    let value = UserDatatype::contiguous(count(T::WORDS), &u64::equivalent_datatype());
    {
        // SAFETY: `value` maps exactly T::WORDS u64 words, no padding; the
        // send buffer holds local.len() values and the receive buffer n,
        // the sum of the counts.
        let sendv = unsafe { View::with_count_and_datatype(&send[..], count(local.len()), &value) };
        let mut recvv =
            unsafe { MutView::with_count_and_datatype(&mut recv[..], count(n), &value) };
        let mut part = PartitionMut::new(&mut recvv, counts, displs);
        world.all_gather_varcount_into(&sendv, &mut part);
    }
    recv.chunks_exact(T::WORDS).map(T::unpack).collect()
}
