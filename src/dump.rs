//! Dump files (manual §2.2 "Run Modes", §2.5 "Restarts"): one field table
//! drives the writer, the reader and the header, as SWIFT's i/o field lists.
//!
//! * Restart dumps `s.##` (or `s.###`) carry the §2.2 variables plus the
//!   [`Group::Restart`] columns needed to continue a run bit-exactly.
//! * Plot dumps `p.##` carry position, density, phase and region, plus any
//!   extra fields the setup names (`plot_extra`).
//! * `dump_eos`, `dump_accel`, `dump_rad` add their §2.2 groups.
//!
//! Code names → manual variables: `s.x` → x y z (cm), `s.v` → vx vy vz
//! (cm/s), `rho` → density (g/cm³), `t` → temp (K), `s.e` → energy (specific
//! internal energy, erg/g; the manual's "ergs"), `s.h` → h (cm), `p` →
//! pressure (dyn/cm²), `m` → mass (g), `region` → region (1-based in the
//! file), `a` → ax ay az (cm/s²). The manual's `thm_con`, `%%heating` (named
//! `heating` here) and `entropy` are not written until the store holds them.
//! Every value goes through [`crate::cdat`], which writes shortest
//! round-trip decimals, so a restart reads back the identical bits.

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::cdat::{self, CdatError, MetaValue, Table};
use crate::fsutil::{self, IoError};
use crate::particles::{Particles, Vec3};

/// Which dumps a field belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// The §2.2 variables, in every restart dump.
    Base,
    /// Added by `dump_eos`.
    Eos,
    /// Added by `dump_accel`.
    Accel,
    /// Added by `dump_rad`; derived from position and velocity, ignored on read.
    Rad,
    /// Extra columns in restart dumps only, needed to continue exactly.
    Restart,
}

/// Which problem dimensions a field exists in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DimRule {
    All,
    AtLeast(usize),
}

impl DimRule {
    pub fn admits(self, dim: usize) -> bool {
        match self {
            DimRule::All => true,
            DimRule::AtLeast(d) => dim >= d,
        }
    }
}

/// How a column's values are checked on read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueKind {
    Real,
    /// An integer in `min..=max` (stored exactly in an f64).
    Int {
        min: i64,
        max: i64,
    },
}

/// One dump column.
pub struct Field {
    pub name: &'static str,
    pub unit: &'static str,
    pub group: Group,
    pub dims: DimRule,
    pub kind: ValueKind,
    /// In every plot dump (position, density, phase, region).
    pub plot: bool,
    /// Written only when the density is integrated by continuity.
    pub continuity_only: bool,
    pub get: fn(&Particles, usize) -> f64,
    pub set: fn(&mut Particles, usize, f64),
}

impl std::fmt::Debug for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Field")
            .field("name", &self.name)
            .field("group", &self.group)
            .finish()
    }
}

/// 2^53: the largest integer range an f64 holds exactly.
const EXACT_INT: i64 = 1 << 53;

const fn real(
    name: &'static str,
    unit: &'static str,
    group: Group,
    dims: DimRule,
    get: fn(&Particles, usize) -> f64,
    set: fn(&mut Particles, usize, f64),
) -> Field {
    Field {
        name,
        unit,
        group,
        dims,
        kind: ValueKind::Real,
        plot: false,
        continuity_only: false,
        get,
        set,
    }
}

const fn plotted(f: Field) -> Field {
    Field { plot: true, ..f }
}

const fn int(f: Field, min: i64, max: i64) -> Field {
    Field {
        kind: ValueKind::Int { min, max },
        ..f
    }
}

fn ignore(_: &mut Particles, _: usize, _: f64) {}

/// |x|, scaled so that huge coordinates do not overflow.
fn radius(x: &Vec3) -> f64 {
    let big = x.amax();
    if big == 0.0 {
        0.0
    } else {
        big * (x / big).norm()
    }
}

use DimRule::{All, AtLeast};
use Group::{Accel, Base, Eos, Rad, Restart};

