//! Every batched entry point of every robot generated with batches (Baxter, 7 joints; UR5, 6),
//! on every instruction set this CPU has, against the plain scalar f64 functions, bit for bit,
//! and the f32 batches against the scalar f32 code (`generic::<f32>`), on 1003 random states
//! (not a multiple of any lane width, so the padded last group is exercised), plus a state with
//! a huge angle, which the lanes hand to the scalar code.

use symdyn_generated::batch;
use symdyn_generated::{Robot, baxter_left, ur5};
use symdyn_tests::*;

/// `count` random states (q, q̇, and a third vector used as τ or q̈) within `robot`'s limits,
/// and one with q₀ = 3·10⁵ rad.
fn states<const N: usize>(robot: &impl Robot<N>, count: usize, seed: u64) -> [Vec<[f64; N]>; 3] {
    let mut rng = Rng::new(seed);
    let mut out: [Vec<[f64; N]>; 3] = Default::default();
    for k in 0..count {
        let s = random_state(&mut rng, robot.limits());
        let mut q: [f64; N] = s.q.try_into().unwrap();
        if k == count / 2 {
            q[0] = 3.0e5;
        }
        out[0].push(q);
        out[1].push(s.qd.try_into().unwrap());
        out[2].push(s.tau.try_into().unwrap());
    }
    out
}

/// A float's bit pattern.
trait Bits: Copy {
    fn bits(self) -> u64;
}
impl Bits for f64 {
    fn bits(self) -> u64 {
        self.to_bits()
    }
}
impl Bits for f32 {
    fn bits(self) -> u64 {
        u64::from(self.to_bits())
    }
}

/// Asserts that `got[k]` is bit-identical to `want(k)` for every state.
fn same_bits<T: Bits, const K: usize>(what: &str, got: &[[T; K]], want: impl Fn(usize) -> [T; K]) {
    for (k, g) in got.iter().enumerate() {
        let w = want(k);
        let same = g.iter().zip(&w).all(|(a, b)| a.bits() == b.bits());
        assert!(same, "{what}: state {k} differs from the scalar code");
    }
}

fn flat<const N: usize, const K: usize>(m: [[f64; N]; N]) -> [f64; K] {
    std::array::from_fn(|i| m[i / N][i % N])
}

/// `forward_dynamics_derivatives`'s result in the batches' layout: q̈, then ∂q̈/∂q, ∂q̈/∂q̇ and
/// ∂q̈/∂τ row-major.
fn fd_derivatives_flat<const N: usize, const K: usize>(
    d: &symdyn_runtime::ForwardDynamicsDerivatives<N>,
) -> [f64; K] {
    let v: Vec<f64> = [
        &d.qdd[..],
        d.dqdd_dq.as_flattened(),
        d.dqdd_dqd.as_flattened(),
        d.dqdd_dtau.as_flattened(),
    ]
    .concat();
    v.try_into().unwrap()
}

/// An f32 state in f64 (exactly).
fn widen<const N: usize>(x: &[f32; N]) -> [f64; N] {
    x.map(f64::from)
}

/// Asserts that every f32 result is within single precision of the f64 one at the same (f32)
/// state, relative to the largest magnitude of its state's result (the solve mixes them), for
/// the states `take` says (the huge angle's sine is not representable to f32's precision).
fn single_precision_close<const K: usize>(
    what: &str,
    got: &[[f32; K]],
    take: impl Fn(usize) -> bool,
    want: impl Fn(usize) -> [f64; K],
) {
    for (k, g) in got.iter().enumerate().filter(|(k, _)| take(*k)) {
        let w = want(k);
        let scale = w.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let worst = g
            .iter()
            .zip(&w)
            .fold(0.0f64, |m, (a, b)| m.max((f64::from(*a) - b).abs()));
        assert!(
            worst <= 1e-4 * scale,
            "{what}: state {k}: {worst:e} of {scale:e}"
        );
    }
}

