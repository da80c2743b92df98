//! The parameter table: every global and region parameter the manual names,
//! declared once (name, type, default, unit, range, manual section, doc).
//!
//! Sources: manual §1.3 (physics switches), §2.2 (debug, path), §2.4 (time
//! step control: `err_tol`, `error_control`, `max_cou_mult`), §2.5 (dumps),
//! §2.6 (quiet start), §2.7 (boundaries, symmetry), §2.9 (particle
//! division), §2.10 (frozen regions), §2.11 (`mu`), §3.3–3.4 (EOS options),
//! §3.6 (EOS test mode), §3.7–3.12 (strength, fracture, Weibull), §4 (decks).
//!
//! One `macro_rules!` list per scope generates the typed struct, its
//! `Default`, the static [`ParamSpec`] table, set-by-statement with type and
//! range checks, and get-by-name (deck text, for the `.par` writer).
//! `docs/parameters.md` is generated from the tables by
//! [`parameters_markdown`].

use crate::eos::EOS_NAMES;
use crate::fields::Vec3;
use crate::materials::MATERIAL_FIELDS;
use crate::script::field::FieldExpr;
use crate::script::{Context, Vocabulary};

pub use crate::paramspec::*;

/// The most particles one run can hold: neighbour lists index particles
/// with u32, and 2^31 particles need on the order of a terabyte.
pub const MAX_PARTICLES: usize = (1 << 31) - 1;

/// The most smooth_vars passes: each pass averages over ~2h, so 100 passes
/// blur over ~20h — far more than any deck needs — and cost 100 neighbour sums.
pub const MAX_SMOOTH_PASSES: i64 = 100;

const POS: Option<Bound> = Some(Bound::Excl(0.0));
const NONNEG: Option<Bound> = Some(Bound::Incl(0.0));
const UNIT_MAX: Option<Bound> = Some(Bound::Incl(1.0));
/// Most divisions behind one particle (`max_divides`): (d + 1)^20 children
/// of one particle is beyond any capacity.
pub const MAX_DIVIDES: u8 = 20;

/// Strength model names of §3.7.
pub const STRENGTH_MODELS: &[&str] = &[
    "no_strength",
    "elastic",
    "elas_perf_plas",
    "elas_str_hard",
    "elas_str_soft",
    "high_str_rate",
    "johnson_cook",
];
/// Strength formulations: the manual's VSP on bonds, or the evolved
/// deviatoric stress tensor (sphc extension, `physics::solid`).
pub const STRENGTH_FORMS: &[&str] = &["bonds", "tensor"];
/// The strain rates `jc_rate` takes (§3.9).
pub const JC_RATES: &[&str] = &["total", "plastic"];
/// Kernel forms.
pub const KERNELS: &[&str] = &["analytic", "table"];
/// Time-step schemes: the manual's one step for all particles (§2.4), or
/// individual power-of-two steps (sphc extension, src/sim/block.rs).
pub const TIME_STEP_KINDS: &[&str] = &["global", "individual"];
/// The most levels of individual time steps: steps down to 2^-40 of the
/// top step, far below any run's need, and ticks still fit in a u64.
pub const MAX_TIME_STEP_LEVELS: i64 = 40;

