//! The emitted functions against the runtime's catalogue ([`Function`]): every function the
//! emitter generates is named after its catalogue entry (`<name>`, or `<name>_flat` for the
//! flat-slice body that the runtime reshapes into the typed method of the same name), except
//! the few in [`UNCATALOGUED`], which no backend but the generated code offers.

use symdyn_runtime::Function;

/// The name of the flat-slice body of `f` (`<name>_flat`): the generated code's function that
/// writes one row-major slice, reshaped by the typed method `<name>`.
pub fn flat(f: Function) -> String {
    format!("{}_flat", f.name())
}

/// Generated functions that are not in the catalogue, and why.
pub const UNCATALOGUED: [(&str, &str); 2] = [
    (
        "forward_dynamics_aba",
        "the articulated-body alternative to `forward_dynamics`, timed against it by `symdyn bench`",
    ),
    (
        "friction_smooth",
        "friction with tanh(q̇/ε) for integrators; `friction` is the catalogue's",
    ),
];

/// The catalogue function an emitted function `name` implements (`None` for the
/// [`UNCATALOGUED`] ones and for anything unknown).
pub fn catalogue_function(name: &str) -> Option<Function> {
    Function::from_name(name.strip_suffix("_flat").unwrap_or(name))
}
