//! The configuration of one run: what the run loop needs, fixed before it
//! starts ([`RunSpec`]), built from the validated problem and the setup.
//! Options whose physics is not in this version are refused here, naming
//! where the deck set them.

use std::path::{Path, PathBuf};

use std::sync::Arc;

use crate::boundary::{
    Ambient, Boundaries, BoundaryKind as Kind, FarField, Inflow, Outflow, Periodic, Reflect, Side,
    SoftReflect, WallLayer,
};
use crate::dump::DumpOptions;
use crate::kernel::KernelChoice;
use crate::particles::{Particles, Vec3};
use crate::physics::hydro::diffusion::Diffusion;
use crate::physics::hydro::pstab::PressureFix;
use crate::physics::hydro::xsph::Xsph;
use crate::physics::{Geometry, Hydro, PhysicsConfig};
use crate::problem::{BoundaryKind, Face, Problem};
use crate::script::Span;
use crate::stepper::StepperConfig;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScreenMode {
    /// Nothing on stdout (tests).
    Quiet,
    /// A status block at each dump; every step for large runs.
    Normal,
    /// A status block every step.
    EveryStep,
}

fn refusals(list: &[(Span, String)]) -> String {
    let mut lines: Vec<String> = list
        .iter()
        .take(MAX_REFUSALS)
        .map(|(span, what)| format!("{span}: {what}"))
        .collect();
    if list.len() > MAX_REFUSALS {
        lines.push(format!("... and {} more", list.len() - MAX_REFUSALS));
    }
    if list.len() > 1 {
        lines.push(format!("{} statements of the deck are refused", list.len()));
    }
    lines.join("\n")
}

/// A problem that cannot become a run.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("{span}: {what} is not implemented in this version of sphc")]
    Unsupported { what: String, span: Span },
    /// Every refused statement of the deck, each with where it stands.
    #[error("{}", refusals(.0))]
    Refused(Vec<(Span, String)>),
    #[error("{0}")]
    Kernel(String),
}

/// Everything the run loop needs, fixed before the run starts.
#[derive(Debug, Clone)]
pub struct RunSpec {
    pub problem_title: String,
    pub run_title: String,
    pub physics: PhysicsConfig,
    pub stepper: StepperConfig,
    pub max_time: f64,
    pub max_steps: u64,
    /// Number of restart dumps s.## over max_time (≤ 0: none).
    pub restart_dumps: i64,
    /// Number of plot dumps p.## over max_time (≤ 0: none).
    pub plot_dumps: i64,
    /// Number of history entries over max_time (≤ 0: no history file).
    pub hist_dumps: i64,
    pub region_names: Vec<String>,
    pub out_dir: PathBuf,
    pub screen: ScreenMode,
    /// Kernel-smoothing passes of the initial energy (§4.1 smooth_vars).
    pub smooth_vars: u32,
    /// Quiet start (§2.6): particles whose setup phase code is below this
    /// (MELTING for quiet_start_solid, VAPORIZING for quiet_start) start at the
    /// setup density; None = off.
    pub quiet: Option<i32>,
    /// Per region: quiet start allowed (false for `no_quiet` regions).
    pub region_quiet: Vec<bool>,
    /// Per region: the defrost time of a frozen region (§2.10; infinite:
    /// frozen for the whole run), `None` for a region that is not frozen.
    pub region_frozen: Vec<Option<f64>>,
    /// Per region: the velocity table of a driven frozen region (§2.10,
    /// `frozen_velocity`): from time T on, velocity V; empty for none.
    pub region_drive: Vec<Vec<(f64, crate::particles::Vec3)>>,
    /// Debug traces (`debug = true` or `sphc d`): a line per phase of every
    /// evaluation, and full details of particle `debug_part` (pnum; 0 = none).
    pub debug: bool,
    pub debug_part: u64,
    /// The data probes (§2.8), resolved against the initial particles;
    /// their readings are history columns.
    pub probes: Vec<crate::probes::Probe>,
    /// Particle division (§2.9); None = off, nothing computed.
    pub division: Option<crate::division::Division>,
    /// `debris_cloud TARGET` (§4.4): the reference of the debris-cloud
    /// measures written beside each restart dump; None = off.
    pub debris: Option<crate::physics::strength::debris::Reference>,
    /// `time_steps = individual` (src/sim/block.rs): the block-step leapfrog in
    /// place of the RKF stepper; None = the manual's global step.
    pub individual: Option<Individual>,
}

/// `time_steps = individual`: the settings of the block steps
/// (src/sim/block.rs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Individual {
    /// The most levels below the top step.
    pub levels: u32,
    /// Each particle's step in units of its own physics step.
    pub courant: f64,
}

/// The default `max_cou_mult` of a strength run (docs/strength.md).
pub const STRENGTH_MAX_COU_MULT: f64 = 0.5;

/// The most refusals one run reports (each with its file:line).
pub const MAX_REFUSALS: usize = 20;

