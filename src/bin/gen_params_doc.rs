//! Prints docs/parameters.md: `cargo run --bin gen_params_doc > docs/parameters.md`.
fn main() {
    print!("{}", sphc::params::parameters_markdown());
}
