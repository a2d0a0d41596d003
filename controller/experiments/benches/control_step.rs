//! One control step of the re-simulation predictor: D = 1.0 s, Ts = 0.01 s (N = 100 buffered
//! torques), RK4 at Ts. Run with `cargo bench -p symdyn-controller` (add `--features numeric`
//! for the numeric-reference Baxter).

use symdyn_controller::{
    Controller, ControllerConfig, Gains, QuinticTrajectory, Scheme, Trajectory,
};
use symdyn_experiments::{StepMode, baxter_pick_and_place};
use symdyn_generated::baxter_left::BaxterLeft;
use symdyn_generated::{InverseDynamics, Robot};
use symdyn_test_support::arms::TwoLinkArm;

fn main() {
    divan::main();
}

fn config<const N: usize>(midpoint: bool) -> ControllerConfig<N> {
    let mut cfg = ControllerConfig::new(
        symdyn_controller::SampledDelay::new(1.0, 0.01).unwrap(),
        Gains::uniform(3.0, 3.0).unwrap(),
    );
    cfg.predictor = Some(Scheme::Resimulation {
        substeps: 1,
        midpoint,
    });
    cfg
}

/// Times `Controller::step` under `cfg` on the measured states `states` (one per sample,
/// cycled; `None`: `q0` at rest).
fn run<const N: usize, R: Robot<N>, T: Trajectory<N>>(
    bencher: divan::Bencher,
    robot: &R,
    traj: &T,
    cfg: ControllerConfig<N>,
    states: Option<Vec<([f64; N], [f64; N])>>,
) {
    let q0 = traj.sample(0.0).q;
    let states = states.unwrap_or_else(|| vec![(q0, [0.0; N]); 500]);
    let mut c = Controller::new(robot, traj, cfg, &q0).unwrap();
    let mut k = 0usize;
    bencher.bench_local(|| {
        k += 1;
        let i = k % states.len();
        // Restart with the states so the buffered torques stay those of a plausible run.
        if i == 0 {
            c.reset();
        }
        let (q, qd) = &states[i];
        c.step(divan::black_box(i as f64 * 0.01), divan::black_box(q), qd)
    });
}

#[divan::bench]
fn two_link_resim_d1(bencher: divan::Bencher) {
    let arm = TwoLinkArm::STANDARD;
    let traj = QuinticTrajectory::new(vec![0.0, 3.0], vec![[0.0, 0.5], [0.8, 1.2]]).unwrap();
    run(bencher, &arm, &traj, config(false), None);
}

#[divan::bench(args = [false, true])]
fn baxter_generated_resim_d1(bencher: divan::Bencher, midpoint: bool) {
    let robot = BaxterLeft;
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits()).unwrap();
    run(bencher, &robot, &traj, config(midpoint), None);
}

#[cfg(feature = "numeric")]
#[divan::bench]
fn baxter_numeric_resim_d1(bencher: divan::Bencher) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../generated/robots/baxter_left.toml");
    let model = symdyn_model::load_robot_file(&path).unwrap();
    let robot = symdyn_controller::numeric::NumericRobot::<7>::new(model).unwrap();
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits()).unwrap();
    run(bencher, &robot, &traj, config(false), None);
}

/// Every controller mode on Baxter, D = 1 s ([`StepMode`]; the robot-side loops with κ at the
/// middle of the hold interval), on [`StepMode::measured_states`].
#[divan::bench(args = StepMode::ALL.map(|m| m.name()))]
fn baxter_mode(bencher: divan::Bencher, mode: &str) {
    let robot = BaxterLeft;
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits()).unwrap();
    let m = StepMode::ALL
        .into_iter()
        .find(|m| m.name() == mode)
        .unwrap();
    let mut cfg = config::<7>(false);
    m.configure(&mut cfg);
    let states = m.measured_states(&robot, &traj, &cfg);
    run(bencher, &robot, &traj, cfg, Some(states));
}

/// The incremental predictor on Baxter, D = 1 s, on the measured states of a closed loop whose
/// plant has its masses scaled by the argument (1: the exact plant), next to the full
/// re-simulation on the same states.
#[divan::bench(args = [1.0, 1.02, 1.05])]
fn baxter_incremental_mass_scale(bencher: divan::Bencher, mass_scale: f64) {
    let robot = BaxterLeft;
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits()).unwrap();
    let mut cfg = config::<7>(false);
    StepMode::Incremental.configure(&mut cfg);
    let states = symdyn_experiments::closed_loop_states(&robot, &traj, &cfg, mass_scale);
    run(bencher, &robot, &traj, cfg, Some(states));
}

/// [`baxter_incremental_mass_scale`]'s states with the full re-simulation.
#[divan::bench(args = [1.0, 1.02, 1.05])]
fn baxter_resim_mass_scale(bencher: divan::Bencher, mass_scale: f64) {
    let robot = BaxterLeft;
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits()).unwrap();
    let cfg = config::<7>(false);
    let states = symdyn_experiments::closed_loop_states(&robot, &traj, &cfg, mass_scale);
    run(bencher, &robot, &traj, cfg, Some(states));
}
