//! The batched lanes and the single-precision functions of Baxter against its scalar f64 code:
//! every instruction set this CPU has is bit-identical to the scalar path (the same operations
//! in the same order, no contraction into FMA), a NaN state poisons only its own outputs, any
//! batch length works, and f32 stays within its documented accuracy.

use symdyn_generated::batch;
use symdyn_generated::baxter_left::{self as bl, BaxterLeft};
use symdyn_generated::{InverseDynamics, Robot, Scalar};
use symdyn_tests::*;

const N: usize = 7;
const K: usize = bl::DYNAMICS_LEN;

fn states(count: usize, seed: u64) -> Vec<([f64; N], [f64; N], [f64; N])> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|_| {
            let s = random_state(&mut rng, BaxterLeft.limits());
            (
                s.q.try_into().unwrap(),
                s.qd.try_into().unwrap(),
                s.tau.try_into().unwrap(),
            )
        })
        .collect()
}

fn scalar_dynamics(q: &[f64; N], qd: &[f64; N]) -> [f64; K] {
    let d = BaxterLeft.dynamics(q, qd);
    let mut out = [0.0; K];
    let flat: Vec<f64> = [
        d.m.as_flattened(),
        d.c.as_flattened(),
        &d.g,
        d.minv.as_flattened(),
    ]
    .concat();
    out.copy_from_slice(&flat);
    out
}

/// Every instruction set, one after the other in one test (the choice is process-wide).
#[test]
fn every_instruction_set_is_bit_identical_to_the_scalar_code() {
    let s = states(1003, 1); // not a multiple of any lane width: the tail is exercised
    let q: Vec<[f64; N]> = s.iter().map(|x| x.0).collect();
    let qd: Vec<[f64; N]> = s.iter().map(|x| x.1).collect();
    let tau: Vec<[f64; N]> = s.iter().map(|x| x.2).collect();
    for isa in available_instruction_sets() {
        assert_eq!(batch::force_instruction_set(isa), isa);
        let mut out = vec![[0.0; K]; s.len()];
        bl::dynamics_batch(&q, &qd, &mut out).unwrap();
        let mut qdd = vec![[0.0; N]; s.len()];
        bl::forward_dynamics_batch(&q, &qd, &tau, &mut qdd).unwrap();
        for (k, (q, qd, tau)) in s.iter().enumerate() {
            let want = scalar_dynamics(q, qd);
            assert!(
                out[k]
                    .iter()
                    .zip(&want)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "{}: state {k} dynamics differ from the scalar code",
                isa.name()
            );
            let want = BaxterLeft.forward_dynamics(q, qd, tau);
            assert_eq!(
                qdd[k].map(f64::to_bits),
                want.map(f64::to_bits),
                "{}: FD {k}",
                isa.name()
            );
        }
        // Lengths that disagree are an error, not a panic.
        let err = bl::dynamics_batch(&q, &qd[1..], &mut out).unwrap_err();
        assert_eq!((err.argument, err.found), ("qd", s.len() - 1));
    }
    batch::force_instruction_set(batch::supported());
}

#[test]
fn a_nan_state_poisons_only_its_own_outputs() {
    let s = states(16, 2);
    let mut q: Vec<[f64; N]> = s.iter().map(|x| x.0).collect();
    let qd: Vec<[f64; N]> = s.iter().map(|x| x.1).collect();
    q[5][2] = f64::NAN;
    let mut out = vec![[0.0; K]; s.len()];
    bl::dynamics_batch(&q, &qd, &mut out).unwrap();
    for (k, o) in out.iter().enumerate() {
        if k == 5 {
            assert!(
                o.iter().any(|v| v.is_nan()),
                "the NaN state has NaN results"
            );
        } else {
            assert_eq!(
                *o,
                scalar_dynamics(&q[k], &qd[k]),
                "state {k} is untouched by the NaN"
            );
        }
    }
}

/// Relative error of f32 against f64, ‖a − b‖∞ / ‖b‖∞ per quantity.
fn rel(a: &[f32], b: &[f64]) -> f64 {
    let d = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((f64::from(*x) - y).abs()));
    d / inf_norm(b)
}