/// Refuse every option whose physics is not in this version, naming where
/// the deck set it: the switches that turn a missing feature on, and the
/// options that only that feature reads (set at all, they would have no
/// effect). All of them are reported at once, up to [`MAX_REFUSALS`].
pub fn check_supported(pr: &Problem) -> Result<(), ConfigError> {
    let p = &pr.params;
    let set = |name: &str| pr.spans.get(name).cloned();
    let mut out: Vec<(Span, String)> = Vec::new();
    let mut refuse = |span: Option<Span>, what: String| {
        out.push((span.unwrap_or_else(Span::builtin), what));
    };
    // the switches, when on
    for (name, on, what) in [
        ("damage", p.damage, "the damage model (§3.13)"),
        (
            "fragmentation",
            p.fragmentation,
            "the fragmentation model (§3.14)",
        ),
    ] {
        if on {
            refuse(
                set(name),
                format!("`{name}`: {what} is not implemented: SPHC 8.84 and later no longer run it (\"not active for version 8.84 and later\"); use `fracture = true` (§3.11, with a strength model) instead"),
            );
        }
    }
    if p.cylindrical {
        cylindrical_refusals(pr, &mut refuse);
    }
    if p.total_energy {
        total_energy_refusals(pr, &mut refuse);
    }
    if p.time_steps == "individual" {
        individual_refusals(pr, &mut refuse);
    } else {
        // (by value: a restart's rs.par lists every global, so "set"
        // cannot be told from "default")
        let d = crate::params::Params::default();
        for (name, differs) in [
            ("time_step_levels", p.time_step_levels != d.time_step_levels),
            (
                "time_step_courant",
                p.time_step_courant != d.time_step_courant,
            ),
        ] {
            if differs {
                refuse(set(name), format!("`{name}` has no effect: it is read by `time_steps = individual`, and time_steps = global"));
            }
        }
    }
    if !p.hydro.visc_switch && p.hydro.visc_switch_kind != "mm" {
        refuse(
            pr.spans.get("visc_switch_kind").cloned(),
            "`visc_switch_kind` has no effect: it chooses the source of `visc_switch`, which is off (set `visc_switch = true`)".into(),
        );
    }
    // the viscosity's switches scale a viscosity that is not there
    if p.hydro.av_alpha == 0.0 && p.hydro.av_beta == 0.0 {
        for (name, on) in [
            ("balsara", p.hydro.balsara),
            ("visc_switch", p.hydro.visc_switch),
            ("visc_shear_limiter", p.hydro.visc_shear_limiter),
        ] {
            if on {
                refuse(
                    pr.spans.get(name).cloned(),
                    format!("`{name}` has no effect: it scales the artificial viscosity, and av_alpha = av_beta = 0 turn it off"),
                );
            }
        }
    }
    for (what, span) in division_without_effect(pr) {
        refuse(span, what);
    }
    // strength options that the deck's strength models do not read
    for (what, span) in strength_options_without_effect(pr) {
        refuse(span, what);
    }
    for (what, span) in tensor_form_conflicts(pr) {
        refuse(span, what);
    }
    for (key, span) in &pr.spans {
        if let Some(q) = key.strip_prefix("cmd/") {
            let cmd = q.split('/').next().unwrap_or(q);
            let why = match cmd {
                "set_units" => "output units other than cgs, which are not implemented in this version of sphc (dumps are in cgs)",
                _ => continue,
            };
            refuse(
                Some(span.clone()),
                format!("`{cmd}` has no effect: it is for {why}"),
            );
        }
        if let Some(q) = key.strip_prefix("material/") {
            if q.ends_with("/thmcon") {
                refuse(Some(span.clone()), "`thmcon` has no effect: thermal conduction is not implemented in this version of sphc".into());
            }
        }
    }
    for q in &pr.probes {
        if pr.params.hist_dumps <= 0 {
            refuse(Some(q.span.clone()), format!("`probe {}` has no effect: probes write to the history file, and hist_dumps = {} writes none", q.name, pr.params.hist_dumps));
        }
        if let crate::probes::ProbeAt::Reg(name) = &q.at {
            if !pr.regions.iter().any(|r| &r.name == name) {
                refuse(
                    Some(q.span.clone()),
                    format!(
                        "`probe {} reg {name}`: no set_region defines region '{name}'",
                        q.name
                    ),
                );
            }
        }
    }
    if let Some((name, span)) = &pr.debris {
        for what in debris_refusals(pr, name) {
            refuse(Some(span.clone()), what);
        }
    }
    for b in &pr.boundaries {
        use BoundaryKind as B;
        let works = matches!(
            b.kind,
            B::Reflect
                | B::SoftReflect
                | B::Ambient
                | B::Periodic
                | B::Inflow
                | B::Outflow
                | B::Fixed
                | B::Glued
        );
        if !works {
            refuse(
                Some(b.span.clone()),
                format!(
                    "boundary type `{}` is not implemented in this version of sphc (only reflect, soft_reflect, ambient, inflow, outflow, fixed, glued and periodic)",
                    b.kind.name()
                ),
            );
        } else if matches!(b.kind, B::Inflow | B::Outflow | B::SoftReflect | B::Ambient)
            && has_strength(pr)
        {
            refuse(
                Some(b.span.clone()),
                format!(
                    "boundary type `{}` is not implemented for strength runs in this version of sphc (the bonds do not follow particles in or out)",
                    b.kind.name()
                ),
            );
        }
    }
    for r in &pr.regions {
        let at = |param: &str| set(&format!("region/{}/{param}", r.name));
        if r.params.spin.is_some() && pr.params.dimension < 2 {
            refuse(at("spin"), format!("`spin` (region '{}') has no effect: a rotation about the z axis needs dimension 2 or 3", r.name));
        }
        if r.params.spin.is_some() && pr.params.cylindrical {
            refuse(at("spin"), format!("`spin` (region '{}') with `cylindrical = true`: a rotation in the (r, z) plane is not axisymmetric, and swirl about the axis is not carried in this version of sphc", r.name));
        }
        if r.params.spin_centre.is_some() && r.params.spin.is_none() {
            refuse(at("spin_centre"), format!("`spin_centre` (region '{}') has no effect: it is read only by `spin`, which the region does not set", r.name));
        }
        if r.params.h_max_mult.is_some() && !pr.params.hydro.h_vary {
            refuse(at("h_max_mult"), format!("`h_max_mult` (region '{}') has no effect: it bounds a varying h, and h_vary = false", r.name));
        }
        if let Some(list) = &r.params.frozen_velocity {
            if let Err(why) = drive_table(
                list,
                pr.params.dimension as usize,
                r.params.frozen.as_deref(),
            ) {
                refuse(
                    at("frozen_velocity"),
                    format!("`frozen_velocity` (region '{}'): {why}", r.name),
                );
            } else if list[0] == 0.0 {
                for v in ["velocity", "velocity_field"] {
                    if let Some(span) = at(v) {
                        refuse(Some(span), format!("`{v}` (region '{}') has no effect: its `frozen_velocity` sets the velocity from t = 0", r.name));
                    }
                }
            }
        }
        if let Some(span) = at("h_vary") {
            refuse(Some(span), format!("`h_vary` (region '{}') has no effect: it is read by nothing per region: h_vary is a global switch in this version (set it at the top level)", r.name));
        }
    }
    if out.is_empty() {
        return Ok(());
    }
    out.sort_by_key(|(s, _)| (s.file.clone(), s.line, s.col));
    out.dedup();
    Err(ConfigError::Refused(out))
}

/// Why `debris_cloud TARGET` cannot measure this deck's debris cloud
/// (docs/strength.md, "Debris cloud"): no such region, not a 2D
/// cylindrical run, or no fracture (the hole and the fragments are the
/// fracture model's).
fn debris_refusals(pr: &Problem, name: &str) -> Vec<String> {
    let mut out = Vec::new();
    if !pr.regions.iter().any(|r| r.name == name) {
        out.push(format!(
            "`debris_cloud {name}`: no set_region defines region '{name}'"
        ));
    }
    if !(pr.params.cylindrical && pr.params.dimension == 2) {
        out.push(format!("`debris_cloud {name}` has no effect: the debris-cloud measures are for 2D cylindrical runs (`cylindrical = true`, dimension 2: x the radius, y the axis of the impact)"));
    }
    if pr.params.restart_dumps <= 0 {
        out.push(format!("`debris_cloud {name}` has no effect: its measures are written beside the restart dumps, and restart_dumps = {} writes none", pr.params.restart_dumps));
    }
    let fracture = pr.params.fracture || pr.regions.iter().any(|r| r.params.fracture == Some(true));
    if !(fracture && has_strength(pr)) {
        out.push(format!("`debris_cloud {name}` has no effect without fracture: the hole and the fragments are those of the fracture model (§3.11; set a strength model and `fracture = true`)"));
    }
    out
}

/// The debris cloud's reference frame (docs/strength.md), from the
/// initial particles `p` (s.00 on a restart: the same positions, velocities,
/// masses and h).
fn debris_reference(
    pr: &Problem,
    p: &Particles,
) -> Result<Option<crate::physics::strength::debris::Reference>, ConfigError> {
    use crate::physics::strength::debris;
    let Some((name, span)) = &pr.debris else {
        return Ok(None);
    };
    // check_supported: the region exists
    let target = pr.regions.iter().position(|r| &r.name == name).unwrap_or(0) as u32;
    let view = debris::View {
        x: &p.s.x,
        v: &p.s.v,
        m: &p.m,
        region: &p.region,
    };
    debris::reference(&view, &p.s.h, pr.params.h_factor(), target)
        .map(Some)
        .map_err(|e| {
            ConfigError::Refused(vec![(span.clone(), format!("`debris_cloud {name}`: {e}"))])
        })
}

