//! Every catalogue function of an expansion, compiled.

use std::time::Duration;

use symdyn_codegen::dynamics::Expansion;
use symdyn_codegen::expr::Id;
use symdyn_runtime::{Argument, CallError, Counts, DimensionError, Function};

use crate::{Jit, JitError, JitFunction, LANES, Options, Spec, batch};

/// The roots of `f`'s compiled function ([`Expansion::catalogue_roots`]): the forward-dynamics
/// derivatives' are solved by [`JitRobot::eval`] as the generated wrapper does.
pub fn roots(e: &Expansion, f: Function) -> Vec<Id> {
    e.catalogue_roots(f)
}

/// Values kept on the stack by [`JitRobot::eval`] (inputs, a multi-result function's results,
/// the LDLᵀ factors); larger robots use the heap.
const STACK: usize = 2048;

/// Runs `f` on a zeroed scratch array of `len` values: on the stack when it fits (in an array
/// not much longer, so that zeroing it costs little).
pub(crate) fn with_scratch<R>(len: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    fn on_stack<const K: usize, R>(len: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
        let mut buf = [0.0f64; K];
        f(&mut buf[..len])
    }
    match len {
        0..=32 => on_stack::<32, R>(len, f),
        33..=128 => on_stack::<128, R>(len, f),
        129..=512 => on_stack::<512, R>(len, f),
        513..=STACK => on_stack::<STACK, R>(len, f),
        _ => f(&mut vec![0.0; len]),
    }
}

/// Every catalogue function of a robot's expansion, compiled to native code.
#[derive(Debug)]
pub struct JitRobot {
    jit: Jit,
    n: usize,
    counts: Counts,
    name: &'static str,
    /// The compiled function of each catalogue entry, by its index in `Function::ALL`.
    index: [Option<usize>; Function::ALL.len()],
}

fn position(f: Function) -> usize {
    Function::ALL
        .iter()
        .position(|&x| x == f)
        .expect("every function is in Function::ALL")
}

impl JitRobot {
    /// Compiles every function `e` has, with the default [`Options`]; `name` is the robot's
    /// (for errors).
    pub fn new(e: &Expansion, name: &'static str) -> Result<JitRobot, JitError> {
        JitRobot::with_options(e, name, &Options::default())
    }

    /// [`JitRobot::new`] with `opts`.
    pub fn with_options(
        e: &Expansion,
        name: &'static str,
        opts: &Options,
    ) -> Result<JitRobot, JitError> {
        let regular = !e.minv.is_empty();
        let mut index = [None; Function::ALL.len()];
        let mut specs = Vec::new();
        for f in Function::ALL {
            if f.needs_forward_dynamics() && !regular {
                continue;
            }
            index[position(f)] = Some(specs.len());
            specs.push(Spec {
                name: f.name().to_string(),
                roots: roots(e, f),
            });
        }
        let jit = Jit::compile(&e.graph, 4 * e.n, &specs, opts)?;
        Ok(JitRobot {
            jit,
            n: e.n,
            counts: Counts {
                joints: e.n,
                // Ten regressor columns per chain body (more than n with mimic joints).
                bodies: e.regressor.len() / (10 * e.n).max(1),
                base_parameters: e.base.count(),
            },
            name,
            index,
        })
    }

    /// Degrees of freedom.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// What the shapes of the robot's results depend on (joints, chain bodies, base parameters).
    pub fn counts(&self) -> Counts {
        self.counts
    }

    /// Whether the robot has `f` (a singular M has no M⁻¹, forward dynamics, kinematics or
    /// derivatives).
    pub fn has(&self, f: Function) -> bool {
        self.index[position(f)].is_some()
    }

