//! Lowering one function of an expression graph to Cranelift IR, in the emitter's order and
//! parts.
//!
//! The operations are those of [`symdyn_codegen::emit::schedule`] (the order the emitted Rust
//! binds its `let`s in), cut into parts of at most `max_ops` operations like the emitter's
//! `#[inline(never)]` parts ([`crate::plan::Plan`]): each part is a function of its own that
//! loads the values earlier parts left in a scratch array and stores the values later parts
//! read; the public function holds the scratch array in its stack frame and calls the parts in
//! turn. Results are stored into the output array as soon as they are computed.
//!
//! Each node is one IEEE operation on its operands' values (no fusion, no reassociation:
//! Cranelift does neither), so the values are those of the emitted Rust whatever the order;
//! sin and cos come from the runtime's `sin_cos` and tanh from its `tanh`, called through
//! registered symbols, and sign is the runtime's branch-free `sign` written out.

use std::collections::HashMap;

use cranelift_codegen::ir::{
    FuncRef, InstBuilder, MemFlags, StackSlotData, StackSlotKind, Value, types,
};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_module::{FuncId, Linkage, Module};
use symdyn_codegen::expr::{Graph, Id, Node};

use crate::JitError;

pub(crate) use crate::calls::{Callees, SIN_COS, TANH, signature, sin_cos, tanh};
pub(crate) use crate::plan::Plan;

/// What one function computes: its roots, and the output positions of each.
pub(crate) struct Target<'a> {
    pub g: &'a Graph,
    pub roots: &'a [Id],
    /// The output positions of each root.
    pub outputs_of: HashMap<Id, Vec<usize>>,
    /// For each argument of a scheduled sin or cos, the sin and cos nodes scheduled.
    pub trig: HashMap<Id, (Option<Id>, Option<Id>)>,
    /// Write the runtime's `sin_cos` out instead of calling it.
    pub inline_sin_cos: bool,
}

impl<'a> Target<'a> {
    pub fn new(g: &'a Graph, roots: &'a [Id], order: &[Id], inline_sin_cos: bool) -> Target<'a> {
        let mut outputs_of: HashMap<Id, Vec<usize>> = HashMap::new();
        for (k, &r) in roots.iter().enumerate() {
            outputs_of.entry(r).or_default().push(k);
        }
        let mut trig: HashMap<Id, (Option<Id>, Option<Id>)> = HashMap::new();
        for &id in order {
            match g.node(id) {
                Node::Sin(a) => trig.entry(a).or_default().0 = Some(id),
                Node::Cos(a) => trig.entry(a).or_default().1 = Some(id),
                _ => {}
            }
        }
        Target {
            g,
            roots,
            outputs_of,
            trig,
            inline_sin_cos,
        }
    }
}

/// The IR of one function body (the whole function or one part).
struct Body<'a, 'b> {
    t: &'a Target<'a>,
    plan: &'a Plan,
    bcx: FunctionBuilder<'b>,
    inputs: Value,
    outputs: Value,
    scratch: Option<Value>,
    values: HashMap<Id, Value>,
    sin_cos: FuncRef,
    tanh: FuncRef,
    /// 16 bytes for `sin_cos`'s results.
    pair: Option<Value>,
}

pub(crate) fn flags() -> MemFlags {
    MemFlags::trusted()
}

/// The byte offset of element `k` of an f64 array.
pub(crate) fn offset(k: usize) -> Result<i32, JitError> {
    k.checked_mul(8)
        .and_then(|o| i32::try_from(o).ok())
        .ok_or_else(|| JitError::Compile("an array offset exceeds 2 GiB".into()))
}

impl Body<'_, '_> {
    /// The value of `id`: computed here, a constant, an input, or carried from an earlier part.
    fn value(&mut self, id: Id) -> Result<Value, JitError> {
        if let Some(&v) = self.values.get(&id) {
            return Ok(v);
        }
        let v = match self.t.g.node(id) {
            Node::Const(bits) => self.bcx.ins().f64const(f64::from_bits(bits)),
            Node::Var(var) => {
                let o = offset(var.0 as usize)?;
                self.bcx
                    .ins()
                    .load(types::F64, flags().with_readonly(), self.inputs, o)
            }
            _ => {
                let (Some(scratch), Some(&k)) = (self.scratch, self.plan.slot.get(&id)) else {
                    return Err(JitError::Compile(format!(
                        "operation {} is used before it is computed",
                        id.0
                    )));
                };
                self.bcx
                    .ins()
                    .load(types::F64, flags(), scratch, offset(k)?)
            }
        };
        // Constants are not kept: Cranelift materializes each where it is used.
        if !matches!(self.t.g.node(id), Node::Const(_)) {
            self.values.insert(id, v);
        }
        Ok(v)
    }

