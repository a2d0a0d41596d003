//! The generated functions never touch the heap: a counting global allocator sees zero
//! allocations across calls to every generated function of every robot (through the slice
//! interface `AnyRobot` with preallocated buffers, and through the typed `Robot<N>` functions
//! and Baxter's free functions).

use symdyn_generated::Robot;
use symdyn_tests::*;

#[global_allocator]
static GLOBAL: symdyn_test_support::CountingAlloc = symdyn_test_support::CountingAlloc;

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

fn typed<const N: usize, R: Robot<N>>(r: &R) {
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
