//! Lowering one function of an expression graph to a lane function: the scalar lowering's
//! schedule and parts (`lower`), each operation one vector instruction over [`LANES`] states.
//!
//! Cranelift 0.127 lowers 128-bit vectors on x86-64 (`F64X2`, with SSE or, where the CPU has
//! it, AVX encodings) and no wider ones, so a lane function evaluates two states at once. Lane
//! `l` reads variable `v` at `inputs[l · stride_in + v]` and writes result `k` at
//! `outputs[l · stride_out + k]`: the states' arrays one after the other, as a batch of single
//! states lies in memory, so the caller copies nothing for a single-result function.
//!
//! Each lane's value is the scalar code's bit for bit: every node is the same IEEE operation
//! (`addpd` is `addsd` per lane; Cranelift neither fuses nor reassociates vectors either), the
//! runtime's `sin_cos` is written out lane-wise as the scalar lowering writes it out, with its
//! fallback (NaN, |x| ≥ 10⁵ in any lane) the runtime called lane by lane, tanh is the runtime's
//! called lane by lane, and sign is the runtime's branch-free `sign` over lane masks.

use std::collections::HashMap;

use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{
    Endianness, FuncRef, InstBuilder, MemFlags, StackSlotData, StackSlotKind, Type, Value, types,
};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_module::{FuncId, Linkage, Module};
use symdyn_codegen::expr::{Graph, Id, Node};

use crate::JitError;
use crate::calls::{COS, Callees, P1, P2, P3, ROUND, SIN, signature};
use crate::lower::{Target, flags, offset};
use crate::plan::Plan;

/// States per lane function call: the widest f64 vector Cranelift lowers on x86-64.
pub const LANES: usize = 2;

/// The vector type of one value over the lanes.
const VEC: Type = types::F64X2;
/// Its integer view (the sign and quadrant bits of `sin_cos`).
const IVEC: Type = types::I64X2;

/// The IR of one lane function body (the whole function or one part).
struct LaneBody<'a, 'b> {
    t: &'a Target<'a>,
    plan: &'a Plan,
    bcx: FunctionBuilder<'b>,
    inputs: Value,
    outputs: Value,
    scratch: Option<Value>,
    values: HashMap<Id, Value>,
    sin_cos: FuncRef,
    tanh: FuncRef,
    /// 16 bytes for the runtime `sin_cos`'s results.
    pair: Option<Value>,
    /// Values between one lane's inputs and the next's.
    stride_in: usize,
    /// Results between one lane's outputs and the next's.
    stride_out: usize,
}

/// Flags of a bitcast between vector types (Cranelift wants the lane order said).
fn lane_cast() -> MemFlags {
    MemFlags::new().with_endianness(Endianness::Little)
}

impl LaneBody<'_, '_> {
    /// `c` in every lane.
    fn splat(&mut self, c: f64) -> Value {
        let s = self.bcx.ins().f64const(c);
        self.bcx.ins().splat(VEC, s)
    }

    /// The integer `c` in every lane.
    fn splat_int(&mut self, c: i64) -> Value {
        let s = self.bcx.ins().iconst(types::I64, c);
        self.bcx.ins().splat(IVEC, s)
    }

    /// The vector of the lanes' scalars `v`.
    fn gather(&mut self, v: [Value; LANES]) -> Value {
        let mut x = self.bcx.ins().splat(VEC, v[0]);
        for (l, &s) in v.iter().enumerate().skip(1) {
            x = self.bcx.ins().insertlane(x, s, l as u8);
        }
        x
    }

    /// The lanes of `x`.
    fn lanes(&mut self, x: Value) -> [Value; LANES] {
        std::array::from_fn(|l| self.bcx.ins().extractlane(x, l as u8))
    }

    /// The value of `id`: computed here, a constant, the lanes' inputs, or carried from an
    /// earlier part.
    fn value(&mut self, id: Id) -> Result<Value, JitError> {
        if let Some(&v) = self.values.get(&id) {
            return Ok(v);
        }
        let v = match self.t.g.node(id) {
            Node::Const(bits) => self.splat(f64::from_bits(bits)),
            Node::Var(var) => {
                let mut s = [self.inputs; LANES];
                for (l, s) in s.iter_mut().enumerate() {
                    let o = offset(l * self.stride_in + var.0 as usize)?;
                    *s = self
                        .bcx
                        .ins()
                        .load(types::F64, flags().with_readonly(), self.inputs, o);
                }
                self.gather(s)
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
                    .load(VEC, flags(), scratch, offset(k * LANES)?)
            }
        };
        // Constants are not kept, as in the scalar lowering.
        if !matches!(self.t.g.node(id), Node::Const(_)) {
            self.values.insert(id, v);
        }
        Ok(v)
    }

