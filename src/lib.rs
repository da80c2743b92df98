//! sphc: smooth particle hydrodynamics for hypervelocity impact, a Rust port of SPHC.
pub mod cdat;
pub mod dump;
pub mod eos;
pub mod fsutil;
pub mod materials;
pub mod particles;
pub mod script;
