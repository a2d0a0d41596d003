//! After `Workspace::new`, the numeric algorithms must not touch the heap.
//!
//! The test binary's counting global allocator (`symdyn_test_support::CountingAlloc`, installed
//! in `main.rs`) tallies allocations per thread, and the test below asserts that the hot paths
//! add none.

use symdyn_model::numeric::{self, Workspace};
use symdyn_model::{Frame, load_robot_file};
use symdyn_test_support::allocations;

#[test]
fn hot_paths_do_not_allocate() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../generated/robots/baxter_left.toml"
    );
    let model = load_robot_file(path.as_ref()).unwrap();
    let mut ws = Workspace::new(&model);
    let q = [0.3, -0.5, 1.1, 0.9, -0.2, 0.6, 1.4];
    let qd = [0.4, -1.0, 0.2, 0.7, -0.3, 1.2, -0.8];
    let qdd = [1.0, 0.5, -0.4, 0.3, 2.0, -1.5, 0.1];
    let (mut v, mut w) = ([0.0; 7], [0.0; 7]);
    let mut mat = [0.0; 49];
    let mut poses = [Frame::identity(); 7];
    let mut coms = [nalgebra::Vector3::zeros(); 7];

    let n = allocations(|| {
        for _ in 0..3 {
            numeric::rnea(&model, &mut ws, &q, &qd, &qdd, &mut v).unwrap();
            numeric::rnea_without_gravity(&model, &mut ws, &q, &qd, &qdd, &mut v).unwrap();
            numeric::gravity(&model, &mut ws, &q, &mut v).unwrap();
            numeric::bias(&model, &mut ws, &q, &qd, &mut v).unwrap();
            numeric::mass_matrix(&model, &mut ws, &q, &mut mat).unwrap();
            numeric::coriolis_matrix(&model, &mut ws, &q, &qd, &mut mat).unwrap();
            numeric::mass_matrix_inverse(&model, &mut ws, &q, &mut mat).unwrap();
            numeric::forward_dynamics(&model, &mut ws, &q, &qd, &v, &mut w).unwrap();
            numeric::kinetic_energy(&model, &mut ws, &q, &qd).unwrap();
            numeric::potential_energy(&model, &mut ws, &q).unwrap();
            numeric::link_poses(&model, &mut ws, &q, &mut poses).unwrap();
            numeric::com_positions(&model, &mut ws, &q, &mut coms).unwrap();
            // Rejected arguments are reported without allocating either.
            assert!(numeric::rnea(&model, &mut ws, &q[..6], &qd, &qdd, &mut v).is_err());
        }
    });
    assert_eq!(n, 0, "numeric hot paths allocated {n} times");

    // The counter does see allocations, so the zero above means something.
    let seen = allocations(|| drop(std::hint::black_box(Box::new(1u64))));
    assert!(seen > 0, "the counting allocator is not installed");
}