crate::param_table! {
    /// Global parameters (top level of a deck).
    struct Params; table GLOBAL_PARAMS;
    @families {
        hydro: crate::physics::hydro::HydroParams = crate::physics::hydro::HYDRO_PARAMS, "Hydrodynamics (the hydro family, `src/physics/hydro/`)";
    }
    problem_title: String = "", Kind::Str, "", [None, None], "§2.2", "Problem title shown on the screen and in dumps.";
    run_title: String = "", Kind::Str, "", [None, None], "§2.2", "Run title (shown after the problem title).";
    dimension: i64 = 1, Kind::Int, "", [Some(Bound::Incl(1.0)), Some(Bound::Incl(3.0))], "§4.1", "Number of space dimensions.";
    nparticles: i64 = 0, Kind::Int, "", [NONNEG, Some(Bound::Incl(MAX_PARTICLES as f64))], "§2.9", "Particle capacity (room for division); 0 = exactly what the setup makes. The setup may not make more.";
    path: String = "", Kind::Str, "", [None, None], "§2.2", "Folder for data writes and reads; the command-line PATH overrides it.";
    max_time: f64 = 1e-6, Kind::Real, "s", [POS, None], "§2.5", "Problem time at which the run stops.";
    max_steps: i64 = 1000000, Kind::Int, "", [Some(Bound::Excl(0.0)), None], "§2.4", "Largest number of steps (sphc default; the manual is silent).";
    err_tol: f64 = 1e-4, Kind::Real, "", [POS, Some(Bound::Excl(1.0))], "§2.4", "Target relative error of one Runge-Kutta step.";
    error_control: bool = true, Kind::Bool, "", [None, None], "§2.4", "Step retries and error-driven step size; false = plain Courant steps.";
    max_cou_mult: f64 = 5.0, Kind::Real, "", [POS, None], "§2.4", "Cap of the step in units of the Courant step.";
    courant: f64 = 0.5, Kind::Real, "", [POS, None], "§2.4", "Step in units of the Courant step when error_control = false (sphc default).";
    time_steps: String = "global", Kind::Choice(TIME_STEP_KINDS), "", [None, None], "§2.4", "global: every particle advances with the one Runge-Kutta step of §2.4 (the pair of time_integrator); individual: kick-drift-kick leapfrog with each particle's own step time_step_courant x min(h/(c + mu_max), sqrt(h/|a|)) rounded down to a power-of-two fraction of the top step, only the particles due computing their rates, with the Saitoh-Makino limiter and wake-up (sphc extension, gas only: docs/physics.md, \"Individual time steps\").";
    time_integrator: String = "rkf23", Kind::Choice(crate::stepper::Integrator::NAMES), "", [None, None], "§2.4 (sphc extension)", "The embedded Runge-Kutta pair of the global step, both first same as last (three evaluations per step) under the same err_tol rule: rkf23, the manual's Runge-Kutta-Fehlberg 2(3) with the 2nd-order solution propagated; bs32, Bogacki-Shampine 3(2) with the 3rd-order solution propagated and the 2nd-order one as the error estimate: at the same err_tol more accurate (energy error 3-34 times smaller) with up to 3.2 times the steps, at the same error the same evaluations as rkf23 within 7 % on the gas decks (docs/physics.md, \"Time step\"; docs/performance.md). Not with time_steps = individual.";
    time_step_courant: f64 = 0.1, Kind::Real, "", [POS, Some(Bound::Incl(1.0))], "§2.4", "time_steps = individual: each particle's step in units of its own physics step min(h/(c + mu_max), sqrt(h/|a|)); the leapfrog's energy error grows about as its 2.5th power (full-sphere Sedov, 9568 particles: 0.06 % at 0.1, 0.36 % at 0.2, 2.3 % at 0.3; docs/physics.md).";
    time_step_levels: i64 = 20, Kind::Int, "", [Some(Bound::Incl(1.0)), Some(Bound::Incl(MAX_TIME_STEP_LEVELS as f64))], "§2.4", "time_steps = individual: the most levels below the top step (the smallest step is 2^-levels of it); the top step is never more than 2^levels times the smallest particle step.";
    h_inp: f64 = 0.0, Kind::Real, "", [NONNEG, None], "§1.2", "Smoothing length in units of the particle spacing; 0 = by dimension: 1 (1D), 1.25 (2D), 1.3 (3D), where the lattice sums of the kernel and of its gradient are exact to 0.1% (1D, 2D) and 0.7% (3D).";
    kernel: String = "analytic", Kind::Choice(KERNELS), "", [None, None], "§1.3", "Kernel evaluation: analytic cubic spline or a lookup table.";
    dx: f64 = 0.0, Kind::Real, "cm", [NONNEG, None], "§4", "Particle spacing at part_mult = 1; 0 = chosen so that the builds fill nparticles.";
    restart_dumps: i64 = 10, Kind::Int, "", [None, None], "§2.2", "Number of s.## dumps evenly spaced over max_time; <= 0 none.";
    plot_dumps: i64 = -1, Kind::Int, "", [None, None], "§2.2", "Number of compact p.## dumps; <= 0 none.";
    hist_dumps: i64 = 100, Kind::Int, "", [None, None], "§2.2", "Number of history entries over the run; <= 0 none.";
    dump_digits: i64 = 2, Kind::Int, "", [Some(Bound::Incl(2.0)), Some(Bound::Incl(3.0))], "§2.2", "Digits of dump numbers (s.00 or s.000).";
    dump_eos: bool = false, Kind::Bool, "", [None, None], "§2.2", "Add art_visc (largest dimensionless viscosity of the particle's pairs) and rhodelv (rho div v) to the dumps. The manual's thm_con, heating and entropy need thermal conduction, which this version does not have, so they are not written.";
    dump_accel: bool = false, Kind::Bool, "", [None, None], "§2.2", "Add the acceleration ax, ay, az to the dumps.";
    dump_rad: bool = false, Kind::Bool, "", [None, None], "§2.2", "Add r, theta, vr to the dumps.";
    vtk_dumps: bool = false, Kind::Bool, "", [None, None], "§2.2", "Also write each dump as a VTK XML file (s.##.vtu, p.##.vtu) and the time series s.pvd, p.pvd, for ParaView or VisIt (sphc extension; `sphc vtk` converts existing dumps).";
    debug: bool = false, Kind::Bool, "", [None, None], "§2.2", "Screen output in all major functions.";
    debug_part: i64 = 0, Kind::Int, "", [NONNEG, None], "§2.2", "Particle number traced by debug output; 0 = none.";
    smooth_vars: i64 = 0, Kind::Int, "", [NONNEG, Some(Bound::Incl(MAX_SMOOTH_PASSES as f64))], "§4.1", "Kernel-smoothing passes over the initial specific energy, across region interfaces: each pass replaces e_i by its SPH average, spreading an initial temperature jump over about 2h (the density jump is already spread by the sum of masses; the pressure follows from both). A uniform field is unchanged.";
    quiet_start: bool = false, Kind::Bool, "", [None, None], "§2.6", "Quiet start for solids and liquids (turns quiet_start_solid off).";
    quiet_start_solid: bool = true, Kind::Bool, "", [None, None], "§2.6", "Quiet start for solids.";
    quiet_decay: bool = true, Kind::Bool, "", [None, None], "§2.6", "In a strength run with a yielding law, each quiet-start correction decays with the particle's plastic pair strain and is gone at 10 % (the manual's rule); false keeps the setup correction for the run (a free surface keeps its neighbour deficit whatever its strain).";
    total_energy: bool = false, Kind::Bool, "", [None, None], "§1.3", "Integrate the total specific energy e + v^2/2 of each particle and take e = (e + v^2/2) - v^2/2 after every Runge-Kutta stage (sphc extension): the Runge-Kutta step then conserves the total energy KE + TE (+ uniform-gravity PE) to round-off instead of to the error tolerance. In cold fast flow e is the difference of two large numbers (docs/physics.md).";
    update_density: bool = true, Kind::Bool, "", [None, None], "§2.6", "Replace densities by the quiet-start density (false only for tests).";
    pmin: f64 = -1e9, Kind::Real, "dyn/cm^2", [None, None], "§3.3", "Most negative volumetric pressure of solids.";
    pmin_liq: f64 = -1e6, Kind::Real, "dyn/cm^2", [None, None], "§3.3", "Most negative pressure of liquids.";
    eos_test: bool = false, Kind::Bool, "", [None, None], "§3.6", "EOS test mode: one step over a block of varying density and temperature.";
    strength_model: String = "no_strength", Kind::Choice(STRENGTH_MODELS), "", [None, None], "§3.7", "Global strength model (also used between regions).";
    hsr_mult: f64 = 1.0, Kind::Real, "", [NONNEG, UNIT_MAX], "§3.7", "Yield increase of high_str_rate (0 = elas_str_hard).";
    yield_ensemble: bool = false, Kind::Bool, "", [None, None], "§3.8", "The bonds of a particle yield together (sphc extension): a radial return of the particle's bond stress, the virial of its bonds, to the von Mises surface Y at the particle's equivalent plastic strain and rate; a bond takes the smaller of its ends' factors. false: each pair yields on its own at c_d Y (the manual). docs/strength.md.";
    strength_form: String = "bonds", Kind::Choice(STRENGTH_FORMS), "", [None, None], "§3.7", "How the strength laws act: `bonds`, the manual's virtual stress points on persistent bonds (VSP); `tensor` (sphc extension), a deviatoric stress tensor per particle evolved by the Jaumann rate from the SPH velocity gradient and returned to the von Mises surface of the same laws after every stage (Libersky & Petschek 1991; Gray, Monaghan & Swift 2001). docs/strength.md.";
    jc_rate: String = "total", Kind::Choice(JC_RATES), "", [None, None], "§3.9", "The strain rate ε̇ of the `strain_rate` factor 1 + C ln ε̇ in the tensor form: `total`, the particle's equivalent deviatoric rate √(2/3 D′:D′) from the velocity gradient (the manual's), elastic part and lattice noise included; `plastic` (sphc extension), the equivalent plastic strain rate of the von Mises return, solved with the return itself (the consistent viscoplastic update; LS-DYNA MAT_015 VP = 1). Only with `strength_form = tensor` and `strain_rate` in some region. docs/strength.md.";
    fracture: bool = false, Kind::Bool, "", [None, None], "§3.11", "Strain-to-fracture model.";
    slip_regions: f64 = 0.0, Kind::Real, "", [NONNEG, UNIT_MAX], "§3.7", "Tension multiplier between different regions.";
    damage: bool = false, Kind::Bool, "", [None, None], "§3.13", "Damage model (inactive since SPHC 8.84).";
    fragmentation: bool = false, Kind::Bool, "", [None, None], "§3.14", "Fragmentation model (inactive since SPHC 8.84).";
    cylindrical: bool = false, Kind::Bool, "", [None, None], "§2.7", "1D/2D cylindrical geometry: axis boundary at x = 0, positive x only.";
    particle_division: bool = false, Kind::Bool, "", [None, None], "§2.9", "Particle division: a particle whose h exceeds divide_mult times its h at t = 0 divides into d + 1 (needs room: nparticles).";
    max_divides: i64 = 4, Kind::Int, "", [NONNEG, Some(Bound::Incl(MAX_DIVIDES as f64))], "§2.9", "Divisions allowed behind a particle (the lower mass limit m0/(d+1)^max_divides); 0 only with division off (the off value of earlier versions' .par files).";
    divide_mult: f64 = 2.0, Kind::Real, "", [Some(Bound::Excl(1.0)), None], "§2.9", "Multiple of its h at t = 0 at which a particle divides.";
    perturb: f64 = 0.0, Kind::Real, "", [NONNEG, Some(Bound::Excl(0.5))], "§1.4", "Random setup displacement, fraction of the spacing.";
    seed: i64 = 1, Kind::Int, "", [None, None], "§1.4", "Seed of the setup perturbation and of the Weibull flaw factors (§3.12; a counter-based draw per particle number, docs/strength.md).";
}

