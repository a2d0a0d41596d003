//! Native code for symdyn's expression graphs at run time, with Cranelift: a robot file that is
//! not compiled into the binary evaluates at (nearly) compiled speed, with no compiler at run
//! time.
//!
//! [`Jit::compile`] lowers functions of a [`Graph`] (each a list of roots) to machine code, in
//! the emitter's schedule and parts (`lower`); [`JitRobot`] compiles every function of the
//! runtime's catalogue ([`symdyn_runtime::Function`]) of an [`Expansion`] and evaluates them
//! like the generated code does (the forward-dynamics derivatives solved with the LDLᵀ
//! factors, the base regressor cut from the regressor's roots).
//!
//! Every compiled function is `extern "C" fn(inputs: *const f64, outputs: *mut f64)`: the
//! inputs are the graph's variables, laid out `[q | q̇ | τ | q̈]` as in
//! [`Expansion::evaluate`], and the roots are written to the outputs in order. A call
//! allocates nothing. The code lives in memory the [`Jit`] owns and frees when dropped.
//!
//! The values are those of the emitted Rust: each node is one IEEE operation on its operands
//! (Cranelift neither fuses nor reassociates), sin and cos are the runtime's `sin_cos` and
//! tanh its `tanh`, both called through registered symbols, and sign is the runtime's
//! branch-free `sign`.
//!
//! With [`Options::lanes`] every function also gets a lane function ([`JitFunction::call_lanes`]):
//! the same schedule over [`LANES`] states at once in vector registers, each lane's values the
//! scalar function's bit for bit (`lanes`).

mod batch;
mod calls;
mod lanes;
mod lower;
mod plan;
mod robot;

use std::time::{Duration, Instant};

use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::FunctionBuilderContext;
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{FuncId, Module};
use symdyn_codegen::expr::{Graph, Id, Node};

pub use lanes::LANES;
pub use robot::{JitRobot, roots};

#[cfg(doc)]
use symdyn_codegen::dynamics::Expansion;

/// Why a graph could not be compiled.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum JitError {
    /// Cranelift does not support this machine (the caller falls back to the interpreter).
    #[error("the JIT does not support this machine: {0}")]
    Unsupported(String),
    /// Compiling failed.
    #[error("JIT compilation failed: {0}")]
    Compile(String),
}

impl JitError {
    fn module(e: cranelift_module::ModuleError) -> JitError {
        // The debug form: the display of a verifier error leaves out which instruction.
        JitError::Compile(format!("{e:?}"))
    }
}

/// How much Cranelift optimizes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OptLevel {
    /// No mid-end optimization: the fastest compile.
    None,
    /// Cranelift's optimizations (e-graph rewrites, GVN, LICM).
    Speed,
}

/// Options of [`Jit::compile`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Options {
    /// Largest number of operations in one compiled function body; longer functions are cut
    /// into parts that pass values through a stack array, as the emitter's are (Cranelift's
    /// register allocation grows faster than linearly with a body's size).
    pub max_ops_per_part: usize,
    /// Cranelift's optimization level.
    pub opt_level: OptLevel,
    /// Run Cranelift's IR verifier on every function (slower compiles).
    pub verify: bool,
    /// Write the runtime's `sin_cos` out in the IR (the same operations, so the same values;
    /// its rare fallback still a call) instead of calling it: no call, no spilled registers.
    pub inline_sin_cos: bool,
    /// Also compile each function's lane function ([`JitFunction::call_lanes`]: [`LANES`]
    /// states per call), about doubling the compile time.
    pub lanes: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            max_ops_per_part: symdyn_codegen::emit::MAX_OPS_PER_FUNCTION,
            opt_level: OptLevel::Speed,
            verify: cfg!(debug_assertions),
            inline_sin_cos: true,
            lanes: true,
        }
    }
}

/// One function to compile: its name and its roots, written to the outputs in this order.
#[derive(Debug, Clone)]
pub struct Spec {
    /// The function's name (unique within one [`Jit::compile`]).
    pub name: String,
    /// Its results.
    pub roots: Vec<Id>,
}

/// The compiled code's type.
type RawFn = unsafe extern "C" fn(*const f64, *mut f64);

/// The ids of one function and of its lane function (if compiled) in the module.
type Ids = (FuncId, Option<FuncId>);

/// The code of `id`, a function of `module` defined with the signature of [`RawFn`].
fn finalized(module: &JITModule, id: FuncId) -> RawFn {
    let ptr = module.get_finalized_function(id);
    // SAFETY: `id` was defined with the signature `(ptr, ptr) -> ()` of `RawFn`.
    unsafe { std::mem::transmute::<*const u8, RawFn>(ptr) }
}

/// One compiled function.
#[derive(Debug, Clone)]
struct Compiled {
    name: String,
    code: RawFn,
    /// The lane function, if compiled.
    lanes: Option<RawFn>,
    outputs: usize,
    ops: usize,
    parts: usize,
    compile_time: Duration,
}

/// Compiled functions of one graph, and the code memory they live in (freed on drop).
pub struct Jit {
    module: Option<JITModule>,
    inputs: usize,
    functions: Vec<Compiled>,
    finalize_time: Duration,
}

