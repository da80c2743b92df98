//! The input-script language (docs/input-language.md).
pub mod ast;
pub use ast::*;