/// Every field, in file column order.
pub static FIELDS: &[Field] = &[
    plotted(real(
        "x",
        "cm",
        Base,
        All,
        |p, i| p.s.x[i].x,
        |p, i, v| p.s.x[i].x = v,
    )),
    plotted(real(
        "y",
        "cm",
        Base,
        AtLeast(2),
        |p, i| p.s.x[i].y,
        |p, i, v| p.s.x[i].y = v,
    )),
    plotted(real(
        "z",
        "cm",
        Base,
        AtLeast(3),
        |p, i| p.s.x[i].z,
        |p, i, v| p.s.x[i].z = v,
    )),
    real(
        "vx",
        "cm/s",
        Base,
        All,
        |p, i| p.s.v[i].x,
        |p, i, v| p.s.v[i].x = v,
    ),
    real(
        "vy",
        "cm/s",
        Base,
        AtLeast(2),
        |p, i| p.s.v[i].y,
        |p, i, v| p.s.v[i].y = v,
    ),
    real(
        "vz",
        "cm/s",
        Base,
        AtLeast(3),
        |p, i| p.s.v[i].z,
        |p, i, v| p.s.v[i].z = v,
    ),
    plotted(real(
        "density",
        "g/cm^3",
        Base,
        All,
        |p, i| p.rho[i],
        |p, i, v| p.rho[i] = v,
    )),
    real("temp", "K", Base, All, |p, i| p.t[i], |p, i, v| p.t[i] = v),
    real(
        "energy",
        "erg/g",
        Base,
        All,
        |p, i| p.s.e[i],
        |p, i, v| p.s.e[i] = v,
    ),
    real(
        "h",
        "cm",
        Base,
        All,
        |p, i| p.s.h[i],
        |p, i, v| p.s.h[i] = v,
    ),
    real(
        "pressure",
        "dyn/cm^2",
        Base,
        All,
        |p, i| p.p[i],
        |p, i, v| p.p[i] = v,
    ),
    plotted(int(
        real(
            "phase",
            "1",
            Base,
            All,
            |p, i| p.phase[i] as f64,
            |p, i, v| p.phase[i] = v as i32,
        ),
        i32::MIN as i64,
        i32::MAX as i64,
    )),
    real("mass", "g", Base, All, |p, i| p.m[i], |p, i, v| p.m[i] = v),
    plotted(int(
        real(
            "region",
            "1",
            Base,
            All,
            |p, i| p.region[i] as f64 + 1.0,
            |p, i, v| p.region[i] = (v - 1.0) as u32,
        ),
        1,
        u32::MAX as i64 + 1,
    )),
    int(
        real(
            "pnum",
            "1",
            Base,
            All,
            |p, i| p.pnum[i] as f64,
            |p, i, v| p.pnum[i] = v as u64,
        ),
        0,
        EXACT_INT,
    ),
    real(
        "art_visc",
        "1",
        Eos,
        All,
        |p, i| p.art_visc[i],
        |p, i, v| p.art_visc[i] = v,
    ),
    real(
        "rhodelv",
        "g/cm^3/s",
        Eos,
        All,
        |p, i| p.rhodelv[i],
        |p, i, v| p.rhodelv[i] = v,
    ),
    real(
        "ax",
        "cm/s^2",
        Accel,
        All,
        |p, i| p.a[i].x,
        |p, i, v| p.a[i].x = v,
    ),
    real(
        "ay",
        "cm/s^2",
        Accel,
        AtLeast(2),
        |p, i| p.a[i].y,
        |p, i, v| p.a[i].y = v,
    ),
    real(
        "az",
        "cm/s^2",
        Accel,
        AtLeast(3),
        |p, i| p.a[i].z,
        |p, i, v| p.a[i].z = v,
    ),
    real("r", "cm", Rad, All, |p, i| radius(&p.s.x[i]), ignore),
    // Angle about the origin measured from the line x = 0 (the +y axis) toward +x.
    real(
        "theta",
        "rad",
        Rad,
        All,
        |p, i| p.s.x[i].x.atan2(p.s.x[i].y),
        ignore,
    ),
    real(
        "vr",
        "cm/s",
        Rad,
        All,
        |p, i| {
            let r = radius(&p.s.x[i]);
            if r > 0.0 {
                p.s.v[i].dot(&(p.s.x[i] / r))
            } else {
                0.0
            }
        },
        ignore,
    ),
    int(
        real(
            "material",
            "1",
            Restart,
            All,
            |p, i| p.material[i] as f64,
            |p, i, v| p.material[i] = v as u32,
        ),
        0,
        u32::MAX as i64,
    ),
    real(
        "eos_hist",
        "1",
        Restart,
        All,
        |p, i| p.eos_hist[i],
        |p, i, v| p.eos_hist[i] = v,
    ),
    real(
        "r0",
        "1",
        Restart,
        All,
        |p, i| p.r0[i],
        |p, i, v| p.r0[i] = v,
    ),
    Field {
        continuity_only: true,
        ..real(
            "rho_evolved",
            "g/cm^3",
            Restart,
            All,
            |p, i| p.s.rho[i],
            |p, i, v| p.s.rho[i] = v,
        )
    },
];