    /// Binds operation `id` (a sin/cos pair is one evaluation).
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
                Node::Sin(a) | Node::Cos(a) => {
                    let x = self.value(a)?;
                    let (s, c) = if self.t.inline_sin_cos {
                        self.inline_sin_cos(x)
                    } else {
                        self.call_sin_cos(x)
                    };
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
                    let x = self.value(a)?;
                    self.sign(x)
                }
                Node::Tanh(a) => {
                    let x = self.value(a)?;
                    let xs = self.lanes(x);
                    let ys = xs.map(|x| {
                        let call = self.bcx.ins().call(self.tanh, &[x]);
                        self.bcx.inst_results(call)[0]
                    });
                    self.gather(ys)
                }
                Node::Const(_) | Node::Var(_) => return Ok(()),
            };
            self.values.insert(id, v);
        }
        let v = self.values[&id];
        if let (Some(scratch), Some(&k)) = (self.scratch, self.plan.slot.get(&id)) {
            self.bcx
                .ins()
                .store(flags(), v, scratch, offset(k * LANES)?);
        }
        self.store_result(id, v)
    }

    /// The runtime's `sign` lane-wise: (x > 0) − (x < 0) + x · 0, each comparison's mask
    /// anded with 1.0 (1.0 or +0.0, the scalar `select`'s values).
    fn sign(&mut self, x: Value) -> Value {
        let zero = self.splat(0.0);
        let one = self.splat(1.0);
        let b = &mut self.bcx;
        let gt = b.ins().fcmp(FloatCC::GreaterThan, x, zero);
        let lt = b.ins().fcmp(FloatCC::LessThan, x, zero);
        let gt = b.ins().bitcast(VEC, lane_cast(), gt);
        let lt = b.ins().bitcast(VEC, lane_cast(), lt);
        let p = b.ins().band(gt, one);
        let m = b.ins().band(lt, one);
        let d = b.ins().fsub(p, m);
        let x0 = b.ins().fmul(x, zero);
        b.ins().fadd(d, x0)
    }

    /// The address of 16 bytes of this function's frame for the runtime `sin_cos`'s results.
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

    /// The runtime's `sin_cos` called lane by lane.
    fn call_sin_cos(&mut self, x: Value) -> (Value, Value) {
        let pair = self.pair_slot();
        let xs = self.lanes(x);
        let mut s = xs;
        let mut c = xs;
        for l in 0..LANES {
            self.bcx.ins().call(self.sin_cos, &[xs[l], pair]);
            s[l] = self.bcx.ins().load(types::F64, flags(), pair, 0);
            c[l] = self.bcx.ins().load(types::F64, flags(), pair, 8);
        }
        (self.gather(s), self.gather(c))
    }

    /// The runtime's `sin_cos` written out lane-wise (the scalar lowering's
    /// `inline_sin_cos`, operation for operation), with its fallback the runtime called lane
    /// by lane in a cold block when any lane needs it (the runtime gives the in-range lanes
    /// the values of the written-out code).
    fn inline_sin_cos(&mut self, x: Value) -> (Value, Value) {
        // The slot's address in a block that dominates every later use, not in the cold block.
        self.pair_slot();
        let limit = self.splat(1.0e5);
        let ax = self.bcx.ins().fabs(x);
        let far = self
            .bcx
            .ins()
            .fcmp(FloatCC::UnorderedOrGreaterThanOrEqual, ax, limit);
        let any_far = self.bcx.ins().vany_true(far);
        let cold = self.bcx.create_block();
        let hot = self.bcx.create_block();
        let join = self.bcx.create_block();
        self.bcx.append_block_param(join, VEC);
        self.bcx.append_block_param(join, VEC);
        self.bcx.set_cold_block(cold);
        self.bcx.ins().brif(any_far, cold, &[], hot, &[]);
        self.bcx.switch_to_block(cold);
        let (s, c) = self.call_sin_cos(x);
        self.bcx.ins().jump(join, &[s.into(), c.into()]);
        self.bcx.switch_to_block(hot);
        let (s, c) = self.reduced_sin_cos(x);
        self.bcx.ins().jump(join, &[s.into(), c.into()]);
        self.bcx.switch_to_block(join);
        let params = self.bcx.block_params(join);
        (params[0], params[1])
    }

    /// `sin_cos_reduced` lane-wise: the reduction by π/2, the two polynomials, and the
    /// quadrant's swap and signs on the bits.
    fn reduced_sin_cos(&mut self, x: Value) -> (Value, Value) {
        let c2pi = self.splat(core::f64::consts::FRAC_2_PI);
        let round = self.splat(ROUND);
        let p = [P1, P2, P3].map(|p| self.splat(p));
        let sin = SIN.map(|c| self.splat(c));
        let cos = COS.map(|c| self.splat(c));
        let one = self.splat(1.0);
        let (i1, i2) = (self.splat_int(1), self.splat_int(2));
        let b = &mut self.bcx;
        let t = b.ins().fmul(x, c2pi);
        let shifted = b.ins().fadd(t, round);
        let k = b.ins().fsub(shifted, round);
        let mut r = x;
        for pc in p {
            let kp = b.ins().fmul(k, pc);
            r = b.ins().fsub(r, kp);
        }
        let r2 = b.ins().fmul(r, r);
        let horner = |b: &mut FunctionBuilder, coefs: &[Value; 8]| {
            let mut acc = coefs[7];
            for &c in coefs[..7].iter().rev() {
                let m = b.ins().fmul(r2, acc);
                acc = b.ins().fadd(c, m);
            }
            acc
        };
        let ps = horner(b, &sin);
        let rr2 = b.ins().fmul(r, r2);
        let rps = b.ins().fmul(rr2, ps);
        let sv = b.ins().fadd(r, rps);
        let pc = horner(b, &cos);
        let r2pc = b.ins().fmul(r2, pc);
        let cv = b.ins().fadd(one, r2pc);
        let bits = |b: &mut FunctionBuilder, v| b.ins().bitcast(IVEC, lane_cast(), v);
        let q = bits(b, shifted);
        let odd = b.ins().band(q, i1);
        let swap = b.ins().ineg(odd);
        let (sb, cb) = (bits(b, sv), bits(b, cv));
        let s_keep = b.ins().band_not(sb, swap);
        let s_take = b.ins().band(cb, swap);
        let s1 = b.ins().bor(s_keep, s_take);
        let c_keep = b.ins().band_not(cb, swap);
        let c_take = b.ins().band(sb, swap);
        let c1 = b.ins().bor(c_keep, c_take);
        let sixty_two = b.ins().iconst(types::I32, 62);
        let q2 = b.ins().band(q, i2);
        let sin_sign = b.ins().ishl(q2, sixty_two);
        let q1 = b.ins().iadd(q, i1);
        let q12 = b.ins().band(q1, i2);
        let cos_sign = b.ins().ishl(q12, sixty_two);
        let s2 = b.ins().bxor(s1, sin_sign);
        let c2 = b.ins().bxor(c1, cos_sign);
        let s = b.ins().bitcast(VEC, lane_cast(), s2);
        let c = b.ins().bitcast(VEC, lane_cast(), c2);
        (s, c)
    }

    /// Stores each lane of `v` at every output position of `id` in that lane's outputs.
    fn store_result(&mut self, id: Id, v: Value) -> Result<(), JitError> {
        let Some(ks) = self.t.outputs_of.get(&id) else {
            return Ok(());
        };
        let lanes = self.lanes(v);
        for &k in ks {
            for (l, &s) in lanes.iter().enumerate() {
                let o = offset(l * self.stride_out + k)?;
                self.bcx.ins().store(flags(), s, self.outputs, o);
            }
        }
        Ok(())
    }

    /// Stores the results that are constants or inputs (no operation computes them).
    fn store_leaves(&mut self) -> Result<(), JitError> {
        let g = self.t.g;
        let mut done = std::collections::HashSet::new();
        for &r in self.t.roots {
            if matches!(g.node(r), Node::Const(_) | Node::Var(_)) && done.insert(r) {
                let v = self.value(r)?;
                self.store_result(r, v)?;
            }
        }
        Ok(())
    }
}

