//! CDAT: the text table format of every SPHC dump (restart `s.##`, plot
//! `p.##`, history). Manual §2.2 says "the data format for all dumps is CDAT,
//! which is a text file format (see Section 6)"; §6 is lost, so the format is
//! specified afresh in `docs/cdat.md`. This module is the format only: no
//! physics, no knowledge of particles (that is `crate::dump`).
//!
//! Layout (see `docs/cdat.md` for the full grammar):
//!
//! ```text
//! x vx density            <- line 1: column names (genfromtxt names=True needs this first)
//! # CDAT 1                <- line 2: format name and format version
//! # n = 2                 <- key = value metadata, `n` = row count
//! # code = "sphc"
//! # units = cm cm/s g/cm^3
//! 0.1 -0 2.7
//! 1e-300 5 2.7
//! ```
//!
//! Numbers are written by [`format_f64`] in shortest round-trip form, so
//! reading gives back the identical bits (−0.0 and subnormals included).

use std::io::Write;
use std::path::{Path, PathBuf};

use thiserror::Error;

/// Highest format version this code reads (and the one it writes).
pub const FORMAT_VERSION: u32 = 1;

/// Keys the format itself owns; a [`Table`]'s `meta` may not use them.
pub const RESERVED_KEYS: [&str; 2] = ["n", "units"];

/// One metadata value.
#[derive(Debug, Clone, PartialEq)]
pub enum MetaValue {
    Num(f64),
    Int(i64),
    Str(String),
    Bool(bool),
}

/// A CDAT table held in memory. `data` is column-major: `data[col][row]`.
/// `units` is either empty (unknown, e.g. an older file without a units
/// line) or has one entry per column.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub meta: Vec<(String, MetaValue)>,
    pub columns: Vec<String>,
    pub units: Vec<String>,
    pub rows: usize,
    pub data: Vec<Vec<f64>>,
}

impl Table {
    /// The value of metadata key `key`, if present.
    pub fn meta_get(&self, key: &str) -> Option<&MetaValue> {
        self.meta.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    /// The column named `name`, if present.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .position(|c| c == name)
            .map(|i| self.data[i].as_slice())
    }
}