crate::param_table! {
    /// Parameters of one `set_region` block. `None` = unset (the global value
    /// or the material's value applies). The options an EOS reads (gamma,
    /// pmin, porosity, ...) are declared beside its code: `eos::EOS_KINDS`.
    struct RegionParams; table REGION_PARAMS;
    material: Option<String> = None, Kind::Str, "", [None, None], "§3.2", "Material name (required).";
    eos: Option<String> = None, Kind::Choice(EOS_NAMES), "", [None, None], "§3.3", "Equation of state (required).";
    density: Option<f64> = None, Kind::Real, "g/cc", [POS, None], "§3.3", "Initial density; default the material's rho_0 (times 1 - porosity with a porous EOS).";
    temp: Option<f64> = None, Kind::Real, "K", [POS, None], "§3.3", "Initial temperature; default 300 K.";
    velocity: Option<Vec3> = None, Kind::Vec3, "cm/s", [None, None], "§4", "Initial velocity; default 0.";
    velocity_field: Option<Vec<FieldExpr>> = None, Kind::Fields { min: 1, max: 3 }, "cm/s", [None, None], "§4", "Initial velocity as expressions of the particle position x, y, z and r (docs/input-language.md, Initial fields); instead of velocity.";
    density_field: Option<Vec<FieldExpr>> = None, Kind::Fields { min: 1, max: 1 }, "g/cc", [POS, None], "§3.3", "Initial density as an expression of x, y, z, r; instead of density. The particle's mass is the field's density times its volume.";
    temp_field: Option<Vec<FieldExpr>> = None, Kind::Fields { min: 1, max: 1 }, "K", [POS, None], "§3.3", "Initial temperature as an expression of x, y, z, r; instead of temp.";
    spin: Option<f64> = None, Kind::Real, "rad/s", [None, None], "§4.2", "Initial rigid rotation about the z axis through spin_centre (counter-clockwise > 0), added to the velocity: v += ω ẑ × (x − c). 2D and 3D.";
    spin_centre: Option<Vec3> = None, Kind::Vec3, "cm", [None, None], "§4.2", "Centre of the initial rotation `spin`; default the origin.";
    frozen: Option<Vec<f64>> = None, Kind::Reals { min: 0, max: 1 }, "s", [NONNEG, None], "§2.10", "Frozen region: `frozen [defrost_time]`: density and pressure computed, no acceleration or heating applied (the velocity stays), free from defrost_time on (default never). Echeck counts the work it does.";
    frozen_velocity: Option<Vec<f64>> = None, Kind::Reals { min: 2, max: 400 }, "s, cm/s", [None, None], "§2.10", "Velocity of a frozen region as a function of time (pistons): `frozen_velocity T1 V1 [T2 V2 ...]`, each V one component per dimension; piecewise constant: V_k from T_k until T_(k+1), the last V after the last T, the region's `velocity` before T1. Times increasing, >= 0 and before the defrost time; each jump is a step boundary and its kinetic energy is counted as the constraint's work (docs/input-language.md).";
    no_quiet: Option<Vec<f64>> = None, Kind::Reals { min: 0, max: 0 }, "", [None, None], "§3.4", "Flag: no quiet start for this region.";
    vary_density: Option<(f64, f64)> = None, Kind::Pair, "g/cc", [POS, None], "§3.6", "EOS test: density from min to max along x.";
    vary_temp: Option<(f64, f64)> = None, Kind::Pair, "K", [POS, None], "§3.6", "EOS test: temperature from min to max along y.";
    strength_model: Option<String> = None, Kind::Choice(STRENGTH_MODELS), "", [None, None], "§3.7", "Region strength model.";
    slip: Option<f64> = None, Kind::Real, "", [NONNEG, UNIT_MAX], "§3.7", "Region value of slip_regions.";
    fracture: Option<bool> = None, Kind::Bool, "", [None, None], "§3.11", "Region fracture switch.";
    weibull: Option<Vec<f64>> = None, Kind::Reals { min: 0, max: 2 }, "", [NONNEG, None], "§3.12", "`weibull [width [shape]]` (defaults 1, 2).";
    weibull2: Option<Vec<f64>> = None, Kind::Reals { min: 0, max: 2 }, "", [NONNEG, None], "§3.12", "`weibull2 [width [shape]]` (defaults 1, 2).";
    jc_params: Option<Vec<f64>> = None, Kind::Reals { min: 1, max: 3 }, "", [None, None], "§3.7", "`jc_params [A B] n` (one or three numbers).";
    temp_soft: Option<Vec<f64>> = None, Kind::Reals { min: 0, max: 1 }, "", [None, None], "§3.10", "`temp_soft [m]` temperature softening.";
    strain_rate: Option<Vec<f64>> = None, Kind::Reals { min: 0, max: 1 }, "", [None, None], "§3.9", "`strain_rate [c]` (default c = 0.06).";
    h_vary: Option<bool> = None, Kind::Bool, "", [None, None], "§1.3", "Region value of h_vary.";
    h_max_mult: Option<f64> = None, Kind::Real, "", [Some(Bound::Incl(1.0)), None], "§1.4", "Bound on the smoothing length of the region's particles (h_vary): h stops growing at h_max_mult times the particle's h at t = 0, so a particle in near-vacuum cannot grow without end and slow the run (docs/physics.md). Unset: no bound.";
}