/// What cylindrical geometry (§2.7) does not run in this version, each
/// refused at the line that asks for it: the hydro options whose
/// axisymmetric form is not written (their pair sums would silently be
/// planar), strength in 1D radial (2D RZ strength works), gravity, the
/// `total_energy` with what sets a velocity or an energy between steps (a
/// frozen region's drive, the wall layers, the inflow and outflow buffer
/// zones, particle division): each would have to keep etot = e + v²/2 by
/// hand, and none does in this version.
/// What `time_steps = individual` (src/sim/block.rs) does not run: every
/// option that keeps per-particle state across steps, changes the state
/// between steps or needs the RKF stepper, each refused where the deck
/// sets it (or at `time_steps`).
fn individual_refusals(pr: &Problem, refuse: &mut impl FnMut(Option<Span>, String)) {
    let p = &pr.params;
    let at = pr.spans.get("time_steps").cloned();
    let set = |name: &str| pr.spans.get(name).cloned().or_else(|| at.clone());
    let not = |what: &str| {
        format!("`time_steps = individual` with {what}: not implemented in this version (the block-step leapfrog is for the gas engine: the hydro family with its defaults, Cartesian geometry, reflect and symmetry boundaries; docs/physics.md)")
    };
    if crate::parallel::size() > 1 {
        refuse(
            at.clone(),
            not(&format!(
                "{} MPI ranks (run it on one rank)",
                crate::parallel::size()
            )),
        );
    }
    let h = &p.hydro;
    let switches = [
        ("continuity", h.continuity, "`continuity`"),
        ("balsara", h.balsara, "`balsara`"),
        (
            "visc_shear_limiter",
            h.visc_shear_limiter,
            "`visc_shear_limiter`",
        ),
        ("x_sph", h.x_sph, "`x_sph`"),
        ("visc_switch", h.visc_switch, "`visc_switch`"),
        ("pstab", h.pstab, "`pstab`"),
        ("p_offset", h.p_offset != 0.0, "`p_offset`"),
        ("av_g1", h.av_g1 != 0.0, "`av_g1`"),
        ("av_g2", h.av_g2 != 0.0, "`av_g2`"),
        ("av_cond", h.av_cond != 0.0, "`av_cond`"),
        (
            "gradient_kind",
            h.gradient_kind != "kernel",
            "`gradient_kind` other than kernel",
        ),
        ("cylindrical", p.cylindrical, "`cylindrical`"),
        ("total_energy", p.total_energy, "`total_energy`"),
        (
            "particle_division",
            p.particle_division,
            "`particle_division`",
        ),
        ("eos_test", p.eos_test, "`eos_test`"),
        ("debug", p.debug, "`debug` (its traces are the RKF stages')"),
        ("quiet_start", p.quiet_start, "`quiet_start`"),
        (
            "update_density",
            !p.update_density,
            "`update_density = false`",
        ),
        (
            "strength_form",
            p.strength_form != "bonds",
            "`strength_form = tensor`",
        ),
    ];
    for (name, on, what) in switches {
        if on {
            refuse(set(name), not(what));
        }
    }
    if has_strength(pr) {
        refuse(set("strength_model"), not("a strength model"));
    }
    if let Some(g) = pr
        .spans
        .get("gravity")
        .cloned()
        .or_else(|| pr.gravity.and_then(|_| at.clone()))
    {
        refuse(Some(g), not("`gravity`"));
    }
    // the RKF step control has no effect on the leapfrog
    // (by value, as a restart's rs.par lists every global)
    let d = crate::params::Params::default();
    for (name, differs) in [
        ("error_control", p.error_control != d.error_control),
        ("err_tol", p.err_tol != d.err_tol),
        ("max_cou_mult", p.max_cou_mult != d.max_cou_mult),
        ("courant", p.courant != d.courant),
        ("time_integrator", p.time_integrator != d.time_integrator),
    ] {
        if differs {
            refuse(set(name), format!("`{name}` has no effect with `time_steps = individual`: it controls the RKF step of §2.4; the leapfrog steps are `time_step_courant` x each particle's limit (docs/physics.md)"));
        }
    }
    for b in &pr.boundaries {
        if b.kind != BoundaryKind::Reflect {
            refuse(
                Some(b.span.clone()),
                not(&format!("a `{}` boundary", b.kind.name())),
            );
        }
    }
    for r in &pr.regions {
        let rat = |param: &str| {
            pr.spans
                .get(&format!("region/{}/{param}", r.name))
                .cloned()
                .or_else(|| at.clone())
        };
        if r.params.frozen.is_some() {
            refuse(
                rat("frozen"),
                not(&format!("the frozen region '{}'", r.name)),
            );
        }
        if r.params.frozen_velocity.is_some() {
            refuse(
                rat("frozen_velocity"),
                not(&format!("`frozen_velocity` (region '{}')", r.name)),
            );
        }
        if r.params.h_max_mult.is_some() {
            refuse(
                rat("h_max_mult"),
                not(&format!("`h_max_mult` (region '{}')", r.name)),
            );
        }
    }
    if let Some((name, span)) = &pr.debris {
        refuse(Some(span.clone()), not(&format!("`debris_cloud {name}`")));
    }
}

fn total_energy_refusals(pr: &Problem, refuse: &mut impl FnMut(Option<Span>, String)) {
    let at = pr.spans.get("total_energy").cloned();
    let why = "it sets velocities or energies between steps outside the integrated total energy";
    for r in &pr.regions {
        if r.params.frozen.is_some() {
            let span = pr.spans.get(&format!("region/{}/frozen", r.name)).cloned();
            refuse(
                span.or_else(|| at.clone()),
                format!("`total_energy = true` with the frozen region '{}': not implemented in this version ({why})", r.name),
            );
        }
    }
    for b in &pr.boundaries {
        if matches!(
            b.kind,
            BoundaryKind::Fixed
                | BoundaryKind::Glued
                | BoundaryKind::Inflow
                | BoundaryKind::Outflow
        ) {
            refuse(
                Some(b.span.clone()),
                format!("`total_energy = true` with a `{}` boundary: not implemented in this version ({why})", b.kind.name()),
            );
        }
    }
    if pr.params.particle_division {
        refuse(
            at.or_else(|| pr.spans.get("particle_division").cloned()),
            format!("`total_energy = true` with `particle_division`: not implemented in this version ({why})"),
        );
    }
}

/// SPH-sum probes, and any boundary or symmetry on the axis face, which is
/// the automatic `axis` boundary.
fn cylindrical_refusals(pr: &Problem, refuse: &mut impl FnMut(Option<Span>, String)) {
    let p = &pr.params;
    let q = &p.hydro;
    let set = |name: &str| pr.spans.get(name).cloned();
    let why = "its axisymmetric form is not implemented in this version of sphc";
    for (name, on) in [
        ("continuity", q.continuity),
        ("alt_pressure_term", q.alt_pressure_term),
        ("x_sph", q.x_sph),
        ("visc_switch", q.visc_switch),
        ("gradient_kind", q.gradient_kind != "kernel"),
        ("av_g1", q.av_g1 != 0.0),
        ("av_g2", q.av_g2 != 0.0),
        ("av_cond", q.av_cond != 0.0),
        ("pstab", q.pstab),
        ("p_offset", q.p_offset != 0.0),
        ("eos_test", p.eos_test),
    ] {
        if on {
            refuse(
                set(name).or_else(|| set("cylindrical")),
                format!("`{name}` with `cylindrical = true`: {why} (only the hydro of docs/physics.md \"Cylindrical geometry\" runs in RZ)"),
            );
        }
    }
    let model = |name: &str| {
        crate::physics::strength::Model::from_name(name, p.hsr_mult)
            .unwrap_or(crate::physics::strength::Model::NoStrength)
    };
    let strength = std::iter::once(p.strength_model.as_str())
        .chain(
            pr.regions
                .iter()
                .filter_map(|r| r.params.strength_model.as_deref()),
        )
        .any(|m| model(m) != crate::physics::strength::Model::NoStrength);
    if strength && p.dimension != 2 {
        refuse(set("strength_model").or_else(|| set("cylindrical")), "strength with `cylindrical = true` in 1D: the radial form needs the axial deviator S_zz of plane strain as well as the hoop stress, which is not implemented in this version of sphc; strength runs in 2D (r, z) (docs/strength.md)".into());
    }
    if pr.gravity.is_some() {
        refuse(
            set("cmd/gravity"),
            format!("`gravity` with `cylindrical = true`: {why}"),
        );
    }
    if let Some(span) = set("cmd/symmetry/x") {
        refuse(Some(span), "`symmetry x` has no effect with `cylindrical = true`: the axis at x = 0 is already a boundary (the automatic `axis`), and the setup keeps x > 0 only".into());
    }
    for b in &pr.boundaries {
        if b.face.axis() == 0 && !b.face.is_max() {
            refuse(Some(b.span.clone()), format!("`boundary {}` with `cylindrical = true`: x = 0 is the axis, whose boundary is set automatically (§2.7)", b.face.name()));
        } else if b.face.axis() == 0 && matches!(b.kind, BoundaryKind::Periodic) {
            refuse(
                Some(b.span.clone()),
                "a periodic radius with `cylindrical = true`: x is the radius".into(),
            );
        }
    }
    for q in &pr.probes {
        if !matches!(q.at, crate::probes::ProbeAt::Moving(_)) {
            refuse(Some(q.span.clone()), format!("`probe {}` with `cylindrical = true`: a fixed or reg probe is an SPH sum, whose axisymmetric form is not implemented in this version of sphc (a moving probe is)", q.name));
        }
    }
}