/// The field named `name`, if any.
pub fn field(name: &str) -> Option<&'static Field> {
    FIELDS.iter().find(|f| f.name == name)
}

/// What goes in a dump.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct DumpOptions {
    pub dim: usize,
    pub dump_eos: bool,
    pub dump_accel: bool,
    pub dump_rad: bool,
    /// A plot dump `p.##` rather than a restart dump `s.##`.
    pub plot: bool,
    /// Extra fields (by column name) for plot dumps.
    pub plot_extra: Vec<String>,
    /// The density is integrated by continuity (`s.rho` is evolved state).
    pub continuity: bool,
}

/// Errors of building, writing or reading a dump.
#[derive(Debug, Error)]
pub enum DumpError {
    #[error(transparent)]
    Cdat(#[from] CdatError),
    #[error(transparent)]
    Io(#[from] IoError),
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("dimension must be 1, 2 or 3, got {0}")]
    BadDim(usize),
    #[error("unknown plot field {0:?}")]
    UnknownPlotField(String),
    #[error("plot field {name:?} does not exist in {dim}D")]
    PlotFieldNotForDim { name: String, dim: usize },
    #[error("particle store is inconsistent: {what} has {len} entries for {n} particles")]
    Inconsistent {
        what: &'static str,
        len: usize,
        n: usize,
    },
    #[error("{}: metadata {key:?}: {reason}", path.display())]
    BadMeta {
        path: PathBuf,
        key: &'static str,
        reason: String,
    },
    #[error("{}: missing column {name:?}", path.display())]
    MissingColumn { path: PathBuf, name: &'static str },
    #[error("{}: column {column:?} does not exist in a {dim}D dump", path.display())]
    ColumnNotForDim {
        path: PathBuf,
        column: String,
        dim: usize,
    },
    #[error("{}: column {column:?}, data row {row}: {value} is not an integer in {min}..={max}", path.display())]
    NotInteger {
        path: PathBuf,
        column: &'static str,
        row: usize,
        value: f64,
        min: i64,
        max: i64,
    },
}

/// The fields of a dump with these options, in column order.
pub fn fields(opts: &DumpOptions) -> Result<Vec<&'static Field>, DumpError> {
    let dim = opts.dim;
    if !(1..=3).contains(&dim) {
        return Err(DumpError::BadDim(dim));
    }
    if opts.plot {
        for name in &opts.plot_extra {
            let f = field(name).ok_or_else(|| DumpError::UnknownPlotField(name.clone()))?;
            if !f.dims.admits(dim) {
                return Err(DumpError::PlotFieldNotForDim {
                    name: name.clone(),
                    dim,
                });
            }
        }
    }
    let wanted = |f: &Field| {
        if opts.plot {
            return f.plot || opts.plot_extra.iter().any(|n| n == f.name);
        }
        let group = match f.group {
            Base | Restart => true,
            Eos => opts.dump_eos,
            Accel => opts.dump_accel,
            Rad => opts.dump_rad,
        };
        group && (!f.continuity_only || opts.continuity)
    };
    Ok(FIELDS
        .iter()
        .filter(|f| f.dims.admits(dim) && wanted(f))
        .collect())
}

/// Every per-particle array must have one entry per particle before any
/// getter indexes it.
fn check_store(p: &Particles, continuity: bool) -> Result<(), DumpError> {
    let n = p.len();
    let lens: [(&'static str, usize); 17] = [
        ("s.x", p.s.x.len()),
        ("s.v", p.s.v.len()),
        ("s.e", p.s.e.len()),
        ("s.h", p.s.h.len()),
        ("region", p.region.len()),
        ("material", p.material.len()),
        ("pnum", p.pnum.len()),
        ("rho", p.rho.len()),
        ("p", p.p.len()),
        ("t", p.t.len()),
        ("phase", p.phase.len()),
        ("eos_hist", p.eos_hist.len()),
        ("r0", p.r0.len()),
        ("art_visc", p.art_visc.len()),
        ("rhodelv", p.rhodelv.len()),
        ("a", p.a.len()),
        ("s.rho", if continuity { p.s.rho.len() } else { n }),
    ];
    match lens.iter().find(|(_, len)| *len != n) {
        Some(&(what, len)) => Err(DumpError::Inconsistent { what, len, n }),
        None => Ok(()),
    }
}

/// The dump of `p` as a table. The writer adds `code`, `code_version`,
/// `kind`, `dimension` and `unit_system`; `meta` should bring
/// `problem_title`, `run_title`, `time`, `step` and, for restarts, the run
/// state (dt, dt_fact, retries, ...).
pub fn to_table(
    p: &Particles,
    opts: &DumpOptions,
    meta: Vec<(String, MetaValue)>,
) -> Result<Table, DumpError> {
    let fs = fields(opts)?;
    check_store(p, opts.continuity)?;
    let n = p.len();
    let kind = if opts.plot { "plot" } else { "restart" };
    let mut all_meta = vec![
        ("code".to_string(), MetaValue::Str("sphc".into())),
        (
            "code_version".to_string(),
            MetaValue::Str(env!("CARGO_PKG_VERSION").into()),
        ),
        ("kind".to_string(), MetaValue::Str(kind.into())),
        ("dimension".to_string(), MetaValue::Int(opts.dim as i64)),
        ("unit_system".to_string(), MetaValue::Str("cgs".into())),
    ];
    all_meta.extend(meta);
    let t = Table {
        meta: all_meta,
        columns: fs.iter().map(|f| f.name.to_string()).collect(),
        units: fs.iter().map(|f| f.unit.to_string()).collect(),
        rows: n,
        data: fs
            .iter()
            .map(|f| (0..n).map(|i| (f.get)(p, i)).collect())
            .collect(),
    };
    cdat::check_table(&t)?;
    Ok(t)
}

/// A dump read back.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedDump {
    pub particles: Particles,
    pub dim: usize,
    /// Every metadata entry of the file (code_version, time, run state, ...).
    pub meta: Vec<(String, MetaValue)>,
    /// Columns this code does not know (from a newer code), skipped.
    pub ignored: Vec<String>,
}

fn meta_str<'a>(t: &'a Table, key: &str) -> Option<&'a str> {
    match t.meta_get(key) {
        Some(MetaValue::Str(s)) => Some(s),
        _ => None,
    }
}

