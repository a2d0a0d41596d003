//! `robots.rs`: the index that a crate of generated robots includes, one `pub mod` per robot
//! and the registry of every robot.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// One robot of the index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IndexEntry {
    /// The module (the robot's name); its body is `<module>.rs` in `OUT_DIR`.
    pub module: String,
    /// The type implementing the runtime's `AnyRobot` ([`super::type_name`] of the module).
    pub type_name: String,
    /// The robot file as shown in the module's documentation.
    pub source: String,
}

/// The index: `pub mod <module> { include!(…/<module>.rs) }` for every entry, then
/// `ROBOTS: &[&dyn AnyRobot]` in entry order and `robot(name)`. `runtime` is the runtime
/// crate's path ([`super::EmitOptions::runtime`]).
pub fn emit_index(entries: &[IndexEntry], runtime: &str) -> TokenStream {
    let rt: TokenStream = runtime.parse().unwrap_or_else(|_| quote!(::symdyn_runtime));
    let modules = entries.iter().map(|e| {
        let doc = format!(
            " Dynamics of `{}`, generated from `{}`.",
            e.module, e.source
        );
        let module = format_ident!("{}", e.module);
        let file = format!("/{}.rs", e.module);
        quote! {
            #[doc = #doc]
            #[allow(clippy::all)]
            pub mod #module {
                include!(concat!(env!("OUT_DIR"), #file));
            }
        }
    });
    let robots = entries.iter().map(|e| {
        let module = format_ident!("{}", e.module);
        let ty = format_ident!("{}", e.type_name);
        quote!(&#module::#ty)
    });
    quote! {
        #(#modules)*

        /// Every generated robot, in robot-file order.
        pub static ROBOTS: &[&dyn #rt::AnyRobot] = &[#(#robots),*];

        /// The generated robot called `name`, if any.
        pub fn robot(name: &str) -> Option<&'static dyn #rt::AnyRobot> {
            ROBOTS.iter().copied().find(|r| r.name() == name)
        }
    }
}