/// Errors of reading (every variant names `path:line`, 1-based) and writing.
#[derive(Debug, Error)]
pub enum CdatError {
    #[error("{}:{line}: missing column header: the first line must be the column names, found {found:?}", path.display())]
    MissingHeader {
        path: PathBuf,
        line: usize,
        found: String,
    },
    #[error("{}:{line}: missing format line: expected `# CDAT <version>` right after the column names, found {found:?}", path.display())]
    MissingFormat {
        path: PathBuf,
        line: usize,
        found: String,
    },
    #[error("{}:{line}: written by a newer format version {version}; this code reads up to {FORMAT_VERSION}", path.display())]
    FutureVersion {
        path: PathBuf,
        line: usize,
        version: u32,
    },
    #[error("{}:{line}: invalid column name {name:?} (names are identifiers: a letter or _, then letters, digits or _)", path.display())]
    BadColumnName {
        path: PathBuf,
        line: usize,
        name: String,
    },
    #[error("{}:{line}: duplicate column {name:?}", path.display())]
    DuplicateColumn {
        path: PathBuf,
        line: usize,
        name: String,
    },
    #[error("{}:{line}: bad metadata line: {reason}", path.display())]
    BadMeta {
        path: PathBuf,
        line: usize,
        reason: String,
    },
    #[error("{}:{line}: duplicate metadata key {key:?}", path.display())]
    DuplicateKey {
        path: PathBuf,
        line: usize,
        key: String,
    },
    #[error("{}:{line}: units line has {found} entries for {expected} columns", path.display())]
    UnitsCount {
        path: PathBuf,
        line: usize,
        expected: usize,
        found: usize,
    },
    #[error("{}:{line}: column {column:?}: not a number: {text:?}", path.display())]
    BadNumber {
        path: PathBuf,
        line: usize,
        column: String,
        text: String,
    },
    #[error("{}:{line}: column {column:?}: non-finite value {text:?} (NaN and infinities are not allowed)", path.display())]
    NonFiniteCell {
        path: PathBuf,
        line: usize,
        column: String,
        text: String,
    },
    #[error("{}:{line}: row has {found} values for {expected} columns", path.display())]
    WrongColumnCount {
        path: PathBuf,
        line: usize,
        expected: usize,
        found: usize,
    },
    #[error("{}:{line}: header says n = {declared} rows but the file has {found}", path.display())]
    RowCountMismatch {
        path: PathBuf,
        line: usize,
        declared: usize,
        found: usize,
    },
    #[error("cannot write column {column:?}, row {row}: non-finite value {value}")]
    NonFinite {
        column: String,
        row: usize,
        value: f64,
    },
    #[error("cannot write metadata {key:?}: non-finite value {value}")]
    NonFiniteMeta { key: String, value: f64 },
    #[error("invalid table: {reason}")]
    BadTable { reason: String },
    #[error("write failed: {0}")]
    Io(#[from] std::io::Error),
}

/// Shortest decimal text that parses back to exactly `x` (Rust's `{}` for
/// 1e-5 ≤ |x| < 1e16, `{:e}` otherwise; zeros as `0` / `-0`).
/// Non-finite input gives `NaN`/`inf` text, which writers must reject first.
pub fn format_f64(x: f64) -> String {
    let mut s = String::new();
    push_f64(&mut s, x);
    s
}

/// [`format_f64`] appended to `out`, without an allocation of its own (the
/// dump writer's inner loop).
///
/// The digits come from `ryu` (about 3× faster than the standard library's
/// formatting, which was most of a dump's write time). Both give the
/// shortest digit string that parses back to `x`, and of the shortest the
/// closest; they differ only when `x` lies exactly half-way between two
/// shortest candidates, where the standard library takes the upper and
/// `ryu` the even one. Such an `x` is found from its bits
/// ([`maybe_half_way`]) and written by the standard library, so the bytes
/// are those of the standard-library writer for every `x` (the unit test
/// compares the two on 2e7 values, ties included).
pub fn push_f64(out: &mut String, x: f64) {
    if x == 0.0 {
        out.push_str(if x.is_sign_negative() { "-0" } else { "0" });
    } else if maybe_half_way(x.abs()) {
        push_f64_std(out, x);
    } else {
        let mut buf = ryu::Buffer::new();
        let s = buf.format_finite(x);
        // ryu lays numbers out as `{}` for 1e-5 <= |x| < 1e16 and as `{:e}`
        // outside, except that it writes whole numbers with ".0".
        out.push_str(s.strip_suffix(".0").unwrap_or(s));
    }
}

/// The standard library's shortest round-trip text (`{}` for
/// 1e-5 ≤ |x| < 1e16, `{:e}` otherwise): the reference [`push_f64`] keeps.
fn push_f64_std(out: &mut String, x: f64) {
    use std::fmt::Write as _;
    // writing to a String cannot fail
    if (1e-5..1e16).contains(&x.abs()) {
        let _ = write!(out, "{x}");
    } else {
        let _ = write!(out, "{x:e}");
    }
}

/// 5^j for j < 27 (5^26 < 2^61).
const POW5: [u64; 27] = {
    let mut t = [1u64; 27];
    let mut i = 1;
    while i < 27 {
        t[i] = t[i - 1] * 5;
        i += 1;
    }
    t
};

/// Could `a > 0` lie exactly half-way between two shortest n-digit
/// candidates D·10^p and (D + 1)·10^p? Then a = (10D + 5)·10^(p−1) exactly:
/// its decimal expansion ends in 5 and has n + 1 digits, and since both
/// candidates are within half an ulp (2^−53 a) of a, 10^−n ≤ 2^−52, so
/// n ≥ 16 and the expansion has 17 or 18 digits (n ≤ 17). With a = m·2^k,
/// m odd: for k < 0 the expansion is m·5^−k (no trailing zero, m·5^−k
/// being odd); for k ≥ 0 it is m·2^k without its trailing zeros. True
/// (write it with the standard library) when that has 16–18 digits and ends
/// in 5, or when a ≥ 2^127 is too large to tell cheaply.
fn maybe_half_way(a: f64) -> bool {
    const LOW: u128 = 1_000_000_000_000_000;
    const HIGH: u128 = 1_000_000_000_000_000_000;
    let bits = a.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1u64 << 52) - 1);
    let (mut m, mut k) = if e == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), e - 1075)
    };
    let tz = m.trailing_zeros();
    m >>= tz;
    k += tz as i32;
    let expansion = if k < 0 {
        match POW5.get((-k) as usize) {
            Some(&p5) => m as u128 * p5 as u128,
            None => return false, // m·5^j ≥ 5^27 > 10^18
        }
    } else {
        if (64 - m.leading_zeros()) as i32 + k > 127 {
            return true;
        }
        let mut v = (m as u128) << k;
        while v.is_multiple_of(10) {
            v /= 10;
        }
        v
    };
    expansion % 10 == 5 && (LOW..HIGH).contains(&expansion)
}

