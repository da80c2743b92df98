//! Exact solutions: what `sphc plot` draws beside a run, and the truths the
//! regression runs (`cargo run --release --bin regress`) compare with.
pub mod hugoniot;
pub mod riemann;
pub mod sedov;
