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

/// Times `Controller::step` under `cfg`; the measured state is `q0` at rest, or with `follow`
/// the task's desired state (a loop that tracks well).
fn run<const N: usize, R: Robot<N>, T: Trajectory<N>>(
    bencher: divan::Bencher,
    robot: &R,
    traj: &T,
    cfg: ControllerConfig<N>,
    follow: bool,
) {
    let q0 = traj.sample(0.0).q;
    let mut c = Controller::new(robot, traj, cfg, &q0).unwrap();
    let mut k = 0usize;
    bencher.bench_local(|| {
        k += 1;
        // Restart now and then so the buffered torques stay those of a plausible run.
        if k.is_multiple_of(500) {
            c.reset();
        }
        let t = (k % 500) as f64 * 0.01;
        let (q, qd) = if follow {
            let d = traj.sample(t);
            (d.q, d.qd)
        } else {
            (q0, [0.0; N])
        };
        c.step(divan::black_box(t), divan::black_box(&q), &qd)
    });
}

#[divan::bench]
fn two_link_resim_d1(bencher: divan::Bencher) {
    let arm = TwoLinkArm::STANDARD;
    let traj = QuinticTrajectory::new(vec![0.0, 3.0], vec![[0.0, 0.5], [0.8, 1.2]]).unwrap();
    run(bencher, &arm, &traj, config(false), false);
}

#[divan::bench(args = [false, true])]
fn baxter_generated_resim_d1(bencher: divan::Bencher, midpoint: bool) {
    let robot = BaxterLeft;
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits()).unwrap();
    run(bencher, &robot, &traj, config(midpoint), false);
}

#[cfg(feature = "numeric")]
#[divan::bench]
fn baxter_numeric_resim_d1(bencher: divan::Bencher) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../generated/robots/baxter_left.toml");
    let model = symdyn_model::load_robot_file(&path).unwrap();
    let robot = symdyn_controller::numeric::NumericRobot::<7>::new(model).unwrap();
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits()).unwrap();
    run(bencher, &robot, &traj, config(false), false);
}

/// Every controller mode on Baxter, D = 1 s ([`StepMode`]; the robot-side loops with κ at the
/// middle of the hold interval), the measured state following the task.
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
    run(bencher, &robot, &traj, cfg, true);
}