fn is_identifier(s: &str) -> bool {
    let mut ch = s.chars();
    match ch.next() {
        Some(c) if c.is_ascii_alphabetic() || c == '_' => {}
        _ => return false,
    }
    ch.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn is_unit_token(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_graphic() && c != '#')
}

fn bad(reason: impl Into<String>) -> CdatError {
    CdatError::BadTable {
        reason: reason.into(),
    }
}

/// Escape a string for a quoted metadata value.
fn quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Text of a metadata value. A `Num` always shows a `.` or an exponent, so
/// the reader can tell it from an `Int`.
fn format_meta(key: &str, v: &MetaValue) -> Result<String, CdatError> {
    Ok(match v {
        MetaValue::Num(x) => {
            if !x.is_finite() {
                return Err(CdatError::NonFiniteMeta {
                    key: key.to_string(),
                    value: *x,
                });
            }
            let s = format_f64(*x);
            if s.contains(['.', 'e']) {
                s
            } else {
                s + ".0"
            }
        }
        MetaValue::Int(i) => i.to_string(),
        MetaValue::Str(s) => quote(s),
        MetaValue::Bool(b) => b.to_string(),
    })
}

/// Check the parts of a header that a writer supplies.
fn check_header(
    meta: &[(String, MetaValue)],
    columns: &[String],
    units: &[String],
) -> Result<(), CdatError> {
    if columns.is_empty() {
        return Err(bad("a table needs at least one column"));
    }
    for (i, c) in columns.iter().enumerate() {
        if !is_identifier(c) {
            return Err(bad(format!("invalid column name {c:?}")));
        }
        if columns[..i].contains(c) {
            return Err(bad(format!("duplicate column {c:?}")));
        }
    }
    if !units.is_empty() && units.len() != columns.len() {
        return Err(bad(format!(
            "{} units for {} columns",
            units.len(),
            columns.len()
        )));
    }
    if let Some(u) = units.iter().find(|u| !is_unit_token(u)) {
        return Err(bad(format!("invalid unit {u:?} (no spaces or '#')")));
    }
    for (i, (k, _)) in meta.iter().enumerate() {
        if !is_identifier(k) {
            return Err(bad(format!("invalid metadata key {k:?}")));
        }
        if RESERVED_KEYS.contains(&k.as_str()) {
            return Err(bad(format!(
                "metadata key {k:?} is reserved for the format"
            )));
        }
        if meta[..i].iter().any(|(k2, _)| k2 == k) {
            return Err(bad(format!("duplicate metadata key {k:?}")));
        }
    }
    Ok(())
}

/// Write the header (column line, format line, `n` when known, metadata,
/// units). With `n = None` the file is open-ended (a history file whose rows
/// are appended later with [`format_row`]).
pub fn write_header(
    w: &mut impl Write,
    meta: &[(String, MetaValue)],
    columns: &[String],
    units: &[String],
    n: Option<usize>,
) -> Result<(), CdatError> {
    check_header(meta, columns, units)?;
    writeln!(w, "{}", columns.join(" "))?;
    writeln!(w, "# CDAT {FORMAT_VERSION}")?;
    if let Some(n) = n {
        writeln!(w, "# n = {n}")?;
    }
    for (k, v) in meta {
        writeln!(w, "# {k} = {}", format_meta(k, v)?)?;
    }
    if !units.is_empty() {
        writeln!(w, "# units = {}", units.join(" "))?;
    }
    Ok(())
}

/// One data row (without newline); `row` is only used to name an error.
pub fn format_row(values: &[f64], columns: &[String], row: usize) -> Result<String, CdatError> {
    if values.len() != columns.len() {
        return Err(bad(format!(
            "row {row} has {} values for {} columns",
            values.len(),
            columns.len()
        )));
    }
    let mut line = String::with_capacity(values.len() * 12);
    for (j, &x) in values.iter().enumerate() {
        if !x.is_finite() {
            return Err(CdatError::NonFinite {
                column: columns[j].clone(),
                row,
                value: x,
            });
        }
        if j > 0 {
            line.push(' ');
        }
        push_f64(&mut line, x);
    }
    Ok(line)
}