// SAFETY: after `compile` the module is never touched again except to free its memory in
// `drop` (which takes `&mut self`); the compiled code is reentrant (it reads its inputs, writes
// its outputs and its own stack frame, and calls the reentrant runtime math).
unsafe impl Send for Jit {}
// SAFETY: as above; `&Jit` only hands out the code pointers.
unsafe impl Sync for Jit {}

impl Drop for Jit {
    fn drop(&mut self) {
        if let Some(m) = self.module.take() {
            // SAFETY: the code pointers live in `self.functions` and die with `self`; no
            // `JitFunction` (which borrows `self`) outlives it.
            unsafe { m.free_memory() };
        }
    }
}

impl std::fmt::Debug for Jit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Jit")
            .field("inputs", &self.inputs)
            .field("functions", &self.functions)
            .field("finalize_time", &self.finalize_time)
            .finish()
    }
}

/// Whether the JIT supports this machine.
pub fn supported() -> bool {
    cranelift_native::builder().is_ok()
}

/// A module for the host, with the runtime's math registered.
fn host_module(opts: &Options) -> Result<JITModule, JitError> {
    let mut flags = settings::builder();
    let set = |f: &mut settings::Builder, k: &str, v: &str| {
        f.set(k, v)
            .map_err(|e| JitError::Compile(format!("setting {k}={v}: {e}")))
    };
    set(&mut flags, "use_colocated_libcalls", "false")?;
    set(&mut flags, "is_pic", "false")?;
    set(
        &mut flags,
        "opt_level",
        match opts.opt_level {
            OptLevel::None => "none",
            OptLevel::Speed => "speed",
        },
    )?;
    set(
        &mut flags,
        "enable_verifier",
        if opts.verify { "true" } else { "false" },
    )?;
    // Large scratch arrays: probe the stack as the frame grows (inline, no libcall).
    set(&mut flags, "enable_probestack", "true")?;
    set(&mut flags, "probestack_strategy", "inline")?;
    let isa = cranelift_native::builder()
        .map_err(|e| JitError::Unsupported(e.to_string()))?
        .finish(settings::Flags::new(flags))
        .map_err(|e| JitError::Unsupported(e.to_string()))?;
    let mut b = JITBuilder::with_isa(isa, cranelift_module::default_libcall_names());
    b.symbol(lower::SIN_COS, lower::sin_cos as *const u8);
    b.symbol(lower::TANH, lower::tanh as *const u8);
    Ok(JITModule::new(b))
}

impl Jit {
    /// Compiles `specs`, functions of `g` whose variables are `0..inputs` (the length of the
    /// input array each compiled function reads).
    pub fn compile(
        g: &Graph,
        inputs: usize,
        specs: &[Spec],
        opts: &Options,
    ) -> Result<Jit, JitError> {
        let mut module = host_module(opts)?;
        let result = Jit::define_all(&mut module, g, inputs, specs, opts);
        let (ids, mut functions) = match result {
            Ok(v) => v,
            Err(e) => {
                // SAFETY: nothing compiled in `module` was handed out.
                unsafe { module.free_memory() };
                return Err(e);
            }
        };
        let start = Instant::now();
        if let Err(e) = module.finalize_definitions() {
            // SAFETY: as above.
            unsafe { module.free_memory() };
            return Err(JitError::module(e));
        }
        for (f, (id, lanes)) in functions.iter_mut().zip(ids) {
            f.code = finalized(&module, id);
            f.lanes = lanes.map(|id| finalized(&module, id));
        }
        Ok(Jit {
            module: Some(module),
            inputs,
            functions,
            finalize_time: start.elapsed(),
        })
    }

    fn define_all(
        module: &mut JITModule,
        g: &Graph,
        inputs: usize,
        specs: &[Spec],
        opts: &Options,
    ) -> Result<(Vec<Ids>, Vec<Compiled>), JitError> {
        let callees = lower::Callees::declare(module)?;
        let mut ctx = module.make_context();
        let mut fctx = FunctionBuilderContext::new();
        let mut ids = Vec::new();
        let mut functions = Vec::new();
        for spec in specs {
            let start = Instant::now();
            let reach = g.reachable(&spec.roots);
            if let Some(v) = reach.iter().find_map(|&id| match g.node(id) {
                Node::Var(v) if v.0 as usize >= inputs => Some(v),
                _ => None,
            }) {
                return Err(JitError::Compile(format!(
                    "`{}` reads variable {} of {inputs}",
                    spec.name, v.0
                )));
            }
            let ops = g.count(&spec.roots).total();
            let (id, parts) = lower::lower(
                module,
                &mut ctx,
                &mut fctx,
                &callees,
                g,
                &spec.roots,
                &spec.name,
                opts,
            )?;
            let lanes = if opts.lanes {
                let name = format!("{}_lanes", spec.name);
                Some(lanes::lower_lanes(
                    module,
                    &mut ctx,
                    &mut fctx,
                    &callees,
                    g,
                    &spec.roots,
                    &name,
                    opts,
                    inputs,
                )?)
            } else {
                None
            };
            ids.push((id, lanes));
            functions.push(Compiled {
                name: spec.name.clone(),
                code: placeholder,
                lanes: None,
                outputs: spec.roots.len(),
                ops,
                parts,
                compile_time: start.elapsed(),
            });
        }
        Ok((ids, functions))
    }

