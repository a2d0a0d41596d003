//! The structure-of-arrays batches (`<f>_batch_soa`, `<f>_batch_soa_f32`: value k of state s at
//! `out[k · states + s]`) of every batched function of Baxter and the UR5, on every instruction
//! set this CPU has, bit-identical to the per-state batches (which `batch_functions` holds to
//! the scalar code): over batch lengths 0, 1, 5 (less than a group) and 1003 (a padded last
//! group), with huge-angle states (the scalar path inside a batch and in its last, partial
//! group) and a NaN state among them.

use symdyn_generated::batch;
use symdyn_generated::{Robot, baxter_left, ur5};
use symdyn_tests::*;

/// `count` random states (q, q̇, and a third vector used as τ or q̈) within `robot`'s limits; of
/// 1003, one has q₀ = 3·10⁵ rad (the lanes hand its group to the scalar code), one a NaN, and
/// the last a huge angle too (the partial last group by the scalar code).
fn states<const N: usize>(robot: &impl Robot<N>, count: usize, seed: u64) -> [Vec<[f64; N]>; 3] {
    let mut rng = Rng::new(seed);
    let mut out: [Vec<[f64; N]>; 3] = Default::default();
    for k in 0..count {
        let s = random_state(&mut rng, robot.limits());
        let mut q: [f64; N] = s.q.try_into().unwrap();
        if count > 100 && k == count / 2 {
            q[0] = 3.0e5;
        }
        if count > 100 && k == count / 3 {
            q[1] = f64::NAN;
        }
        // The partial last group's scalar path.
        if count > 100 && k == count - 1 {
            q[2] = -3.0e5;
        }
        out[0].push(q);
        out[1].push(s.qd.try_into().unwrap());
        out[2].push(s.tau.try_into().unwrap());
    }
    out
}

/// Runs `$batch` and `$soa` on the same arguments and asserts that value k of state s is the
/// same bits in both (NaN included).
macro_rules! same_as_per_state {
    ($what:expr, $batch:path, $soa:path, $k:expr, $zero:expr, $($arg:expr),+) => {{
        let len = [$($arg.len()),+][0];
        let mut per_state = vec![[$zero; $k]; len];
        $batch($($arg,)+ &mut per_state).unwrap();
        let mut soa = vec![$zero; $k * len];
        $soa($($arg,)+ &mut soa).unwrap();
        for (s, row) in per_state.iter().enumerate() {
            for (k, v) in row.iter().enumerate() {
                assert_eq!(
                    soa[k * len + s].to_bits(),
                    v.to_bits(),
                    "{}: value {k} of state {s} of {len}",
                    $what
                );
            }
        }
    }};
}

