//! One batched function's entry points (`<f>_batch`, `<f>_batch_f32`, `<f>_batch_soa`,
//! `<f>_batch_soa_f32`) and their runners in the instruction sets' modules: the length check,
//! the dispatch on the instruction set, the lanes through the runtime's `run_soa` (or the
//! scalar code state by state), and the per-state solve of the forward-dynamics derivatives.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use super::super::soa::scratch_const;
use super::super::spec::{FnSpec, Output};
use super::{SETS, Set, baseline, scalar_path, solves_per_state, stem};

/// How one entry point is called: its scalar type, inputs, result length and layout.
pub(super) struct Entry<'a> {
    spec: &'a FnSpec,
    single: bool,
    rt: &'a TokenStream,
    /// Structure-of-arrays results (`<f>_batch_soa`: value k of state s at `out[k · states +
    /// s]`) instead of one array per state (`<f>_batch`).
    soa: bool,
    /// Whether the function has lane copies; without, every instruction set runs the scalar
    /// code and the entry point calls the baseline set's runner.
    pub(super) lanes: bool,
}

impl Entry<'_> {
    /// `_soa` for the structure-of-arrays entry points and their runners.
    fn layout(&self) -> &'static str {
        if self.soa { "_soa" } else { "" }
    }

    /// The type of `out`.
    fn out_type(&self) -> TokenStream {
        let s = self.scalar();
        let k = Literal::usize_unsuffixed(self.spec.roots.len());
        if self.soa {
            quote!(&mut [#s])
        } else {
            quote!(&mut [[#s; #k]])
        }
    }

    fn scalar(&self) -> TokenStream {
        if self.single {
            quote!(f32)
        } else {
            quote!(f64)
        }
    }

    fn args(&self) -> Vec<Ident> {
        self.spec
            .inputs
            .iter()
            .map(|i| format_ident!("{}", i.name))
            .collect()
    }

    /// The scalar function, its result reshaped to one flat array: the plain function in f64
    /// (bit-identical to the lanes, and already compiled; `dynamics_flat` excepted), the
    /// `generic` one in f32.
    fn scalar_call(&self, args: &[TokenStream]) -> TokenStream {
        let name = &self.spec.name;
        let call = if self.single {
            let f = format_ident!("{name}");
            quote!(super::generic::#f::<f32>(#(#args),*))
        } else if name == "dynamics_flat" {
            // No plain function returns M, C, G, M⁻¹ flat (`dynamics` returns the struct, and
            // copying it out costs 45 ns a state): the generic one, bit-identical in f64.
            return quote!(super::generic::dynamics_flat::<f64>(#(#args),*));
        } else {
            let f = format_ident!("{name}");
            quote!(super::#f(#(#args),*))
        };
        match self.spec.output {
            Output::Matrix(n) => {
                let n = Literal::usize_unsuffixed(n);
                quote!({
                    let m = #call;
                    core::array::from_fn(|i| m[i / #n][i % #n])
                })
            }
            _ => call,
        }
    }

    /// The runner's name and parameters (inputs, then `out`).
    fn runner_signature(&self) -> (Ident, Vec<TokenStream>) {
        let (s, args) = (self.scalar(), self.args());
        let n = Literal::usize_unsuffixed(self.spec.inputs[0].len);
        let suffix = if self.single { "f32" } else { "f64" };
        let runner = format_ident!("{}_batch{}_{suffix}", stem(self.spec), self.layout());
        let mut params: Vec<TokenStream> = args.iter().map(|a| quote!(#a: &[[#s; #n]])).collect();
        let out_type = self.out_type();
        params.push(quote!(out: #out_type));
        (runner, params)
    }

    /// The runner of a set without lanes for this precision: the scalar code state by state.
    fn scalar_runner(&self) -> TokenStream {
        let (rt, s, args) = (self.rt, self.scalar(), self.args());
        let k = Literal::usize_unsuffixed(self.spec.roots.len());
        let (runner, params) = self.runner_signature();
        let call = self.scalar_call(&args.iter().map(|a| quote!(&#a[i])).collect::<Vec<_>>());
        let first = &args[0];
        let body = if self.soa {
            quote! {
                let states = #first.len();
                for i in 0..states {
                    #rt::batch::scatter_values::<#s, #k>(out, states, i, #call);
                }
            }
        } else {
            quote! {
                for (i, o) in out.iter_mut().enumerate() {
                    *o = #call;
                }
            }
        };
        quote! {
            pub(super) fn #runner(#(#params),*) {
                #body
            }
        }
    }

    /// The runner of one instruction set: the scalar loop, or the lanes through `run_soa`
    /// (`run_soa_values` for structure-of-arrays results).
    pub(super) fn runner(&self, set: &Set) -> TokenStream {
        if !self.lanes || scalar_path(set.feature, self.single) {
            return self.scalar_runner();
        }
        let rt = self.rt;
        let (s, args) = (self.scalar(), self.args());
        let n = Literal::usize_unsuffixed(self.spec.inputs[0].len);
        let k = Literal::usize_unsuffixed(self.spec.roots.len());
        let suffix = if self.single { "f32" } else { "f64" };
        let (runner, params) = self.runner_signature();
        let l = Literal::usize_unsuffixed(if self.single {
            set.lanes.1
        } else {
            set.lanes.0
        });
        let lane_fn = format_ident!("{}_{suffix}", stem(self.spec));
        let scratch = scratch_const(&lane_fn.to_string());
        let attrs = match set.feature {
            Some(f) => quote! {
                #[cfg(any(target_arch = "x86_64", target_arch = "x86"))]
                #[target_feature(enable = #f)]
            },
            None => TokenStream::new(),
        };
        // The lane sin_cos is exact below these (the scalar one's reduction limits).
        let limit = if self.single {
            quote!(1.0e4f32)
        } else {
            quote!(1.0e5f64)
        };
        let names = [quote!(a), quote!(b), quote!(c)];
        let used = &names[..args.len()];
        let mut slices: Vec<TokenStream> = args.iter().map(|a| quote!(#a)).collect();
        slices.resize(3, quote!(&[]));
        let scalar = self.scalar_call(used);
        let run = if self.soa {
            quote!(run_soa_values)
        } else {
            quote!(run_soa)
        };
        quote! {
            #attrs
            pub(super) fn #runner(#(#params),*) {
                // Cleared once per batch; every slot is written before it is read.
                let mut t = [[0.0 as #s; #l]; #scratch];
                #rt::batch::#run::<#s, #l, #n, #k>(
                    #(#slices,)* out, #limit,
                    |a, b, c, o| {
                        let _ = (&a, &b, &c);
                        #lane_fn(#(#used,)* o, &mut t)
                    },
                    |a, b, c| {
                        let _ = (&a, &b, &c);
                        #scalar
                    },
                )
            }
        }
    }

    /// The call of the runners: a `match` on the instruction set whose arms call their set's
    /// runner, or the baseline set's runner for a function without lanes.
    fn dispatch(&self) -> TokenStream {
        let (rt, args) = (self.rt, self.args());
        let suffix = if self.single { "f32" } else { "f64" };
        let runner = format_ident!("{}_batch{}_{suffix}", stem(self.spec), self.layout());
        if !self.lanes {
            let m = format_ident!("{}", baseline().module);
            return quote!(#m::#runner(#(#args,)* out););
        }
        let arms = SETS
            .iter()
            .rev()
            .map(|set| {
                let m = format_ident!("{}", set.module);
                let v = format_ident!("{}", set.variant);
                match set.feature {
                    // SAFETY: `instruction_set` only returns sets this CPU supports.
                    Some(_) => quote! {
                        #[cfg(any(target_arch = "x86_64", target_arch = "x86"))]
                        #rt::batch::InstructionSet::#v => unsafe { #m::#runner(#(#args,)* out) },
                    },
                    None => quote!(_ => #m::#runner(#(#args,)* out),),
                }
            })
            .collect::<Vec<_>>();
        quote! {
            match #rt::batch::instruction_set() {
                #(#arms)*
            }
        }
    }

    /// The entry point's doc comment: what it computes, in which precision and layout.
    fn doc(&self) -> String {
        let k = self.spec.roots.len();
        let layout = if solves_per_state(self.spec) {
            format!(
                "one entry per state: q̈ (n), ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ = M⁻¹ (n² each, row-major), \
                 {k} values; the LDLᵀ factors and ∂τ/∂x are solved state by state"
            )
        } else if self.soa {
            format!(
                "structure of arrays: value k of state s at `out[k * states + s]`, {k} values \
                 per state{}",
                if self.lanes {
                    ", the results left in the lanes' layout"
                } else {
                    ""
                }
            )
        } else {
            "one entry per state".to_string()
        };
        let how = if self.lanes {
            "on the lanes the CPU has (see `symdyn_runtime::batch`)"
        } else {
            "state by state on the scalar code (this build has no lane copies of it: \
             `Builder::batched_derivatives`, the `batch-derivatives` feature of \
             symdyn-generated)"
        };
        let odd = if self.lanes {
            "; a state with a NaN or huge angle is computed by the scalar code"
        } else {
            ""
        };
        format!(
            " `{}` of every state ({}), into `out` ({layout}), {how}. Every input must hold \
             the same number of states, and `out` its values for as many{odd}.",
            if solves_per_state(self.spec) {
                "forward_dynamics_derivatives"
            } else {
                &self.spec.name
            },
            if self.single {
                "single precision"
            } else {
                "double precision, bit-identical to the scalar functions"
            }
        )
    }

    /// The public entry point (its runners are in the instruction sets' modules): the length
    /// check, the dispatch, and for the forward-dynamics derivatives the solve of each state.
    pub(super) fn items(&self) -> TokenStream {
        let rt = self.rt;
        let (s, args) = (self.scalar(), self.args());
        let n = Literal::usize_unsuffixed(self.spec.inputs[0].len);
        let k = Literal::usize_unsuffixed(self.spec.roots.len());
        let f = format_ident!(
            "{}_batch{}{}",
            stem(self.spec),
            self.layout(),
            if self.single { "_f32" } else { "" }
        );
        let params: Vec<TokenStream> = args.iter().map(|a| quote!(#a: &[[#s; #n]])).collect();
        let checks = args.iter().map(|a| {
            let name = a.to_string();
            quote!((#name, #a.len()))
        });
        let check = if self.soa {
            quote!(#rt::batch::check_batch_values(&[#(#checks,)*], out.len(), #k)?;)
        } else {
            quote!(#rt::batch::check_batch(&[#(#checks,)* ("out", out.len())])?;)
        };
        let dispatch = self.dispatch();
        let doc = self.doc();
        let out_type = self.out_type();
        let solve = if solves_per_state(self.spec) {
            quote! {
                for o in out.iter_mut() {
                    #rt::forward_dynamics_derivatives_in_place::<#s, #n>(o);
                }
            }
        } else {
            TokenStream::new()
        };
        quote! {
            #[doc = #doc]
            pub fn #f(#(#params,)* out: #out_type) -> Result<(), #rt::batch::BatchLengthError> {
                #check
                #dispatch
                #solve
                Ok(())
            }
        }
    }
}

/// The entry points of a batched function: f64 and f32, each with one array per state and
/// (unless each state is solved afterwards) with structure-of-arrays results.
pub(super) fn entries<'a>(
    spec: &'a FnSpec,
    rt: &'a TokenStream,
    lanes: bool,
) -> impl Iterator<Item = Entry<'a>> {
    let layouts: &[bool] = if solves_per_state(spec) {
        &[false]
    } else {
        &[false, true]
    };
    layouts.iter().flat_map(move |&soa| {
        [false, true].map(|single| Entry {
            spec,
            single,
            rt,
            soa,
            lanes,
        })
    })
}
