//! The hydro family's parameters (manual §1.3), declared beside its code:
//! the deck reads them at the top level like any global, `.par` files list
//! them under §1.3, and docs/parameters.md has them in their own table.
//! [`super::Hydro::new`] is the one place they become the family.

use crate::paramspec::{Bound, Kind};

const NONNEG: Option<Bound> = Some(Bound::Incl(0.0));
const POS: Option<Bound> = Some(Bound::Excl(0.0));
/// The sources of `visc_switch` (switch.rs).
const SWITCH_KINDS: &[&str] = &["mm", "cd"];
/// The gradients of the pair forces (iad.rs).
const GRADIENT_KINDS: &[&str] = &["kernel", "corrected", "iad"];

crate::param_table! {
    /// Parameters of the hydro family.
    struct HydroParams; table HYDRO_PARAMS;
    continuity: bool = false, Kind::Bool, "", [None, None], "§1.3", "Integrate the density by the continuity equation instead of the sum of masses.";
    alt_pressure_term: bool = false, Kind::Bool, "", [None, None], "§1.3", "Use the (P_i + P_j)/(rho_i rho_j) form of the pressure force.";
    av_alpha: f64 = 1.0, Kind::Real, "", [NONNEG, None], "§1.3", "Linear artificial-viscosity coefficient (sphc default).";
    av_beta: f64 = 1.0, Kind::Real, "", [NONNEG, None], "§1.3", "Quadratic artificial-viscosity coefficient (sphc default).";
    balsara: bool = false, Kind::Bool, "", [None, None], "§1.3", "Balsara shear switch on the artificial viscosity.";
    visc_shear_limiter: bool = false, Kind::Bool, "", [None, None], "§1.3", "Cullen & Dehnen (2010) shear limiter on the artificial viscosity: each pair's Pi is scaled by the mean of xi = (2 div v)^2/((2 div v)^2 + S:S), so the viscosity is a bulk viscosity in compression and none in isochoric (plastic) flow; 2D cylindrical too (sphc extension).";
    h_vary: bool = true, Kind::Bool, "", [None, None], "§1.3", "Let the smoothing length vary (used for vapour-state regions).";
    x_sph: bool = false, Kind::Bool, "", [None, None], "§1.3", "XSPH mean-flow velocity correction.";
    eps_xsph: f64 = 0.1, Kind::Real, "", [NONNEG, None], "§1.3", "XSPH coefficient.";
    av_g1: f64 = 0.0, Kind::Real, "", [NONNEG, None], "§1.3", "Artificial thermal diffusion coefficient g1.";
    av_g2: f64 = 0.0, Kind::Real, "", [NONNEG, None], "§1.3", "Artificial thermal diffusion coefficient g2.";
    visc_switch: bool = false, Kind::Bool, "", [None, None], "§1.3", "Time-dependent viscosity coefficient per particle (Morris & Monaghan 1997, source of Rosswog et al. 2000, Balsara limiter when balsara is on): alpha decays to visc_alpha_min away from shocks and rises to av_alpha in compression (sphc extension).";
    visc_switch_kind: String = "mm", Kind::Choice(SWITCH_KINDS), "", [None, None], "§1.3", "Source of visc_switch: mm (Morris & Monaghan 1997, from -div v) or cd (Cullen & Dehnen 2010, from the time derivative of div v with their limiter; alpha rises at once to alpha_loc and decays over h/(visc_decay v_sig)) (sphc extension).";
    visc_alpha_min: f64 = 0.1, Kind::Real, "", [NONNEG, None], "§1.3", "Floor of the switched viscosity coefficient (visc_switch).";
    visc_decay: f64 = 0.1, Kind::Real, "", [POS, None], "§1.3", "Decay rate l of the switched coefficient, d alpha/dt = -(alpha - alpha_min) l c/h + ... (visc_switch).";
    gradient_kind: String = "kernel", Kind::Choice(GRADIENT_KINDS), "", [None, None], "§1.3", "Gradient of the pressure and viscosity forces and the energy equation: kernel (the kernel gradient, eqs 4, 5, 7), corrected (the kernel gradient renormalised by each particle's matrix, Randles & Libersky 1996) or iad (the integral approach, Garcia-Senz et al. 2012); the last two are exact for linear fields on any particle set, conserve momentum and energy, and angular momentum to the run's accuracy (sphc extension; Cartesian geometry).";
    av_cond: f64 = 0.0, Kind::Real, "", [NONNEG, None], "§1.3", "Price (2008) artificial conductivity alpha_u on every pair, signal speed sqrt(|P_i - P_j|/rho) (sphc extension; 0 = off, 1 is Price's value).";
    p_offset: f64 = 0.0, Kind::Real, "", [NONNEG, None], "§1.3", "Pressure offset for liquid equilibria (0.1 recommended when used).";
    pstab: bool = false, Kind::Bool, "", [None, None], "§1.3", "Monaghan pressure stabilisation.";
}
