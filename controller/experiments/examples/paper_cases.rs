//! Prints the summaries of the paper's cases on the generated Baxter arm:
//! `cargo run --release -p symdyn-experiments --example paper_cases`.

use symdyn_controller::Gains;
use symdyn_controller::InitialInput;
use symdyn_controller::SampledDelay;
use symdyn_experiments::baxter_pick_and_place;
use symdyn_experiments::{
    PAPER_TS, PAPER_WINDOW, PREDICTOR_GAIN, compare_schemes, reproduce, robustness,
};
use symdyn_generated::InverseDynamics;
use symdyn_generated::baxter_left::BaxterLeft;

fn d(seconds: f64) -> SampledDelay {
    SampledDelay::new(seconds, PAPER_TS).expect("a multiple of Ts")
}

fn main() {
    let robot = BaxterLeft;
    let t0 = std::time::Instant::now();
    let r = reproduce(&robot, InitialInput::GravityHold).expect("valid cases");
    for c in &r.cases {
        let s = &c.summary;
        println!(
            "{:<14} unstable {:<5} diverged at {:?} max_err_window {:?} rms {:.4} settle {:?} peak {:?}",
            c.case.name,
            s.unstable,
            s.diverged_at,
            s.max_err_window,
            s.rms_err,
            s.settle_time,
            s.peak_torque
                .iter()
                .map(|x| (x * 10.0).round() / 10.0)
                .collect::<Vec<_>>()
        );
    }
    println!("margin: {:?}", r.margin);
    println!("reproduce took {:?}", t0.elapsed());
    let traj = baxter_pick_and_place(robot.joint_names(), robot.limits()).unwrap();
    let g = Gains::uniform(PREDICTOR_GAIN, PREDICTOR_GAIN).unwrap();
    for p in robustness(
        &robot,
        &traj,
        d(1.0),
        g,
        6.0,
        Some(PAPER_WINDOW),
        InitialInput::Zero,
    )
    .unwrap()
    {
        println!(
            "{:<10} diverged {} max_err_window {:?} settle {:?}",
            p.label, p.summary.diverged, p.summary.max_err_window, p.summary.settle_time
        );
    }
    for c in compare_schemes(
        &robot,
        &traj,
        &[0.1, 0.3, 0.5, 0.8, 1.0, 1.5, 2.0].map(d),
        g,
        8.0,
    )
    .unwrap()
    {
        println!(
            "D {:.2}: resim div {} final {:?} pred_rms {:?} | eq9 div {} at {:?} final {:?} pred_rms {:?}",
            c.delay,
            c.resim.diverged,
            c.resim.final_err,
            c.resim_prediction_rms,
            c.eq9.diverged,
            c.eq9.diverged_at,
            c.eq9.final_err,
            c.eq9_prediction_rms
        );
    }
}