    /// Binds operation `id` (a sin/cos pair is one call).
    fn op(&mut self, id: Id) -> Result<(), JitError> {
        if !self.values.contains_key(&id) {
            let v = match self.t.g.node(id) {
                Node::Add(a, b) => {
                    let (a, b) = (self.value(a)?, self.value(b)?);
                    self.bcx.ins().fadd(a, b)
                }
                Node::Sub(a, b) => {
                    let (a, b) = (self.value(a)?, self.value(b)?);
                    self.bcx.ins().fsub(a, b)
                }
                Node::Mul(a, b) => {
                    let (a, b) = (self.value(a)?, self.value(b)?);
                    self.bcx.ins().fmul(a, b)
                }
                Node::Div(a, b) => {
                    let (a, b) = (self.value(a)?, self.value(b)?);
                    self.bcx.ins().fdiv(a, b)
                }
                Node::Neg(a) => {
                    let a = self.value(a)?;
                    self.bcx.ins().fneg(a)
                }
                Node::Sin(a) | Node::Cos(a) if self.t.inline_sin_cos => {
                    let x = self.value(a)?;
                    let (s, c) = self.inline_sin_cos(x)?;
                    let (sin, cos) = self.t.trig.get(&a).copied().unwrap_or_default();
                    if let Some(sin) = sin {
                        self.values.insert(sin, s);
                    }
                    if let Some(cos) = cos {
                        self.values.insert(cos, c);
                    }
                    if matches!(self.t.g.node(id), Node::Sin(_)) {
                        s
                    } else {
                        c
                    }
                }
                Node::Sin(a) | Node::Cos(a) => {
                    let x = self.value(a)?;
                    let pair = self.pair_slot();
                    self.bcx.ins().call(self.sin_cos, &[x, pair]);
                    let s = self.bcx.ins().load(types::F64, flags(), pair, 0);
                    let c = self.bcx.ins().load(types::F64, flags(), pair, 8);
                    let (sin, cos) = self.t.trig.get(&a).copied().unwrap_or_default();
                    if let Some(sin) = sin {
                        self.values.insert(sin, s);
                    }
                    if let Some(cos) = cos {
                        self.values.insert(cos, c);
                    }
                    if matches!(self.t.g.node(id), Node::Sin(_)) {
                        s
                    } else {
                        c
                    }
                }
                Node::Sign(a) => {
                    // The runtime's `sign`: (x > 0) − (x < 0) + x · 0.
                    use cranelift_codegen::ir::condcodes::FloatCC;
                    let x = self.value(a)?;
                    let zero = self.bcx.ins().f64const(0.0);
                    let one = self.bcx.ins().f64const(1.0);
                    let gt = self.bcx.ins().fcmp(FloatCC::GreaterThan, x, zero);
                    let lt = self.bcx.ins().fcmp(FloatCC::LessThan, x, zero);
                    let p = self.bcx.ins().select(gt, one, zero);
                    let m = self.bcx.ins().select(lt, one, zero);
                    let d = self.bcx.ins().fsub(p, m);
                    let x0 = self.bcx.ins().fmul(x, zero);
                    self.bcx.ins().fadd(d, x0)
                }
                Node::Tanh(a) => {
                    let x = self.value(a)?;
                    let call = self.bcx.ins().call(self.tanh, &[x]);
                    self.bcx.inst_results(call)[0]
                }
                Node::Const(_) | Node::Var(_) => return Ok(()),
            };
            self.values.insert(id, v);
        }
        let v = self.values[&id];
        if let (Some(scratch), Some(&k)) = (self.scratch, self.plan.slot.get(&id)) {
            self.bcx.ins().store(flags(), v, scratch, offset(k)?);
        }
        self.store_result(id, v)
    }

    /// The address of 16 bytes of this function's frame for `sin_cos`'s results.
    fn pair_slot(&mut self) -> Value {
        if let Some(p) = self.pair {
            return p;
        }
        let ptr = self.bcx.func.dfg.value_type(self.inputs);
        let ss = self.bcx.create_sized_stack_slot(StackSlotData::new(
            StackSlotKind::ExplicitSlot,
            16,
            3,
        ));
        let p = self.bcx.ins().stack_addr(ptr, ss, 0);
        self.pair = Some(p);
        p
    }