/// The derivative batches of one robot module on the current instruction set: ∂τ/∂x against
/// the scalar flat function, and q̈ with ∂q̈/∂x (the lanes' factors solved state by state)
/// against the scalar function, which solves through `forward_dynamics_derivatives_from_ldl`;
/// the f32 twins against the scalar f32 code and, for the forward ones, the f64 results.
macro_rules! check_derivatives {
    ($m:ident, ($q:expr, $qd:expr, $x:expr), ($q32:expr, $qd32:expr, $x32:expr), $at:expr) => {{
        use $m as r;
        const N: usize = r::DOF;
        let (q, qd, x): (&[[f64; N]], &[[f64; N]], &[[f64; N]]) = ($q, $qd, $x);
        let (q32, qd32, x32): (&[[f32; N]], &[[f32; N]], &[[f32; N]]) = ($q32, $qd32, $x32);
        let len = q.len();
        let at = $at;
        // The derivatives: ∂τ/∂x against the scalar flat function, and q̈ with ∂q̈/∂x
        // (the lanes' factors solved state by state) against the scalar function, which
        // solves through `forward_dynamics_derivatives_from_ldl`.
        let mut d = vec![[0.0; r::INVERSE_DYNAMICS_DERIVATIVES_LEN]; len];
        r::inverse_dynamics_derivatives_batch(&q, &qd, &x, &mut d).unwrap();
        same_bits(&at("inverse_dynamics_derivatives"), &d, |k| {
            r::inverse_dynamics_derivatives_flat(&q[k], &qd[k], &x[k])
        });
        let mut f = vec![[0.0; r::FORWARD_DYNAMICS_DERIVATIVES_LEN]; len];
        r::forward_dynamics_derivatives_batch(&q, &qd, &x, &mut f).unwrap();
        same_bits(&at("forward_dynamics_derivatives"), &f, |k| {
            fd_derivatives_flat(&r::forward_dynamics_derivatives(&q[k], &qd[k], &x[k]))
        });
        let mut d32 = vec![[0.0f32; r::INVERSE_DYNAMICS_DERIVATIVES_LEN]; len];
        r::inverse_dynamics_derivatives_batch_f32(&q32, &qd32, &x32, &mut d32).unwrap();
        same_bits(&at("inverse_dynamics_derivatives f32"), &d32, |k| {
            r::generic::inverse_dynamics_derivatives_flat::<f32>(&q32[k], &qd32[k], &x32[k])
        });
        // f32 forward derivatives: the lanes against the scalar f32 code, and the solved
        // result against the f64 one to single precision (the solve is the runtime's, so
        // the f64 comparison is what holds it).
        let mut f32s_out = vec![[0.0f32; r::FORWARD_DYNAMICS_DERIVATIVES_LEN]; len];
        r::forward_dynamics_derivatives_batch_f32(&q32, &qd32, &x32, &mut f32s_out).unwrap();
        same_bits(&at("forward_dynamics_derivatives f32"), &f32s_out, |k| {
            let mut v =
                r::generic::forward_dynamics_derivatives_flat::<f32>(&q32[k], &qd32[k], &x32[k]);
            symdyn_runtime::forward_dynamics_derivatives_in_place::<f32, N>(&mut v);
            v
        });
        let ordinary = |k: usize| q32[k].iter().all(|a| a.abs() < 1.0e4);
        single_precision_close(
            &at("forward_dynamics_derivatives f32"),
            &f32s_out,
            ordinary,
            |k| {
                let (q, qd, x) = (widen(&q32[k]), widen(&qd32[k]), widen(&x32[k]));
                fd_derivatives_flat(&r::forward_dynamics_derivatives(&q, &qd, &x))
            },
        );
    }};
}