    /// The compiled function behind `f`, if the robot has it.
    pub fn function(&self, f: Function) -> Option<JitFunction<'_>> {
        self.index[position(f)].map(|k| self.jit.function(k))
    }

    /// Every compiled function with its catalogue entry.
    pub fn functions(&self) -> impl Iterator<Item = (Function, JitFunction<'_>)> {
        Function::ALL
            .into_iter()
            .filter_map(|f| self.function(f).map(|j| (f, j)))
    }

    /// The whole compile time: every function, and linking.
    pub fn compile_time(&self) -> Duration {
        self.jit
            .functions()
            .map(|f| f.compile_time())
            .sum::<Duration>()
            + self.jit.finalize_time()
    }

    /// The underlying compiled functions.
    pub fn jit(&self) -> &Jit {
        &self.jit
    }

    /// Evaluates `f` at every state of a batch: `args` in the order of [`Function::arguments`],
    /// each the states' vectors one after the other (`states · n` values), `out` one slice per
    /// result of [`Function::outputs`], each the states' results one after the other. The
    /// states go through the lane functions [`LANES`] at a time (the last `states % LANES` one
    /// by one through [`JitRobot::eval`]); each state's results are [`JitRobot::eval`]'s bit for
    /// bit. Allocates nothing for robots of up to 18 joints (two states' results of the
    /// multi-result functions on the stack).
    pub fn eval_batch(
        &self,
        f: Function,
        args: &[&[f64]],
        out: &mut [&mut [f64]],
    ) -> Result<(), CallError> {
        let Some(code) = self.function(f) else {
            return Err(CallError::NoForwardDynamics { robot: self.name });
        };
        let states = batch::check(f, self.counts, args, out)?;
        let lanes = states - states % LANES;
        let n = self.n;
        let sizes = batch::Sizes::of(f, self.counts);
        // A batch shorter than the lanes goes straight to the scalar code: no scratch to zero.
        if lanes > 0 {
            self.run_all_lanes(f, &code, &sizes, args, out, lanes)?;
        }
        for s in lanes..states {
            let mut state: [&[f64]; 4] = [&[]; 4];
            for (slot, a) in state.iter_mut().zip(args) {
                *slot = &a[s * n..(s + 1) * n];
            }
            let mut outs: [&mut [f64]; 4] = Default::default();
            for ((slot, o), len) in outs.iter_mut().zip(out.iter_mut()).zip(sizes.iter()) {
                *slot = &mut o[s * len..(s + 1) * len];
            }
            self.eval(f, &state[..args.len()], &mut outs[..sizes.len()])?;
        }
        Ok(())
    }

    /// The lane functions of `f` over states `0..lanes` (a multiple of [`LANES`]).
    fn run_all_lanes(
        &self,
        f: Function,
        code: &JitFunction<'_>,
        sizes: &batch::Sizes,
        args: &[&[f64]],
        out: &mut [&mut [f64]],
        lanes: usize,
    ) -> Result<(), CallError> {
        let n = self.n;
        // A single result is written in place: no scratch for it.
        let single = sizes.len() == 1 && !matches!(f, Function::ForwardDynamicsDerivatives);
        let results = if single { 0 } else { LANES * code.outputs() };
        with_scratch(LANES * 4 * n, |inputs| {
            with_scratch(results, |results| {
                for s in (0..lanes).step_by(LANES) {
                    batch::gather(f, n, args, s, inputs);
                    self.run_lanes(f, code, sizes, inputs, results, out, s)?;
                }
                Ok::<(), CallError>(())
            })
        })
    }

    /// The lane function of `f` at states `s..s + LANES` (their inputs gathered in `inputs`),
    /// its results written into `out` (through `results`, unless `f` has one result, which the
    /// lane function writes in place).
    #[allow(clippy::too_many_arguments)]
    fn run_lanes(
        &self,
        f: Function,
        code: &JitFunction<'_>,
        sizes: &batch::Sizes,
        inputs: &[f64],
        results: &mut [f64],
        out: &mut [&mut [f64]],
        s: usize,
    ) -> Result<(), CallError> {
        let dim = |e: crate::LengthError| {
            CallError::Dimension(DimensionError {
                argument: e.array,
                expected: e.expected,
                found: e.found,
            })
        };
        let n = self.n;
        match (f, out) {
            (Function::ForwardDynamicsDerivatives, [dq, dqd, dtau]) => {
                code.call_lanes(inputs, results).map_err(dim)?;
                let nn = n * n;
                for (l, t) in results.chunks_exact(3 * nn).enumerate() {
                    let at = (s + l) * nn..(s + l + 1) * nn;
                    let (dq, dqd, dtau) =
                        (&mut dq[at.clone()], &mut dqd[at.clone()], &mut dtau[at]);
                    solve_derivatives(n, t, dq, dqd, dtau);
                }
                Ok(())
            }
            (_, [o]) => {
                let len = sizes[0];
                code.call_lanes(inputs, &mut o[s * len..(s + LANES) * len])
                    .map_err(dim)
            }
            (_, out) => {
                code.call_lanes(inputs, results).map_err(dim)?;
                for (l, r) in results.chunks_exact(code.outputs()).enumerate() {
                    let mut at = 0;
                    for (o, &len) in out.iter_mut().zip(sizes.iter()) {
                        o[(s + l) * len..(s + l + 1) * len].copy_from_slice(&r[at..at + len]);
                        at += len;
                    }
                }
                Ok(())
            }
        }
    }

    /// Evaluates `f` at one state: `args` in the order of [`Function::arguments`], `out` one
    /// slice per result of [`Function::outputs`] (row-major). Allocates nothing for robots of
    /// up to 26 joints.
    pub fn eval(
        &self,
        f: Function,
        args: &[&[f64]],
        out: &mut [&mut [f64]],
    ) -> Result<(), CallError> {
        let n = self.n;
        let Some(code) = self.function(f) else {
            return Err(CallError::NoForwardDynamics { robot: self.name });
        };
        let dim = |argument, expected, found| {
            CallError::Dimension(DimensionError {
                argument,
                expected,
                found,
            })
        };
        if args.len() != f.arguments().len() {
            return Err(dim("args", f.arguments().len(), args.len()));
        }
        for (a, v) in f.arguments().iter().zip(args) {
            if v.len() != n {
                return Err(dim(a.name(), n, v.len()));
            }
        }
        let outputs = f.outputs();
        if out.len() != outputs.len() {
            return Err(dim("out", outputs.len(), out.len()));
        }
        for (o, s) in outputs.iter().zip(out.iter()) {
            let expected = o.shape.dims(self.counts).len();
            if s.len() != expected {
                return Err(dim(o.name, expected, s.len()));
            }
        }
        let call = |inputs: &[f64], o: &mut [f64]| {
            code.call(inputs, o)
                .map_err(|e| dim(e.array, e.expected, e.found))
        };
        with_scratch(4 * n, |inputs| {
            for (a, v) in f.arguments().iter().zip(args) {
                let block = match a {
                    Argument::Q => 0,
                    Argument::Qd => 1,
                    Argument::Tau => 2,
                    Argument::Qdd => 3,
                };
                inputs[block * n..(block + 1) * n].copy_from_slice(v);
            }
            match (f, out) {
                (Function::ForwardDynamicsDerivatives, [dq, dqd, dtau]) => {
                    with_scratch(3 * n * n, |t| {
                        call(inputs, t)?;
                        solve_derivatives(n, t, dq, dqd, dtau);
                        Ok(())
                    })
                }
                (_, [o]) => call(inputs, o),
                (_, out) => with_scratch(code.outputs(), |t| {
                    call(inputs, t)?;
                    let mut at = 0;
                    for o in out.iter_mut() {
                        o.copy_from_slice(&t[at..at + o.len()]);
                        at += o.len();
                    }
                    Ok(())
                }),
            }
        })
    }
}

/// The forward-dynamics derivatives from the compiled function's results `t` (∂τ/∂q, ∂τ/∂q̇
/// and M's LDLᵀ factors), as the generated wrapper (`forward_dynamics_derivatives_from_ldl`)
/// solves them.
fn solve_derivatives(n: usize, t: &[f64], dq: &mut [f64], dqd: &mut [f64], dtau: &mut [f64]) {
    let (d, factor) = t.split_at(2 * n * n);
    dq.copy_from_slice(&d[..n * n]);
    dqd.copy_from_slice(&d[n * n..]);
    symdyn_runtime::ldl_solve_flat(n, factor, dq);
    symdyn_runtime::ldl_solve_flat(n, factor, dqd);
    for (k, v) in dtau.iter_mut().enumerate() {
        *v = f64::from(k / n == k % n);
    }
    symdyn_runtime::ldl_solve_flat(n, factor, dtau);
    dq.iter_mut().chain(dqd.iter_mut()).for_each(|v| *v = -*v);
}