    /// The runtime's `sin_cos` written out (`symdyn_runtime::math::sin_cos_reduced`, operation
    /// for operation), with its fallback (NaN, |x| ≥ 10⁵) a call of the runtime in a cold
    /// block.
    fn inline_sin_cos(&mut self, x: Value) -> Result<(Value, Value), JitError> {
        use crate::calls::{COS, P1, P2, P3, ROUND, SIN};
        use cranelift_codegen::ir::condcodes::FloatCC;
        let pair = self.pair_slot();
        let b = &mut self.bcx;
        let ax = b.ins().fabs(x);
        let limit = b.ins().f64const(1.0e5);
        let far = b
            .ins()
            .fcmp(FloatCC::UnorderedOrGreaterThanOrEqual, ax, limit);
        let cold = b.create_block();
        let hot = b.create_block();
        let join = b.create_block();
        b.append_block_param(join, types::F64);
        b.append_block_param(join, types::F64);
        b.set_cold_block(cold);
        b.ins().brif(far, cold, &[], hot, &[]);
        // Cold: the runtime's own sin_cos (its libm fallback).
        b.switch_to_block(cold);
        b.ins().call(self.sin_cos, &[x, pair]);
        let s = b.ins().load(types::F64, flags(), pair, 0);
        let c = b.ins().load(types::F64, flags(), pair, 8);
        b.ins().jump(join, &[s.into(), c.into()]);
        // Hot: the reduction and the polynomials.
        b.switch_to_block(hot);
        let c2pi = b.ins().f64const(core::f64::consts::FRAC_2_PI);
        let round = b.ins().f64const(ROUND);
        let t = b.ins().fmul(x, c2pi);
        let shifted = b.ins().fadd(t, round);
        let k = b.ins().fsub(shifted, round);
        let mut r = x;
        for p in [P1, P2, P3] {
            let pc = b.ins().f64const(p);
            let kp = b.ins().fmul(k, pc);
            r = b.ins().fsub(r, kp);
        }
        let r2 = b.ins().fmul(r, r);
        let horner = |b: &mut FunctionBuilder, coefs: &[f64; 8]| {
            let mut acc = b.ins().f64const(coefs[7]);
            for &c in coefs[..7].iter().rev() {
                let m = b.ins().fmul(r2, acc);
                let cc = b.ins().f64const(c);
                acc = b.ins().fadd(cc, m);
            }
            acc
        };
        let ps = horner(b, &SIN);
        let rr2 = b.ins().fmul(r, r2);
        let rps = b.ins().fmul(rr2, ps);
        let sv = b.ins().fadd(r, rps);
        let pc = horner(b, &COS);
        let one = b.ins().f64const(1.0);
        let r2pc = b.ins().fmul(r2, pc);
        let cv = b.ins().fadd(one, r2pc);
        let bits = |b: &mut FunctionBuilder, v| b.ins().bitcast(types::I64, MemFlags::new(), v);
        let q = bits(b, shifted);
        let odd = b.ins().band_imm(q, 1);
        let swap = b.ins().ineg(odd);
        let (sb, cb) = (bits(b, sv), bits(b, cv));
        let s_keep = b.ins().band_not(sb, swap);
        let s_take = b.ins().band(cb, swap);
        let s1 = b.ins().bor(s_keep, s_take);
        let c_keep = b.ins().band_not(cb, swap);
        let c_take = b.ins().band(sb, swap);
        let c1 = b.ins().bor(c_keep, c_take);
        let q2 = b.ins().band_imm(q, 2);
        let sin_sign = b.ins().ishl_imm(q2, 62);
        let q1 = b.ins().iadd_imm(q, 1);
        let q12 = b.ins().band_imm(q1, 2);
        let cos_sign = b.ins().ishl_imm(q12, 62);
        let s2 = b.ins().bxor(s1, sin_sign);
        let c2 = b.ins().bxor(c1, cos_sign);
        let s = b.ins().bitcast(types::F64, MemFlags::new(), s2);
        let c = b.ins().bitcast(types::F64, MemFlags::new(), c2);
        b.ins().jump(join, &[s.into(), c.into()]);
        b.switch_to_block(join);
        let params = b.block_params(join);
        Ok((params[0], params[1]))
    }

    /// Stores `v` at every output position of `id`.
    fn store_result(&mut self, id: Id, v: Value) -> Result<(), JitError> {
        if let Some(ks) = self.t.outputs_of.get(&id) {
            for &k in ks {
                let o = offset(k)?;
                self.bcx.ins().store(flags(), v, self.outputs, o);
            }
        }
        Ok(())
    }
}