/// The dump's dimension: the `dimension` key, or (older files) the highest
/// position column present.
fn dump_dim(t: &Table, path: &Path) -> Result<usize, DumpError> {
    match t.meta_get("dimension") {
        Some(MetaValue::Int(d)) if (1..=3).contains(d) => Ok(*d as usize),
        Some(v) => Err(DumpError::BadMeta {
            path: path.to_path_buf(),
            key: "dimension",
            reason: format!("must be 1, 2 or 3, got {v:?}"),
        }),
        None if t.column("z").is_some() => Ok(3),
        None if t.column("y").is_some() => Ok(2),
        None => Ok(1),
    }
}

fn check_int(f: &'static Field, col: &[f64], path: &Path) -> Result<(), DumpError> {
    if let ValueKind::Int { min, max } = f.kind {
        let ok = |v: f64| v.fract() == 0.0 && v >= min as f64 && v <= max as f64;
        if let Some(row) = col.iter().position(|&v| !ok(v)) {
            return Err(DumpError::NotInteger {
                path: path.to_path_buf(),
                column: f.name,
                row: row + 1,
                value: col[row],
                min,
                max,
            });
        }
    }
    Ok(())
}

/// Particles from a dump table written by this code, any earlier version
/// included. Restart dumps must hold every [`Group::Base`] column of their
/// dimension; plot dumps only positions. Absent columns keep the defaults of
/// [`Particles::push`] (zeros; `pnum` 1..=n; `s.rho` empty unless
/// `rho_evolved` is present). Derived `dump_rad` columns are not read back.
pub fn from_table(t: &Table, path: &Path) -> Result<LoadedDump, DumpError> {
    let dim = dump_dim(t, path)?;
    let plot = meta_str(t, "kind") == Some("plot");
    let required = FIELDS.iter().filter(|f| {
        f.dims.admits(dim) && f.group == Base && (!plot || ["x", "y", "z"].contains(&f.name))
    });
    for f in required {
        if t.column(f.name).is_none() {
            return Err(DumpError::MissingColumn {
                path: path.to_path_buf(),
                name: f.name,
            });
        }
    }
    let n = t.rows;
    let mut p = Particles::with_capacity(n);
    for _ in 0..n {
        p.push(Vec3::zeros(), Vec3::zeros(), 0.0, 0.0, 0.0, 0.0, 0, 0);
    }
    let mut ignored = Vec::new();
    for (name, col) in t.columns.iter().zip(&t.data) {
        let Some(f) = field(name) else {
            ignored.push(name.clone());
            continue;
        };
        if !f.dims.admits(dim) {
            return Err(DumpError::ColumnNotForDim {
                path: path.to_path_buf(),
                column: name.clone(),
                dim,
            });
        }
        check_int(f, col, path)?;
        if f.continuity_only {
            p.s.rho = vec![0.0; n];
        }
        for (i, &v) in col.iter().enumerate() {
            (f.set)(&mut p, i, v);
        }
    }
    Ok(LoadedDump {
        particles: p,
        dim,
        meta: t.meta.clone(),
        ignored,
    })
}

