//! The validated problem: the meaning of every statement of a deck.
//!
//! Manual §2.7 (symmetry, boundaries, per_offset), §3.2 (set_material,
//! add_material), §3.3–3.4 (regions: material, eos and their options,
//! set_jwl), §3.6 (eos_test, vary_density, vary_temp), §4 (decks: set_region
//! blocks, then begin_region builds).
//!
//! [`build_problem`] turns a [`Deck`] into an immutable [`Problem`] or the
//! first semantic error, with file:line:column. Nothing is clamped or
//! ignored: every out-of-range value, duplicate, unknown name or missing
//! requirement is an error. The one soft case, a region that is defined but
//! never built, is a warning.
//!
//! Inside one `begin_region` body the settings (`origin`, `part_mult`, ...)
//! apply to every `do_*` of that body, whatever their order (the §4 decks
//! write `do_block 0.4` before `origin -0.4`); each setting may appear once.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::eos::{Eos, EosInput, EosKind, EosSettings};
use crate::materials::{Material, MaterialTable, MATERIAL_FIELDS, MAX_ADDED};
use crate::params::{
    canonical, command_names, did_you_mean, Bound, Kind, ParamSpec, ParamValue, Params,
    RegionParams, REGION_PARAMS,
};
use crate::particles::Vec3;
use crate::script::{Arg, Block, BlockKind, Context, Deck, Item, Span, Stmt, Value};

pub use crate::eos::make_eos;
pub use crate::materials::builtin;

/// A face of the box: axis and side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Face {
    Xmin,
    Xmax,
    Ymin,
    Ymax,
    Zmin,
    Zmax,
}

impl Face {
    pub const NAMES: &'static [&'static str] = &["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"];
    const ALL: [Face; 6] = [
        Face::Xmin,
        Face::Xmax,
        Face::Ymin,
        Face::Ymax,
        Face::Zmin,
        Face::Zmax,
    ];
    pub fn axis(self) -> usize {
        self as usize / 2
    }
    pub fn is_max(self) -> bool {
        self as usize % 2 == 1
    }
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
    fn parse(s: &str) -> Option<Face> {
        Self::NAMES
            .iter()
            .position(|n| *n == s)
            .map(|i| Self::ALL[i])
    }
}

/// Boundary types of §2.7.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BoundaryKind {
    Reflect,
    SoftReflect,
    Fixed,
    Glued,
    Ambient,
    Inflow,
    Outflow,
    Periodic,
}

impl BoundaryKind {
    pub const NAMES: &'static [&'static str] = &[
        "reflect",
        "soft_reflect",
        "fixed",
        "glued",
        "ambient",
        "inflow",
        "outflow",
        "periodic",
    ];
    const ALL: [BoundaryKind; 8] = [
        BoundaryKind::Reflect,
        BoundaryKind::SoftReflect,
        BoundaryKind::Fixed,
        BoundaryKind::Glued,
        BoundaryKind::Ambient,
        BoundaryKind::Inflow,
        BoundaryKind::Outflow,
        BoundaryKind::Periodic,
    ];
    pub fn name(self) -> &'static str {
        Self::NAMES[Self::ALL.iter().position(|k| *k == self).expect("listed")]
    }
    fn parse(s: &str) -> Option<BoundaryKind> {
        Self::NAMES
            .iter()
            .position(|n| *n == s)
            .map(|i| Self::ALL[i])
    }
}

/// `boundary FACE TYPE [POSITION]`.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundarySpec {
    pub face: Face,
    pub kind: BoundaryKind,
    /// None: the edge of the setup (extreme particle coordinate ± half a spacing).
    pub position: Option<f64>,
    /// `ambient_state FACE ...` of an `ambient` face; None: the state of
    /// the particles next to the face at t = 0.
    pub far: Option<FarSpec>,
    pub span: Span,
}

/// `ambient_state FACE DENSITY TEMP [VX [VY [VZ]]]`: the far-field state of
/// an ambient face (the pressure from the EOS of the region next to it).
#[derive(Debug, Clone, PartialEq)]
pub struct FarSpec {
    /// g/cm³.
    pub density: f64,
    /// K.
    pub temp: f64,
    /// cm/s, one component per dimension given (the rest 0).
    pub velocity: [f64; 3],
    pub span: Span,
}

/// `set_units QUANTITY LABEL FACTOR`.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitSpec {
    pub quantity: String,
    pub label: String,
    pub factor: f64,
}

/// One region, resolved against the material table.
#[derive(Debug, Clone)]
pub struct Region {
    pub name: String,
    pub params: RegionParams,
    /// Index into `Problem::materials`.
    pub material: usize,
    pub eos: Arc<dyn Eos>,
    /// The row of `eos::EOS_KINDS` its `eos` names.
    pub eos_kind: &'static EosKind,
    /// The EOS options the region sets (`gamma`, `pmin`, ...: the rows the
    /// EOS files declare), checked and by name.
    pub eos_settings: EosSettings,
    /// Initial density, g/cc (density, else rho_0·(1 − porosity) with a
    /// porous EOS, else rho_0).
    pub density: f64,
    /// Initial temperature, K.
    pub temp: f64,
    /// Initial velocity, cm/s.
    pub velocity: Vec3,
    /// Where its `set_region` stands.
    pub span: Span,
}

/// Geometry of one `do_*` command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Lengths per axis (components beyond the dimension are 0).
    Block {
        len: Vec3,
    },
    Sphere {
        r: f64,
    },
    /// Axis along the last active axis.
    Cylinder {
        r: f64,
        len: f64,
    },
    Shell {
        r_in: f64,
        r_out: f64,
    },
}

/// Where a shape stands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Placement {
    /// Lower corner of a block, base centre of a cylinder, centre of a sphere or shell.
    Origin(Vec3),
    Center(Vec3),
}

/// One `do_*` of a `begin_region` body with the body's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Build {
    pub region: usize,
    pub shape: Shape,
    pub placement: Placement,
    pub offset: Vec3,
    pub part_mult: f64,
    pub spacing: Option<f64>,
    pub n: Option<i64>,
    pub perturb: Option<f64>,
    pub seed: Option<i64>,
    pub velocity: Option<Vec3>,
    pub span: Span,
}