/// What every body of one lane function shares.
struct Shared<'a> {
    callees: &'a Callees,
    t: &'a Target<'a>,
    plan: &'a Plan,
    stride_in: usize,
}

/// Defines `func` as a lane body: part `p` of the plan, or with `parts` the public function
/// that holds the scratch array and calls them (then the leaves), or with neither and one part
/// the whole function.
fn define<M: Module>(
    module: &mut M,
    ctx: &mut cranelift_codegen::Context,
    fctx: &mut FunctionBuilderContext,
    s: &Shared,
    func: FuncId,
    body: Option<usize>,
    parts: &[FuncId],
) -> Result<(), JitError> {
    let whole = parts.is_empty() && s.plan.parts.len() == 1;
    let is_part = body.is_some() && !whole;
    ctx.func.signature = signature(module, if is_part { 3 } else { 2 });
    ctx.func.name = cranelift_codegen::ir::UserFuncName::user(0, func.as_u32());
    {
        let mut bcx = FunctionBuilder::new(&mut ctx.func, fctx);
        let refs: Vec<FuncRef> = parts
            .iter()
            .map(|&id| module.declare_func_in_func(id, bcx.func))
            .collect();
        let sin_cos = module.declare_func_in_func(s.callees.sin_cos, bcx.func);
        let tanh = module.declare_func_in_func(s.callees.tanh, bcx.func);
        let block = bcx.create_block();
        bcx.append_block_params_for_function_params(block);
        bcx.switch_to_block(block);
        let params = bcx.block_params(block).to_vec();
        if !refs.is_empty() {
            let ptr = module.target_config().pointer_type();
            let bytes = u32::try_from(s.plan.slot.len().max(1) * 8 * LANES)
                .map_err(|_| JitError::Compile("the scratch array exceeds 4 GiB".into()))?;
            let ss = bcx.create_sized_stack_slot(StackSlotData::new(
                StackSlotKind::ExplicitSlot,
                bytes,
                4,
            ));
            let scratch = bcx.ins().stack_addr(ptr, ss, 0);
            for f in refs {
                bcx.ins().call(f, &[params[0], params[1], scratch]);
            }
        }
        let mut b = LaneBody {
            t: s.t,
            plan: s.plan,
            bcx,
            inputs: params[0],
            outputs: params[1],
            scratch: params.get(2).copied(),
            values: HashMap::new(),
            sin_cos,
            tanh,
            pair: None,
            stride_in: s.stride_in,
            stride_out: s.t.roots.len(),
        };
        if let Some(p) = body {
            for &id in &s.plan.parts[p] {
                b.op(id)?;
            }
        }
        if !is_part {
            b.store_leaves()?;
        }
        b.bcx.ins().return_(&[]);
        b.bcx.seal_all_blocks();
        b.bcx.finalize();
    }
    module
        .define_function(func, ctx)
        .map_err(JitError::module)?;
    module.clear_context(ctx);
    Ok(())
}

