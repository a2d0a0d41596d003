//! Task-file bytes → the task reader of `symdyn simulate` and `robustness` on Baxter's left
//! arm: an error naming the file, or a trajectory whose every sample is finite and inside the
//! joint limits; never a panic, and never a check whose cost grows with the task's duration
//! (a waypoint at t = 1e20 s is checked as fast as one at 1 s: libFuzzer's timeout catches it).
#![no_main]

use libfuzzer_sys::fuzz_target;
use symdyn_controller::Trajectory;
use symdyn_experiments::parse_task;
use symdyn_generated::InverseDynamics;
use symdyn_generated::baxter_left::BaxterLeft;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let robot = BaxterLeft;
    let (names, limits) = (robot.joint_names(), robot.limits());
    match parse_task("task.toml", text, names, limits) {
        Err(e) => assert!(e.to_string().contains("task.toml"), "{e}"),
        Ok(traj) => {
            let (t0, t1) = (traj.times()[0], traj.end_time());
            // Samples across the span (and outside it) are finite and within the position
            // limits the check promised, up to rounding.
            for k in 0..=64 {
                let t = t0 + (t1 - t0) * (k as f64 / 64.0);
                for t in [t, -1.0, t1 + 1.0] {
                    let s = traj.sample(t);
                    for j in 0..7 {
                        assert!(s.q[j].is_finite() && s.qd[j].is_finite() && s.qdd[j].is_finite());
                        let l = &limits[j];
                        let slack = 1e-9 * (1.0 + l.upper.abs().max(l.lower.abs()));
                        assert!(
                            s.q[j] >= l.lower - slack && s.q[j] <= l.upper + slack,
                            "joint {j} at t = {t}: {} outside [{}, {}]",
                            s.q[j],
                            l.lower,
                            l.upper
                        );
                    }
                }
            }
        }
    }
});
