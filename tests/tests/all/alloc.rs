//! The generated functions never touch the heap: a counting global allocator sees zero
//! allocations across calls to every generated function of every robot (through the slice
//! interface `AnyRobot` with preallocated buffers, and through the typed `Robot<N>` functions
//! and Baxter's free functions).

use symdyn_generated::{Derivatives, Kinematics, Robot};
use symdyn_tests::*;

// The counting allocator is the global allocator of the whole test binary (main.rs).
use symdyn_test_support::allocations;

#[test]
fn counter_counts() {
    let n = allocations(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert!(n >= 1, "the counting allocator must see a Vec allocation");
}

#[test]
fn any_robot_calls_do_not_allocate() {
    for r in symdyn_generated::ROBOTS {
        let n = r.dof();
        let s = random_state(&mut Rng::new(9), r.limits());
        let (mut m, mut c, mut g, mut minv, mut qdd) = (
            vec![0.0; n * n],
            vec![0.0; n * n],
            vec![0.0; n],
            vec![0.0; n * n],
            vec![0.0; n],
        );
        let states: Vec<f64> = [s.q.clone(), s.qd.clone(), s.tau.clone()].concat();
        let count = allocations(|| {
            for _ in 0..10 {
                r.dynamics_into(&s.q, &s.qd, &mut m, &mut c, &mut g, &mut minv)
                    .unwrap();
                r.forward_dynamics_into(&s.q, &s.qd, &s.tau, &mut qdd)
                    .unwrap();
                for f in symdyn_generated::Function::ALL {
                    std::hint::black_box(r.run_states(f, &states).unwrap());
                }
                // Errors are values, not heap messages.
                std::hint::black_box(
                    r.forward_dynamics_into(&s.q[1..], &s.qd, &s.tau, &mut qdd)
                        .unwrap_err(),
                );
            }
        });
        assert_eq!(count, 0, "{}: AnyRobot calls allocated", r.name());
        assert!(
            m.iter().any(|&x| x != 0.0) && qdd.iter().all(|x| x.is_finite()),
            "outputs written"
        );
    }
}

fn typed<const N: usize, R: Robot<N> + Kinematics<N> + Derivatives<N>>(r: &R) {
    let s = random_state(&mut Rng::new(10), r.limits());
    let (q, qd, tau): ([f64; N], [f64; N], [f64; N]) = (
        s.q.try_into().unwrap(),
        s.qd.try_into().unwrap(),
        s.tau.try_into().unwrap(),
    );
    let count = allocations(|| {
        std::hint::black_box(r.mass_matrix(std::hint::black_box(&q)));
        std::hint::black_box(r.coriolis_matrix(&q, &qd));
        std::hint::black_box(r.gravity(&q));
        std::hint::black_box(r.mass_matrix_inverse(&q));
        std::hint::black_box(r.bias(&q, &qd));
        std::hint::black_box(r.forward_dynamics(&q, &qd, &tau));
        std::hint::black_box(r.dynamics(&q, &qd));
        std::hint::black_box(r.inverse_dynamics(&q, &qd, &tau));
        std::hint::black_box(r.tool_pose(&q));
        std::hint::black_box(r.link_poses(&q));
        std::hint::black_box(r.tool_jacobian(&q));
        std::hint::black_box(r.tool_jacobian_dot_qd(&q, &qd));
        std::hint::black_box(r.inverse_dynamics_derivatives(&q, &qd, &tau));
        std::hint::black_box(r.forward_dynamics_derivatives(&q, &qd, &tau));
    });
    assert_eq!(count, 0, "{}: typed calls allocated", r.name());
}

#[test]
fn typed_calls_do_not_allocate() {
    let mut visited = Vec::new();
    macro_rules! check {
        ($module:ident, $ty:ident, $n:expr) => {
            typed::<$n, _>(&symdyn_generated::$module::$ty);
            visited.push(stringify!($module));
        };
    }
    for_each_robot!(check);
    assert_for_each_robot_complete(&visited);
    typed::<2, _>(&planar::planar_two_link::PlanarTwoLink);
}

#[test]
fn baxter_free_functions_do_not_allocate() {
    use symdyn_generated::baxter_left as b;
    let (q, qd, tau) = ([0.3; 7], [-0.4; 7], [1.0; 7]);
    let count = allocations(|| {
        std::hint::black_box(b::mass_matrix(std::hint::black_box(&q)));
        std::hint::black_box(b::coriolis_matrix(&q, &qd));
        std::hint::black_box(b::gravity(&q));
        std::hint::black_box(b::mass_matrix_inverse(&q));
        std::hint::black_box(b::bias(&q, &qd));
        std::hint::black_box(b::forward_dynamics(&q, &qd, &tau));
        std::hint::black_box(b::dynamics(&q, &qd));
    });
    assert_eq!(count, 0);
}

#[test]
fn kinematics_and_derivatives_into_do_not_allocate() {
    for r in symdyn_generated::ROBOTS {
        let n = r.dof();
        let s = random_state(&mut Rng::new(11), r.limits());
        let (mut pose, mut poses, mut jac, mut six, mut tau) = (
            vec![0.0; 16],
            vec![0.0; 16 * n],
            vec![0.0; 6 * n],
            vec![0.0; 6],
            vec![0.0; n],
        );
        let mut d: Vec<Vec<f64>> = vec![vec![0.0; n * n]; 5];
        let count = allocations(|| {
            for _ in 0..10 {
                r.tool_pose_into(&s.q, &mut pose).unwrap();
                r.link_poses_into(&s.q, &mut poses).unwrap();
                r.tool_jacobian_into(&s.q, &mut jac).unwrap();
                r.tool_jacobian_dot_qd_into(&s.q, &s.qd, &mut six).unwrap();
                r.inverse_dynamics_into(&s.q, &s.qd, &s.tau, &mut tau)
                    .unwrap();
                let [a, b, c, e, f] = &mut d[..] else {
                    unreachable!()
                };
                r.inverse_dynamics_derivatives_into(&s.q, &s.qd, &s.tau, a, b)
                    .unwrap();
                r.forward_dynamics_derivatives_into(&s.q, &s.qd, &s.tau, c, e, f)
                    .unwrap();
                std::hint::black_box(r.tool_jacobian_into(&s.q[1..], &mut jac).unwrap_err());
            }
        });
        assert_eq!(
            count,
            0,
            "{}: kinematics/derivative calls allocated",
            r.name()
        );
        assert!(pose[15] == 1.0 && jac.iter().all(|x| x.is_finite()));
        assert!(
            d.iter().all(|m| m.iter().any(|&x| x != 0.0)),
            "outputs written"
        );
    }
}

#[test]
fn baxter_kinematics_free_functions_do_not_allocate() {
    use symdyn_generated::baxter_left as b;
    let (q, qd, qdd) = ([0.3; 7], [-0.4; 7], [1.0; 7]);
    let count = allocations(|| {
        std::hint::black_box(b::tool_pose(std::hint::black_box(&q)));
        std::hint::black_box(b::link_poses(&q));
        std::hint::black_box(b::tool_jacobian(&q));
        std::hint::black_box(b::tool_jacobian_dot_qd(&q, &qd));
        std::hint::black_box(b::inverse_dynamics(&q, &qd, &qdd));
        std::hint::black_box(b::inverse_dynamics_derivatives(&q, &qd, &qdd));
        std::hint::black_box(b::forward_dynamics_derivatives(&q, &qd, &qdd));
    });
    assert_eq!(count, 0);
}

#[test]
fn batched_calls_do_not_allocate() {
    use symdyn_generated::baxter_left as bl;
    // The instruction set is chosen (and `SYMDYN_ISA` read) on the first call, once.
    symdyn_generated::batch::instruction_set();
    let q = vec![[0.3; 7]; 37];
    let qd = vec![[0.1; 7]; 37];
    let q32 = vec![[0.3f32; 7]; 37];
    let mut out = vec![[0.0; bl::DYNAMICS_LEN]; 37];
    let mut out32 = vec![[0.0f32; bl::DYNAMICS_LEN]; 37];
    let mut qdd = vec![[0.0; 7]; 37];
    let mut pose = vec![[0.0; bl::TOOL_POSE_JACOBIAN_LEN]; 37];
    let mut yb = vec![[0.0; bl::BASE_REGRESSOR_LEN]; 37];
    let mut did = vec![[0.0; bl::INVERSE_DYNAMICS_DERIVATIVES_LEN]; 37];
    let mut fdd = vec![[0.0; bl::FORWARD_DYNAMICS_DERIVATIVES_LEN]; 37];
    let mut fdd32 = vec![[0.0f32; bl::FORWARD_DYNAMICS_DERIVATIVES_LEN]; 37];
    let count = allocations(|| {
        bl::dynamics_batch(&q, &qd, &mut out).unwrap();
        bl::dynamics_batch_f32(&q32, &q32, &mut out32).unwrap();
        bl::forward_dynamics_batch(&q, &qd, &qd, &mut qdd).unwrap();
        bl::inverse_dynamics_batch(&q, &qd, &qd, &mut qdd).unwrap();
        bl::gravity_batch(&q, &mut qdd).unwrap();
        bl::tool_pose_jacobian_batch(&q, &mut pose).unwrap();
        bl::base_regressor_batch(&q, &qd, &qd, &mut yb).unwrap();
        bl::inverse_dynamics_derivatives_batch(&q, &qd, &qd, &mut did).unwrap();
        bl::forward_dynamics_derivatives_batch(&q, &qd, &qd, &mut fdd).unwrap();
        bl::forward_dynamics_derivatives_batch_f32(&q32, &q32, &q32, &mut fdd32).unwrap();
        std::hint::black_box(bl::dynamics_batch(&q, &qd[1..], &mut out).unwrap_err());
    });
    assert_eq!(count, 0, "batched calls allocated {count} times");
}
