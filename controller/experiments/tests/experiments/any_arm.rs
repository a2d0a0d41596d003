//! Every compiled-in arm converges on its example task (`examples/tasks/`) with the predictor,
//! and bad task files are errors naming the file, the waypoint and the field.

use std::path::{Path, PathBuf};

use symdyn_controller::Gains;
use symdyn_experiments::{PlantSpec, RunSettings, load_task, parse_task, simulate_task};
use symdyn_generated::baxter_left::BaxterLeft;
use symdyn_generated::baxter_left_urdf::BaxterLeftUrdf;
use symdyn_generated::panda::Panda;
use symdyn_generated::ur5::Ur5;
use symdyn_generated::{InverseDynamics, Robot};

fn task_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../examples/tasks/{name}_task.toml"))
}

/// With an exact model the predictor makes e₂ = ė₁ + αe₁ decay like e^(−βt) after t = D, so
/// two seconds after the 6 s task ends (α = β = 3: e^(−6) ≈ 2.5e-3 of the error at the end of
/// the motion) the error is far below a milliradian.
fn converges<const N: usize, R: Robot<N>>(robot: &R, task: &str) {
    let traj = load_task(&task_path(task), robot.joint_names(), robot.limits()).unwrap();
    let mut s = RunSettings::new(0.5, Gains::<N>::uniform(3.0, 3.0).unwrap());
    s.duration = 8.0;
    let run = simulate_task(robot, robot, PlantSpec::nominal(robot.name()), &traj, &s).unwrap();
    let sm = &run.summary;
    assert!(!sm.unstable, "{}: {sm:?}", robot.name());
    let err = sm.max_err_window.unwrap();
    assert!(
        err < 1e-3,
        "{}: max |e1| over the last second {err}",
        robot.name()
    );
}

#[test]
fn every_compiled_in_arm_converges_on_its_example_task_at_half_a_second() {
    converges(&Ur5, "ur5");
    converges(&Panda, "panda");
    converges(&BaxterLeft, "baxter");
    converges(&BaxterLeftUrdf, "baxter");
}

fn refused(text: &str, needles: &[&str]) {
    let e = parse_task("bad.toml", text, Ur5.joint_names(), Ur5.limits())
        .unwrap_err()
        .to_string();
    for n in needles {
        assert!(e.contains(n), "`{n}` not in: {e}");
    }
}

const Q: &str = "[0.0, -1.6, 1.4, -1.4, -1.57, 0.0]";

#[test]
fn bad_task_files_name_file_waypoint_and_field() {
    refused("", &["bad.toml", "waypoint", "at least two"]);
    let unsorted = format!(
        "[[waypoint]]\nt = 0.0\nq = {Q}\n[[waypoint]]\nt = 2.0\nq = {Q}\n[[waypoint]]\nt = 1.0\nq = {Q}\n"
    );
    refused(&unsorted, &["bad.toml", "waypoint 3", "`t`"]);
    let late = format!("[[waypoint]]\nt = 0.5\nq = {Q}\n[[waypoint]]\nt = 2.0\nq = {Q}\n");
    refused(&late, &["waypoint 1", "`t`", "t = 0"]);
    let short = format!("[[waypoint]]\nt = 0.0\nq = {Q}\n[[waypoint]]\nt = 2.0\nq = [0.0, 1.0]\n");
    refused(
        &short,
        &["bad.toml", "waypoint 2", "`q`", "2 values", "6 joints"],
    );
    let nan = format!(
        "[[waypoint]]\nt = 0.0\nq = {Q}\n[[waypoint]]\nt = 2.0\nq = [0.0, nan, 1.4, -1.4, -1.57, 0.0]\n"
    );
    refused(&nan, &["waypoint 2", "`q`", "joint 2", "not finite"]);
    // UR5 joints reach ±2π = ±6.283… rad.
    let far = format!(
        "[[waypoint]]\nt = 0.0\nq = {Q}\n[[waypoint]]\nt = 2.0\nq = [7.0, -1.6, 1.4, -1.4, -1.57, 0.0]\n"
    );
    refused(&far, &["waypoint 2", "`q`", "joint 1", "position limits"]);
    let fast = format!(
        "[[waypoint]]\nt = 0.0\nq = {Q}\n[[waypoint]]\nt = 2.0\nq = {Q}\nqd = [4.0, 0, 0, 0, 0, 0]\n"
    );
    refused(&fast, &["waypoint 2", "`qd`", "velocity limit"]);
    // 6 rad in 0.5 s peaks at 1.875 · 6 / 0.5 = 22.5 rad/s between the waypoints.
    let rush = format!(
        "[[waypoint]]\nt = 0.0\nq = {Q}\n[[waypoint]]\nt = 0.5\nq = [6.0, -1.6, 1.4, -1.4, -1.57, 0.0]\n"
    );
    refused(&rush, &["bad.toml", "between waypoints", "velocity"]);
    refused("[[waypoint]]\nt = 0.0\n", &["bad.toml", "q"]);
}

#[test]
fn given_knot_velocities_and_accelerations_are_met() {
    let text = format!(
        "[[waypoint]]\nt = 0.0\nq = {Q}\n[[waypoint]]\nt = 1.0\nq = [0.2, -1.5, 1.3, -1.4, -1.5, 0.1]\nqd = [0.1, 0.05, -0.05, 0.0, 0.02, 0.03]\nqdd = [0.3, 0.0, 0.0, 0.0, 0.0, -0.2]\n[[waypoint]]\nt = 2.0\nq = {Q}\n"
    );
    let traj = parse_task("ok.toml", &text, Ur5.joint_names(), Ur5.limits()).unwrap();
    use symdyn_controller::Trajectory;
    let s = traj.sample(1.0);
    assert!((s.q[0] - 0.2).abs() < 1e-12 && (s.qd[0] - 0.1).abs() < 1e-12);
    assert!((s.qdd[0] - 0.3).abs() < 1e-9 && (s.qdd[5] + 0.2).abs() < 1e-9);
    // Continuity of q̈ across the knot (the two quintics meet with the same acceleration).
    let (a, b) = (traj.sample(1.0 - 1e-7), traj.sample(1.0 + 1e-7));
    assert!((a.qdd[0] - b.qdd[0]).abs() < 1e-4);
    // Default: zero velocity at the other knots.
    assert_eq!(traj.sample(2.0).qd, [0.0; 6]);
}
