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
use std::sync::Arc;

use crate::materials::Material;

pub mod crush;
pub mod grun;
pub mod jwl;
pub mod linear;
pub mod moylan;
pub mod pg;
pub mod usup;
pub mod water;
pub mod won;

/// Gas constant of §3.3, erg/(mol K) (the manual's fixed value).
pub const R_GAS: f64 = 8.317e7;
/// Boltzmann constant, erg/K (CODATA 2018).
pub const K_BOLTZ: f64 = 1.380_649e-16;
/// Electron volt, erg (CODATA 2018).
pub const EV: f64 = 1.602_176_634e-12;
/// Atomic mass unit, g (CODATA 2018).
pub const AMU: f64 = 1.660_539_066_6e-24;
/// Default volumetric tension limit of condensed phases (§3.3 "pmin"), dyn/cm².
pub const PMIN_DEFAULT: f64 = -1e9;
/// Default tension limit of liquids (§3.3 "pmin_liq"), dyn/cm².
pub const PMIN_LIQ_DEFAULT: f64 = -1e6;
/// Reference temperature of the Hugoniot-based models (usup, grun, won), K.
pub const T_REF: f64 = 300.0;
/// Smallest density an EOS evaluates at; guards ρ → 0 and bad input, g/cc.
pub const RHO_TINY: f64 = 1e-30;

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
        [
            Fractured,
            Damaged,
            Crushed,
            Plastic,
            Solid,
            Melting,
            Liquid,
            Vaporizing,
            MolecGas,
            Dissociating,
            AtomicGas,
            Ionizing,
            FullyIonized,
        ]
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
#[allow(clippy::wrong_self_convention)] // the two forms of §3.3, named by their inputs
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

/// Options a region can set that EOSs read (all optional; None = the model's default).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EosOptions {
    /// pg: ratio of specific heats γ (default 5/3).
    pub gamma: Option<f64>,
    /// pg: mean molecular weight; water/moylan/grun: pressure scale factor (§2.11).
    pub mu: Option<f64>,
    /// pg: polytropic exponent γ' of §3.3.
    pub gammap: Option<f64>,
    /// Tension limit of condensed phases, dyn/cm² (default −1e9).
    pub pmin: Option<f64>,
    /// Tension limit of liquids (grun), dyn/cm² (default −1e6).
    pub pmin_liq: Option<f64>,
    /// crush family: initial porosity n0 = 1 − ρ/ρ0 (a region that sets
    /// `density` instead must convert it to a porosity).
    pub porosity: Option<f64>,
    /// crush: pressure at the end of the elastic range, dyn/cm² (default 5 sy).
    pub p_elastic: Option<f64>,
    /// crush: pressure at which the material is fully crushed, dyn/cm² (default 10 st).
    pub p_crush: Option<f64>,
    /// crush: exponent of the crush curve (default 1, a linear ramp).
    pub cshape: Option<f64>,
    /// jwl: `set_jwl w A B R1 R2` (A, B in dyn/cm²).
    pub jwl: Option<[f64; 5]>,
    /// jwl: specific heat converting energy to temperature, erg/g/K.
    pub cv: Option<f64>,
    /// jwl: reference (unreacted) density ρ0 the relative density is taken
    /// against, g/cc — the region's initial density. Default: the material's rho_0.
    pub rho0: Option<f64>,
}

impl EosOptions {
    pub fn pmin_or_default(&self) -> f64 {
        self.pmin.unwrap_or(PMIN_DEFAULT)
    }
    pub fn pmin_liq_or_default(&self) -> f64 {
        self.pmin_liq.unwrap_or(PMIN_LIQ_DEFAULT)
    }
    /// Pressure scale factor of §2.11 (default 1).
    pub fn mu_scale(&self) -> f64 {
        self.mu.unwrap_or(1.0)
    }
}