    /// The number of compiled functions.
    pub fn len(&self) -> usize {
        self.functions.len()
    }

    /// Whether no function was compiled.
    pub fn is_empty(&self) -> bool {
        self.functions.is_empty()
    }

    /// Function `k`, in the order of the specs given to [`Jit::compile`].
    ///
    /// # Panics
    /// If `k` is out of range.
    pub fn function(&self, k: usize) -> JitFunction<'_> {
        JitFunction {
            inputs: self.inputs,
            f: &self.functions[k],
        }
    }

    /// The functions, in order.
    pub fn functions(&self) -> impl Iterator<Item = JitFunction<'_>> {
        (0..self.len()).map(|k| self.function(k))
    }

    /// The time linking took (after every function was compiled).
    pub fn finalize_time(&self) -> Duration {
        self.finalize_time
    }
}

unsafe extern "C" fn placeholder(_: *const f64, _: *mut f64) {}

/// The length of an input or output array does not match the compiled function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("`{array}` has length {found}, the compiled function needs {expected}")]
pub struct LengthError {
    /// `inputs` or `outputs`.
    pub array: &'static str,
    /// Length needed.
    pub expected: usize,
    /// Length given.
    pub found: usize,
}

/// One compiled function of a [`Jit`].
#[derive(Debug, Clone, Copy)]
pub struct JitFunction<'a> {
    inputs: usize,
    f: &'a Compiled,
}

impl JitFunction<'_> {
    /// Evaluates the function: `inputs` are the graph's variables, `outputs` receives the
    /// roots in order. Allocates nothing.
    pub fn call(&self, inputs: &[f64], outputs: &mut [f64]) -> Result<(), LengthError> {
        if inputs.len() != self.inputs {
            return Err(LengthError {
                array: "inputs",
                expected: self.inputs,
                found: inputs.len(),
            });
        }
        if outputs.len() != self.f.outputs {
            return Err(LengthError {
                array: "outputs",
                expected: self.f.outputs,
                found: outputs.len(),
            });
        }
        // SAFETY: the code reads `inputs[..self.inputs]` (every variable is checked to be below
        // it at compile time) and writes `outputs[..self.f.outputs]`, both checked above.
        unsafe { (self.f.code)(inputs.as_ptr(), outputs.as_mut_ptr()) };
        Ok(())
    }

    /// Evaluates the function at [`LANES`] states at once: `inputs` holds each state's
    /// [`JitFunction::inputs`] values one after the other, `outputs` receives each state's
    /// results one after the other, each state's bit for bit those of [`JitFunction::call`].
    /// Runs the lane function where it was compiled ([`Options::lanes`]), else the scalar
    /// function once per state. Allocates nothing.
    pub fn call_lanes(&self, inputs: &[f64], outputs: &mut [f64]) -> Result<(), LengthError> {
        let (i, o) = (self.inputs, self.f.outputs);
        if inputs.len() != LANES * i {
            return Err(LengthError {
                array: "inputs",
                expected: LANES * i,
                found: inputs.len(),
            });
        }
        if outputs.len() != LANES * o {
            return Err(LengthError {
                array: "outputs",
                expected: LANES * o,
                found: outputs.len(),
            });
        }
        match self.f.lanes {
            // SAFETY: lane `l` of the code reads `inputs[l * i..][..i]` (every variable is
            // below `i`, checked at compile time) and writes `outputs[l * o..][..o]`, both
            // inside the lengths checked above.
            Some(code) => unsafe { code(inputs.as_ptr(), outputs.as_mut_ptr()) },
            None => {
                for l in 0..LANES {
                    let (x, y) = (
                        &inputs[l * i..(l + 1) * i],
                        &mut outputs[l * o..(l + 1) * o],
                    );
                    // SAFETY: as in `call`: each state's slices have the lengths it needs.
                    unsafe { (self.f.code)(x.as_ptr(), y.as_mut_ptr()) };
                }
            }
        }
        Ok(())
    }

    /// Whether the function has a lane function ([`Options::lanes`]).
    pub fn has_lanes(&self) -> bool {
        self.f.lanes.is_some()
    }

    /// The function's name.
    pub fn name(&self) -> &str {
        &self.f.name
    }

    /// The number of inputs it reads.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// The number of outputs it writes.
    pub fn outputs(&self) -> usize {
        self.f.outputs
    }

    /// The arithmetic operations it executes ([`Graph::count`]).
    pub fn ops(&self) -> usize {
        self.f.ops
    }

    /// The parts its body was cut into.
    pub fn parts(&self) -> usize {
        self.f.parts
    }

    /// How long lowering and compiling it took.
    pub fn compile_time(&self) -> Duration {
        self.f.compile_time
    }
}