/// Write a dump file atomically (see [`fsutil::write_atomic`]).
pub fn write_dump(
    path: &Path,
    p: &Particles,
    opts: &DumpOptions,
    meta: Vec<(String, MetaValue)>,
) -> Result<(), DumpError> {
    let t = to_table(p, opts, meta)?;
    fsutil::write_atomic(path, |w| cdat::write_table(w, &t))?;
    Ok(())
}

/// Read a dump file.
pub fn read_dump(path: &Path) -> Result<LoadedDump, DumpError> {
    let text = std::fs::read_to_string(path).map_err(|source| DumpError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let t = cdat::read_table(&text, path)?;
    from_table(&t, path)
}

/// Dump file name: `s.00`, `s.15`, or with `three_digit` `s.000`. Numbers
/// past the width simply grow (`s.100`).
pub fn dump_name(prefix: &str, k: usize, three_digit: bool) -> String {
    if three_digit {
        format!("{prefix}.{k:03}")
    } else {
        format!("{prefix}.{k:02}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert_eq!(dump_name("s", 0, false), "s.00");
        assert_eq!(dump_name("s", 15, false), "s.15");
        assert_eq!(dump_name("p", 7, true), "p.007");
        assert_eq!(dump_name("s", 123, false), "s.123");
    }

    #[test]
    fn field_names_unique_and_valid() {
        for (i, f) in FIELDS.iter().enumerate() {
            assert!(FIELDS[..i].iter().all(|g| g.name != f.name), "{}", f.name);
            assert!(f
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_'));
        }
    }

    #[test]
    fn column_sets_per_dimension() {
        let o = |dim, plot| DumpOptions {
            dim,
            plot,
            ..Default::default()
        };
        let names =
            |o: &DumpOptions| -> Vec<&str> { fields(o).unwrap().iter().map(|f| f.name).collect() };
        assert_eq!(
            names(&o(1, false)),
            [
                "x", "vx", "density", "temp", "energy", "h", "pressure", "phase", "mass", "region",
                "pnum", "material", "eos_hist", "r0"
            ]
        );
        assert_eq!(names(&o(2, true)), ["x", "y", "density", "phase", "region"]);
        let mut p3 = o(3, true);
        p3.plot_extra = vec!["temp".into()];
        assert_eq!(
            names(&p3),
            ["x", "y", "z", "density", "temp", "phase", "region"]
        );
        p3.plot_extra = vec!["bogus".into()];
        assert!(matches!(fields(&p3), Err(DumpError::UnknownPlotField(_))));
        assert!(matches!(fields(&o(4, false)), Err(DumpError::BadDim(4))));
    }
}