/// The checks of one robot module, for every batched function, both precisions.
macro_rules! check_robot {
    ($m:ident, $robot:expr, $n:literal) => {{
        use $m as r;
        const N: usize = $n;
        for count in [0, 1, 5, 1003] {
            let [q, qd, x] = states(&$robot, count, 11);
            let (q32, qd32, x32) = (f32s(&q), f32s(&qd), f32s(&x));
            for isa in available_instruction_sets() {
                assert_eq!(batch::force_instruction_set(isa), isa);
                let at = |f: &str| format!("{} {f} on {}", stringify!($m), isa.name());
                same_as_per_state!(
                    at("dynamics"),
                    r::dynamics_batch,
                    r::dynamics_batch_soa,
                    r::DYNAMICS_LEN,
                    0.0,
                    &q,
                    &qd
                );
                same_as_per_state!(
                    at("forward_dynamics"),
                    r::forward_dynamics_batch,
                    r::forward_dynamics_batch_soa,
                    N,
                    0.0,
                    &q,
                    &qd,
                    &x
                );
                same_as_per_state!(
                    at("inverse_dynamics"),
                    r::inverse_dynamics_batch,
                    r::inverse_dynamics_batch_soa,
                    N,
                    0.0,
                    &q,
                    &qd,
                    &x
                );
                same_as_per_state!(
                    at("bias"),
                    r::bias_batch,
                    r::bias_batch_soa,
                    N,
                    0.0,
                    &q,
                    &qd
                );
                same_as_per_state!(
                    at("gravity"),
                    r::gravity_batch,
                    r::gravity_batch_soa,
                    N,
                    0.0,
                    &q
                );
                same_as_per_state!(
                    at("mass_matrix"),
                    r::mass_matrix_batch,
                    r::mass_matrix_batch_soa,
                    N * N,
                    0.0,
                    &q
                );
                same_as_per_state!(
                    at("tool_pose_jacobian"),
                    r::tool_pose_jacobian_batch,
                    r::tool_pose_jacobian_batch_soa,
                    r::TOOL_POSE_JACOBIAN_LEN,
                    0.0,
                    &q
                );
                same_as_per_state!(
                    at("base_regressor"),
                    r::base_regressor_batch,
                    r::base_regressor_batch_soa,
                    r::BASE_REGRESSOR_LEN,
                    0.0,
                    &q,
                    &qd,
                    &x
                );
                same_as_per_state!(
                    at("inverse_dynamics_derivatives"),
                    r::inverse_dynamics_derivatives_batch,
                    r::inverse_dynamics_derivatives_batch_soa,
                    r::INVERSE_DYNAMICS_DERIVATIVES_LEN,
                    0.0,
                    &q,
                    &qd,
                    &x
                );
                same_as_per_state!(
                    at("inverse_dynamics_derivatives f32"),
                    r::inverse_dynamics_derivatives_batch_f32,
                    r::inverse_dynamics_derivatives_batch_soa_f32,
                    r::INVERSE_DYNAMICS_DERIVATIVES_LEN,
                    0.0f32,
                    &q32,
                    &qd32,
                    &x32
                );
                same_as_per_state!(
                    at("dynamics f32"),
                    r::dynamics_batch_f32,
                    r::dynamics_batch_soa_f32,
                    r::DYNAMICS_LEN,
                    0.0f32,
                    &q32,
                    &qd32
                );
                same_as_per_state!(
                    at("forward_dynamics f32"),
                    r::forward_dynamics_batch_f32,
                    r::forward_dynamics_batch_soa_f32,
                    N,
                    0.0f32,
                    &q32,
                    &qd32,
                    &x32
                );
                same_as_per_state!(
                    at("inverse_dynamics f32"),
                    r::inverse_dynamics_batch_f32,
                    r::inverse_dynamics_batch_soa_f32,
                    N,
                    0.0f32,
                    &q32,
                    &qd32,
                    &x32
                );
                same_as_per_state!(
                    at("bias f32"),
                    r::bias_batch_f32,
                    r::bias_batch_soa_f32,
                    N,
                    0.0f32,
                    &q32,
                    &qd32
                );
                same_as_per_state!(
                    at("gravity f32"),
                    r::gravity_batch_f32,
                    r::gravity_batch_soa_f32,
                    N,
                    0.0f32,
                    &q32
                );
                same_as_per_state!(
                    at("mass_matrix f32"),
                    r::mass_matrix_batch_f32,
                    r::mass_matrix_batch_soa_f32,
                    N * N,
                    0.0f32,
                    &q32
                );
                same_as_per_state!(
                    at("tool_pose_jacobian f32"),
                    r::tool_pose_jacobian_batch_f32,
                    r::tool_pose_jacobian_batch_soa_f32,
                    r::TOOL_POSE_JACOBIAN_LEN,
                    0.0f32,
                    &q32
                );
                same_as_per_state!(
                    at("base_regressor f32"),
                    r::base_regressor_batch_f32,
                    r::base_regressor_batch_soa_f32,
                    r::BASE_REGRESSOR_LEN,
                    0.0f32,
                    &q32,
                    &qd32,
                    &x32
                );
            }
        }
        batch::force_instruction_set(batch::supported());
    }};
}

/// One test: the instruction set is process-wide, so the robots run one after the other.
#[test]
fn every_structure_of_arrays_batch_is_the_per_state_batch_bit_for_bit() {
    check_robot!(baxter_left, baxter_left::BaxterLeft, 7);
    check_robot!(ur5, ur5::Ur5, 6);
}

/// An `out` that does not hold K values per state, or inputs that disagree, are an error
/// naming the argument and the counts, not a panic, and nothing is written.
#[test]
fn a_structure_of_arrays_result_of_the_wrong_length_is_an_error() {
    let [q, qd, _] = states(&baxter_left::BaxterLeft, 10, 12);
    let k = 7;
    let mut out = vec![-1.0; k * 10 - 1];
    let err = baxter_left::bias_batch_soa(&q, &qd, &mut out).unwrap_err();
    assert_eq!(
        (err.argument, err.expected, err.found, err.values_per_state),
        ("out", 70, 69, 7)
    );
    assert!(
        err.to_string()
            .contains("69 values, expected 70 (7 per state)"),
        "{err}"
    );
    assert!(out.iter().all(|&v| v == -1.0), "nothing written");
    let mut out = vec![-1.0; k * 10];
    let err = baxter_left::bias_batch_soa(&q, &qd[1..], &mut out).unwrap_err();
    assert_eq!((err.argument, err.found), ("qd", 9));
    assert!(out.iter().all(|&v| v == -1.0), "nothing written");
}
