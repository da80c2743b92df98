//! Equations of state (manual §3.3–3.6). One trait, one file per model;
//! `pg.rs` (the perfect gas) is the template a newcomer copies.
//!
//! Each EOS has the two forms of §3.3:
//! * setup:  (ρ, T) → (P, E, c, phase)   — [`Eos::from_rho_t`]
//! * run:    (ρ, E) → (P, T, c, phase)   — [`Eos::from_rho_e`]
//!
//! Path-dependent models (crush, fabric, granite, berrea) carry one history
//! variable per particle (the porosity). The run loop passes the committed
//! value in and commits the returned one only when a step is accepted, so a
//! retried Runge–Kutta step never crushes material twice.

use std::fmt::Debug;

/// Phase codes of §3.5, as written in the dumps.
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Phase {
    Fractured = -10,
    Damaged = -5,
    Crushed = -3,
    Plastic = -2,
    Solid = 0,
    Melting = 5,
    Liquid = 10,
    Vaporizing = 15,
    MolecGas = 20,
    Dissociating = 22,
    AtomicGas = 24,
    Ionizing = 26,
    FullyIonized = 30,
}

impl Phase {
    pub fn code(self) -> i32 {
        self as i32
    }
    /// The phase with this code, if any.
    pub fn from_code(code: i32) -> Option<Phase> {
        use Phase::*;
        [Fractured, Damaged, Crushed, Plastic, Solid, Melting, Liquid, Vaporizing, MolecGas, Dissociating, AtomicGas, Ionizing, FullyIonized]
            .into_iter()
            .find(|p| p.code() == code)
    }
    /// Vapour or hotter: the states in which `h_vary` applies (§1.3).
    pub fn is_vapor(self) -> bool {
        self.code() >= Phase::Vaporizing.code()
    }
}

/// Thermodynamic state returned by an EOS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thermo {
    /// Pressure, dyn/cm².
    pub p: f64,
    /// Specific internal energy, erg/g.
    pub e: f64,
    /// Temperature, K.
    pub t: f64,
    /// Sound speed, cm/s (always > 0).
    pub cs: f64,
    pub phase: Phase,
    /// History variable after this evaluation (porosity; 0 for memoryless EOSs).
    pub hist: f64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EosError {
    #[error("{eos}: {msg}")]
    Invalid { eos: &'static str, msg: String },
}

/// An equation of state, fully configured for one region (material constants
/// and region options are baked in at construction).
pub trait Eos: Send + Sync + Debug {
    /// The name used after `eos` in a deck.
    fn name(&self) -> &'static str;
    /// Setup form: density and temperature → pressure, energy, sound speed, phase.
    /// `hist` is the initial history variable (e.g. porosity) or 0.
    fn from_rho_t(&self, rho: f64, t: f64, hist: f64) -> Result<Thermo, EosError>;
    /// Run form: density and energy → pressure, temperature, sound speed, phase.
    /// Must never panic and must return a positive sound speed for any finite
    /// positive density; `hist` is the committed history value.
    fn from_rho_e(&self, rho: f64, e: f64, hist: f64) -> Thermo;
    /// True if the EOS carries a history variable.
    fn has_history(&self) -> bool {
        false
    }
}
