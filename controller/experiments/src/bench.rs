//! Timing of one control step, for `symdyn bench`.

use std::time::Instant;

use symdyn_runtime::Robot;

use symdyn_controller::{Controller, ControllerConfig, Gains, SampledDelay, Scheme, Trajectory};

use crate::task::PAPER_TS;

/// Mean wall time of one re-simulation control step (D = 1.0 s, Ts = 0.01 s, so N = 100
/// buffered torques, RK4 at Ts) in nanoseconds, over `iters` steps (after 10 warm-up steps).
pub fn bench_control_step_ns<const N: usize, R: Robot<N> + ?Sized, T: Trajectory<N> + ?Sized>(
    robot: &R,
    trajectory: &T,
    iters: usize,
) -> f64 {
    let gains = Gains::uniform(5.0, 5.0).expect("constant gains are valid");
    let delay = SampledDelay::new(1.0, PAPER_TS).expect("1 s is 100 samples");
    let mut cfg = ControllerConfig::new(delay, gains);
    cfg.predictor = Some(Scheme::Resimulation {
        substeps: 1,
        midpoint: false,
    });
    let q0 = trajectory.sample(0.0).q;
    let mut c = Controller::new(robot, trajectory, cfg, &q0).expect("one substep");
    // The measured state follows the desired trajectory (a loop that tracks well), cycling
    // through the task so that the prediction never runs away from a frozen measurement.
    let states: Vec<([f64; N], [f64; N])> = (0..500)
        .map(|k| {
            let d = trajectory.sample(k as f64 * PAPER_TS);
            (d.q, d.qd)
        })
        .collect();
    for (k, (q, qd)) in states.iter().take(10).enumerate() {
        std::hint::black_box(c.step(k as f64 * PAPER_TS, q, qd));
    }
    let iters = iters.max(1);
    let start = Instant::now();
    for k in 0..iters {
        let i = (10 + k) % states.len();
        if i == 0 {
            c.reset();
        }
        let (q, qd) = &states[i];
        let t = std::hint::black_box(i as f64 * PAPER_TS);
        std::hint::black_box(c.step(t, std::hint::black_box(q), std::hint::black_box(qd)));
    }
    start.elapsed().as_nanos() as f64 / iters as f64
}

/// [`bench_control_step_ns`] for a 7-joint arm on the Baxter pick-and-place trajectory (the
/// trajectory is built from the robot's names and limits; panics if the waypoints are outside
/// the limits).
pub fn bench_baxter_control_step_ns<R: Robot<7> + ?Sized>(robot: &R, iters: usize) -> f64 {
    let traj = crate::task::baxter_pick_and_place(robot.joint_names(), robot.limits())
        .expect("the Baxter task lies inside the robot's limits");
    bench_control_step_ns(robot, &traj, iters)
}
