//! Rust emission: expression graphs → straight-line functions (quote → syn → prettyplease).
//!
//! Each function is a flat sequence of `let` bindings, one arithmetic operation each, in
//! depth-first post-order from the outputs (operands before users, each value close to its
//! use); sin and cos of a joint angle come from one `sin_cos` call. Large
//! functions are split into `#[inline(never)]` parts that pass the values later parts need
//! through a stack array, so that no single function overwhelms LLVM (compile time grows
//! super-linearly with function size).

mod batch;
mod catalogue;
mod derived;
mod function;
mod index;
mod regressor;
mod robot;
mod schedule;
mod signature;
mod soa;

pub use catalogue::{UNCATALOGUED, catalogue_function};
pub use function::{FnSpec, Generic, Input, Output, emit_function, emit_generic};
pub use index::{IndexEntry, emit_index};
pub use robot::{EmitOptions, FunctionStats, emit_robot, function_specs, type_name};
