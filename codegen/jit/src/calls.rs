//! The runtime functions JIT code calls (`sin_cos`, `tanh`), their symbols and declarations,
//! and the signature of every lowered function.

use cranelift_codegen::ir::{AbiParam, Signature, types};
use cranelift_module::{FuncId, Linkage, Module};

use crate::JitError;

/// The symbol of the `sin_cos` the JIT code calls.
pub(crate) const SIN_COS: &str = "symdyn_jit_sin_cos";
/// The symbol of the `tanh` the JIT code calls.
pub(crate) const TANH: &str = "symdyn_jit_tanh";

/// `(sin x, cos x)` of the runtime, written to `out[0]`, `out[1]`.
///
/// # Safety
/// `out` is valid for two writes.
pub(crate) unsafe extern "C" fn sin_cos(x: f64, out: *mut f64) {
    let (s, c) = symdyn_runtime::math::sin_cos(x);
    // SAFETY: the JIT code passes a 16-byte stack slot of its own.
    unsafe {
        out.write(s);
        out.add(1).write(c);
    }
}

/// The runtime's `tanh`.
pub(crate) extern "C" fn tanh(x: f64) -> f64 {
    symdyn_runtime::math::tanh(x)
}

// The constants of the runtime's `sin_cos_reduced` (`symdyn_runtime::math`), which the JIT writes
// out (`Options::inline_sin_cos`) in its scalar and its lane code: π/2 in three parts, the
// rounding shift and the two polynomials.
pub(crate) const P1: f64 = 1.5707963267341256;
pub(crate) const P2: f64 = 6.077100506303966e-11;
pub(crate) const P3: f64 = 2.0222662487959506e-21;
pub(crate) const ROUND: f64 = 6755399441055744.0;
pub(crate) const SIN: [f64; 8] = [
    -1.6666666666666666e-1,
    8.333333333333333e-3,
    -1.984126984126984e-4,
    2.7557319223985893e-6,
    -2.505210838544172e-8,
    1.6059043836821613e-10,
    -7.647163731819816e-13,
    2.8114572543455206e-15,
];
pub(crate) const COS: [f64; 8] = [
    -0.5,
    4.1666666666666664e-2,
    -1.388888888888889e-3,
    2.48015873015873e-5,
    -2.755731922398589e-7,
    2.08767569878681e-9,
    -1.1470745597729725e-11,
    4.779477332387385e-14,
];

/// The functions every lowered function calls.
pub(crate) struct Callees {
    /// `sin_cos(x, out)`.
    pub sin_cos: FuncId,
    /// `tanh(x)`.
    pub tanh: FuncId,
}

impl Callees {
    /// Declares the runtime's functions in `module`.
    pub fn declare<M: Module>(module: &mut M) -> Result<Callees, JitError> {
        let ptr = module.target_config().pointer_type();
        let mut sc = module.make_signature();
        sc.params.push(AbiParam::new(types::F64));
        sc.params.push(AbiParam::new(ptr));
        let mut th = module.make_signature();
        th.params.push(AbiParam::new(types::F64));
        th.returns.push(AbiParam::new(types::F64));
        Ok(Callees {
            sin_cos: module
                .declare_function(SIN_COS, Linkage::Import, &sc)
                .map_err(JitError::module)?,
            tanh: module
                .declare_function(TANH, Linkage::Import, &th)
                .map_err(JitError::module)?,
        })
    }
}

/// The signature `extern "C" fn(inputs: *const f64, outputs: *mut f64)` (and a third pointer,
/// the scratch array, for parts).
pub(crate) fn signature<M: Module>(module: &M, pointers: usize) -> Signature {
    let ptr = module.target_config().pointer_type();
    let mut s = module.make_signature();
    for _ in 0..pointers {
        s.params.push(AbiParam::new(ptr));
    }
    s
}
