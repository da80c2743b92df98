//! Persistent nearest-neighbour bonds and their per-bond state: the `.nbr`
//! files of §2.2 and §2.5 (s.##.nbr beside each restart dump of a strength
//! run, rs.nbr on restart).
//!
//! The VSP strength model (a later version) keeps, for each particle, bonds
//! to its nearest neighbours, each with a state that must survive a restart
//! exactly: the rest length, the plastic (yield) strain, the fracture flag.
//! This module is the container and its file format now, so that dumps and
//! restarts are ready: a CDAT table (docs/cdat.md, `kind = "bonds"`) with one
//! row per bond — `i j` (the particles' pnum), then one column per state
//! variable — written and read bit for bit like every dump.

use std::path::Path;

use crate::cdat::{self, CdatError, MetaValue, Table};
use crate::fsutil::{self, IoError};

/// Bonds between particles (by pnum) with named per-bond state columns.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Bonds {
    pub i: Vec<u64>,
    pub j: Vec<u64>,
    /// (name, unit, one value per bond), e.g. ("r0", "cm", ..), ("fractured", "1", ..).
    pub state: Vec<(String, String, Vec<f64>)>,
}

#[derive(Debug, thiserror::Error)]
pub enum BondsError {
    #[error(transparent)]
    Cdat(#[from] CdatError),
    #[error(transparent)]
    Io(#[from] IoError),
    #[error("{}: {msg}", path.display())]
    Bad {
        path: std::path::PathBuf,
        msg: String,
    },
}

impl Bonds {
    pub fn len(&self) -> usize {
        self.i.len()
    }
    pub fn is_empty(&self) -> bool {
        self.i.is_empty()
    }

    fn to_table(&self, meta: Vec<(String, MetaValue)>) -> Table {
        let mut columns = vec!["i".to_string(), "j".to_string()];
        let mut units = vec!["1".to_string(), "1".to_string()];
        let mut data = vec![
            self.i.iter().map(|&k| k as f64).collect(),
            self.j.iter().map(|&k| k as f64).collect(),
        ];
        for (name, unit, v) in &self.state {
            columns.push(name.clone());
            units.push(unit.clone());
            data.push(v.clone());
        }
        let mut all = vec![
            ("code".to_string(), MetaValue::Str("sphc".into())),
            (
                "code_version".to_string(),
                MetaValue::Str(env!("CARGO_PKG_VERSION").into()),
            ),
            ("kind".to_string(), MetaValue::Str("bonds".into())),
        ];
        all.extend(meta);
        Table {
            meta: all,
            columns,
            units,
            rows: self.len(),
            data,
        }
    }

    /// Write `path` atomically (temporary name, fsync, rename).
    pub fn write(&self, path: &Path, meta: Vec<(String, MetaValue)>) -> Result<(), BondsError> {
        let t = self.to_table(meta);
        fsutil::write_atomic(path, |w| cdat::write_table(w, &t))?;
        Ok(())
    }

    /// Read a `.nbr` file; `pnums` are the particles of the dump it belongs
    /// to: every bond must join two of them.
    pub fn read(path: &Path, pnums: &[u64]) -> Result<Bonds, BondsError> {
        let bad = |msg: String| BondsError::Bad {
            path: path.to_path_buf(),
            msg,
        };
        let text = std::fs::read_to_string(path).map_err(|e| bad(format!("cannot read: {e}")))?;
        let t = cdat::read_table(&text, path)?;
        match t.meta_get("kind") {
            Some(MetaValue::Str(k)) if k == "bonds" => {}
            other => {
                return Err(bad(format!(
                    "not a bond file (kind = {other:?}, expected \"bonds\")"
                )))
            }
        }
        if t.columns.len() < 2 || t.columns[0] != "i" || t.columns[1] != "j" {
            return Err(bad(
                "the first two columns must be i and j (the bonded particles' pnum)".into(),
            ));
        }
        let mut known: Vec<u64> = pnums.to_vec();
        known.sort_unstable();
        let as_pnum = |x: f64, row: usize, col: &str| -> Result<u64, BondsError> {
            if x >= 1.0
                && x.fract() == 0.0
                && x <= u64::MAX as f64
                && known.binary_search(&(x as u64)).is_ok()
            {
                Ok(x as u64)
            } else {
                Err(bad(format!(
                    "bond {} joins {col} = {x}, which is not a particle of the dump",
                    row + 1
                )))
            }
        };
        let mut b = Bonds::default();
        for row in 0..t.rows {
            b.i.push(as_pnum(t.data[0][row], row, "i")?);
            b.j.push(as_pnum(t.data[1][row], row, "j")?);
        }
        let units = |c: usize| t.units.get(c).cloned().unwrap_or_else(|| "1".into());
        for c in 2..t.columns.len() {
            b.state
                .push((t.columns[c].clone(), units(c), t.data[c].clone()));
        }
        Ok(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(tag: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("sphc-bonds-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn bonds_round_trip_bit_for_bit() {
        let b = Bonds {
            i: vec![1, 1, 2],
            j: vec![2, 3, 3],
            state: vec![
                ("r0".into(), "cm".into(), vec![0.1 + 0.2, 1e-300, -0.0]),
                ("fractured".into(), "1".into(), vec![0.0, 1.0, 0.0]),
            ],
        };
        let d = dir("rt");
        let p = d.join("s.01.nbr");
        b.write(&p, vec![("time".into(), MetaValue::Num(1e-6))])
            .unwrap();
        let r = Bonds::read(&p, &[1, 2, 3]).unwrap();
        assert_eq!(r.i, b.i);
        assert_eq!(r.j, b.j);
        for (a, c) in r.state.iter().zip(&b.state) {
            assert_eq!((&a.0, &a.1), (&c.0, &c.1));
            assert!(a
                .2
                .iter()
                .zip(&c.2)
                .all(|(x, y)| x.to_bits() == y.to_bits()));
        }
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn a_bond_to_an_unknown_particle_is_an_error() {
        let b = Bonds {
            i: vec![1],
            j: vec![9],
            state: vec![],
        };
        let d = dir("bad");
        let p = d.join("rs.nbr");
        b.write(&p, vec![]).unwrap();
        let e = Bonds::read(&p, &[1, 2]).unwrap_err().to_string();
        assert!(e.contains("rs.nbr") && e.contains("j = 9"), "{e}");
        std::fs::remove_dir_all(&d).ok();
    }
}