/// Everything [`write_table`] checks before writing a byte: shapes, names,
/// units, metadata and that every value is finite.
pub fn check_table(t: &Table) -> Result<(), CdatError> {
    check_header(&t.meta, &t.columns, &t.units)?;
    if t.data.len() != t.columns.len() {
        return Err(bad(format!(
            "{} data columns for {} names",
            t.data.len(),
            t.columns.len()
        )));
    }
    if let Some((j, c)) = t.data.iter().enumerate().find(|(_, c)| c.len() != t.rows) {
        return Err(bad(format!(
            "column {:?} has {} values for {} rows",
            t.columns[j],
            c.len(),
            t.rows
        )));
    }
    for (j, col) in t.data.iter().enumerate() {
        if let Some(row) = col.iter().position(|x| !x.is_finite()) {
            return Err(CdatError::NonFinite {
                column: t.columns[j].clone(),
                row,
                value: col[row],
            });
        }
    }
    for (k, v) in &t.meta {
        format_meta(k, v)?;
    }
    Ok(())
}

/// Write a whole table. Every check of [`check_table`] runs before the first
/// byte; only an I/O error can leave a partial file, so write through
/// `crate::fsutil::write_atomic`.
pub fn write_table(w: &mut impl Write, t: &Table) -> Result<(), CdatError> {
    use rayon::prelude::*;
    check_table(t)?;
    write_header(w, &t.meta, &t.columns, &t.units, Some(t.rows))?;
    // Rows are formatted in parallel in fixed blocks and written in order,
    // so the bytes do not depend on the thread count.
    let blocks: Vec<usize> = (0..t.rows).step_by(ROWS_PER_BLOCK).collect();
    for batch in blocks.chunks(BLOCKS_PER_BATCH) {
        let texts: Vec<String> = batch
            .par_iter()
            .map(|&start| format_block(t, start..(start + ROWS_PER_BLOCK).min(t.rows)))
            .collect();
        for text in &texts {
            w.write_all(text.as_bytes())?;
        }
    }
    Ok(())
}

/// Rows per parallel formatting task of [`write_table`].
const ROWS_PER_BLOCK: usize = 2048;
/// Blocks formatted before they are written: bounds the text held in memory
/// (about 64 blocks × 2048 rows × 200 bytes = 26 MB for a wide dump).
const BLOCKS_PER_BATCH: usize = 64;

/// Rows `rows` of a checked table as text, one line each.
fn format_block(t: &Table, rows: std::ops::Range<usize>) -> String {
    let mut out = String::with_capacity(rows.len() * t.columns.len() * 20);
    for row in rows {
        for (j, col) in t.data.iter().enumerate() {
            if j > 0 {
                out.push(' ');
            }
            push_f64(&mut out, col[row]);
        }
        out.push('\n');
    }
    out
}

/// Read state: where we are in the file.
struct Reader<'a> {
    path: &'a Path,
}