/// A command (not a parameter): syntax and meaning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandSpec {
    pub name: &'static str,
    pub context: Context,
    pub syntax: &'static str,
    pub section: &'static str,
    pub doc: &'static str,
}

/// Top-level commands and geometry (begin_region body) commands.
pub static COMMANDS: &[CommandSpec] = &[
    CommandSpec { name: "symmetry", context: Context::TopLevel, syntax: "symmetry x|y|z", section: "§2.7", doc: "Reflect boundary at 0 on the axis; the setup drops negative coordinates. Repeatable." },
    CommandSpec { name: "boundary", context: Context::TopLevel, syntax: "boundary FACE TYPE [POSITION]", section: "§2.7", doc: "FACE: xmin xmax ymin ymax zmin zmax; TYPE: reflect, periodic (with per_offset), inflow (buffer zone: the setup's state next to the face flows in), outflow (buffer zone: particles leave), fixed and glued (the setup's particles beyond POSITION, default the outermost 4h, are a wall at rest; fixed holds their state, glued only their place); soft_reflect (ghosts: the layer next to the face translated one depth, whole spacings >= 2.4h, beyond it, with its velocity and state; particles crossing it are removed; no inflow); ambient (non-reflecting far field: ghosts are each column's first particle repeated outward at the column's spacing, at the characteristic far-field state of `ambient_state`, default the particles next to the face at t = 0: waves leave, a different pressure relaxes to the ambient; crossers removed, with their enthalpy; no inflow); POSITION default: extreme particle coordinate -/+ half a spacing." },
    CommandSpec { name: "ambient_state", context: Context::TopLevel, syntax: "ambient_state FACE DENSITY TEMP [VX [VY [VZ]]]", section: "§2.7", doc: "Far-field state of an `ambient` face: density (g/cc), temperature (K; the pressure from the EOS of the region next to the face) and velocity (cm/s, default 0; its normal component enters). Without it: the mean pressure and normal velocity of the particles next to the face at t = 0 (docs/physics.md, \"Ambient boundaries\")." },
    CommandSpec { name: "per_offset", context: Context::TopLevel, syntax: "per_offset FACE VALUE", section: "§2.7", doc: "Ghost offset of a periodic boundary (e.g. +1 at xmin, -1 at xmax)." },
    CommandSpec { name: "set_jwl", context: Context::TopLevel, syntax: "set_jwl w A B R1 R2", section: "§3.4", doc: "Constants of the JWL EOS (cgs)." },
    CommandSpec { name: "print_eos_table", context: Context::TopLevel, syntax: "print_eos_table", section: "§3.2", doc: "Print the material table as CSV." },
    CommandSpec { name: "set_units", context: Context::TopLevel, syntax: "set_units QUANTITY LABEL FACTOR", section: "§3.1", doc: "Units of a quantity in plot and restart files." },
    CommandSpec { name: "plot_var", context: Context::TopLevel, syntax: "plot_var NAME", section: "§2.2", doc: "Extra column of the plot dumps. Repeatable." },
    CommandSpec { name: "probe", context: Context::TopLevel, syntax: "probe NAME fixed|moving X [Y [Z]] | probe NAME reg REGION", section: "§2.8", doc: "Data probe written to the history as columns NAME_...: fixed = SPH sum at a point; moving = the particle nearest the point at t = 0, followed; reg = SPH sum at the region's centre of mass. Repeatable (docs/running.md)." },
    CommandSpec { name: "debris_cloud", context: Context::TopLevel, syntax: "debris_cloud TARGET", section: "§4.4", doc: "Debris-cloud measures of an impact on the plate region TARGET (2D cylindrical, with fracture): leading-edge speed, hole diameter, largest fragment, in d.## beside each restart dump and on the screen (docs/strength.md)." },
    CommandSpec { name: "gravity", context: Context::TopLevel, syntax: "gravity GX [GY [GZ]] | gravity radial GM [X [Y [Z]]]", section: "§3.15", doc: "External gravity: a uniform acceleration (cm/s^2), or a point mass GM (cm^3/s^2) at (X, Y, Z), default the origin. Echeck includes the potential energy (history column PE)." },
    CommandSpec { name: "do_block", context: Context::Build, syntax: "do_block LX [LY [LZ]]", section: "§3.6", doc: "Segment, rectangle or box: lower corner at origin, or centred at center. Lengths beyond the dimension are unused." },
    CommandSpec { name: "do_sphere", context: Context::Build, syntax: "do_sphere R", section: "§4", doc: "Sphere (circle in 2D, segment [-R, R] in 1D) centred at center (or origin)." },
    CommandSpec { name: "do_cylinder", context: Context::Build, syntax: "do_cylinder R L", section: "§4", doc: "Cylinder of radius R, length L along the last axis (z in 3D; in 2D the rectangle |x| <= R, 0 <= y <= L). Base at origin, or middle at center. Not in 1D." },
    CommandSpec { name: "do_shell", context: Context::Build, syntax: "do_shell R_IN R_OUT", section: "§4", doc: "Spherical shell R_IN <= r <= R_OUT (annulus in 2D, two segments in 1D) centred at center (or origin)." },
    CommandSpec { name: "part_mult", context: Context::Build, syntax: "part_mult = X", section: "§3.6", doc: "Linear resolution multiplier: spacing = dx / part_mult (> 0, default 1)." },
    CommandSpec { name: "spacing", context: Context::Build, syntax: "spacing = S", section: "§4", doc: "Particle spacing of this build (cm); overrides dx and part_mult." },
    CommandSpec { name: "n", context: Context::Build, syntax: "n = N", section: "§4", doc: "Particles along the first axis of the shape; overrides dx and part_mult." },
    CommandSpec { name: "origin", context: Context::Build, syntax: "origin X [Y [Z]]", section: "§4", doc: "Lower corner of a block (base of a cylinder, centre of a sphere); default 0." },
    CommandSpec { name: "center", context: Context::Build, syntax: "center X [Y [Z]]", section: "§4", doc: "Centre of the shape (instead of origin)." },
    CommandSpec { name: "offset", context: Context::Build, syntax: "offset X [Y [Z]]", section: "§4", doc: "Shift added to the placement." },
    CommandSpec { name: "perturb", context: Context::Build, syntax: "perturb = F", section: "§1.4", doc: "Random displacement of this build, fraction of the spacing in [0, 0.5)." },
    CommandSpec { name: "seed", context: Context::Build, syntax: "seed = N", section: "§1.4", doc: "Perturbation seed of this build." },
    CommandSpec { name: "velocity", context: Context::Build, syntax: "velocity VX [VY [VZ]]", section: "§4", doc: "Initial velocity of this build (overrides the region's)." },
];

