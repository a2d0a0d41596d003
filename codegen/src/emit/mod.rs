//! Rust emission: expression graphs → straight-line functions (quote → syn → prettyplease).
//!
//! Each function is a flat sequence of `let` bindings, one arithmetic operation each, in
//! depth-first post-order from the outputs (operands before users, each value close to its
//! use); sin and cos of a joint angle come from one `sin_cos` call. Large
//! functions are split into `#[inline(never)]` parts that pass the values later parts need
//! through a stack array, so that no single function overwhelms LLVM (compile time grows
//! super-linearly with function size).

mod batch;
mod derived;
mod function;
mod quantities;
mod regressor;
mod robot;
mod schedule;
mod signature;
mod soa;
mod spec;

pub use function::{Generic, emit_function, emit_generic};
pub use quantities::function_specs;
pub use robot::{EmitOptions, FunctionStats, emit_robot, type_name};
pub use spec::{FnSpec, Input, Output};
