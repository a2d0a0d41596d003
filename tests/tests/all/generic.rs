//! Every robot's `generic` module against its plain f64 functions: with `S = f64` bit-identical
//! (the same operations in the same order), with `S = f32` within single precision's reach.

use symdyn_generated::{InverseDynamics, Kinematics};
use symdyn_tests::*;

/// max |a − b| / max(‖b‖∞, 1) for f32 results against f64 ones.
fn rel32(a: &[f32], b: &[f64]) -> f64 {
    let d = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((f64::from(*x) - y).abs()));
    d / inf_norm(b).max(1.0)
}

#[test]
fn generic_f64_is_bit_identical_and_f32_is_close() {
    let mut visited = Vec::new();
    macro_rules! check {
        ($module:ident, $ty:ident, $n:expr) => {{
            use symdyn_generated::$module as m;
            let r = m::$ty;
            let mut rng = Rng::new(21);
            for _ in 0..200 {
                let s = random_state(&mut rng, InverseDynamics::limits(&r));
                let q: [f64; $n] = s.q.clone().try_into().unwrap();
                let qd: [f64; $n] = s.qd.clone().try_into().unwrap();
                let tau: [f64; $n] = s.tau.clone().try_into().unwrap();
                let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(m::generic::mass_matrix(&q), m::mass_matrix(&q));
                assert_eq!(
                    bits(m::generic::coriolis_matrix(&q, &qd).as_flattened()),
                    bits(m::coriolis_matrix(&q, &qd).as_flattened())
                );
                assert_eq!(bits(&m::generic::gravity(&q)), bits(&m::gravity(&q)));
                assert_eq!(
                    bits(&m::generic::forward_dynamics(&q, &qd, &tau)),
                    bits(&m::forward_dynamics(&q, &qd, &tau))
                );
                assert_eq!(
                    bits(&m::generic::regressor_flat(&q, &qd, &tau)),
                    bits(&m::regressor_flat(&q, &qd, &tau))
                );
                assert_eq!(
                    bits(m::generic::tool_pose(&q).as_flattened()),
                    bits(Kinematics::tool_pose(&r, &q).as_flattened())
                );
                // f32 at the f32-rounded state, against f64 at the same state.
                let q32 = q.map(|v| v as f32);
                let qr = q32.map(f64::from);
                let g32 = m::generic::gravity(&q32);
                let e = rel32(&g32, &m::gravity(&qr));
                assert!(
                    e < 1e-5,
                    "{}: f32 gravity relative error {e:e}",
                    stringify!($module)
                );
                let m32 = m::generic::mass_matrix(&q32);
                let e = rel32(m32.as_flattened(), m::mass_matrix(&qr).as_flattened());
                assert!(
                    e < 1e-5,
                    "{}: f32 mass matrix relative error {e:e}",
                    stringify!($module)
                );
            }
            visited.push(stringify!($module));
        }};
    }
    for_each_robot!(check);
    assert_for_each_robot_complete(&visited);
}