/// The edge of the particles on a face: the extreme coordinate on `axis`
/// ± half a spacing (h / h_inp), so a lattice block is exactly bounded.
fn particle_edge(p: &Particles, axis: usize, side: Side, h_inp: f64) -> f64 {
    let mut best: Option<f64> = None;
    for i in 0..p.len() {
        // a zone's buffer (in the s.00 a restart reads) lies beyond its face
        let buffer = |c: &u8| *c == crate::particles::INFLOW || *c == crate::particles::OUTFLOW;
        if p.frozen.get(i).is_some_and(buffer) {
            continue;
        }
        let x = p.s.x[i][axis];
        let edge = match side {
            Side::Lo => x - 0.5 * p.s.h[i] / h_inp,
            Side::Hi => x + 0.5 * p.s.h[i] / h_inp,
        };
        let better = match (best, side) {
            (None, _) => true,
            (Some(e), Side::Lo) => edge < e,
            (Some(e), Side::Hi) => edge > e,
        };
        if better {
            best = Some(edge);
        }
    }
    best.unwrap_or(0.0)
}

/// The lattice spacing (h / h_inp) of the free particle nearest the plane
/// inside: the spacing a zone's buffer or a soft_reflect layer continues.
fn spacing_inside(
    p: &Particles,
    plane: &Reflect,
    h_inp: f64,
    b: &crate::problem::BoundarySpec,
) -> Result<f64, ConfigError> {
    let nearest = (0..p.len())
        .filter(|&i| p.frozen.get(i).is_none_or(|&c| c == crate::particles::FREE))
        .map(|i| (plane.distance(&p.s.x[i]), i))
        .filter(|d| d.0 >= 0.0)
        .min_by(|x, y| x.0.total_cmp(&y.0));
    match nearest {
        Some((_, i)) => Ok(p.s.h[i] / h_inp),
        None => Err(ConfigError::Unsupported {
            what: format!(
                "`boundary {} {}`: no particle lies inside the plane to fill its zone",
                b.face.name(),
                b.kind.name()
            ),
            span: b.span.clone(),
        }),
    }
}

/// The free particles inside `plane` nearest it: those within half a
/// lattice spacing of the nearest (the first layer), in index order.
fn first_layer(p: &Particles, plane: &Reflect, h_inp: f64) -> Vec<usize> {
    let free = |i: usize| p.frozen.get(i).is_none_or(|&c| c == crate::particles::FREE);
    let inside: Vec<(f64, usize)> = (0..p.len())
        .filter(|&i| free(i))
        .map(|i| (plane.distance(&p.s.x[i]), i))
        .filter(|d| d.0 >= 0.0)
        .collect();
    let Some(&(d0, i0)) = inside.iter().min_by(|x, y| x.0.total_cmp(&y.0)) else {
        return Vec::new();
    };
    let half = 0.5 * p.s.h[i0] / h_inp;
    inside
        .iter()
        .filter(|d| d.0 < d0 + half)
        .map(|d| d.1)
        .collect()
}

/// An explicit far field (`ambient_state`): the pressure from the EOS of
/// the region of the particle nearest the face, at the given density and
/// temperature.
fn far_from_deck(
    pr: &Problem,
    p: &Particles,
    plane: &Reflect,
    f: &crate::problem::FarSpec,
) -> Result<FarField, ConfigError> {
    let unsupported = |what: String| ConfigError::Unsupported {
        what,
        span: f.span.clone(),
    };
    let h_inp = pr.params.h_factor();
    let Some(&i) = first_layer(p, plane, h_inp).first() else {
        return Err(unsupported(
            "`ambient_state`: no particle lies inside its face to give the far field its material"
                .into(),
        ));
    };
    let region = &pr.regions[p.region[i] as usize];
    let th = region.eos.from_rho_t(f.density, f.temp, 0.0).map_err(|e| {
        unsupported(format!(
            "`ambient_state`: the EOS of region '{}' at {} g/cc and {} K: {e}",
            region.name, f.density, f.temp
        ))
    })?;
    Ok(FarField {
        p: th.p,
        v: Vec3::new(f.velocity[0], f.velocity[1], f.velocity[2]),
    })
}

/// Settle the default far field of every `ambient` face without an
/// `ambient_state`: the mean pressure and velocity of the first layer of
/// particles inside it (sequential sums in index order), from the
/// particles at t = 0 after initialisation (the driver's, or a restart's
/// s.00: the same numbers, so a restart continues with the same far field).
pub fn settle_ambient(b: &mut Boundaries, p: &Particles, h_inp: f64) {
    for k in b.kinds.iter_mut() {
        let Some(mut a) = k.ambient() else { continue };
        if a.far.is_some() {
            continue;
        }
        let plane = Reflect {
            axis: a.layer.axis,
            side: a.layer.side,
            pos: a.layer.pos,
        };
        let layer = first_layer(p, &plane, h_inp);
        let n = layer.len().max(1) as f64;
        let (mut ps, mut vs) = (0.0, Vec3::zeros());
        for &i in &layer {
            ps += p.p[i];
            vs += p.s.v[i];
        }
        a.far = Some(FarField {
            p: ps / n,
            v: vs / n,
        });
        *k = Arc::new(a);
    }
}

/// The relative mismatch allowed between a periodic pair's explicit
/// positions and its offset: both are deck numbers, so only rounding.
const PERIOD_TOL: f64 = 1e-9;

