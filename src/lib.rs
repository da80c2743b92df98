//! sphc: smooth particle hydrodynamics for hypervelocity impact, a Rust port of SPHC.
pub mod boundary;
pub mod cdat;
pub mod dump;
pub mod eos;
pub mod fmt;
pub mod fsutil;
pub mod kernel;
pub mod materials;
pub mod output;
pub mod particles;
pub mod physics;
pub mod script;
pub mod sim;
pub mod stepper;
pub mod timers;
pub mod tree;
