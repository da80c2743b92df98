//! sphc: smooth particle hydrodynamics for hypervelocity impact, a Rust port of SPHC.
pub mod eos;
pub mod materials;
pub mod par;
pub mod params;
pub mod particles;
pub mod problem;
pub mod script;
pub mod setup;