/// Lowers the lane function of `roots` of `g` into `module` as `name` (each lane's inputs
/// `stride_in` values long), parts included.
#[allow(clippy::too_many_arguments)]
pub(crate) fn lower_lanes<M: Module>(
    module: &mut M,
    ctx: &mut cranelift_codegen::Context,
    fctx: &mut FunctionBuilderContext,
    callees: &Callees,
    g: &Graph,
    roots: &[Id],
    name: &str,
    opts: &crate::Options,
    stride_in: usize,
) -> Result<FuncId, JitError> {
    let order = symdyn_codegen::emit::schedule(g, roots);
    let plan = Plan::new(g, &order, opts.max_ops_per_part);
    let t = Target::new(g, roots, &order, opts.inline_sin_cos);
    let s = Shared {
        callees,
        t: &t,
        plan: &plan,
        stride_in,
    };
    let main = module
        .declare_function(name, Linkage::Local, &signature(module, 2))
        .map_err(JitError::module)?;
    if plan.parts.len() == 1 {
        define(module, ctx, fctx, &s, main, Some(0), &[])?;
        return Ok(main);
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
        define(module, ctx, fctx, &s, id, Some(p), &[])?;
        parts.push(id);
    }
    define(module, ctx, fctx, &s, main, None, &parts)?;
    Ok(main)
}
