//! sphc: smooth particle hydrodynamics for hypervelocity impact, a Rust port of SPHC.
pub mod eos;
pub mod materials;
pub mod particles;
pub mod script;
pub mod boundary;
pub mod kernel;
pub mod physics;
pub mod stepper;
pub mod timers;
pub mod tree;
pub mod fmt;