/// The boundaries of the run, in deck order, then the symmetry planes at 0
/// (reflect walls). A face's default position is the edge of the particles
/// (half a spacing beyond the outermost particle). A periodic pair is
/// anchored at its low face (explicit or default); its high face lies one
/// period (the low face's `per_offset`) above it.
pub fn boundaries(pr: &Problem, p: &Particles) -> Result<Boundaries, ConfigError> {
    let dim = pr.params.dimension as usize;
    let h_inp = pr.params.h_factor();
    let offset = |face: Face| {
        pr.per_offsets
            .iter()
            .find(|(f, _)| *f == face)
            .map(|(_, v)| *v)
    };
    let low_face = |axis: usize| {
        pr.boundaries
            .iter()
            .find(|b| b.face.axis() == axis && !b.face.is_max())
    };
    let mut kinds: Vec<Arc<dyn Kind>> = Vec::new();
    for b in &pr.boundaries {
        let a = b.face.axis();
        if a >= dim {
            continue;
        }
        let side = if b.face.is_max() { Side::Hi } else { Side::Lo };
        let edge = || particle_edge(p, a, side, h_inp);
        match b.kind {
            BoundaryKind::Reflect => {
                let pos = b.position.unwrap_or_else(edge);
                kinds.push(Arc::new(Reflect { axis: a, side, pos }));
            }
            BoundaryKind::Periodic => {
                // problem.rs checked: both faces periodic, offsets ±L, L > 0
                let off = offset(b.face).expect("checked: per_offset given");
                let lo = low_face(a).expect("checked: both faces periodic");
                let lo_pos = lo
                    .position
                    .unwrap_or_else(|| particle_edge(p, a, Side::Lo, h_inp));
                let pos = match side {
                    Side::Lo => lo_pos,
                    Side::Hi => {
                        let pos = lo_pos - off;
                        if let Some(given) = b.position {
                            if (given - pos).abs() > PERIOD_TOL * off.abs() {
                                return Err(ConfigError::Unsupported {
                                    what: format!(
                                        "`boundary {} periodic {given}` lies {} from the low face, but its per_offset says the period is {}: a periodic pair",
                                        b.face.name(),
                                        crate::params::fmt_num(given - lo_pos),
                                        crate::params::fmt_num(-off)
                                    ),
                                    span: b.span.clone(),
                                });
                            }
                        }
                        pos
                    }
                };
                kinds.push(Arc::new(Periodic {
                    axis: a,
                    side,
                    pos,
                    offset: off,
                }));
            }
            BoundaryKind::Fixed | BoundaryKind::Glued => {
                let edge = edge();
                let plane = Reflect {
                    axis: a,
                    side,
                    pos: edge,
                };
                let pos = match b.position {
                    Some(pos) => pos,
                    None => {
                        // the outermost whole spacings covering 4h
                        let nearest = (0..p.len())
                            .map(|i| (plane.distance(&p.s.x[i]), i))
                            .filter(|d| d.0 >= 0.0)
                            .min_by(|x, y| x.0.total_cmp(&y.0));
                        let dx = nearest.map_or(0.0, |(_, i)| p.s.h[i] / h_inp);
                        let depth = Inflow::depth_for(dx, h_inp);
                        match side {
                            Side::Lo => edge + depth,
                            Side::Hi => edge - depth,
                        }
                    }
                };
                kinds.push(Arc::new(WallLayer {
                    axis: a,
                    side,
                    edge,
                    pos,
                    glued: b.kind == BoundaryKind::Glued,
                }));
            }
            BoundaryKind::SoftReflect => {
                let pos = b.position.unwrap_or_else(edge);
                let dx = spacing_inside(p, &Reflect { axis: a, side, pos }, h_inp, b)?;
                kinds.push(Arc::new(SoftReflect {
                    axis: a,
                    side,
                    pos,
                    depth: SoftReflect::depth_for(dx, h_inp),
                }));
            }
            BoundaryKind::Ambient => {
                let pos = b.position.unwrap_or_else(edge);
                let plane = Reflect { axis: a, side, pos };
                let dx = spacing_inside(p, &plane, h_inp, b)?;
                let far = match &b.far {
                    Some(f) => Some(far_from_deck(pr, p, &plane, f)?),
                    None => None,
                };
                kinds.push(Arc::new(Ambient {
                    layer: SoftReflect {
                        axis: a,
                        side,
                        pos,
                        depth: SoftReflect::depth_for(dx, h_inp),
                    },
                    far,
                    spacing: dx,
                }));
            }
            BoundaryKind::Outflow | BoundaryKind::Inflow => {
                let pos = b.position.unwrap_or_else(edge);
                let dx = spacing_inside(p, &Reflect { axis: a, side, pos }, h_inp, b)?;
                let depth = Inflow::depth_for(dx, h_inp);
                if b.kind == BoundaryKind::Inflow {
                    kinds.push(Arc::new(Inflow {
                        axis: a,
                        side,
                        pos,
                        depth,
                    }));
                } else {
                    kinds.push(Arc::new(Outflow {
                        axis: a,
                        side,
                        pos,
                        depth,
                    }));
                }
            }
        }
    }
    if pr.params.cylindrical {
        // the automatic `axis` boundary of §2.7: mirror ghosts across x = 0
        kinds.push(Arc::new(Reflect {
            axis: 0,
            side: Side::Lo,
            pos: 0.0,
        }));
    }
    for (a, &on) in pr.symmetry.iter().enumerate() {
        let taken = pr
            .boundaries
            .iter()
            .any(|b| b.face.axis() == a && !b.face.is_max());
        if on && a < dim && !taken {
            kinds.push(Arc::new(Reflect {
                axis: a,
                side: Side::Lo,
                pos: 0.0,
            }));
        }
    }
    Ok(Boundaries::new(kinds))
}

/// The fixed description of the run.
pub fn spec_from_problem(
    pr: &Problem,
    p: &Particles,
    out_dir: &Path,
    screen: ScreenMode,
) -> Result<RunSpec, ConfigError> {
    check_supported(pr)?;
    let q = &pr.params;
    let dim = q.dimension as usize;
    let kernel = match q.kernel.as_str() {
        "table" => KernelChoice::table(dim),
        _ => KernelChoice::analytic(dim),
    }
    .map_err(|e| ConfigError::Kernel(e.to_string()))?;
    // eos_test evaluates the EOS at exactly the densities it was given (§3.6)
    let hydro = Hydro::new(&q.hydro, q.eos_test);
    let bounds = boundaries(pr, p)?;
    let strength = strength_from_problem(pr)?;
    let tensor = q.strength_form == "tensor";
    let physics = PhysicsConfig {
        geometry: if q.cylindrical {
            Geometry::Cylindrical(dim)
        } else {
            Geometry::Cartesian(dim)
        },
        kernel: kernel.clone(),
        continuity: hydro.continuity,
        strength: strength.clone().filter(|_| !tensor).map(|mut f| {
            // bonds through the symmetry planes and walls (docs/strength.md)
            f.mirrors = bounds.kinds.iter().map(|k| k.mirror_plane()).collect();
            f
        }),
        solid: strength.filter(|_| tensor).map(|f| {
            let mut sol =
                crate::physics::solid::Solid::from_strength(&f, q.cylindrical, f.quiet_decay);
            sol.plastic_rate = q.jc_rate == "plastic";
            sol
        }),
        boundaries: bounds,
        region_eos: pr.regions.iter().map(|r| r.eos.clone()).collect(),
        hydro,
        diffusion: Diffusion::new(q.hydro.av_g1, q.hydro.av_g2, q.hydro.av_cond),
        xsph: q.hydro.x_sph.then(|| Xsph {
            eps: q.hydro.eps_xsph,
            alt_pressure: q.hydro.alt_pressure_term,
            h_vary: q.hydro.h_vary,
            kernel: kernel.clone(),
        }),
        pressure_fix: PressureFix::new(
            q.hydro.pstab,
            q.hydro.p_offset,
            q.hydro.alt_pressure_term,
            q.h_factor(),
            &kernel,
        ),
        eos_only_quiet: !q.update_density,
        total_energy: q.total_energy,
        gravity: pr.gravity,
        h_cap: h_caps(pr, p),
    };
    let stepper = StepperConfig {
        err_tol: q.err_tol,
        error_control: q.error_control,
        // (at the default value, whether or not written: a restart's rs.par
        // lists every global, so "set" cannot be told from "default")
        max_cou_mult: if (physics.strength.is_some() || physics.solid.is_some())
            && q.max_cou_mult == crate::params::Params::default().max_cou_mult
        {
            // undamped elastic waves grow under the 2nd-order RK step beyond
            // about half the Courant step (measured: a translating elastic rod
            // gains energy at 1.4, none at 0.5); the manual's strength runs
            // use 0.5 (§4.2)
            STRENGTH_MAX_COU_MULT.min(q.max_cou_mult)
        } else {
            q.max_cou_mult
        },
        courant: q.courant,
        first_step: 0.1,
        // (the table's Choice has checked the name)
        integrator: crate::stepper::Integrator::from_name(&q.time_integrator).unwrap_or_default(),
    };
    let (max_steps, restart_dumps) = if q.eos_test {
        (1, 1)
    } else {
        (q.max_steps as u64, q.restart_dumps)
    };
    Ok(RunSpec {
        problem_title: q.problem_title.clone(),
        run_title: q.run_title.clone(),
        physics,
        stepper,
        max_time: q.max_time,
        max_steps,
        restart_dumps,
        plot_dumps: q.plot_dumps,
        hist_dumps: q.hist_dumps,
        region_names: pr.regions.iter().map(|r| r.name.clone()).collect(),
        out_dir: out_dir.to_path_buf(),
        screen,
        smooth_vars: q.smooth_vars as u32,
        debug: q.debug,
        debug_part: q.debug_part as u64,
        probes: probes(pr, p)?,
        division: division(pr, p)?,
        debris: debris_reference(pr, p)?,
        individual: (q.time_steps == "individual").then_some(Individual {
            levels: q.time_step_levels as u32,
            courant: q.time_step_courant,
        }),
        quiet: if q.eos_test {
            None
        } else if q.quiet_start {
            Some(crate::eos::Phase::Vaporizing.code())
        } else if q.quiet_start_solid {
            Some(crate::eos::Phase::Melting.code())
        } else {
            None
        },
        region_quiet: pr
            .regions
            .iter()
            .map(|r| r.params.no_quiet.is_none())
            .collect(),
        region_frozen: pr
            .regions
            .iter()
            .map(|r| {
                r.params
                    .frozen
                    .as_ref()
                    .map(|a| a.first().copied().unwrap_or(f64::INFINITY))
            })
            .collect(),
        region_drive: pr
            .regions
            .iter()
            .map(|r| {
                r.params
                    .frozen_velocity
                    .as_ref()
                    .and_then(|l| drive_table(l, dim, r.params.frozen.as_deref()).ok())
                    .unwrap_or_default()
            })
            .collect(),
    })
}