/// Every name `eos NAME` accepts.
pub const EOS_NAMES: &[&str] = &[
    "pg", "linear", "usup", "grun", "won", "water", "moylan", "crush", "fabric", "granite",
    "berrea", "jwl",
];

/// Builds the EOS `name` for one region from its material and options,
/// validating every constant the model needs.
pub fn make_eos(name: &str, mat: &Material, opts: &EosOptions) -> Result<Arc<dyn Eos>, EosError> {
    Ok(match name {
        "pg" => Arc::new(pg::PerfectGas::new(mat, opts)?),
        "linear" => Arc::new(linear::Linear::new(mat, opts)?),
        "usup" => Arc::new(usup::Usup::new(mat, opts)?),
        "grun" => Arc::new(grun::Grun::new(mat, opts)?),
        "won" => Arc::new(won::Won::new(mat, opts)?),
        "water" => Arc::new(water::Water::new(mat, opts)?),
        "moylan" => Arc::new(moylan::Moylan::new(mat, opts)?),
        "crush" => Arc::new(crush::Crush::new(crush::Kind::Crush, mat, opts)?),
        "fabric" => Arc::new(crush::Crush::new(crush::Kind::Fabric, mat, opts)?),
        "granite" => Arc::new(crush::Crush::new(crush::Kind::Granite, mat, opts)?),
        "berrea" => Arc::new(crush::Crush::new(crush::Kind::Berrea, mat, opts)?),
        "jwl" => Arc::new(jwl::Jwl::new(mat, opts)?),
        _ => {
            return Err(EosError::Invalid {
                eos: "eos",
                msg: format!(
                    "unknown equation of state '{name}' (known: {})",
                    EOS_NAMES.join(", ")
                ),
            })
        }
    })
}

/// Shorthand for a validation error.
pub(crate) fn invalid(eos: &'static str, msg: impl Into<String>) -> EosError {
    EosError::Invalid {
        eos,
        msg: msg.into(),
    }
}

/// Checks that `v` is finite and strictly positive.
pub(crate) fn need_pos(eos: &'static str, what: &str, v: f64) -> Result<f64, EosError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(invalid(eos, format!("{what} must be > 0 (got {v})")))
    }
}

/// Clamps run-time input into the evaluable domain so that no EOS returns
/// NaN: density to at least [`RHO_TINY`], non-finite energy to 0.
pub(crate) fn sane(rho: f64, e: f64) -> (f64, f64) {
    let rho = if rho.is_finite() && rho > RHO_TINY {
        rho
    } else if rho == f64::INFINITY {
        1e30
    } else {
        RHO_TINY
    };
    let e = if e.is_finite() { e } else { 0.0 };
    (rho, e)
}

/// Sound speed from c², floored at `floor` (> 0) so it is always real and
/// positive even where the model has c² ≤ 0 (spinodal, tension cut-off).
pub(crate) fn cs_from_c2(c2: f64, floor: f64) -> f64 {
    debug_assert!(floor > 0.0);
    if c2.is_finite() && c2 > floor * floor {
        c2.sqrt()
    } else {
        floor
    }
}

/// c² = (∂P/∂ρ)_E + (P/ρ²)(∂P/∂E)_ρ by central differences of `p(ρ, E)`;
/// `e_scale` is a typical energy of the state (sets the E step).
pub(crate) fn fd_c2(p: impl Fn(f64, f64) -> f64, rho: f64, e: f64, e_scale: f64) -> f64 {
    // Relative step: ~ cube root of machine epsilon for central differences.
    const REL_STEP: f64 = 1e-5;
    let dr = REL_STEP * rho;
    let de = REL_STEP * (e.abs() + e_scale.abs()).max(1.0);
    let dpdr = (p(rho + dr, e) - p(rho - dr, e)) / (2.0 * dr);
    let dpde = (p(rho, e + de) - p(rho, e - de)) / (2.0 * de);
    dpdr + p(rho, e) / (rho * rho) * dpde
}
