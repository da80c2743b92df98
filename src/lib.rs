//! sphc: smooth particle hydrodynamics for hypervelocity impact, a Rust port of SPHC.
pub mod eos;
pub mod kernel;
pub mod materials;
pub mod particles;
pub mod script;
pub mod tree;