/// Names of the commands of one context.
pub fn command_names(ctx: Context) -> impl Iterator<Item = &'static str> {
    COMMANDS
        .iter()
        .filter(move |c| c.context == ctx)
        .map(|c| c.name)
}

/// The vocabulary the script layer consults.
#[derive(Debug, Clone, Copy, Default)]
pub struct Vocab;

impl Vocabulary for Vocab {
    fn knows(&self, ctx: Context, name: &str) -> bool {
        self.names(ctx).contains(&name)
    }
    fn names(&self, ctx: Context) -> Vec<&'static str> {
        match ctx {
            Context::TopLevel => Params::all_specs()
                .map(|s| s.name)
                .chain(command_names(ctx))
                .collect(),
            Context::Region => REGION_PARAMS
                .iter()
                .map(|s| s.name)
                .chain(crate::eos::option_names())
                .chain(ALIASES.iter().map(|a| a.0))
                .collect(),
            Context::Material => MATERIAL_FIELDS
                .iter()
                .map(|f| f.0)
                .chain([crate::materials::SHEAR_MODULUS_ONLY])
                .collect(),
            Context::Build => command_names(ctx).collect(),
        }
    }
    fn field_vars(&self, ctx: Context, name: &str) -> &'static [&'static str] {
        let field = ctx == Context::Region
            && REGION_PARAMS
                .iter()
                .any(|s| s.name == name && matches!(s.kind, Kind::Fields { .. }));
        if field {
            crate::script::field::POSITION_VARS
        } else {
            &[]
        }
    }
}