impl Reader<'_> {
    fn meta_err(&self, line: usize, reason: impl Into<String>) -> CdatError {
        CdatError::BadMeta {
            path: self.path.to_path_buf(),
            line,
            reason: reason.into(),
        }
    }

    fn unquote(&self, line: usize, s: &str) -> Result<String, CdatError> {
        let body = &s[1..];
        let mut out = String::new();
        let mut it = body.char_indices();
        while let Some((i, c)) = it.next() {
            match c {
                '"' => {
                    if !body[i + 1..].trim().is_empty() {
                        return Err(self.meta_err(line, "text after the closing quote"));
                    }
                    return Ok(out);
                }
                '\\' => match it.next().map(|(_, c)| c) {
                    Some('"') => out.push('"'),
                    Some('\\') => out.push('\\'),
                    Some('n') => out.push('\n'),
                    Some('r') => out.push('\r'),
                    Some('t') => out.push('\t'),
                    Some('u') => {
                        let rest = &body[i + 2..];
                        let close = rest
                            .find('}')
                            .filter(|_| rest.starts_with('{'))
                            .ok_or_else(|| self.meta_err(line, "bad \\u{...} escape"))?;
                        let ch = u32::from_str_radix(&rest[1..close], 16)
                            .ok()
                            .and_then(char::from_u32)
                            .ok_or_else(|| self.meta_err(line, "bad \\u{...} escape"))?;
                        out.push(ch);
                        // Skip the `{hex}` just consumed.
                        for _ in 0..rest[..=close].chars().count() {
                            it.next();
                        }
                    }
                    _ => return Err(self.meta_err(line, "unknown escape in string")),
                },
                c => out.push(c),
            }
        }
        Err(self.meta_err(line, "unterminated string"))
    }

    fn parse_value(&self, line: usize, s: &str) -> Result<MetaValue, CdatError> {
        if s.starts_with('"') {
            return self.unquote(line, s).map(MetaValue::Str);
        }
        match s {
            "true" => return Ok(MetaValue::Bool(true)),
            "false" => return Ok(MetaValue::Bool(false)),
            _ => {}
        }
        let digits = s.strip_prefix(['+', '-']).unwrap_or(s);
        if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) {
            return s
                .parse::<i64>()
                .map(MetaValue::Int)
                .map_err(|_| self.meta_err(line, format!("integer out of range: {s:?}")));
        }
        match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(MetaValue::Num(x)),
            Ok(_) => Err(self.meta_err(line, format!("non-finite number {s:?}"))),
            Err(_) => Err(self.meta_err(line, format!("not a value: {s:?}"))),
        }
    }
}