/// The checks of one robot module, for every batched function.
macro_rules! check_robot {
    ($m:ident, $robot:expr, $n:literal) => {{
        use $m as r;
        const N: usize = $n;
        let [q, qd, x] = states(&$robot, 1003, 7);
        let (q32, qd32, x32) = (f32s(&q), f32s(&qd), f32s(&x));
        let len = q.len();
        let name = stringify!($m);
        for isa in available_instruction_sets() {
            assert_eq!(batch::force_instruction_set(isa), isa);
            let at = |f: &str| format!("{name} {f} on {}", isa.name());

            let mut out = vec![[0.0; r::DYNAMICS_LEN]; len];
            r::dynamics_batch(&q, &qd, &mut out).unwrap();
            same_bits(&at("dynamics"), &out, |k| {
                let d = r::dynamics(&q[k], &qd[k]);
                let v: Vec<f64> = [
                    d.m.as_flattened(),
                    d.c.as_flattened(),
                    &d.g,
                    d.minv.as_flattened(),
                ]
                .concat();
                v.try_into().unwrap()
            });
            let mut out32 = vec![[0.0f32; r::DYNAMICS_LEN]; len];
            r::dynamics_batch_f32(&q32, &qd32, &mut out32).unwrap();
            same_bits(&at("dynamics f32"), &out32, |k| {
                r::generic::dynamics_flat::<f32>(&q32[k], &qd32[k])
            });

            let mut v = vec![[0.0; N]; len];
            r::forward_dynamics_batch(&q, &qd, &x, &mut v).unwrap();
            same_bits(&at("forward_dynamics"), &v, |k| {
                r::forward_dynamics(&q[k], &qd[k], &x[k])
            });
            r::inverse_dynamics_batch(&q, &qd, &x, &mut v).unwrap();
            same_bits(&at("inverse_dynamics"), &v, |k| {
                r::inverse_dynamics(&q[k], &qd[k], &x[k])
            });
            r::bias_batch(&q, &qd, &mut v).unwrap();
            same_bits(&at("bias"), &v, |k| r::bias(&q[k], &qd[k]));
            r::gravity_batch(&q, &mut v).unwrap();
            same_bits(&at("gravity"), &v, |k| r::gravity(&q[k]));

            let mut m = vec![[0.0; N * N]; len];
            r::mass_matrix_batch(&q, &mut m).unwrap();
            same_bits(&at("mass_matrix"), &m, |k| flat(r::mass_matrix(&q[k])));

            let mut p = vec![[0.0; r::TOOL_POSE_JACOBIAN_LEN]; len];
            r::tool_pose_jacobian_batch(&q, &mut p).unwrap();
            same_bits(&at("tool_pose_jacobian"), &p, |k| {
                r::tool_pose_jacobian_flat(&q[k])
            });

            let mut y = vec![[0.0; r::BASE_REGRESSOR_LEN]; len];
            r::base_regressor_batch(&q, &qd, &x, &mut y).unwrap();
            same_bits(&at("base_regressor"), &y, |k| {
                r::base_regressor_flat(&q[k], &qd[k], &x[k])
            });

            // The f32 twins of the rest, against the scalar f32 code.
            let mut v32 = vec![[0.0f32; N]; len];
            r::forward_dynamics_batch_f32(&q32, &qd32, &x32, &mut v32).unwrap();
            same_bits(&at("forward_dynamics f32"), &v32, |k| {
                r::generic::forward_dynamics::<f32>(&q32[k], &qd32[k], &x32[k])
            });
            r::inverse_dynamics_batch_f32(&q32, &qd32, &x32, &mut v32).unwrap();
            same_bits(&at("inverse_dynamics f32"), &v32, |k| {
                r::generic::inverse_dynamics::<f32>(&q32[k], &qd32[k], &x32[k])
            });
            r::bias_batch_f32(&q32, &qd32, &mut v32).unwrap();
            same_bits(&at("bias f32"), &v32, |k| {
                r::generic::bias::<f32>(&q32[k], &qd32[k])
            });
            r::gravity_batch_f32(&q32, &mut v32).unwrap();
            same_bits(&at("gravity f32"), &v32, |k| {
                r::generic::gravity::<f32>(&q32[k])
            });
            let mut m32 = vec![[0.0f32; N * N]; len];
            r::mass_matrix_batch_f32(&q32, &mut m32).unwrap();
            same_bits(&at("mass_matrix f32"), &m32, |k| {
                let m = r::generic::mass_matrix::<f32>(&q32[k]);
                std::array::from_fn(|i| m[i / N][i % N])
            });
            let mut p32 = vec![[0.0f32; r::TOOL_POSE_JACOBIAN_LEN]; len];
            r::tool_pose_jacobian_batch_f32(&q32, &mut p32).unwrap();
            same_bits(&at("tool_pose_jacobian f32"), &p32, |k| {
                r::generic::tool_pose_jacobian_flat::<f32>(&q32[k])
            });
            let mut y32 = vec![[0.0f32; r::BASE_REGRESSOR_LEN]; len];
            r::base_regressor_batch_f32(&q32, &qd32, &x32, &mut y32).unwrap();
            same_bits(&at("base_regressor f32"), &y32, |k| {
                r::generic::base_regressor_flat::<f32>(&q32[k], &qd32[k], &x32[k])
            });

            check_derivatives!($m, (&q, &qd, &x), (&q32, &qd32, &x32), at);

            // Lengths that disagree are an error naming the argument, not a panic.
            let err = r::inverse_dynamics_batch(&q, &qd, &x[1..], &mut v).unwrap_err();
            assert_eq!((err.argument, err.found), ("qdd", len - 1));
            let err = r::gravity_batch(&q, &mut v[1..]).unwrap_err();
            assert_eq!((err.argument, err.found), ("out", len - 1));
        }
        batch::force_instruction_set(batch::supported());
    }};
}

/// One test: the instruction set is process-wide, so the robots run one after the other.
#[test]
fn every_batched_function_of_every_batched_robot_is_the_scalar_code() {
    check_robot!(baxter_left, baxter_left::BaxterLeft, 7);
    check_robot!(ur5, ur5::Ur5, 6);
}