fn md_escape(s: &str) -> String {
    s.replace('|', "\\|")
}

fn md_table(out: &mut String, table: &[ParamSpec]) {
    out.push_str(
        "| name | type | default | unit | range | section | doc |\n|---|---|---|---|---|---|---|\n",
    );
    for s in table {
        let default = if s.default == "None" {
            "(unset)"
        } else {
            s.default
        };
        out.push_str(&format!(
            "| `{}` | {} | `{}` | {} | {} | {} | {} |\n",
            s.name,
            md_escape(&s.kind.describe()),
            md_escape(default),
            s.unit,
            s.range_text(),
            s.section,
            md_escape(s.doc)
        ));
    }
}

/// The text of docs/parameters.md, generated from the tables.
pub fn parameters_markdown() -> String {
    let mut out = String::from(
        "# sphc parameters\n\nGenerated from `src/params.rs` by `cargo run --bin gen_params_doc > docs/parameters.md`; do not edit.\n\n## Global parameters\n\n",
    );
    md_table(&mut out, GLOBAL_PARAMS);
    for (title, rows) in Params::family_tables() {
        out.push_str(&format!(
            "\n### {title}\n\nTop-level parameters declared beside the family's code.\n\n"
        ));
        md_table(&mut out, rows);
    }
    out.push_str("\n## Region parameters (`set_region NAME ... end_region`)\n\n");
    md_table(&mut out, REGION_PARAMS);
    out.push_str("\nAliases: ");
    let al: Vec<String> = ALIASES
        .iter()
        .map(|(a, c)| format!("`{a}` = `{c}`"))
        .collect();
    out.push_str(&al.join(", "));
    out.push('\n');
    out.push_str("\n## Equation-of-state options (region parameters read by the region's `eos`)\n\nDeclared beside each EOS's code (`src/eos/`, table `EOS_KINDS`). The same name may mean different things to different EOSs; each is listed under the EOS that reads it. An option the region's EOS does not read has no effect: it gets a warning naming its line (the `.par` file keeps it).\n");
    for k in crate::eos::EOS_KINDS {
        out.push_str(&format!(
            "\n### `eos {}` ({}): {}\n\n",
            k.name, k.section, k.title
        ));
        md_table(&mut out, k.options);
    }
    for (title, ctx) in [
        ("Top-level commands", Context::TopLevel),
        (
            "Geometry commands (`begin_region NAME` body)",
            Context::Build,
        ),
    ] {
        out.push_str(&format!(
            "\n## {title}\n\n| syntax | section | doc |\n|---|---|---|\n"
        ));
        for c in COMMANDS.iter().filter(|c| c.context == ctx) {
            out.push_str(&format!(
                "| `{}` | {} | {} |\n",
                md_escape(c.syntax),
                c.section,
                md_escape(c.doc)
            ));
        }
    }
    out.push_str("\n## Material constants (`set_material NAME ... end_material`, `add_material`)\n\n| name | unit | doc |\n|---|---|---|\n");
    for (n, u, d) in MATERIAL_FIELDS {
        out.push_str(&format!("| `{n}` | {u} | {d} |\n"));
    }
    out.push_str(&format!(
        "| `{}` | dyn/cm^2 | Shear modulus only (§3.7): sets ey = 2.66 sm and pr = 0.33; not stored, refused beside ey or pr. |\n",
        crate::materials::SHEAR_MODULUS_ONLY
    ));
    out
}

impl Params {
    /// The smoothing length in units of the particle spacing: `h_inp`, or
    /// when it is 0 the value for the dimension (see docs/physics.md).
    pub fn h_factor(&self) -> f64 {
        if self.h_inp > 0.0 {
            self.h_inp
        } else {
            match self.dimension {
                1 => 1.0,
                2 => 1.25,
                _ => 1.3,
            }
        }
    }
}
