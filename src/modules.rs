//! Built-in ("pre-compiled") problems for `sphc b` (manual §2.1–2.2).
//!
//! `input.inp` in the data folder names a module with its first word; the
//! rest of the file is deck text whose statements override the module's:
//! a parameter set there replaces the module's value, a `set_region` block
//! replaces the module's block of the same name. Without `input.inp` the
//! default module runs ([`DEFAULT_MODULE`], §2.2: "Each version of SPHC is
//! set up to run a specific module problem by default"), and the run says so.

use std::path::Path;

use crate::error::DriverError;
use crate::problem::Problem;
use crate::script::{Deck, Item};

/// (name, description, deck text).
pub const MODULES: &[(&str, &str, &str)] = &[
    (
        "shock_mod",
        "the 4:1 shock tube of §4.1",
        include_str!("../inputs/shock.inp"),
    ),
    (
        "bop_mod",
        "the BURT ball on plate of §4.4 (2D cylindrical, strength, fracture)",
        include_str!("../inputs/burt.inp"),
    ),
];

/// The module `sphc b` runs when the data folder has no `input.inp`: the
/// ball on plate, the manual's installation test (§2.1).
pub const DEFAULT_MODULE: &str = "bop_mod";

/// Read `input.inp`, find its module and apply the overrides.
pub fn load_module_run(input: &Path, inputs_dir: Option<&Path>) -> Result<Problem, DriverError> {
    let text = if std::fs::symlink_metadata(input).is_err() {
        // no input.inp at all: the default module, unchanged (§2.2)
        eprintln!(
            "no {} : running the default module {DEFAULT_MODULE} (§2.2; input.inp names another)",
            input.display()
        );
        DEFAULT_MODULE.to_string()
    } else {
        read_input(input)?
    };
    module_problem(input, &text, inputs_dir)
}

/// The text of an existing `input.inp`.
fn read_input(input: &Path) -> Result<String, DriverError> {
    std::fs::read_to_string(input).map_err(|e| DriverError::Input {
        path: input.to_path_buf(),
        msg: format!("cannot read the module-run file ({e}); it names a module on its first line, e.g. `bop_mod`"),
    })
}

/// The module `text` names with its first word, with the rest of it
/// applied as overrides (`input` names the file in messages).
fn module_problem(
    input: &Path,
    text: &str,
    inputs_dir: Option<&Path>,
) -> Result<Problem, DriverError> {
    let trimmed = text.trim_start();
    let name: String = trimmed.split_whitespace().next().unwrap_or("").to_string();
    let Some(&(_, _, deck_text)) = MODULES.iter().find(|m| m.0 == name) else {
        let known: Vec<&str> = MODULES.iter().map(|m| m.0).collect();
        return Err(DriverError::Input {
            path: input.to_path_buf(),
            msg: format!(
                "unknown module '{name}'; the built-in modules are: {}",
                known.join(", ")
            ),
        });
    };
    // blank out the module name but keep line numbers for messages
    let offset = text.len() - trimmed.len();
    let mut rest = text.to_string();
    rest.replace_range(offset..offset + name.len(), &" ".repeat(name.len()));
    let base = inputs_dir.map(|d| d.to_path_buf());
    let vocab = &crate::params::Vocab;
    let label = format!("<module {name}>");
    let parse = |t: &str, label: &str, dir: Option<&Path>| {
        crate::script::parse_str_full(t, label, dir, inputs_dir, vocab)
            .map_err(crate::problem::LoadError::from)
    };
    let over = parse(&rest, &input.display().to_string(), input.parent())?;
    let plain = parse(deck_text, &label, base.as_deref())?;
    let (text, unknown) = with_variables(deck_text, &plain.variables, &over.variables, &rest);
    if let Some(v) = unknown.first() {
        let known: Vec<&str> = plain.variables.keys().map(|k| k.as_str()).collect();
        return Err(DriverError::Input {
            path: input.to_path_buf(),
            msg: format!(
                "'{v}' is set but never used, and is not an adjustable parameter of module {name} (its parameters: {}; docs/running.md)",
                if known.is_empty() { "none".to_string() } else { known.join(", ") }
            ),
        });
    }
    let module = parse(&text, &label, base.as_deref())?.deck;
    let over = over.deck;
    let deck = merge(module, over);
    Ok(crate::problem::build_problem(&deck).map_err(crate::problem::LoadError::from)?)
}

/// The module text with the overrides' user variables applied: after each
/// line of the module that assigns a variable `input.inp` sets, that value
/// is assigned again (variables are substituted as the deck is read, so the
/// module's later expressions — sizes, speeds, the spacing — see the new
/// value). Also the override variables the module does not have and
/// input.inp itself never uses (a misspelt parameter of the module).
fn with_variables(
    module: &str,
    mine: &std::collections::BTreeMap<String, f64>,
    over: &std::collections::BTreeMap<String, f64>,
    over_text: &str,
) -> (String, Vec<String>) {
    let assigns = |line: &str, v: &str| {
        let code = line.split('#').next().unwrap_or("").trim_start();
        code.strip_prefix(v)
            .is_some_and(|r| r.trim_start().starts_with('=') && !r.trim_start().starts_with("=="))
    };
    let mut out = String::with_capacity(module.len());
    for line in module.lines() {
        out.push_str(line);
        out.push('\n');
        for (v, x) in over.iter().filter(|(v, _)| mine.contains_key(*v)) {
            if assigns(line, v) {
                out.push_str(&format!("{v} = {x:?}\n"));
            }
        }
    }
    let uses = |v: &str| {
        over_text
            .lines()
            .map(|l| l.split('#').next().unwrap_or(""))
            .flat_map(|l| l.split(|c: char| !(c.is_alphanumeric() || c == '_')))
            .filter(|w| *w == v)
            .count()
    };
    let unknown = over
        .keys()
        .filter(|v| !mine.contains_key(*v) && uses(v) < 2)
        .cloned()
        .collect();
    (out, unknown)
}

/// The module deck with the overrides applied: an override replaces the
/// module's statement or block of the same name where it stands (so blocks
/// stay ahead of the builds that use them); anything new is appended.
pub fn merge(mut module: Deck, over: Deck) -> Deck {
    for item in over.items {
        let key = item.clone();
        let same = |m: &Item| match (m, &key) {
            (Item::Stmt(a), Item::Stmt(b)) => a.name == b.name,
            (Item::Block(a), Item::Block(b)) => a.kind == b.kind && a.name == b.name,
            _ => false,
        };
        match module.items.iter().position(same) {
            Some(k) => {
                module.items[k] = item;
                // any further copies in the module are dropped
                let mut seen = false;
                let keep: Vec<bool> = module
                    .items
                    .iter()
                    .map(|m| {
                        if same(m) {
                            let first = !seen;
                            seen = true;
                            first
                        } else {
                            true
                        }
                    })
                    .collect();
                let mut it = keep.iter();
                module.items.retain(|_| *it.next().unwrap_or(&true));
            }
            None => module.items.push(item),
        }
    }
    module
}