/// Worst and median relative error of f32 per quantity over 2000 states; the bounds are those of
/// docs/src/benchmarks/batches.md (M, C, G within 1e-5 of their size; M⁻¹ and q̈ lose cond(M)
/// on top).
#[test]
fn single_precision_accuracy() {
    let s = states(2000, 3);
    let n2 = N * N;
    let names = ["M", "C", "G", "Minv", "qdd"];
    let mut errs: Vec<Vec<f64>> = vec![Vec::new(); 5];
    let q32: Vec<[f32; N]> = s.iter().map(|x| x.0.map(|v| v as f32)).collect();
    let qd32: Vec<[f32; N]> = s.iter().map(|x| x.1.map(|v| v as f32)).collect();
    let tau32: Vec<[f32; N]> = s.iter().map(|x| x.2.map(|v| v as f32)).collect();
    let mut out = vec![[0.0f32; K]; s.len()];
    bl::dynamics_batch_f32(&q32, &qd32, &mut out).unwrap();
    let mut qdd = vec![[0.0f32; N]; s.len()];
    bl::forward_dynamics_batch_f32(&q32, &qd32, &tau32, &mut qdd).unwrap();
    for (k, (q, qd, tau)) in s.iter().enumerate() {
        // The f64 reference at the f32-rounded state: the error is the arithmetic's alone.
        let q = q.map(|v| f64::from(v as f32));
        let qd = qd.map(|v| f64::from(v as f32));
        let tau = tau.map(|v| f64::from(v as f32));
        let want = scalar_dynamics(&q, &qd);
        let o = &out[k];
        let scalar = bl::generic::dynamics_flat::<f32>(&q32[k], &qd32[k]);
        assert_eq!(&scalar, o, "batched f32 equals scalar f32");
        let blocks = [(0, n2), (n2, 2 * n2), (2 * n2, 2 * n2 + N), (2 * n2 + N, K)];
        for (b, (lo, hi)) in blocks.into_iter().enumerate() {
            errs[b].push(rel(&o[lo..hi], &want[lo..hi]));
        }
        errs[4].push(rel(&qdd[k], &BaxterLeft.forward_dynamics(&q, &qd, &tau)));
    }
    for (name, e) in names.iter().zip(&mut errs) {
        e.sort_by(f64::total_cmp);
        let (median, worst) = (e[e.len() / 2], e[e.len() - 1]);
        println!("f32 {name}: median {median:.2e}, worst {worst:.2e}");
        let bound = if matches!(*name, "Minv" | "qdd") {
            1e-2
        } else {
            1e-5
        };
        assert!(
            worst < bound,
            "f32 {name}: worst relative error {worst:e} ≥ {bound:e}"
        );
    }
}

#[test]
fn generic_f64_is_the_scalar_code_and_f32_sin_cos_is_accurate() {
    for (q, qd, _) in states(50, 4) {
        assert_eq!(
            bl::generic::dynamics_flat::<f64>(&q, &qd),
            scalar_dynamics(&q, &qd)
        );
    }
    let (s, c) = Scalar::sin_cos(0.5f32);
    assert!(
        (f64::from(s) - 0.5f64.sin()).abs() < 1e-7 && (f64::from(c) - 0.5f64.cos()).abs() < 1e-7
    );
}

/// Dual numbers through the generic forward dynamics give each column of ∂q̈/∂q, ∂q̈/∂q̇ and
/// ∂q̈/∂τ: against the generated symbolic derivatives.
#[test]
#[allow(clippy::needless_range_loop)] // j seeds a direction and picks a column
fn dual_numbers_differentiate_the_generic_code() {
    use symdyn_generated::Derivatives;
    use symdyn_runtime::num_dual::Dual64;
    for (q, qd, tau) in states(20, 5) {
        let d = BaxterLeft.forward_dynamics_derivatives(&q, &qd, &tau);
        for (block, want) in [(0, &d.dqdd_dq), (1, &d.dqdd_dqd), (2, &d.dqdd_dtau)] {
            for j in 0..N {
                let seed = |x: &[f64; N], b: usize| -> [Dual64; N] {
                    std::array::from_fn(|i| Dual64::new(x[i], f64::from(b == block && i == j)))
                };
                let qdd =
                    bl::generic::forward_dynamics(&seed(&q, 0), &seed(&qd, 1), &seed(&tau, 2));
                let got: Vec<f64> = qdd.iter().map(|v| v.eps).collect();
                let col: Vec<f64> = (0..N).map(|i| want[i][j]).collect();
                assert_close(&format!("block {block} column {j}"), &got, &col, 1e-9, 1.0);
                let re: Vec<f64> = qdd.iter().map(|v| v.re).collect();
                assert_eq!(re, d.qdd.to_vec(), "the real parts are the f64 code's");
            }
        }
    }
}
