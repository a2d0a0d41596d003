//! The control step makes no heap allocation after construction (counting global allocator,
//! counting only on the test's own thread).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use symdyn_controller::test_arms::TwoLinkArm;
use symdyn_controller::{Controller, ControllerConfig, Gains, QuinticTrajectory, Scheme};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    static ON: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if ON.with(|c| c.get()) {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        if ON.with(|c| c.get()) {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn control_step_does_not_allocate() {
    let arm = TwoLinkArm::STANDARD;
    let traj = QuinticTrajectory::new(vec![0.0, 2.0], vec![[0.0, 0.5], [1.0, 1.5]]).unwrap();
    for scheme in [
        None,
        Some(Scheme::Resimulation {
            substeps: 1,
            midpoint: false,
        }),
        Some(Scheme::Resimulation {
            substeps: 4,
            midpoint: true,
        }),
        Some(Scheme::Eq9),
    ] {
        let mut cc = ControllerConfig::new(
            symdyn_controller::SampledDelay::new(1.0, 0.01).unwrap(),
            Gains::uniform(5.0, 5.0).unwrap(),
        );
        cc.predictor = scheme;
        let mut c = Controller::new(&arm, &traj, cc, &[0.0, 0.5]).unwrap();
        ALLOCS.store(0, Ordering::Relaxed);
        ON.with(|f| f.set(true));
        let mut sum = 0.0;
        for k in 0..300 {
            let t = k as f64 * 0.01;
            let tau = c.step(t, &[0.01 * t, 0.5], &[0.01, 0.0]);
            sum += tau[0];
        }
        ON.with(|f| f.set(false));
        let n = ALLOCS.load(Ordering::Relaxed);
        std::hint::black_box(sum);
        assert_eq!(n, 0, "{scheme:?}: {n} allocations in 300 steps");
    }
}

#[test]
fn baxter_control_step_does_not_allocate() {
    use symdyn_generated::Robot;
    let robot = symdyn_generated::baxter_left::BaxterLeft;
    // Two poses well inside Baxter's limits; the paper's task lives in symdyn-experiments.
    let traj = QuinticTrajectory::new(
        vec![0.0, 3.0],
        vec![
            [0.5, 0.1, -0.2, 1.3, 0.1, 1.0, -0.3],
            [0.0, -0.7, 0.0, 1.4, 0.7, 0.8, 0.2],
        ],
    )
    .unwrap();
    traj.validate(robot.joint_names(), robot.limits()).unwrap();
    let q0 = symdyn_controller::Trajectory::sample(&traj, 0.0).q;
    let cases = [
        (None, false),
        (Some(Scheme::default()), false),
        (Some(Scheme::Eq9), false),
        (Some(Scheme::default()), true),
    ];
    for (scheme, estimate) in cases {
        let mut cc = ControllerConfig::new(
            symdyn_controller::SampledDelay::new(1.0, 0.01).unwrap(),
            Gains::uniform(3.0, 3.0).unwrap(),
        );
        cc.predictor = scheme;
        if estimate {
            cc.initial_input = symdyn_controller::InitialInput::Hold;
            cc = cc.with_disturbance_estimate();
        }
        let mut c = Controller::new(&robot, &traj, cc, &q0).unwrap();
        ALLOCS.store(0, Ordering::Relaxed);
        ON.with(|f| f.set(true));
        for k in 0..20 {
            std::hint::black_box(c.step(k as f64 * 0.01, &q0, &[0.0; 7]));
        }
        ON.with(|f| f.set(false));
        let n = ALLOCS.load(Ordering::Relaxed);
        assert_eq!(
            n, 0,
            "{scheme:?}, estimate {estimate}: {n} allocations in 20 steps"
        );
    }
}
