//! Rust emission: expression graphs → straight-line functions (quote → syn → prettyplease).
//!
//! Each function is a flat sequence of `let` bindings, one arithmetic operation each, in
//! depth-first post-order from the outputs (operands before users, each value close to its
//! use); sin and cos of a joint angle come from one `sin_cos` call. Large
//! functions are split into `#[inline(never)]` parts that pass the values later parts need
//! through a stack array, so that no single function overwhelms LLVM (compile time grows
//! super-linearly with function size).

mod batch;
mod body;
mod catalogue;
mod derived;
mod function;
mod index;
mod quantities;
mod regressor;
mod robot;
mod schedule;
mod signature;
mod soa;
mod spec;

pub use body::{expand_bodies, splice_bodies};
pub use catalogue::{UNCATALOGUED, catalogue_function};
pub use function::{Generic, emit_function, emit_generic};
pub use index::{IndexEntry, emit_index};
pub use quantities::function_specs;
pub use robot::{EmitOptions, FunctionStats, emit_robot, type_name};
pub use spec::{FnSpec, Input, Output};

/// The operations that evaluating `roots` takes, in the order the emitter writes them (operands
/// before users, depth-first from the outputs, sin/cos of inputs first; constants and
/// variables left out): what another back end (the JIT) follows to get the same code shape.
pub fn schedule(g: &crate::expr::Graph, roots: &[crate::expr::Id]) -> Vec<crate::expr::Id> {
    schedule::schedule(g, roots)
}

/// The default largest number of operations in one emitted function body
/// ([`EmitOptions::max_ops_per_function`]).
pub const MAX_OPS_PER_FUNCTION: usize = 1500;