/// The whole validated problem.
#[derive(Debug, Clone)]
pub struct Problem {
    pub params: Params,
    pub materials: MaterialTable,
    pub regions: Vec<Region>,
    pub builds: Vec<Build>,
    pub symmetry: [bool; 3],
    pub boundaries: Vec<BoundarySpec>,
    pub per_offsets: Vec<(Face, f64)>,
    pub units: Vec<UnitSpec>,
    pub plot_vars: Vec<String>,
    pub jwl: Option<[f64; 5]>,
    pub print_eos_table: bool,
    /// The data probes (§2.8), in deck order.
    pub probes: Vec<crate::probes::ProbeSpec>,
    /// External gravity (§3.15), `gravity ...`.
    pub gravity: Option<crate::physics::gravity::Gravity>,
    /// `debris_cloud TARGET` (§4.4): the target region's name and where
    /// the command stands.
    pub debris: Option<(String, Span)>,
    /// Where each parameter was set: `name` for globals, `region/NAME/param` for regions.
    pub spans: BTreeMap<String, Span>,
    pub warnings: Vec<ProblemWarning>,
}

/// A questionable but legal deck.
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemWarning {
    pub span: Span,
    pub message: String,
}

impl std::fmt::Display for ProblemWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: warning: {}", self.span, self.message)
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProblemErrorKind {
    #[error("{0}")]
    Param(#[from] crate::params::ParamError),
    #[error("unknown {what} `{name}`{hint}")]
    Unknown {
        what: &'static str,
        name: String,
        hint: String,
    },
    #[error("`{name}` is set twice (first at {first})")]
    Duplicate { name: String, first: Span },
    #[error("{what} \"{name}\" is defined twice (first at {first})")]
    DuplicateBlock {
        what: &'static str,
        name: String,
        first: Span,
    },
    #[error("begin_region \"{name}\": no set_region defines this region{hint}")]
    UndefinedRegion { name: String, hint: String },
    #[error("region \"{region}\" needs `{what}`")]
    Missing { region: String, what: String },
    #[error("region \"{region}\": {msg}")]
    Eos { region: String, msg: String },
    #[error("{0}")]
    Invalid(String),
}

/// A semantic error in a deck, at file:line:column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{span}: {kind}")]
pub struct ProblemError {
    pub span: Span,
    pub kind: ProblemErrorKind,
}

fn err<T>(span: &Span, kind: ProblemErrorKind) -> Result<T, ProblemError> {
    Err(ProblemError {
        span: span.clone(),
        kind,
    })
}

fn invalid<T>(span: &Span, msg: impl Into<String>) -> Result<T, ProblemError> {
    err(span, ProblemErrorKind::Invalid(msg.into()))
}

/// Remembers where each name was first set in one scope.
#[derive(Default)]
struct Seen(BTreeMap<String, Span>);

impl Seen {
    fn first(&mut self, name: &str, span: &Span) -> Result<(), ProblemError> {
        if let Some(first) = self.0.get(name) {
            return err(
                span,
                ProblemErrorKind::Duplicate {
                    name: name.into(),
                    first: first.clone(),
                },
            );
        }
        self.0.insert(name.into(), span.clone());
        Ok(())
    }
}

fn word(stmt: &Stmt, i: usize, what: &str) -> Result<String, ProblemError> {
    match stmt.args.get(i).map(|a| &a.value) {
        Some(Value::Ident(s)) | Some(Value::Str(s)) => Ok(s.clone()),
        Some(v) => invalid(
            &stmt.args[i].span,
            format!("`{}` expects {what}, got {v}", stmt.name),
        ),
        None => invalid(
            &stmt.span,
            format!("`{}` expects {what} as argument {}", stmt.name, i + 1),
        ),
    }
}

fn number(stmt: &Stmt, i: usize, what: &str) -> Result<f64, ProblemError> {
    match stmt.args.get(i).map(|a| &a.value) {
        Some(Value::Num(x)) => Ok(*x),
        Some(v) => invalid(
            &stmt.args[i].span,
            format!("`{}` expects {what} (a number), got {v}", stmt.name),
        ),
        None => invalid(
            &stmt.span,
            format!("`{}` expects {what} as argument {}", stmt.name, i + 1),
        ),
    }
}

fn arg_count(stmt: &Stmt, min: usize, max: usize, syntax: &str) -> Result<(), ProblemError> {
    let n = stmt.args.len();
    if n < min || n > max {
        return invalid(
            &stmt.span,
            format!("wrong number of arguments ({n}) for `{syntax}`"),
        );
    }
    Ok(())
}

fn axis_of(stmt: &Stmt, dim: usize) -> Result<usize, ProblemError> {
    let a = word(stmt, 0, "an axis x, y or z")?;
    let ax = match a.as_str() {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        _ => {
            return invalid(
                &stmt.args[0].span,
                format!("`{}`: `{a}` is not an axis (x, y or z)", stmt.name),
            )
        }
    };
    if ax >= dim {
        return invalid(
            &stmt.args[0].span,
            format!("`{}` {a}: axis beyond dimension {dim}", stmt.name),
        );
    }
    Ok(ax)
}

fn face_of(stmt: &Stmt, dim: usize) -> Result<Face, ProblemError> {
    let s = word(stmt, 0, "a face")?;
    let Some(f) = Face::parse(&s) else {
        let hint = did_you_mean(&s, Face::NAMES);
        return err(
            &stmt.args[0].span,
            ProblemErrorKind::Unknown {
                what: "face",
                name: s,
                hint,
            },
        );
    };
    if f.axis() >= dim {
        return invalid(
            &stmt.args[0].span,
            format!("face {s} is beyond dimension {dim}"),
        );
    }
    Ok(f)
}

/// One `set_region` block as read: name, region parameters, span, where
/// each parameter was set, and its EOS-option statements (checked against
/// the region's own EOS in `resolve_region`).
type RegionDraft = (
    String,
    RegionParams,
    Span,
    BTreeMap<String, Span>,
    Vec<Stmt>,
);

/// Everything collected from the deck before regions are resolved.
#[derive(Default)]
struct Draft {
    pr: Params,
    seen: Seen,
    spans: BTreeMap<String, Span>,
    commands: Vec<Stmt>,
    regions: Vec<RegionDraft>,
    blocks: Vec<Block>,
}

/// Validate a deck.
pub fn build_problem(deck: &Deck) -> Result<Problem, ProblemError> {
    let mut d = Draft::default();
    let mut mats = builtin();
    let mut mat_seen: BTreeMap<String, Span> = BTreeMap::new();
    for item in &deck.items {
        match item {
            Item::Stmt(s) => top_stmt(&mut d, s)?,
            Item::Block(b) => match b.kind {
                BlockKind::SetRegion => region_block(&mut d, b)?,
                BlockKind::SetMaterial | BlockKind::AddMaterial => {
                    material_block(&mut mats, &mut mat_seen, &mut d.spans, b)?
                }
                BlockKind::BeginRegion => d.blocks.push(b.clone()),
            },
        }
    }
    finish(d, mats)
}

fn top_stmt(d: &mut Draft, s: &Stmt) -> Result<(), ProblemError> {
    if Params::all_specs().any(|p| p.name == s.name) {
        d.seen.first(&s.name, &s.span)?;
        d.pr.set(s).map_err(|e| ProblemError {
            span: e.span_in(s),
            kind: e.into(),
        })?;
        d.spans.insert(s.name.clone(), s.span.clone());
        Ok(())
    } else if command_names(Context::TopLevel).any(|c| c == s.name) {
        d.commands.push(s.clone());
        Ok(())
    } else {
        let known = crate::script::Vocabulary::names(&crate::params::Vocab, Context::TopLevel);
        err(
            &s.span,
            ProblemErrorKind::Unknown {
                what: "parameter",
                name: s.name.clone(),
                hint: did_you_mean(&s.name, &known),
            },
        )
    }
}

fn region_block(d: &mut Draft, b: &Block) -> Result<(), ProblemError> {
    if let Some(first) = d.regions.iter().find(|r| r.0 == b.name) {
        return err(
            &b.span,
            ProblemErrorKind::DuplicateBlock {
                what: "region",
                name: b.name.clone(),
                first: first.2.clone(),
            },
        );
    }
    let mut rp = RegionParams::default();
    let mut seen = Seen::default();
    let mut spans = BTreeMap::new();
    let mut eos_stmts = Vec::new();
    let param_err = |s: &Stmt, e: crate::params::ParamError| ProblemError {
        span: e.span_in(s),
        kind: e.into(),
    };
    for s in &b.body {
        let name = canonical(&s.name);
        seen.first(name, &s.span)?;
        if let (true, Some(Value::Num(x))) = (name == "material", s.args.first().map(|a| &a.value))
        {
            return invalid(
                &s.args[0].span,
                crate::materials::numbered_material_message(*x),
            );
        }
        if REGION_PARAMS.iter().any(|p| p.name == name) {
            rp.set(s).map_err(|e| param_err(s, e))?;
        } else if let Some(spec) = crate::eos::option_spec(name) {
            // an EOS option: checked here against the first EOS that reads
            // it, again in resolve_region against the region's own EOS
            f64::parse(spec, &s.args).map_err(|e| param_err(s, e))?;
            eos_stmts.push(s.clone());
        } else {
            let known = region_param_names();
            let e = crate::params::ParamError::Unknown {
                name: s.name.clone(),
                hint: did_you_mean(&s.name, &known),
            };
            return Err(param_err(s, e));
        }
        spans.insert(name.to_string(), s.span.clone());
    }
    d.regions
        .push((b.name.clone(), rp, b.span.clone(), spans, eos_stmts));
    Ok(())
}

fn material_block(
    mats: &mut MaterialTable,
    seen_blocks: &mut BTreeMap<String, Span>,
    spans: &mut BTreeMap<String, Span>,
    b: &Block,
) -> Result<(), ProblemError> {
    let key = format!("{:?}/{}", b.kind, b.name);
    if let Some(first) = seen_blocks.get(&key) {
        return err(
            &b.span,
            ProblemErrorKind::DuplicateBlock {
                what: "material block",
                name: b.name.clone(),
                first: first.clone(),
            },
        );
    }
    seen_blocks.insert(key, b.span.clone());
    let idx = match (b.kind, mats.find(&b.name)) {
        (BlockKind::SetMaterial, Some(i)) => i,
        (BlockKind::SetMaterial, None) => {
            let names: Vec<&str> = mats.materials.iter().map(|m| m.name.as_str()).collect();
            let hint = did_you_mean(&b.name, &names);
            return err(
                &b.span,
                ProblemErrorKind::Unknown {
                    what: "material",
                    name: b.name.clone(),
                    hint,
                },
            );
        }
        (_, Some(_)) => {
            return invalid(
                &b.span,
                format!(
                    "add_material \"{}\": the material already exists (use set_material)",
                    b.name
                ),
            )
        }
        (_, None) => {
            if mats.materials.len() - mats.n_builtin >= MAX_ADDED {
                return invalid(
                    &b.span,
                    format!("add_material: at most {MAX_ADDED} materials may be added"),
                );
            }
            let number = mats.materials.len() + 1;
            mats.materials.push(Material {
                name: b.name.clone(),
                number,
                description: "added".into(),
                ..Default::default()
            });
            mats.materials.len() - 1
        }
    };
    let mut seen = Seen::default();
    for s in &b.body {
        seen.first(&s.name, &s.span)?;
        spans.insert(format!("material/{}/{}", b.name, s.name), s.span.clone());
        arg_count(s, 1, 1, &format!("{} VALUE", s.name))?;
        let x = number(s, 0, "the value")?;
        if s.name == crate::materials::SHEAR_MODULUS_ONLY {
            shear_modulus_only(&s.span, x, &b.body, &mut mats.materials[idx])?;
            continue;
        }
        if !mats.materials[idx].set(&s.name, x) {
            let names: Vec<&str> = MATERIAL_FIELDS.iter().map(|f| f.0).collect();
            let hint = did_you_mean(&s.name, &names);
            return err(
                &s.span,
                ProblemErrorKind::Unknown {
                    what: "material constant",
                    name: s.name.clone(),
                    hint,
                },
            );
        }
    }
    Ok(())
}

/// `sm = VALUE` in a material block (§3.7, "shear modulus only"): sets
/// Ey = 2.66 Sm and Pr = 0.33. It is refused beside `ey` or `pr` in the
/// same block (one of the two would have no effect) and for Sm <= 0.
fn shear_modulus_only(
    span: &Span,
    sm: f64,
    body: &[Stmt],
    m: &mut Material,
) -> Result<(), ProblemError> {
    if !(sm > 0.0 && sm.is_finite()) {
        return invalid(
            span,
            format!("sm (the shear modulus, dyn/cm^2) must be positive, got {sm}"),
        );
    }
    if let Some(o) = body.iter().find(|o| o.name == "ey" || o.name == "pr") {
        return invalid(
            &o.span,
            format!(
                "`{}` beside `sm` has no effect: sm alone gives Pr = 0.33 and Ey = 2.66 Sm (§3.7); give either sm or ey and pr",
                o.name
            ),
        );
    }
    let (ey, pr) = crate::materials::from_shear_modulus(sm);
    m.ey = ey;
    m.pr = pr;
    Ok(())
}

struct Cmds {
    symmetry: [bool; 3],
    boundaries: Vec<BoundarySpec>,
    ambient: Vec<(Face, FarSpec)>,
    per_offsets: Vec<(Face, f64)>,
    units: Vec<UnitSpec>,
    plot_vars: Vec<String>,
    jwl: Option<[f64; 5]>,
    print_eos_table: bool,
    probes: Vec<crate::probes::ProbeSpec>,
    gravity: Option<crate::physics::gravity::Gravity>,
    debris: Option<(String, Span)>,
    /// Where the commands that set options stand (`cmd/NAME/ARG`).
    spans: Vec<(String, Span)>,
}

fn commands(cmds: &[Stmt], dim: usize) -> Result<Cmds, ProblemError> {
    let mut c = Cmds {
        symmetry: [false; 3],
        boundaries: Vec::new(),
        ambient: Vec::new(),
        per_offsets: Vec::new(),
        units: Vec::new(),
        plot_vars: Vec::new(),
        jwl: None,
        print_eos_table: false,
        probes: Vec::new(),
        gravity: None,
        debris: None,
        spans: Vec::new(),
    };
    let mut seen = Seen::default();
    for s in cmds {
        match s.name.as_str() {
            "symmetry" => {
                arg_count(s, 1, 1, "symmetry x|y|z")?;
                let ax = axis_of(s, dim)?;
                seen.first(&format!("symmetry {}", ["x", "y", "z"][ax]), &s.span)?;
                c.symmetry[ax] = true;
                c.spans.push((
                    format!("cmd/symmetry/{}", ["x", "y", "z"][ax]),
                    s.span.clone(),
                ));
            }
            "boundary" => {
                arg_count(s, 2, 3, "boundary FACE TYPE [POSITION]")?;
                let face = face_of(s, dim)?;
                seen.first(&format!("boundary {}", face.name()), &s.span)?;
                let t = word(s, 1, "a boundary type")?;
                let Some(kind) = BoundaryKind::parse(&t) else {
                    // §2.7's unsupported words (wall, piston, absorb) included:
                    // the message lists the valid types
                    let mut hint = did_you_mean(&t, BoundaryKind::NAMES);
                    if hint.is_empty() {
                        hint = format!(
                            ": valid boundary types are {}",
                            BoundaryKind::NAMES.join(", ")
                        );
                    }
                    return err(
                        &s.args[1].span,
                        ProblemErrorKind::Unknown {
                            what: "boundary type",
                            name: t,
                            hint,
                        },
                    );
                };
                let position = if s.args.len() == 3 {
                    Some(number(s, 2, "the position")?)
                } else {
                    None
                };
                c.boundaries.push(BoundarySpec {
                    face,
                    kind,
                    position,
                    far: None,
                    span: s.span.clone(),
                });
            }
            "ambient_state" => {
                const SYNTAX: &str = "ambient_state FACE DENSITY TEMP [VX [VY [VZ]]]";
                arg_count(s, 3, 3 + dim, SYNTAX)?;
                let face = face_of(s, dim)?;
                seen.first(&format!("ambient_state {}", face.name()), &s.span)?;
                let density = number(s, 1, "the density")?;
                let temp = number(s, 2, "the temperature")?;
                if !(density > 0.0 && density.is_finite() && temp >= 0.0 && temp.is_finite()) {
                    return invalid(
                        &s.span,
                        format!("`{SYNTAX}`: the density must be > 0 and the temperature >= 0 (got {density}, {temp})"),
                    );
                }
                let mut velocity = [0.0; 3];
                for (k, v) in velocity.iter_mut().enumerate().take(s.args.len() - 3) {
                    *v = number(s, 3 + k, "a velocity component")?;
                }
                c.ambient.push((
                    face,
                    FarSpec {
                        density,
                        temp,
                        velocity,
                        span: s.span.clone(),
                    },
                ));
            }
            "per_offset" => {
                arg_count(s, 2, 2, "per_offset FACE VALUE")?;
                let face = face_of(s, dim)?;
                seen.first(&format!("per_offset {}", face.name()), &s.span)?;
                c.per_offsets.push((face, number(s, 1, "the offset")?));
                c.spans
                    .push((format!("cmd/per_offset/{}", face.name()), s.span.clone()));
            }
            "set_jwl" => {
                arg_count(s, 5, 5, "set_jwl w A B R1 R2")?;
                seen.first("set_jwl", &s.span)?;
                let mut k = [0.0; 5];
                for (i, v) in k.iter_mut().enumerate() {
                    *v = number(s, i, ["w", "A", "B", "R1", "R2"][i])?;
                }
                c.jwl = Some(k);
            }
            "print_eos_table" => {
                arg_count(s, 0, 0, "print_eos_table")?;
                c.print_eos_table = true;
            }
            "set_units" => {
                arg_count(s, 3, 3, "set_units QUANTITY LABEL FACTOR")?;
                let quantity = word(s, 0, "a quantity")?;
                seen.first(&format!("set_units {quantity}"), &s.span)?;
                let label = word(s, 1, "a label")?;
                let factor = number(s, 2, "the factor")?;
                if factor <= 0.0 || !factor.is_finite() {
                    return invalid(
                        &s.args[2].span,
                        format!("set_units: factor {factor} must be > 0"),
                    );
                }
                c.spans
                    .push((format!("cmd/set_units/{quantity}"), s.span.clone()));
                c.units.push(UnitSpec {
                    quantity,
                    label,
                    factor,
                });
            }
            "plot_var" => {
                arg_count(s, 1, 1, "plot_var NAME")?;
                let v = word(s, 0, "a variable name")?;
                seen.first(&format!("plot_var {v}"), &s.span)?;
                c.plot_vars.push(v);
            }
            "probe" => c.probes.push(probe_of(s, dim)?),
            "debris_cloud" => {
                arg_count(s, 1, 1, "debris_cloud TARGET")?;
                seen.first("debris_cloud", &s.span)?;
                c.debris = Some((word(s, 0, "a region name")?, s.span.clone()));
            }
            "gravity" => {
                seen.first("gravity", &s.span)?;
                c.gravity = Some(gravity_of(s, dim)?);
                c.spans.push(("cmd/gravity".into(), s.span.clone()));
            }
            other => unreachable!("command `{other}` is in COMMANDS but has no meaning"),
        }
    }
    check_periodic(&c)?;
    attach_ambient(&mut c)?;
    for (k, q) in c.probes.iter().enumerate() {
        if let Some(first) = c.probes[..k].iter().find(|o| o.name == q.name) {
            return err(
                &q.span,
                ProblemErrorKind::Duplicate {
                    name: format!("probe {}", q.name),
                    first: first.span.clone(),
                },
            );
        }
    }
    Ok(c)
}

/// The numbers of `stmt` from argument `from` on, at most `dim` of them
/// (a point or a vector; missing components are 0).
fn vector_of(stmt: &Stmt, from: usize, dim: usize, what: &str) -> Result<Vec3, ProblemError> {
    let n = stmt.args.len().saturating_sub(from);
    if n > dim {
        return invalid(
            &stmt.args[from + dim].span,
            format!(
                "`{}`: {what} has {n} components, but the problem is {dim}D",
                stmt.name
            ),
        );
    }
    let mut v = Vec3::zeros();
    for k in 0..n {
        v[k] = number(stmt, from + k, what)?;
    }
    Ok(v)
}

/// `probe NAME fixed|moving X [Y [Z]]` or `probe NAME reg REGION` (§2.8).
fn probe_of(s: &Stmt, dim: usize) -> Result<crate::probes::ProbeSpec, ProblemError> {
    use crate::probes::{ProbeAt, ProbeSpec, KINDS};
    const SYNTAX: &str = "probe NAME fixed|moving X [Y [Z]] or probe NAME reg REGION";
    arg_count(s, 3, 2 + dim, SYNTAX)?;
    let name = word(
        s,
        0,
        "the probe's name (its history columns are NAME_rho, ...)",
    )?;
    let ok_name = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !ok_name {
        return invalid(
            &s.args[0].span,
            format!("probe name `{name}`: a name of letters, digits and _ that starts with a letter (it names history columns)"),
        );
    }
    let kind = match &s.args[1].value {
        Value::Ident(k) | Value::Str(k) => k.clone(),
        v => {
            return invalid(
                &s.args[1].span,
                format!(
                    "`probe {name}` expects a kind ({}) after the name, got {v} (syntax: {SYNTAX})",
                    KINDS.join(", ")
                ),
            )
        }
    };
    let at = match kind.as_str() {
        "fixed" => ProbeAt::Fixed(vector_of(s, 2, dim, "the point")?),
        "moving" => ProbeAt::Moving(vector_of(s, 2, dim, "the point")?),
        "reg" => {
            arg_count(s, 3, 3, "probe NAME reg REGION")?;
            ProbeAt::Reg(word(s, 2, "a region name")?)
        }
        _ => {
            return err(
                &s.args[1].span,
                ProblemErrorKind::Unknown {
                    what: "probe kind",
                    name: kind.clone(),
                    hint: did_you_mean(&kind, KINDS),
                },
            )
        }
    };
    Ok(ProbeSpec {
        name,
        at,
        span: s.span.clone(),
    })
}

/// `gravity GX [GY [GZ]]` or `gravity radial GM [X [Y [Z]]]` (§3.15).
fn gravity_of(s: &Stmt, dim: usize) -> Result<crate::physics::gravity::Gravity, ProblemError> {
    use crate::physics::gravity::Gravity;
    let radial = matches!(s.args.first().map(|a| &a.value), Some(Value::Ident(w)) if w == "radial");
    let g = if radial {
        arg_count(s, 2, 2 + dim, "gravity radial GM [X [Y [Z]]]")?;
        let gm = number(s, 1, "GM, the point mass times G (cm^3/s^2)")?;
        if !(gm.is_finite() && gm > 0.0) {
            return invalid(
                &s.args[1].span,
                format!("`gravity radial`: GM = {gm} must be > 0 (an attracting point mass)"),
            );
        }
        Gravity::Radial {
            gm,
            centre: vector_of(s, 2, dim, "the centre")?,
        }
    } else {
        arg_count(
            s,
            1,
            dim,
            "gravity GX [GY [GZ]] (one component per dimension)",
        )?;
        let g = vector_of(s, 0, dim, "the acceleration")?;
        if g == Vec3::zeros() {
            return invalid(
                &s.span,
                "`gravity` with every component 0 has no effect (leave it out)",
            );
        }
        Gravity::Uniform(g)
    };
    Ok(g)
}

/// Each `ambient_state` belongs to its face's `boundary FACE ambient`
/// (anywhere in the deck); on any other face it would have no effect.
fn attach_ambient(c: &mut Cmds) -> Result<(), ProblemError> {
    for (face, far) in std::mem::take(&mut c.ambient) {
        match c.boundaries.iter_mut().find(|b| b.face == face) {
            Some(b) if b.kind == BoundaryKind::Ambient => b.far = Some(far),
            _ => {
                return invalid(
                    &far.span,
                    format!(
                        "`ambient_state {}` has no effect: it is the far-field state of an ambient boundary, and {} is not one (`boundary {} ambient`)",
                        face.name(),
                        face.name(),
                        face.name()
                    ),
                )
            }
        }
    }
    Ok(())
}

/// A periodic axis joins its two faces (§2.7): both faces periodic, each
/// with its `per_offset`, +L on the low face and −L on the high one (L > 0);
/// no symmetry plane on it; and no per_offset on a face that is not periodic.
fn check_periodic(c: &Cmds) -> Result<(), ProblemError> {
    let offset_span = |face: Face| {
        c.spans
            .iter()
            .find(|(k, _)| *k == format!("cmd/per_offset/{}", face.name()))
            .map(|(_, s)| s.clone())
            .unwrap_or_else(Span::builtin)
    };
    let offset = |face: Face| {
        c.per_offsets
            .iter()
            .find(|(f, _)| *f == face)
            .map(|(_, v)| *v)
    };
    let kind = |face: Face| c.boundaries.iter().find(|b| b.face == face).map(|b| b.kind);
    for (face, _) in &c.per_offsets {
        if kind(*face) != Some(BoundaryKind::Periodic) {
            return invalid(
                &offset_span(*face),
                format!(
                    "`per_offset {}` has no effect: it is the ghost offset of a periodic boundary, and {} is not one (`boundary {} periodic`)",
                    face.name(),
                    face.name(),
                    face.name()
                ),
            );
        }
    }
    for b in c
        .boundaries
        .iter()
        .filter(|b| b.kind == BoundaryKind::Periodic)
    {
        let (lo, hi) = (
            Face::ALL[2 * b.face.axis()],
            Face::ALL[2 * b.face.axis() + 1],
        );
        let Some(off) = offset(b.face) else {
            return invalid(
                &b.span,
                format!(
                    "periodic boundary {} needs `per_offset {} VALUE` ({} the period)",
                    b.face.name(),
                    b.face.name(),
                    if b.face.is_max() { "minus" } else { "plus" }
                ),
            );
        };
        let other = if b.face.is_max() { lo } else { hi };
        if kind(other) != Some(BoundaryKind::Periodic) {
            return invalid(
                &b.span,
                format!(
                    "periodic boundary {} needs its partner: `boundary {} periodic` (the two faces of an axis are joined)",
                    b.face.name(),
                    other.name()
                ),
            );
        }
        let sign_ok = if b.face.is_max() {
            off < 0.0
        } else {
            off > 0.0
        };
        if !sign_ok || !off.is_finite() {
            return invalid(
                &offset_span(b.face),
                format!(
                    "per_offset {} = {off}: the offset of the {} face of a periodic pair is {}L, the period L > 0 (e.g. +1 at xmin and -1 at xmax for a box from 0 to 1)",
                    b.face.name(),
                    if b.face.is_max() { "high" } else { "low" },
                    if b.face.is_max() { "-" } else { "+" }
                ),
            );
        }
        if !b.face.is_max() {
            if let Some(off_hi) = offset(hi) {
                if (off + off_hi).abs() > 1e-12 * off.abs() {
                    return invalid(
                        &offset_span(hi),
                        format!(
                            "per_offset {} = {off_hi} must be minus per_offset {} = {off}: the two faces of a periodic pair share one period",
                            hi.name(),
                            lo.name()
                        ),
                    );
                }
            }
            if c.symmetry[b.face.axis()] {
                return invalid(
                    &b.span,
                    format!(
                        "periodic boundary {} and `symmetry {}` on the same axis: an axis is either periodic or mirrored at 0",
                        b.face.name(),
                        ["x", "y", "z"][b.face.axis()]
                    ),
                );
            }
        }
    }
    Ok(())
}

fn check_params(pr: &Params, spans: &BTreeMap<String, Span>) -> Result<(), ProblemError> {
    let at = |name: &str| spans.get(name).cloned().unwrap_or_else(Span::builtin);
    if pr.cylindrical && pr.dimension == 3 {
        return invalid(
            &at("cylindrical"),
            "cylindrical geometry needs dimension 1 or 2",
        );
    }
    if pr.debug_part > 0 && pr.nparticles > 0 && pr.debug_part > pr.nparticles {
        return invalid(
            &at("debug_part"),
            format!(
                "debug_part {} exceeds nparticles {}",
                pr.debug_part, pr.nparticles
            ),
        );
    }
    Ok(())
}

fn resolve_region(
    (name, rp, span, spans, eos_stmts): &RegionDraft,
    mats: &MaterialTable,
    jwl: Option<[f64; 5]>,
    pr: &Params,
    warnings: &mut Vec<ProblemWarning>,
) -> Result<Region, ProblemError> {
    let at = |p: &str| spans.get(p).cloned().unwrap_or_else(|| span.clone());
    let missing = |what: &str| {
        err(
            span,
            ProblemErrorKind::Missing {
                region: name.clone(),
                what: what.into(),
            },
        )
    };
    let Some(mat_name) = &rp.material else {
        return missing("material");
    };
    let Some(eos_name) = &rp.eos else {
        return missing("eos");
    };
    let Some(material) = mats.find(mat_name) else {
        let names: Vec<&str> = mats.materials.iter().map(|m| m.name.as_str()).collect();
        let hint = did_you_mean(mat_name, &names);
        return err(
            &at("material"),
            ProblemErrorKind::Unknown {
                what: "material",
                name: mat_name.clone(),
                hint,
            },
        );
    };
    let m = mats.get(material);
    let Some(kind) = crate::eos::kind(eos_name) else {
        let hint = did_you_mean(eos_name, crate::eos::EOS_NAMES);
        return err(
            &at("eos"),
            ProblemErrorKind::Unknown {
                what: "equation of state",
                name: eos_name.clone(),
                hint,
            },
        );
    };
    // The EOS options, checked against the rows of the region's own EOS
    // (those of the first EOS that declares a name it does not read, which
    // is kept for the .par file and warned about: it changes nothing).
    let mut eos_settings = EosSettings::default();
    for s in eos_stmts {
        let name = canonical(&s.name);
        // region_block kept only statements that some EOS declares
        let own = kind.options.iter().find(|o| o.name == name);
        let Some(spec) = own.or_else(|| crate::eos::option_spec(name)) else {
            continue;
        };
        let value = f64::parse(spec, &s.args).map_err(|e| ProblemError {
            span: e.span_in(s),
            kind: e.into(),
        })?;
        eos_settings.set(spec.name, value);
        if own.is_none() {
            warnings.push(ProblemWarning {
                span: s.span.clone(),
                message: no_effect(name, kind),
            });
        }
    }
    // Only an EOS that reads a porosity starts below its material's density.
    let porosity = kind
        .reads("porosity")
        .then(|| eos_settings.get("porosity"))
        .flatten();
    let density = match (rp.density, porosity) {
        (Some(d), _) => d,
        (None, Some(n)) if m.rho_0 > 0.0 => m.rho_0 * (1.0 - n),
        (None, None) if m.rho_0 > 0.0 => m.rho_0,
        _ => return missing(&format!("density (material {mat_name} has no rho_0)")),
    };
    if let Some(jc) = &rp.jc_params {
        if jc.len() == 2 {
            return invalid(
                &at("jc_params"),
                "jc_params takes n, or A B n (got 2 numbers)",
            );
        }
    }
    for (p, needs) in [
        ("vary_density", rp.vary_density.is_some()),
        ("vary_temp", rp.vary_temp.is_some()),
    ] {
        if needs && !pr.eos_test {
            return invalid(
                &at(p),
                format!("`{p}` is only meaningful with eos_test (§3.6)"),
            );
        }
    }
    // An initial field replaces its constant: both set is one too many.
    let (vf, df, tf) = (
        rp.velocity_field.is_some(),
        rp.density_field.is_some(),
        rp.temp_field.is_some(),
    );
    for (field, other, both) in [
        ("velocity_field", "velocity", vf && rp.velocity.is_some()),
        ("density_field", "density", df && rp.density.is_some()),
        (
            "density_field",
            "vary_density",
            df && rp.vary_density.is_some(),
        ),
        ("temp_field", "temp", tf && rp.temp.is_some()),
        ("temp_field", "vary_temp", tf && rp.vary_temp.is_some()),
    ] {
        if both {
            return invalid(
                &at(field),
                format!(
                    "`{field}` and `{other}` both give region '{name}' its initial value: keep one"
                ),
            );
        }
    }
    if rp.vary_temp.is_some() && pr.dimension < 2 {
        return invalid(
            &at("vary_temp"),
            "vary_temp spreads along y: it needs dimension >= 2",
        );
    }
    let input = EosInput {
        material: m,
        settings: eos_settings.clone(),
        density: rp.density,
        initial_density: Some(density),
        pmin: pr.pmin,
        pmin_liq: pr.pmin_liq,
        jwl,
    };
    let eos: Arc<dyn Eos> = (kind.make)(&input).map_err(|e| ProblemError {
        span: at("eos"),
        kind: ProblemErrorKind::Eos {
            region: name.clone(),
            msg: e.to_string(),
        },
    })?;
    Ok(Region {
        name: name.clone(),
        params: rp.clone(),
        material,
        eos,
        eos_kind: kind,
        eos_settings,
        density,
        temp: rp.temp.unwrap_or(300.0),
        velocity: rp.velocity.unwrap_or_else(Vec3::zeros),
        span: span.clone(),
    })
}

/// The warning for a region option that its EOS does not read.
fn no_effect(name: &str, kind: &EosKind) -> String {
    let own: Vec<&str> = kind.options.iter().map(|o| o.name).collect();
    let readers: Vec<&str> = crate::eos::EOS_KINDS
        .iter()
        .filter(|k| k.reads(name))
        .map(|k| k.name)
        .collect();
    format!(
        "`{name}` has no effect with eos {} (it reads {}; `{name}` is an option of eos {})",
        kind.name,
        own.join(", "),
        readers.join(", ")
    )
}

/// The settings a `begin_region` body may hold, as parameter rows (for the
/// shared type and range checks).
static BUILD_SETTINGS: &[ParamSpec] = &[
    bs("part_mult", Kind::Real, Some(Bound::Excl(0.0)), None),
    bs("spacing", Kind::Real, Some(Bound::Excl(0.0)), None),
    bs("n", Kind::Int, Some(Bound::Incl(1.0)), None),
    bs("origin", Kind::Vec3, None, None),
    bs("center", Kind::Vec3, None, None),
    bs("offset", Kind::Vec3, None, None),
    bs(
        "perturb",
        Kind::Real,
        Some(Bound::Incl(0.0)),
        Some(Bound::Excl(0.5)),
    ),
    bs("seed", Kind::Int, None, None),
    bs("velocity", Kind::Vec3, None, None),
];

const fn bs(name: &'static str, kind: Kind, min: Option<Bound>, max: Option<Bound>) -> ParamSpec {
    ParamSpec {
        name,
        kind,
        default: "",
        unit: "",
        min,
        max,
        section: "§4",
        doc: "",
    }
}

fn setting<T: ParamValue>(s: &Stmt) -> Result<T, ProblemError> {
    let spec = BUILD_SETTINGS
        .iter()
        .find(|p| p.name == s.name)
        .expect("build setting");
    T::parse(spec, &s.args).map_err(|e| ProblemError {
        span: e.span_in(s),
        kind: e.into(),
    })
}

fn positive(s: &Stmt, a: &Arg, what: &str) -> Result<f64, ProblemError> {
    match a.value {
        Value::Num(x) if x > 0.0 && x.is_finite() => Ok(x),
        Value::Num(x) => invalid(&a.span, format!("`{}`: {what} {x} must be > 0", s.name)),
        ref v => invalid(
            &a.span,
            format!("`{}` expects {what} (a number), got {v}", s.name),
        ),
    }
}

fn shape_of(s: &Stmt, dim: usize) -> Result<Shape, ProblemError> {
    match s.name.as_str() {
        "do_block" => {
            if s.args.len() < dim || s.args.len() > 3 {
                return invalid(&s.span, format!("wrong number of arguments ({}) for `do_block LX [LY [LZ]]` in dimension {dim}", s.args.len()));
            }
            let mut len = Vec3::zeros();
            for (i, a) in s.args.iter().enumerate() {
                let x = positive(s, a, "length")?;
                if i < dim {
                    len[i] = x;
                }
            }
            Ok(Shape::Block { len })
        }
        "do_sphere" => {
            arg_count(s, 1, 1, "do_sphere R")?;
            Ok(Shape::Sphere {
                r: positive(s, &s.args[0], "radius")?,
            })
        }
        "do_cylinder" => {
            arg_count(s, 2, 2, "do_cylinder R L")?;
            if dim == 1 {
                return invalid(
                    &s.span,
                    "do_cylinder needs dimension 2 or 3 (use do_block in 1D)",
                );
            }
            Ok(Shape::Cylinder {
                r: positive(s, &s.args[0], "radius")?,
                len: positive(s, &s.args[1], "length")?,
            })
        }
        "do_shell" => {
            arg_count(s, 2, 2, "do_shell R_IN R_OUT")?;
            let r_in = match s.args[0].value {
                Value::Num(x) if x >= 0.0 => x,
                _ => return invalid(&s.args[0].span, "do_shell: R_IN must be a number >= 0"),
            };
            let r_out = positive(s, &s.args[1], "outer radius")?;
            if r_out <= r_in {
                return invalid(
                    &s.args[1].span,
                    format!("do_shell: R_OUT {r_out} must exceed R_IN {r_in}"),
                );
            }
            Ok(Shape::Shell { r_in, r_out })
        }
        _ => unreachable!("not a shape command"),
    }
}

fn build_block(b: &Block, region: usize, dim: usize) -> Result<Vec<Build>, ProblemError> {
    let mut seen = Seen::default();
    let mut shapes = Vec::new();
    let mut t = Build {
        region,
        shape: Shape::Sphere { r: 0.0 },
        placement: Placement::Origin(Vec3::zeros()),
        offset: Vec3::zeros(),
        part_mult: 1.0,
        spacing: None,
        n: None,
        perturb: None,
        seed: None,
        velocity: None,
        span: b.span.clone(),
    };
    let mut origin_span: Option<Span> = None;
    for s in &b.body {
        if s.name.starts_with("do_") && command_names(Context::Build).any(|c| c == s.name) {
            shapes.push((shape_of(s, dim)?, s.span.clone()));
            continue;
        }
        seen.first(&s.name, &s.span)?;
        match s.name.as_str() {
            "part_mult" => t.part_mult = setting(s)?,
            "spacing" => t.spacing = Some(setting(s)?),
            "n" => t.n = Some(setting(s)?),
            "origin" | "center" => {
                if let Some(first) = &origin_span {
                    return invalid(
                        &s.span,
                        format!("give origin or center, not both (the other is at {first})"),
                    );
                }
                origin_span = Some(s.span.clone());
                let v: Vec3 = setting(s)?;
                t.placement = if s.name == "origin" {
                    Placement::Origin(v)
                } else {
                    Placement::Center(v)
                };
            }
            "offset" => t.offset = setting(s)?,
            "perturb" => t.perturb = Some(setting(s)?),
            "seed" => t.seed = Some(setting(s)?),
            "velocity" => t.velocity = Some(setting(s)?),
            _ => {
                let names: Vec<&str> = command_names(Context::Build).collect();
                let hint = did_you_mean(&s.name, &names);
                return err(
                    &s.span,
                    ProblemErrorKind::Unknown {
                        what: "geometry command",
                        name: s.name.clone(),
                        hint,
                    },
                );
            }
        }
    }
    if let (Some(_), Some(_)) = (t.spacing, t.n) {
        return invalid(
            &b.span,
            format!("begin_region \"{}\": give spacing or n, not both", b.name),
        );
    }
    if shapes.is_empty() {
        return invalid(&b.span, format!("begin_region \"{}\" builds nothing (no do_block, do_sphere, do_cylinder or do_shell)", b.name));
    }
    Ok(shapes
        .into_iter()
        .map(|(shape, span)| Build {
            shape,
            span,
            ..t.clone()
        })
        .collect())
}

fn finish(d: Draft, mats: MaterialTable) -> Result<Problem, ProblemError> {
    let mut pr = d.pr;
    check_params(&pr, &d.spans)?;
    if pr.quiet_start {
        // §2.6: "Setting quiet_start turns off the quiet_start_solid flag".
        pr.quiet_start_solid = false;
    }
    let dim = pr.dimension as usize;
    let c = commands(&d.commands, dim)?;
    let mut warnings = Vec::new();
    let regions = d
        .regions
        .iter()
        .map(|r| resolve_region(r, &mats, c.jwl, &pr, &mut warnings))
        .collect::<Result<Vec<_>, _>>()?;
    if let [_, second, ..] = &regions
        .iter()
        .filter(|r| r.eos.name() == "jwl")
        .collect::<Vec<_>>()[..]
    {
        return invalid(&second.span, "only one region may use the jwl eos (§3.4)");
    }
    let mut spans = d.spans;
    spans.extend(c.spans.iter().cloned());
    for (name, _, _, rs, _) in &d.regions {
        for (p, s) in rs {
            spans.insert(format!("region/{name}/{p}"), s.clone());
        }
    }
    // linearly exact gradients measure worse than the kernel's in 1D
    // (docs/validation.md, "Linearly exact gradients"): say so where set
    if dim == 1 && pr.hydro.gradient_kind != "kernel" && !pr.cylindrical {
        if let Some(span) = spans.get("gradient_kind") {
            warnings.push(ProblemWarning {
                span: span.clone(),
                message: format!(
                    "`gradient_kind = {}` in 1D: on a 1D lattice the kernel gradient is already nearly exact for linear fields, and this option measured worse on the shock tubes (L1 of density x2 on shock.inp, x10 on blast.inp; docs/validation.md); it is meant for 2D and 3D",
                    pr.hydro.gradient_kind
                ),
            });
        }
    }
    let mut builds = Vec::new();
    for b in &d.blocks {
        let Some(ri) = regions.iter().position(|r| r.name == b.name) else {
            let names: Vec<&str> = regions.iter().map(|r| r.name.as_str()).collect();
            return err(
                &b.span,
                ProblemErrorKind::UndefinedRegion {
                    name: b.name.clone(),
                    hint: did_you_mean(&b.name, &names),
                },
            );
        };
        builds.extend(build_block(b, ri, dim)?);
    }
    warnings.extend(
        regions
            .iter()
            .enumerate()
            .filter(|(i, _)| !builds.iter().any(|b| b.region == *i))
            .map(|(_, r)| ProblemWarning {
                span: r.span.clone(),
                message: format!("region \"{}\" is never built", r.name),
            }),
    );
    Ok(Problem {
        params: pr,
        materials: mats,
        regions,
        builds,
        symmetry: c.symmetry,
        boundaries: c.boundaries,
        per_offsets: c.per_offsets,
        units: c.units,
        plot_vars: c.plot_vars,
        jwl: c.jwl,
        print_eos_table: c.print_eos_table,
        probes: c.probes,
        gravity: c.gravity,
        debris: c.debris,
        spans,
        warnings,
    })
}

/// The region parameter names (the EOS options included), for messages.
pub fn region_param_names() -> Vec<&'static str> {
    REGION_PARAMS
        .iter()
        .map(|s| s.name)
        .chain(crate::eos::option_names())
        .collect()
}

/// A deck that failed to load: a syntax error or a semantic one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoadError {
    #[error("{0}")]
    Script(#[from] crate::script::ScriptError),
    #[error("{0}")]
    Problem(#[from] ProblemError),
}

/// Parse and validate a deck file (`inputs_dir`: where `read_file` also looks).
pub fn load(
    path: &std::path::Path,
    inputs_dir: Option<&std::path::Path>,
) -> Result<Problem, LoadError> {
    let deck = crate::script::parse_file(path, inputs_dir, &crate::params::Vocab)?;
    Ok(build_problem(&deck)?)
}

/// Parse and validate deck text (`name` appears in messages).
pub fn load_str(
    text: &str,
    name: &str,
    inputs_dir: Option<&std::path::Path>,
) -> Result<Problem, LoadError> {
    let deck = crate::script::parse_str(text, name, None, inputs_dir, &crate::params::Vocab)?;
    Ok(build_problem(&deck)?)
}