/// Parse a CDAT text. `path` only names errors. Accepts every format version
/// up to [`FORMAT_VERSION`]; blank lines are ignored, and `#` lines after the
/// first data row are comments.
pub fn read_table(text: &str, path: &Path) -> Result<Table, CdatError> {
    let rd = Reader { path };
    let pb = || path.to_path_buf();
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());

    // 1. Column names.
    let (hline, header) = lines.next().unwrap_or((1, ""));
    if header.is_empty() || header.starts_with('#') {
        return Err(CdatError::MissingHeader {
            path: pb(),
            line: hline,
            found: header.to_string(),
        });
    }
    let mut columns: Vec<String> = Vec::new();
    for name in header.split_ascii_whitespace() {
        if !is_identifier(name) {
            // A first line of numbers means the header line is missing.
            return Err(if name.parse::<f64>().is_ok() {
                CdatError::MissingHeader {
                    path: pb(),
                    line: hline,
                    found: header.to_string(),
                }
            } else {
                CdatError::BadColumnName {
                    path: pb(),
                    line: hline,
                    name: name.to_string(),
                }
            });
        }
        if columns.iter().any(|c| c == name) {
            return Err(CdatError::DuplicateColumn {
                path: pb(),
                line: hline,
                name: name.to_string(),
            });
        }
        columns.push(name.to_string());
    }

    // 2. Format line.
    let (fline, ftext) = lines.next().unwrap_or((hline + 1, ""));
    let version = ftext
        .strip_prefix('#')
        .map(str::split_ascii_whitespace)
        .and_then(|mut w| match (w.next(), w.next(), w.next()) {
            (Some("CDAT"), Some(v), None) => v.parse::<u32>().ok(),
            _ => None,
        })
        .ok_or_else(|| CdatError::MissingFormat {
            path: pb(),
            line: fline,
            found: ftext.to_string(),
        })?;
    if version == 0 {
        return Err(CdatError::MissingFormat {
            path: pb(),
            line: fline,
            found: ftext.to_string(),
        });
    }
    if version > FORMAT_VERSION {
        return Err(CdatError::FutureVersion {
            path: pb(),
            line: fline,
            version,
        });
    }

    // 3. Metadata, then rows.
    let mut meta: Vec<(String, MetaValue)> = Vec::new();
    let mut units: Vec<String> = Vec::new();
    let mut declared_n: Option<(usize, usize)> = None;
    let mut seen_keys: Vec<String> = Vec::new();
    let mut data: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let mut rows = 0usize;
    let mut in_rows = false;
    for (ln, l) in lines {
        if let Some(body) = l.strip_prefix('#') {
            if in_rows {
                continue;
            }
            let (key, value) = body
                .split_once('=')
                .map(|(k, v)| (k.trim(), v.trim()))
                .ok_or_else(|| rd.meta_err(ln, "expected `# key = value`"))?;
            if !is_identifier(key) {
                return Err(rd.meta_err(ln, format!("invalid key {key:?}")));
            }
            if seen_keys.iter().any(|k| k == key) {
                return Err(CdatError::DuplicateKey {
                    path: pb(),
                    line: ln,
                    key: key.to_string(),
                });
            }
            seen_keys.push(key.to_string());
            match key {
                "units" => {
                    units = value.split_ascii_whitespace().map(String::from).collect();
                    if units.len() != columns.len() {
                        return Err(CdatError::UnitsCount {
                            path: pb(),
                            line: ln,
                            expected: columns.len(),
                            found: units.len(),
                        });
                    }
                }
                "n" => {
                    let n = value.parse::<usize>().map_err(|_| {
                        rd.meta_err(ln, format!("n must be a count, got {value:?}"))
                    })?;
                    declared_n = Some((n, ln));
                }
                _ => meta.push((key.to_string(), rd.parse_value(ln, value)?)),
            }
            continue;
        }
        in_rows = true;
        let mut count = 0usize;
        for (j, cell) in l.split_ascii_whitespace().enumerate() {
            count += 1;
            if j >= columns.len() {
                continue;
            }
            let x = cell.parse::<f64>().map_err(|_| CdatError::BadNumber {
                path: pb(),
                line: ln,
                column: columns[j].clone(),
                text: cell.to_string(),
            })?;
            if !x.is_finite() {
                return Err(CdatError::NonFiniteCell {
                    path: pb(),
                    line: ln,
                    column: columns[j].clone(),
                    text: cell.to_string(),
                });
            }
            data[j].push(x);
        }
        if count != columns.len() {
            return Err(CdatError::WrongColumnCount {
                path: pb(),
                line: ln,
                expected: columns.len(),
                found: count,
            });
        }
        rows += 1;
    }
    if let Some((n, ln)) = declared_n {
        if n != rows {
            return Err(CdatError::RowCountMismatch {
                path: pb(),
                line: ln,
                declared: n,
                found: rows,
            });
        }
    }
    Ok(Table {
        meta,
        columns,
        units,
        rows,
        data,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_examples() {
        assert_eq!(format_f64(0.0), "0");
        assert_eq!(format_f64(-0.0), "-0");
        assert_eq!(format_f64(1.0), "1");
        assert_eq!(format_f64(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(format_f64(1e300), "1e300");
        assert_eq!(format_f64(-2.5e-7), "-2.5e-7");
        assert_eq!(format_f64(1e16), "1e16");
        assert_eq!(format_f64(1e-5), "0.00001");
        // exactly half-way between two 17-digit candidates: the upper one
        assert_eq!(
            format_f64(25162075611.0 + 61.0 / 128.0),
            "25162075611.476563"
        );
    }

    /// The fast writer gives the standard library's bytes for every kind of
    /// number: random bit patterns (every exponent, subnormals), random
    /// values of every scale, whole numbers, dyadic fractions (where exact
    /// half-way cases live) and large integers.
    #[test]
    fn fast_formatting_is_the_standard_librarys() {
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut checked = 0;
        let mut check = |x: f64| {
            if !x.is_finite() || x == 0.0 {
                return;
            }
            let (mut fast, mut reference) = (String::new(), String::new());
            push_f64(&mut fast, x);
            push_f64_std(&mut reference, x);
            assert_eq!(fast, reference, "{x:?}");
            checked += 1;
        };
        for _ in 0..200_000 {
            check(f64::from_bits(next()));
            let unit = (next() >> 11) as f64 / (1u64 << 53) as f64;
            check(unit * 10f64.powi((next() % 80) as i32 - 40));
            let j = next() % 12;
            let whole = (next() % (1u64 << (52 - j))) as f64;
            let part = (next() % (1u64 << j)) as f64 / (1u64 << j) as f64;
            check(whole + part);
            check(-(whole + part));
            check(((next() >> 11) as f64) * 2f64.powi((next() % 90) as i32));
            check((next() % 100_000) as f64);
        }
        assert!(checked > 1_000_000);
    }

    #[test]
    fn quoted_strings_round_trip() {
        let rd = Reader {
            path: Path::new("t"),
        };
        let s = "a \"b\" \\ c\nd\te\u{1}é";
        assert_eq!(rd.unquote(1, &quote(s)).unwrap(), s);
    }
}
