//! After `Workspace::new`, the numeric algorithms must not touch the heap.
//!
//! A counting global allocator tallies allocations per thread (the test harness allocates on
//! its own threads, which must not count), and the single test below asserts that the hot
//! paths add none.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use symdyn_model::numeric::{self, Workspace};
use symdyn_model::{Frame, load_robot_file};

struct Counting;

thread_local! {
    // `const` initialisation: reading it never allocates, so the allocator may use it.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn bump() {
    // `try_with`: during thread teardown the slot may already be gone.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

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

    let before = allocations();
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
    let after = allocations();
    assert_eq!(
        after - before,
        0,
        "numeric hot paths allocated {} times",
        after - before
    );

    // The counter does see allocations, so the zero above means something.
    let boxed = std::hint::black_box(Box::new(1u64));
    assert!(allocations() > after);
    drop(boxed);
}