/// Defines `id` in `module` as the body of part `p` of `plan` (or the whole function when
/// `main` and there is one part), with signature `(inputs, outputs[, scratch])`.
#[allow(clippy::too_many_arguments)]
fn define_body<M: Module>(
    module: &mut M,
    ctx: &mut cranelift_codegen::Context,
    fctx: &mut FunctionBuilderContext,
    callees: &Callees,
    t: &Target,
    plan: &Plan,
    p: usize,
    func: FuncId,
    whole: bool,
) -> Result<(), JitError> {
    ctx.func.signature = signature(module, if whole { 2 } else { 3 });
    ctx.func.name = cranelift_codegen::ir::UserFuncName::user(0, func.as_u32());
    {
        let mut bcx = FunctionBuilder::new(&mut ctx.func, fctx);
        let sin_cos = module.declare_func_in_func(callees.sin_cos, bcx.func);
        let tanh = module.declare_func_in_func(callees.tanh, bcx.func);
        let block = bcx.create_block();
        bcx.append_block_params_for_function_params(block);
        bcx.switch_to_block(block);
        let params = bcx.block_params(block).to_vec();
        let mut body = Body {
            t,
            plan,
            bcx,
            inputs: params[0],
            outputs: params[1],
            scratch: params.get(2).copied(),
            values: HashMap::new(),
            sin_cos,
            tanh,
            pair: None,
        };
        for &id in &plan.parts[p] {
            body.op(id)?;
        }
        if whole {
            store_leaves(&mut body)?;
        }
        body.bcx.ins().return_(&[]);
        body.bcx.seal_all_blocks();
        body.bcx.finalize();
    }
    module
        .define_function(func, ctx)
        .map_err(JitError::module)?;
    module.clear_context(ctx);
    Ok(())
}

/// Stores the results that are constants or inputs (no operation computes them).
fn store_leaves(body: &mut Body) -> Result<(), JitError> {
    let g = body.t.g;
    let mut done = std::collections::HashSet::new();
    for &r in body.t.roots {
        if matches!(g.node(r), Node::Const(_) | Node::Var(_)) && done.insert(r) {
            let v = body.value(r)?;
            body.store_result(r, v)?;
        }
    }
    Ok(())
}

/// Lowers the function `roots` of `g` into `module` as `name`, parts included; returns its id
/// and its number of parts.
#[allow(clippy::too_many_arguments)]
pub(crate) fn lower<M: Module>(
    module: &mut M,
    ctx: &mut cranelift_codegen::Context,
    fctx: &mut FunctionBuilderContext,
    callees: &Callees,
    g: &Graph,
    roots: &[Id],
    name: &str,
    opts: &crate::Options,
) -> Result<(FuncId, usize), JitError> {
    let order = symdyn_codegen::emit::schedule(g, roots);
    let plan = Plan::new(g, &order, opts.max_ops_per_part);
    let t = Target::new(g, roots, &order, opts.inline_sin_cos);
    let main = module
        .declare_function(name, Linkage::Local, &signature(module, 2))
        .map_err(JitError::module)?;
    if plan.parts.len() == 1 {
        define_body(module, ctx, fctx, callees, &t, &plan, 0, main, true)?;
        return Ok((main, 1));
    }
    let mut parts = Vec::new();
    for p in 0..plan.parts.len() {
        let id = module
            .declare_function(
                &format!("{name}_part{p}"),
                Linkage::Local,
                &signature(module, 3),
            )
            .map_err(JitError::module)?;
        define_body(module, ctx, fctx, callees, &t, &plan, p, id, false)?;
        parts.push(id);
    }
    // The public function: the scratch array in its frame, the parts in turn, then the
    // results no operation computes.
    ctx.func.signature = signature(module, 2);
    ctx.func.name = cranelift_codegen::ir::UserFuncName::user(0, main.as_u32());
    {
        let mut bcx = FunctionBuilder::new(&mut ctx.func, fctx);
        let refs: Vec<FuncRef> = parts
            .iter()
            .map(|&id| module.declare_func_in_func(id, bcx.func))
            .collect();
        let sin_cos = module.declare_func_in_func(callees.sin_cos, bcx.func);
        let tanh = module.declare_func_in_func(callees.tanh, bcx.func);
        let block = bcx.create_block();
        bcx.append_block_params_for_function_params(block);
        bcx.switch_to_block(block);
        let params = bcx.block_params(block).to_vec();
        let ptr = module.target_config().pointer_type();
        let bytes = u32::try_from(plan.slot.len().max(1) * 8)
            .map_err(|_| JitError::Compile("the scratch array exceeds 4 GiB".into()))?;
        let ss =
            bcx.create_sized_stack_slot(StackSlotData::new(StackSlotKind::ExplicitSlot, bytes, 3));
        let scratch = bcx.ins().stack_addr(ptr, ss, 0);
        for f in refs {
            bcx.ins().call(f, &[params[0], params[1], scratch]);
        }
        let mut body = Body {
            t: &t,
            plan: &plan,
            bcx,
            inputs: params[0],
            outputs: params[1],
            scratch: None,
            values: HashMap::new(),
            sin_cos,
            tanh,
            pair: None,
        };
        store_leaves(&mut body)?;
        body.bcx.ins().return_(&[]);
        body.bcx.seal_all_blocks();
        body.bcx.finalize();
    }
    module
        .define_function(main, ctx)
        .map_err(JitError::module)?;
    module.clear_context(ctx);
    Ok((main, parts.len()))
}
