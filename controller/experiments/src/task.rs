//! The paper's task: a 6 s pick-and-place for Baxter's left arm that lifts over an obstacle.

use symdyn_controller::{ControlError, QuinticTrajectory};
use symdyn_runtime::JointLimits;

/// Knot times of the Baxter pick-and-place task, in seconds (6 s in all, as in the paper).
pub const BAXTER_TASK_TIMES: [f64; 5] = [0.0, 1.5, 3.0, 4.5, 6.0];

/// Waypoints of the Baxter pick-and-place task, joints `left_s0, s1, e0, e1, w0, w1, w2` (rad):
///
/// 0. t = 0 s, *pick*: hand low and to the left, elbow bent, wrist pitched down at the object.
/// 1. t = 1.5 s, *lift*: shoulder raised (s1 negative is up), elbow opening, starting to swing.
/// 2. t = 3 s, *over the obstacle*: arm high in front (s0 = 0), elbow still bent, forearm rolled
///    (w0 = 0.7); the paper notes the arm is near a singular configuration here.
/// 3. t = 4.5 s, *approach*: swung to the right side, descending.
/// 4. t = 6 s, *place*: hand low on the right, mirror of the pick pose.
///
/// All lie well inside the limits of `generated/robots/baxter_left.toml` (checked by
/// [`baxter_pick_and_place`] against the robot's limits).
pub const BAXTER_TASK_WAYPOINTS: [[f64; 7]; 5] = [
    [0.55, 0.10, -0.20, 1.30, 0.15, 1.05, -0.30],
    [0.40, -0.45, -0.10, 1.60, 0.40, 0.90, -0.10],
    [0.00, -0.75, 0.00, 1.45, 0.70, 0.80, 0.20],
    [-0.40, -0.40, 0.10, 1.50, 0.40, 0.95, 0.40],
    [-0.55, 0.10, 0.20, 1.25, 0.15, 1.10, 0.50],
];

/// The 6 s pick-and-place task that lifts over an obstacle ([`BAXTER_TASK_WAYPOINTS`]), validated
/// against the given joint names and limits (pass the Baxter robot's).
pub fn baxter_pick_and_place(
    names: &'static [&'static str; 7],
    limits: &[JointLimits; 7],
) -> Result<QuinticTrajectory<7>, ControlError> {
    let traj = QuinticTrajectory::new(BAXTER_TASK_TIMES.to_vec(), BAXTER_TASK_WAYPOINTS.to_vec())?;
    traj.validate(names, limits)?;
    Ok(traj)
}

/// The paper's controller sampling period on Baxter (100 Hz), in seconds.
pub const PAPER_TS: f64 = 0.01;

/// Duration of the task and of the paper's runs (s).
pub const TASK_DURATION: f64 = 6.0;

/// The window of the paper's error figure, "after 4 s" to the end of the task (s).
pub const PAPER_WINDOW: [f64; 2] = [4.0, TASK_DURATION];

/// The built-in task of a robot: the paper's pick-and-place for the Baxter arms (7 joints,
/// names starting `baxter`); any other robot needs a task file.
pub fn default_task<const N: usize>(
    robot: &str,
    names: &'static [&'static str; N],
    limits: &[JointLimits; N],
) -> Result<QuinticTrajectory<N>, ControlError> {
    if N != 7 || !robot.starts_with("baxter") {
        return Err(ControlError::InvalidTrajectory(format!(
            "robot `{robot}` has no built-in task; pass --trajectory FILE (examples in \
             examples/tasks/)"
        )));
    }
    let points: Vec<[f64; N]> = BAXTER_TASK_WAYPOINTS
        .iter()
        .map(|w| std::array::from_fn(|j| w[j]))
        .collect();
    let traj = QuinticTrajectory::new(BAXTER_TASK_TIMES.to_vec(), points)?;
    traj.validate(names, limits)?;
    Ok(traj)
}