/// The table of `frozen_velocity` (§2.10) as (T, V) pairs, or why it is
/// not one: groups of 1 + dim numbers, times ≥ 0 and increasing, the
/// region frozen (`frozen`, given as its list) and every time before its
/// defrost time.
pub fn drive_table(
    list: &[f64],
    dim: usize,
    frozen: Option<&[f64]>,
) -> Result<Vec<(f64, crate::particles::Vec3)>, String> {
    let Some(frozen) = frozen else {
        return Err(
            "has no effect: it drives a frozen region, and the region is not `frozen`".into(),
        );
    };
    let group = 1 + dim;
    if !list.len().is_multiple_of(group) {
        return Err(format!(
            "{} numbers, expected groups of {group} (a time and {dim} velocity component{})",
            list.len(),
            if dim > 1 { "s" } else { "" }
        ));
    }
    let defrost = frozen.first().copied().unwrap_or(f64::INFINITY);
    let mut out: Vec<(f64, crate::particles::Vec3)> = Vec::new();
    for g in list.chunks(group) {
        let t = g[0];
        if !(t >= 0.0 && t.is_finite()) {
            return Err(format!("time {t} must be >= 0"));
        }
        if let Some((prev, _)) = out.last() {
            if t <= *prev {
                return Err(format!("time {t} after {prev}: the times must increase"));
            }
        }
        if t >= defrost {
            return Err(format!(
                "time {t} has no effect: the region defrosts at {defrost}"
            ));
        }
        let mut v = crate::particles::Vec3::zeros();
        for k in 0..dim {
            v[k] = g[1 + k];
        }
        out.push((t, v));
    }
    Ok(out)
}

/// The run's particle division (§2.9), with the room the deck leaves for
/// it: `nparticles` must exceed the particles the setup makes (`p`, s.00 on
/// a restart).
fn division(pr: &Problem, p: &Particles) -> Result<Option<crate::division::Division>, ConfigError> {
    let q = &pr.params;
    if !q.particle_division {
        return Ok(None);
    }
    let capacity = q.nparticles.max(0) as usize;
    if capacity <= p.len() {
        let span = pr
            .spans
            .get("nparticles")
            .or_else(|| pr.spans.get("particle_division"))
            .cloned()
            .unwrap_or_else(Span::builtin);
        return Err(ConfigError::Refused(vec![(
            span,
            format!(
                "`particle_division` needs room for the new particles: nparticles = {} but the setup makes {}; give nparticles as the capacity, larger than {} (§2.9: \"Room for the extra particles must be allowed for in the choice of nparticles\"), and dx so that the setup does not fill it",
                q.nparticles,
                p.len(),
                p.len()
            ),
        )]));
    }
    Ok(Some(crate::division::Division {
        dim: q.dimension as usize,
        max_divides: q.max_divides as u8,
        divide_mult: q.divide_mult,
        capacity,
        seed: q.seed,
    }))
}

/// Particle division (§2.9): its options without the switch, and the
/// switch where division could not act or could not be followed.
fn division_without_effect(pr: &Problem) -> Vec<(String, Option<Span>)> {
    let p = &pr.params;
    let set = |name: &str| pr.spans.get(name).cloned();
    let d = crate::params::Params::default();
    let mut out = Vec::new();
    if !p.particle_division {
        // (at the default value, whether or not written: rs.par lists every global)
        for (name, changed) in [
            // 0 was the off value of earlier versions (their .par files list it)
            (
                "max_divides",
                p.max_divides != d.max_divides && p.max_divides != 0,
            ),
            ("divide_mult", p.divide_mult != d.divide_mult),
        ] {
            if changed {
                out.push((format!("`{name}` has no effect: it is read only by particle division (§2.9), which is off (`particle_division = true` turns it on)"), set(name)));
            }
        }
        return out;
    }
    if p.max_divides == 0 {
        out.push((
            "`max_divides = 0`: with particle division on, no particle could divide; give 1 or more (default 4)".to_string(),
            set("max_divides"),
        ));
    }
    let mut why = |what: &str| {
        out.push((
            format!("`particle_division`: {what}"),
            set("particle_division"),
        ))
    };
    if !p.hydro.h_vary {
        why("has no effect with h_vary = false: a particle divides when its smoothing length grows (§2.9)");
    }
    let strength = p.strength_model != "no_strength"
        || pr.regions.iter().any(|r| {
            r.params
                .strength_model
                .as_deref()
                .is_some_and(|m| m != "no_strength")
        });
    if strength {
        why("is not implemented with strength: the bonds of a dividing particle would have to be shared among its children (issue 13)");
    }
    if p.cylindrical {
        why("is not implemented with `cylindrical = true`: the children of a ring would have to keep its mass per radian as well as its total (docs/physics.md)");
    }
    if let Some(r) = pr.regions.iter().find(|r| r.params.h_max_mult.is_some()) {
        why(&format!("cannot be used with `h_max_mult` (region '{}'): the bound stops the growth of h that triggers division; use one or the other", r.name));
    }
    out
}

/// Each particle's largest h, by pnum − 1: its region's `h_max_mult`
/// times its h in the initial particles `p` (s.00 on a restart);
/// infinite where its region sets none; empty when no region does.
fn h_caps(pr: &Problem, p: &Particles) -> Vec<f64> {
    if pr.regions.iter().all(|r| r.params.h_max_mult.is_none()) {
        return Vec::new();
    }
    let n = p.pnum.iter().copied().max().unwrap_or(0) as usize;
    let mut cap = vec![f64::INFINITY; n];
    for i in 0..p.len() {
        if let Some(k) = pr.regions[p.region[i] as usize].params.h_max_mult {
            cap[p.pnum[i] as usize - 1] = k * p.s.h[i];
        }
    }
    cap
}

/// The probes of the run (§2.8): a moving probe follows the particle
/// nearest its point in the initial particles `p` (a restart passes s.00).
fn probes(pr: &Problem, p: &Particles) -> Result<Vec<crate::probes::Probe>, ConfigError> {
    use crate::probes::{nearest, Probe, ProbeAt};
    pr.probes
        .iter()
        .map(|q| {
            let name = q.name.clone();
            Ok(match &q.at {
                ProbeAt::Fixed(x) => Probe::Fixed { name, x: *x },
                ProbeAt::Moving(x) => {
                    let i = nearest(p, x).ok_or_else(|| ConfigError::Unsupported {
                        what: format!("`probe {name} moving` in a run without particles"),
                        span: q.span.clone(),
                    })?;
                    Probe::Moving {
                        name,
                        pnum: p.pnum[i],
                    }
                }
                ProbeAt::Reg(r) => Probe::Reg {
                    name,
                    // check_supported: the region exists
                    region: pr.regions.iter().position(|g| &g.name == r).unwrap_or(0) as u32,
                },
            })
        })
        .collect()
}

/// The restart-dump columns a run writes (§2.2 groups as the deck asks).
pub fn dump_options(pr: &Problem, spec: &RunSpec) -> DumpOptions {
    let q = &pr.params;
    DumpOptions {
        dim: spec.physics.dim(),
        dump_eos: q.dump_eos,
        dump_accel: q.dump_accel,
        dump_rad: q.dump_rad,
        plot: false,
        plot_extra: pr.plot_vars.clone(),
    }
}

