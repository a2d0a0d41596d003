//! The delay controller embedded in your own loop, against a plant symdyn does not provide.
//!
//! The plant here is written out by hand, as a user's simulator (or the driver of a real arm)
//! would be: semi-implicit Euler at 2 kHz (not symdyn's RK4), optional joint damping that the
//! controller does not know, and the robot compensating its own gravity as Baxter's firmware
//! does in torque mode. The delay line is the user's too: each command is queued and
//! reaches the joints D later. The controller is the paper's: re-simulation predictor,
//! α = β = 3, the robot's effort limits.
//!
//! ```text
//! cargo run --release -p symdyn-controller --example own_loop -- DELAY [DAMPING]
//! ```
//! prints the tracking error every second and over the last second (rad). Measured: with no
//! damping the arm ends on the task (D = 1 s: 1.4e-4 rad over the last second, the Euler
//! integrator's difference from the controller's RK4 model); with 0.1 N·m·s/rad of damping the
//! controller does not know, it does not: 5.2e-1 rad at D = 1 s, 1.9e-1 at D = 0.2 s and
//! 9.7e-2 even at D = 0. The paper's law (α = β = 3 rad/s) has no integral action and Baxter's
//! wrist moves little inertia, so an unmodelled torque of a few hundredths of a N·m is a large
//! error; the controller guide's robustness table and `symdyn robustness` show which modes
//! recover.

use std::collections::VecDeque;

use symdyn_controller::{Controller, ControllerConfig, Gains, InitialInput, QuinticTrajectory};
use symdyn_controller::{SampledDelay, Trajectory, plant::GravityCompensated};
use symdyn_generated::baxter_left::BaxterLeft;
use symdyn_generated::{InverseDynamics, Robot};

/// The user's plant: Baxter's joints obeying the generated model plus damping, integrated
/// their own way.
struct Plant {
    q: [f64; 7],
    qd: [f64; 7],
    damping: f64,
}

impl Plant {
    /// Advances by `h` under the motor torque `tau` (the command plus the robot's gravity
    /// compensation).
    fn step(&mut self, tau: &[f64; 7], h: f64) {
        let friction: [f64; 7] = std::array::from_fn(|i| tau[i] - self.damping * self.qd[i]);
        let qdd = BaxterLeft.forward_dynamics(&self.q, &self.qd, &friction);
        for ((q, qd), a) in self.q.iter_mut().zip(&mut self.qd).zip(qdd) {
            *qd += h * a;
            *q += h * *qd;
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arg = |k: usize, default: f64| std::env::args().nth(k).map_or(Ok(default), |s| s.parse());
    let (delay, damping): (f64, f64) = (arg(1, 1.0)?, arg(2, 0.0)?);
    let (ts, plant_steps, duration) = (0.01, 20, 6.0);
    let arm = BaxterLeft;
    // The paper's pick-and-place over an obstacle (rad; `symdyn_experiments::BAXTER_TASK_*`).
    let task = QuinticTrajectory::new(
        vec![0.0, 1.5, 3.0, 4.5, 6.0],
        vec![
            [0.55, 0.10, -0.20, 1.30, 0.15, 1.05, -0.30],
            [0.40, -0.45, -0.10, 1.60, 0.40, 0.90, -0.10],
            [0.00, -0.75, 0.00, 1.45, 0.70, 0.80, 0.20],
            [-0.40, -0.40, 0.10, 1.50, 0.40, 0.95, 0.40],
            [-0.55, 0.10, 0.20, 1.25, 0.15, 1.10, 0.50],
        ],
    )?;
    task.validate(arm.joint_names(), arm.limits())?;
    let mut config = ControllerConfig::new(
        SampledDelay::new(delay, ts)?,
        Gains::new([3.0; 7], [3.0; 7])?,
    );
    // Torque mode with the robot compensating its gravity: nothing is sent before t = D, and
    // the controller's model is the arm without gravity (the robot cancels it).
    config.initial_input = InitialInput::Zero;
    let model = GravityCompensated::new(&arm, true);
    let q0 = task.sample(0.0).q;
    let mut controller = Controller::new(&model, &task, config, &q0)?;

    let mut plant = Plant {
        q: q0,
        qd: [0.0; 7],
        damping,
    };
    let samples = (delay / ts).round() as usize;
    let mut line: VecDeque<[f64; 7]> =
        std::iter::repeat_n(controller.initial_torque(), samples).collect();
    let h = ts / plant_steps as f64;
    let mut worst_last_second = 0.0f64;
    for k in 0..=(duration / ts).round() as usize {
        let t = k as f64 * ts;
        // Measure, command, queue: the command sent now acts at t + D.
        line.push_back(controller.step(t, &plant.q, &plant.qd));
        let acting = line.pop_front().expect("the line holds D of commands");
        for _ in 0..plant_steps {
            let g = arm.gravity(&plant.q);
            let motor: [f64; 7] = std::array::from_fn(|i| acting[i] + g[i]);
            plant.step(&motor, h);
        }
        let want = task.sample(t + ts).q;
        let err = (0..7)
            .map(|i| (want[i] - plant.q[i]).abs())
            .fold(0.0, f64::max);
        if t + ts >= duration - 1.0 {
            worst_last_second = worst_last_second.max(err);
        }
        if k % 100 == 99 {
            println!("t = {:4.1} s   max |q_des − q| = {err:.2e} rad", t + ts);
        }
    }
    println!(
        "D = {delay} s, damping {damping} N·m·s/rad: max |q_des − q| over the last second = \
         {worst_last_second:.2e} rad"
    );
    Ok(())
}
