//! Options whose physics is not in this version are refused with file:line
//! (issue 9 items 2–7): the switches that turn a missing feature on, every
//! option only such a feature reads (set at all it would have no effect),
//! set_units, region h_vary and material thmcon — all of a deck's refusals
//! in one run, and bounded smooth_vars.

use sphc::config::check_supported;
use sphc::problem::load_str;

const REGION: &str = "set_region gas\n material pg\n eos pg\n gamma = 5/3\n mu = 1\n density = 1\nend_region\nbegin_region gas\n do_block 1\nend_region\n";

/// The refusal message of a deck that loads (None: accepted).
fn refusals(text: &str) -> Option<String> {
    let pr = load_str(text, "t.inp", None).unwrap_or_else(|e| panic!("{e}\n{text}"));
    check_supported(&pr).err().map(|e| e.to_string())
}

#[test]
fn a_plain_deck_is_accepted() {
    assert_eq!(refusals(&format!("dx = 0.1\n{REGION}")), None);
}

#[test]
fn each_option_of_a_missing_feature_is_refused_at_its_line() {
    // (statement, its line in the deck, a word the message must hold)
    // (per_offset on a face that is not periodic: periodic::periodic_deck_errors_name_their_line)
    let cases = [
        ("hsr_mult = 0.5", "hsr_mult"),
        ("slip_regions = 0.5", "slip_regions"),
        ("divide_mult = 3", "divide_mult"),
        ("set_units length mm 10", "set_units"),
    ];
    for (stmt, word) in cases {
        let m = refusals(&format!("dx = 0.1\n{stmt}\n{REGION}"))
            .unwrap_or_else(|| panic!("{stmt} accepted"));
        assert!(m.starts_with("t.inp:2:"), "{stmt}: {m}");
        assert!(m.contains(word) && m.contains("no effect"), "{stmt}: {m}");
    }
    let region_cases = [
        "fracture = true",
        "slip = 0.5",
        "weibull 1 2",
        "weibull2",
        "jc_params 0.3",
        "strain_rate 0.06",
        "temp_soft 1",
        "h_vary = false",
    ];
    for stmt in region_cases {
        let deck = format!(
            "dx = 0.1\nset_region gas\n material pg\n eos pg\n gamma = 5/3\n mu = 1\n density = 1\n {stmt}\nend_region\nbegin_region gas\n do_block 1\nend_region\n"
        );
        let m = refusals(&deck).unwrap_or_else(|| panic!("region {stmt} accepted"));
        let name = stmt.split([' ', '=']).next().unwrap();
        assert!(m.starts_with("t.inp:8:"), "{stmt}: {m}");
        assert!(
            m.contains(name) && m.contains("region 'gas'"),
            "{stmt}: {m}"
        );
    }
    let m = refusals(&format!(
        "dx = 0.1\nset_material pg\n thmcon = 1e5\nend_material\n{REGION}"
    ))
    .unwrap();
    assert!(m.starts_with("t.inp:3:") && m.contains("thmcon"), "{m}");
}

#[test]
fn every_refusal_of_a_deck_is_reported_in_one_run() {
    // strength with 1D radial geometry and damage (§3.13) are both refused,
    // and both are reported by the one run
    let deck = format!(
        "dimension = 1\ndx = 0.1\nstrength_model = elastic\ndamage = true\ncylindrical = true\n{REGION}"
    );
    let m = refusals(&deck).unwrap();
    for (line, word) in [(3, "strength"), (4, "damage")] {
        assert!(
            m.lines()
                .any(|l| l.starts_with(&format!("t.inp:{line}:")) && l.contains(word)),
            "line {line} ({word}) missing in:\n{m}"
        );
    }
    assert!(m.contains("2 statements of the deck are refused"), "{m}");
}

#[test]
fn smooth_vars_is_bounded() {
    for bad in [
        "smooth_vars = 4294967296",
        "smooth_vars = 101",
        "smooth_vars = -1",
    ] {
        let e = load_str(&format!("dx = 0.1\n{bad}\n{REGION}"), "t.inp", None).unwrap_err();
        assert!(e.to_string().contains("out of range"), "{bad}: {e}");
    }
    assert!(load_str(
        &format!("dx = 0.1\nsmooth_vars = 100\n{REGION}"),
        "t.inp",
        None
    )
    .is_ok());
}

/// What docs/parameters.md promises for dump_eos is what a dump holds.
#[test]
fn dump_eos_columns_are_the_documented_ones() {
    let opts = |eos| sphc::dump::DumpOptions {
        dim: 1,
        dump_eos: eos,
        ..Default::default()
    };
    let names = |o| -> Vec<&str> {
        sphc::dump::fields(&o)
            .unwrap()
            .iter()
            .map(|f| f.name())
            .collect()
    };
    let base = names(opts(false));
    let extra: Vec<&str> = names(opts(true))
        .into_iter()
        .filter(|n| !base.contains(n))
        .collect();
    assert_eq!(extra, ["art_visc", "rhodelv"]);
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/parameters.md"))
        .unwrap();
    let row = doc.lines().find(|l| l.starts_with("| `dump_eos`")).unwrap();
    for c in &extra {
        assert!(row.contains(c), "{row}");
    }
    assert!(row.contains("not written"), "{row}");
}