/// Does any region carry a strength model (a run with bonds)?
fn has_strength(pr: &Problem) -> bool {
    use crate::physics::strength::Model;
    let none = |name: &str| {
        Model::from_name(name, pr.params.hsr_mult).unwrap_or(Model::NoStrength) == Model::NoStrength
    };
    !none(&pr.params.strength_model) || pr.regions.iter().any(|r| !none(&region_model(pr, r)))
}

/// A region's strength model as the run uses it: its own `strength_model`,
/// else the global one.
fn region_model(pr: &Problem, r: &crate::problem::Region) -> String {
    r.params
        .strength_model
        .clone()
        .unwrap_or_else(|| pr.params.strength_model.clone())
}

/// `strength_form = tensor` without strength, or with an option of the
/// bonds' VSP form that the tensor form does not implement (each with
/// where it was set; docs/strength.md, "The tensor form").
fn tensor_form_conflicts(pr: &Problem) -> Vec<(String, Option<Span>)> {
    let p = &pr.params;
    if p.strength_form != "tensor" {
        return Vec::new();
    }
    let set = |name: &str| pr.spans.get(name).cloned();
    let mut out = Vec::new();
    if !has_strength(pr) {
        out.push((
            "`strength_form = tensor` has no effect: it is how the strength laws act, and no region has a `strength_model`".to_string(),
            set("strength_form"),
        ));
    }
    let conflict = |name: &str, what: &str| {
        format!("`{name}` with `strength_form = tensor`: {what} is a property of the bonds (`strength_form = bonds`), which the tensor form does not have in this version of sphc")
    };
    let globals = [
        (
            "fracture",
            p.fracture,
            "fracture by bond elongation (§3.11)",
        ),
        (
            "yield_ensemble",
            p.yield_ensemble,
            "the bonds' particle-level yield",
        ),
        (
            "slip_regions",
            p.slip_regions != 0.0,
            "the tension multiplier between regions (§3.7)",
        ),
    ];
    for (name, on, what) in globals {
        if on {
            out.push((
                conflict(name, what),
                set(name).or_else(|| set("strength_form")),
            ));
        }
    }
    for r in &pr.regions {
        let at = |param: &str| set(&format!("region/{}/{param}", r.name));
        let region = [
            (
                "fracture",
                r.params.fracture == Some(true),
                "fracture by bond elongation (§3.11)",
            ),
            (
                "weibull",
                at("weibull").is_some(),
                "the Weibull flaws of the bonds' fracture (§3.12)",
            ),
            (
                "weibull2",
                at("weibull2").is_some(),
                "the Weibull flaws of the bonds' yield (§3.12)",
            ),
            (
                "slip",
                at("slip").is_some(),
                "the tension multiplier between regions (§3.7)",
            ),
        ];
        for (name, on, what) in region {
            if on {
                out.push((
                    conflict(name, what),
                    at(name).or_else(|| set("strength_form")),
                ));
            }
        }
    }
    out
}

/// Strength options set in the deck that no strength law of the run reads
/// (each with where it was set): errors, as every option without effect is.
fn strength_options_without_effect(pr: &Problem) -> Vec<(String, Option<Span>)> {
    use crate::physics::strength::Model;
    let p = &pr.params;
    let set = |name: &str| pr.spans.get(name).cloned();
    let model = |name: &str| Model::from_name(name, p.hsr_mult).unwrap_or(Model::NoStrength);
    let global = model(&p.strength_model);
    let models: Vec<Model> = pr
        .regions
        .iter()
        .map(|r| model(&region_model(pr, r)))
        .collect();
    let mut out = Vec::new();
    let any = |f: &dyn Fn(Model) -> bool| f(global) || models.iter().any(|&m| f(m));
    if p.hsr_mult != 1.0 && !any(&|m| matches!(m, Model::HighStrRate(_))) {
        out.push((
            "`hsr_mult` has no effect: it is read only by `strength_model high_str_rate`, which no region uses".to_string(),
            set("hsr_mult"),
        ));
    }
    if p.slip_regions != 0.0 && global == Model::NoStrength {
        out.push((
            "`slip_regions` has no effect: it scales the tension between regions, which carry strength only with a global `strength_model` (§3.7)".to_string(),
            set("slip_regions"),
        ));
    }
    if !p.quiet_decay && !any(&|m| m.yields()) {
        out.push((
            "`quiet_decay` has no effect: the quiet-start correction decays only in a strength run with a yielding law (§2.6), and no region has one".to_string(),
            set("quiet_decay"),
        ));
    }
    if p.jc_rate != "total" {
        let rated = pr
            .regions
            .iter()
            .zip(&models)
            .any(|(r, &m)| (m.yields() || global.yields()) && r.params.strain_rate.is_some());
        if p.strength_form != "tensor" {
            out.push((
                format!("`jc_rate = {}` has no effect: it is the strain rate of the tensor form's von Mises return (`strength_form = tensor`); the bonds take the rate of each pair (§3.9)", p.jc_rate),
                set("jc_rate"),
            ));
        } else if !rated {
            out.push((
                format!("`jc_rate = {}` has no effect: it chooses the rate of the `strain_rate` factor (§3.9), and no region with a yielding strength law sets `strain_rate`", p.jc_rate),
                set("jc_rate"),
            ));
        }
    }
    if p.yield_ensemble && !any(&|m| m.yields()) {
        out.push((
            "`yield_ensemble` has no effect: it is the yield rule of the bonds of a yielding strength law, and no region has one".to_string(),
            set("yield_ensemble"),
        ));
    }
    if p.fracture && !any(&|m| m != Model::NoStrength) {
        out.push((
            "`fracture` has no effect: it breaks the bonds of a strength model (\"Strength must be enabled for the fracture model to work\", §3.11), and no region has one: set `strength_model`".to_string(),
            set("fracture"),
        ));
    }
    for (r, &m) in pr.regions.iter().zip(&models) {
        let at = |param: &str| set(&format!("region/{}/{param}", r.name));
        let no_effect = |param: &str, why: &str| {
            (
                format!(
                    "`{param}` (region '{}') has no effect: it is read only by {why}",
                    r.name
                ),
                at(param),
            )
        };
        if at("slip").is_some() && global == Model::NoStrength {
            out.push(no_effect(
                "slip",
                "the strength between regions (a global `strength_model`, §3.7), which this deck does not set",
            ));
        }
        if at("jc_params").is_some() && m != Model::JohnsonCook && global != Model::JohnsonCook {
            out.push(no_effect(
                "jc_params",
                "the Johnson–Cook strength model (`strength_model johnson_cook`), which this region does not use",
            ));
        }
        if r.params.fracture == Some(true) && m == Model::NoStrength {
            out.push(no_effect(
                "fracture",
                "the bonds of a strength model (§3.11 \"Strength must be enabled\"), and this region has none",
            ));
        }
        let fractures = r.params.fracture.unwrap_or(p.fracture);
        if at("weibull").is_some() && !(fractures && m != Model::NoStrength) {
            out.push(no_effect(
                "weibull",
                "fracture (it scales the fracture strain Em, §3.12), which this region does not use: set `fracture = true`",
            ));
        }
        if at("weibull2").is_some() && !m.yields() {
            out.push(no_effect(
                "weibull2",
                "a yielding strength model (it scales Sy and St, §3.12), which this region does not use",
            ));
        }
        if at("weibull").is_some() && at("weibull2").is_some() {
            out.push((
                format!("`weibull` and `weibull2` (region '{}'): a particle has one flaw factor; choose one of the two models (§3.12)", r.name),
                at("weibull2"),
            ));
        }
        for param in ["weibull", "weibull2"] {
            let v = if param == "weibull" {
                &r.params.weibull
            } else {
                &r.params.weibull2
            };
            if let Some(shape) = v.as_ref().and_then(|a| a.get(1)) {
                if *shape <= 0.0 {
                    out.push((
                        format!(
                            "`{param}` (region '{}'): the shape must be positive, found {shape}",
                            r.name
                        ),
                        at(param),
                    ));
                }
            }
        }
        for param in ["strain_rate", "temp_soft"] {
            if at(param).is_some() && !m.yields() && !global.yields() {
                out.push(no_effect(
                    param,
                    "a yielding strength model (elas_perf_plas ... johnson_cook), which this region does not use",
                ));
            }
        }
    }
    out
}

