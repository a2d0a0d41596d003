//! What to emit: a function's specification ([`FnSpec`]: its name, arguments, result shape and
//! the graph roots of its values) and the lanes of a structure-of-arrays copy ([`Soa`]). Every
//! emitter reads these; none of them is defined by an emitter.

use proc_macro2::TokenStream;
use quote::quote;

use crate::expr::Id;

/// A function argument: a `&[f64; N]` array whose element i is variable `first_var + i`.
#[derive(Debug, Clone)]
pub struct Input {
    /// Argument name.
    pub name: &'static str,
    /// Variable of element 0.
    pub first_var: u32,
    /// Array length.
    pub len: usize,
}

/// The shape of a function's result.
#[derive(Debug, Clone, Copy)]
pub enum Output {
    /// `[f64; n]`.
    Vector(usize),
    /// `[[f64; n]; n]`, row-major.
    Matrix(usize),
    /// `Dynamics<n>` from four blocks: M (n²), C (n²), G (n), M⁻¹ (n²).
    Dynamics(usize),
}

/// What to emit.
#[derive(Debug, Clone)]
pub struct FnSpec {
    /// Function name.
    pub name: String,
    /// Doc comment lines.
    pub doc: Vec<String>,
    /// Arguments.
    pub inputs: Vec<Input>,
    /// Result shape.
    pub output: Output,
    /// Result values, flattened in the order of `output`.
    pub roots: Vec<Id>,
}

/// The lanes and precision of a lane loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Soa {
    /// States per call.
    pub lanes: usize,
    /// f32 instead of f64.
    pub single: bool,
}

impl Soa {
    pub(super) fn scalar(&self) -> TokenStream {
        if self.single {
            quote!(f32)
        } else {
            quote!(f64)
        }
    }
}
