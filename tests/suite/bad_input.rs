//! Bad input to the `sphc` command: each case starts the built binary and
//! checks a non-zero exit, a message that names file:line:column (where there
//! is a file) and what was expected, no panic, and nothing left in the data
//! folder (no s.00, no half-written *.tmp.* file).

use crate::common;

use common::runs::TempDir;
use std::path::Path;
use std::process::{Command, Output};

fn shock_text() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("inputs/shock.inp");
    std::fs::read_to_string(p).expect("inputs/shock.inp")
}

/// inputs/shock.inp with one line replaced (asserting the line is there).
fn shock_with(line: usize, old: &str, new: &str) -> String {
    let text = shock_text();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    assert!(
        lines[line - 1].contains(old),
        "shock.inp:{line} is {:?}, not {old:?}",
        lines[line - 1]
    );
    lines[line - 1] = lines[line - 1].replace(old, new);
    lines.join("\n") + "\n"
}

fn sphc(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sphc"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("start sphc")
}

/// Run `args` in `dir`; it must fail cleanly. Returns stderr.
fn fails(dir: &Path, args: &[&str]) -> String {
    let o = sphc(dir, args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(
        !o.status.success(),
        "sphc {args:?} succeeded; stdout:\n{}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(!err.contains("panicked"), "panic: {err}");
    assert!(err.starts_with("sphc: "), "{err}");
    err
}

/// Nothing but the given files in `dir`: no dump, no temp file.
fn only(dir: &Path, allowed: &[&str]) {
    for e in std::fs::read_dir(dir).expect("read dir") {
        let name = e.expect("entry").file_name().to_string_lossy().into_owned();
        assert!(
            allowed.contains(&name.as_str()),
            "{name} left in {}",
            dir.display()
        );
    }
}

/// Write `files` into a fresh folder, run `sphc s i deck.inp data` and
/// `sphc i deck.inp data` and return the message (the same for both).
fn deck_fails(test: &str, files: &[(&str, &str)]) -> String {
    let d = TempDir::new(test);
    for (name, text) in files {
        std::fs::write(d.path().join(name), text).unwrap();
    }
    std::fs::create_dir(d.path().join("data")).unwrap();
    let setup = fails(d.path(), &["s", "i", "deck.inp", "data"]);
    only(&d.path().join("data"), &[]);
    let run = fails(d.path(), &["i", "deck.inp", "data"]);
    only(&d.path().join("data"), &[]);
    let names: Vec<&str> = files.iter().map(|f| f.0).chain(["data"]).collect();
    only(d.path(), &names);
    assert_eq!(setup, run);
    setup
}

fn has(err: &str, parts: &[&str]) {
    for p in parts {
        assert!(err.contains(p), "expected {p:?} in: {err}");
    }
}

#[test]
fn unknown_command() {
    let e = deck_fails(
        "unknown-cmd",
        &[("deck.inp", "dimension = 1\nfrobnicate 3\n")],
    );
    has(
        &e,
        &["deck.inp:2:1:", "unknown command 'frobnicate'", "expected"],
    );
}

#[test]
fn bad_expression() {
    // the line ends where a value should follow '+': column 25
    let e = deck_fails(
        "bad-expr",
        &[("deck.inp", "dimension = 1\nmax_time = 1.5e-6 * (2 +\n")],
    );
    has(&e, &["deck.inp:2:25:", "expected a value"]);
}

#[test]
fn undefined_variable() {
    let e = deck_fails(
        "undef-var",
        &[("deck.inp", "dimension = 1\nmax_time = foo * 2\n")],
    );
    has(
        &e,
        &["deck.inp:2:12:", "undefined variable 'foo'", "expected"],
    );
}

#[test]
fn reassigned_constant() {
    let e = deck_fails(
        "reassign-const",
        &[("deck.inp", "constant\na = 1\nconstant false\na = 2\n")],
    );
    has(
        &e,
        &[
            "deck.inp:4:1:",
            "cannot re-assign 'a'",
            "constant at deck.inp:2:1",
        ],
    );
}

#[test]
fn unterminated_block() {
    let e = deck_fails(
        "unterm-block",
        &[("deck.inp", "set_region \"r\"\n  material pg\n  eos pg\n")],
    );
    has(
        &e,
        &["deck.inp:1:1:", "expected 'end_region'", "end of file"],
    );
}

#[test]
fn unterminated_string() {
    let e = deck_fails("unterm-string", &[("deck.inp", "problem_title \"abc\n")]);
    has(
        &e,
        &[
            "deck.inp:1:15:",
            "unterminated string",
            "expected a closing",
        ],
    );
}

#[test]
fn missing_read_file_target() {
    let e = deck_fails(
        "missing-include",
        &[(
            "deck.inp",
            "dimension = 1\nread_file \"no-such-file.inp\"\n",
        )],
    );
    has(&e, &["deck.inp:2:1:", "cannot find 'no-such-file.inp'"]);
}

#[test]
fn include_cycle() {
    let e = deck_fails(
        "include-cycle",
        &[
            ("deck.inp", "read_file \"a.inp\"\n"),
            ("a.inp", "dimension = 1\nread_file \"deck.inp\"\n"),
        ],
    );
    has(
        &e,
        &[
            "a.inp:2:1:",
            "read_file cycle",
            "deck.inp -> a.inp -> deck.inp",
        ],
    );
}

#[test]
fn begin_region_of_undefined_region() {
    let deck = shock_with(39, "\"low den\"", "\"low dens\"");
    let e = deck_fails("undef-region", &[("deck.inp", &deck)]);
    has(
        &e,
        &[
            "deck.inp:39:1:",
            "begin_region \"low dens\"",
            "no set_region defines",
        ],
    );
}

#[test]
fn wrong_number_of_arguments() {
    let e = deck_fails("nargs-param", &[("deck.inp", "dimension = 1 2\n")]);
    has(
        &e,
        &[
            "deck.inp:1:1:",
            "`dimension` expects an integer",
            "2 argument",
        ],
    );
    let e = deck_fails("nargs-cmd", &[("deck.inp", "boundary xmin\n")]);
    has(
        &e,
        &[
            "deck.inp:1:1:",
            "wrong number of arguments",
            "boundary FACE TYPE [POSITION]",
        ],
    );
}

#[test]
fn non_positive_density() {
    let deck = shock_with(24, "density = 4", "density = 0");
    let e = deck_fails("density", &[("deck.inp", &deck)]);
    has(
        &e,
        &["deck.inp:24:15:", "`density` = 0", "out of range (0, inf)"],
    );
}

#[test]
fn non_positive_temperature() {
    let deck = shock_with(25, "temp = 300", "temp = -5");
    let e = deck_fails("temp", &[("deck.inp", &deck)]);
    has(
        &e,
        &["deck.inp:25:12:", "`temp` = -5", "out of range (0, inf)"],
    );
}

#[test]
fn dimension_four() {
    let deck = shock_with(8, "dimension = 1", "dimension = 4");
    let e = deck_fails("dim4", &[("deck.inp", &deck)]);
    has(
        &e,
        &["deck.inp:8:17:", "`dimension` = 4", "out of range [1, 3]"],
    );
}

#[test]
fn unsupported_option_is_refused_before_any_dump() {
    // valid deck text whose physics is not in this version: setup runs, then stops
    let deck = shock_text() + "damage = true\n";
    let e = deck_fails("unsupported", &[("deck.inp", &deck)]);
    has(&e, &["deck.inp:42:1:", "`damage`", "not implemented"]);
}

#[test]
fn data_path_that_is_a_file() {
    let d = TempDir::new("path-file");
    std::fs::write(d.path().join("deck.inp"), shock_text()).unwrap();
    std::fs::write(d.path().join("plain"), "").unwrap();
    let e = fails(d.path(), &["s", "i", "deck.inp", "plain"]);
    has(&e, &["data folder plain", "not a folder"]);
    only(d.path(), &["deck.inp", "plain"]);
}

#[test]
fn data_path_that_does_not_exist() {
    let d = TempDir::new("path-missing");
    std::fs::write(d.path().join("deck.inp"), shock_text()).unwrap();
    let e = fails(d.path(), &["i", "deck.inp", "no/such/dir"]);
    has(&e, &["data folder no/such/dir", "no such folder"]);
    only(d.path(), &["deck.inp"]);
}

#[test]
fn data_path_on_a_read_only_mount() {
    // procfs refuses new regular files even to root
    let d = TempDir::new("path-proc");
    std::fs::write(d.path().join("deck.inp"), shock_text()).unwrap();
    let e = fails(d.path(), &["s", "i", "deck.inp", "/proc"]);
    has(&e, &["data folder /proc", "cannot write here"]);
    assert!(!Path::new("/proc/s.00").exists());
    only(d.path(), &["deck.inp"]);
}

#[test]
fn missing_input_file() {
    let d = TempDir::new("no-input");
    let e = fails(d.path(), &["i", "nosuch.inp"]);
    has(
        &e,
        &["nosuch.inp", "cannot read the input file", "expected"],
    );
    assert!(!e.contains(":0:0"), "{e}");
    // an input.inp that cannot be read (a folder) is an error; a missing
    // one runs the default module (cli.rs `no_input_inp_runs_the_default_module`)
    std::fs::create_dir(d.path().join("input.inp")).unwrap();
    let e = fails(d.path(), &["b", "."]);
    has(&e, &["input.inp", "cannot read the module-run file"]);
    only(d.path(), &["input.inp"]);
}

#[test]
fn unknown_run_mode_and_malformed_command_lines() {
    let d = TempDir::new("cmdline");
    for (args, want) in [
        (&["x"][..], "unknown run mode 'x'"),
        (&[][..], "no run mode given"),
        (&["i"][..], "needs an input file"),
        (&["s", "i"][..], "needs an input file"),
        (
            &["i", "a.inp", "dir", "extra"][..],
            "unexpected argument 'extra'",
        ),
    ] {
        let o = sphc(d.path(), args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(want) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    let e = fails(d.path(), &["x"]);
    has(&e, &["expected one of ? b i s d r"]);
    only(d.path(), &[]);
}