/// The strength family of the problem (None: no strength anywhere).
fn strength_from_problem(pr: &Problem) -> Result<Option<crate::physics::Strength>, ConfigError> {
    use crate::physics::strength::{Calibration, FlowLaw, JcParams, Model, PairLaw, Strength};
    let p = &pr.params;
    let model = |name: &str| Model::from_name(name, p.hsr_mult).unwrap_or(Model::NoStrength);
    let global = model(&p.strength_model);
    let nr = pr.regions.len();
    let models: Vec<Model> = pr
        .regions
        .iter()
        .map(|r| model(&region_model(pr, r)))
        .collect();
    if global == Model::NoStrength && models.iter().all(|&m| m == Model::NoStrength) {
        return Ok(None);
    }
    let unsupported = |what: String, span: Span| ConfigError::Unsupported { what, span };
    // each region's constants
    let mut own: Vec<(f64, FlowLaw, Option<f64>)> = Vec::with_capacity(nr);
    for (r, &m) in pr.regions.iter().zip(&models) {
        let mat = pr.materials.get(r.material);
        let span = |param: &str| {
            pr.spans
                .get(&format!("region/{}/{param}", r.name))
                .cloned()
                .unwrap_or_else(|| r.span.clone())
        };
        let g = if mat.ey > 0.0 && mat.pr > -1.0 && mat.pr < 0.5 {
            mat.ey / (2.0 * (1.0 + mat.pr))
        } else {
            0.0
        };
        let needs = m != Model::NoStrength || global != Model::NoStrength;
        if needs && g <= 0.0 {
            return Err(unsupported(
                format!(
                    "strength in region '{}' with material '{}', which has no Young's modulus and Poisson's ratio (ey = {:e}, pr = {}): set them with set_material, or `strength_model no_strength` for the region;",
                    r.name, mat.name, mat.ey, mat.pr
                ),
                r.span.clone(),
            ));
        }
        let jc = match &r.params.jc_params {
            None => None,
            Some(args) => Some(JcParams::from_args(args, mat.sy, mat.st, mat.em, mat.ey).ok_or_else(|| {
                unsupported(
                    format!("`jc_params` with {} numbers (region '{}'): give `jc_params n` or `jc_params A B n`; ", args.len(), r.name),
                    span("jc_params"),
                )
            })?),
        };
        if m == Model::JohnsonCook && jc.is_none() {
            return Err(unsupported(
                format!("`strength_model johnson_cook` without `jc_params` (region '{}'): the Johnson–Cook model needs `jc_params [A B] n`;", r.name),
                span("strength_model"),
            ));
        }
        let opt = |v: &Option<Vec<f64>>, default: f64| {
            v.as_ref().map(|a| a.first().copied().unwrap_or(default))
        };
        own.push((
            g,
            FlowLaw {
                model: m,
                sy: mat.sy,
                st: mat.st,
                em: mat.em,
                ey: mat.ey,
                jc,
                c: opt(&r.params.strain_rate, 0.06),
                m: opt(&r.params.temp_soft, 1.0),
                tmelt: mat.tmelt,
            },
            r.params.slip,
        ));
    }
    let mean = |a: f64, b: f64| 0.5 * (a + b);
    let mean_opt = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(x), Some(y)) => Some(mean(x, y)),
        (x, None) => x,
        (None, y) => y,
    };
    let mut laws = vec![None; nr * nr];
    let mut g_max = vec![0.0_f64; nr];
    for a in 0..nr {
        for b in 0..nr {
            let (ga, fa, sa) = own[a];
            let (gb, fb, sb) = own[b];
            let law = if a == b {
                (fa.model != Model::NoStrength).then_some(PairLaw {
                    g: ga,
                    flow: fa,
                    tension: 1.0,
                })
            } else if global == Model::NoStrength {
                None
            } else {
                let jc = match (fa.jc, fb.jc) {
                    (Some(x), Some(y)) => Some(JcParams {
                        a: mean(x.a, y.a),
                        b: mean(x.b, y.b),
                        n: mean(x.n, y.n),
                    }),
                    (x, None) => x,
                    (None, y) => y,
                };
                if global == Model::JohnsonCook && jc.is_none() {
                    return Err(unsupported(
                        format!("the global `strength_model johnson_cook` acts between regions '{}' and '{}', neither of which gives `jc_params`;", pr.regions[a].name, pr.regions[b].name),
                        pr.spans.get("strength_model").cloned().unwrap_or_else(Span::builtin),
                    ));
                }
                Some(PairLaw {
                    g: mean(ga, gb),
                    flow: FlowLaw {
                        model: global,
                        sy: mean(fa.sy, fb.sy),
                        st: mean(fa.st, fb.st),
                        em: mean(fa.em, fb.em),
                        ey: mean(fa.ey, fb.ey),
                        jc,
                        c: mean_opt(fa.c, fb.c),
                        m: mean_opt(fa.m, fb.m),
                        tmelt: mean(fa.tmelt, fb.tmelt),
                    },
                    tension: mean_opt(sa, sb).unwrap_or(p.slip_regions),
                })
            };
            if let Some(l) = &law {
                g_max[a] = g_max[a].max(l.g);
            }
            laws[a * nr + b] = law;
        }
    }
    let flat: Vec<&PairLaw> = laws.iter().flatten().collect();
    // fracture (§3.11): within a region its switch, else the global one;
    // between regions the global one (with the slip multiplier of the law)
    let region_frac: Vec<bool> = pr
        .regions
        .iter()
        .map(|r| r.params.fracture.unwrap_or(p.fracture))
        .collect();
    let mut fracture = vec![false; nr * nr];
    for a in 0..nr {
        for b in 0..nr {
            let on = if a == b { region_frac[a] } else { p.fracture };
            fracture[a * nr + b] = on && laws[a * nr + b].is_some();
        }
    }
    for (a, r) in pr.regions.iter().enumerate() {
        let em = own[a].1.em;
        if fracture[a * nr + a] && !(em > 0.0 && em.is_finite()) {
            return Err(unsupported(
                format!("fracture in region '{}' with material '{}', whose maximum elongation em is {em}: fracture needs em > 0 (set it with set_material);", r.name, pr.materials.get(r.material).name),
                pr.spans.get(&format!("region/{}/fracture", r.name)).or_else(|| pr.spans.get("fracture")).cloned().unwrap_or_else(|| r.span.clone()),
            ));
        }
    }
    if !fracture.iter().any(|&f| f) {
        fracture.clear();
    }
    // Weibull flaws (§3.12)
    let mut flaws: Vec<Option<crate::physics::strength::Weibull>> = pr
        .regions
        .iter()
        .map(|r| {
            use crate::physics::strength::{FlawKind, Weibull};
            match (&r.params.weibull, &r.params.weibull2) {
                (Some(a), _) => Some(Weibull::from_args(FlawKind::Strain, a)),
                (None, Some(a)) => Some(Weibull::from_args(FlawKind::Strength, a)),
                _ => None,
            }
        })
        .collect();
    if flaws.iter().all(|w| w.is_none()) {
        flaws.clear();
    }
    Ok(Some(Strength {
        fracture,
        flaws,
        seed: p.seed,
        dim: p.dimension as usize,
        cal: Calibration::of(p.dimension as usize),
        n_regions: nr,
        plastic: flat.iter().any(|l| l.flow.model.yields()),
        quiet_decay: p.quiet_decay && flat.iter().any(|l| l.flow.model.yields()),
        rate_on: flat
            .iter()
            .any(|l| l.flow.model.yields() && l.flow.c.is_some()),
        temp_on: flat
            .iter()
            .any(|l| l.flow.model.yields() && l.flow.m.is_some()),
        laws,
        g_max,
        mirrors: Vec::new(),
        ensemble: p.yield_ensemble,
    }))
}
