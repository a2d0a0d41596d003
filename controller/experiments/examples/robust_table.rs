//! Issue 22 item 3: max |e₁| over the last second, every target case against every method
//! (Baxter, D = 1 s, torque mode, servo off):
//! `cargo run --release -p symdyn-experiments --features numeric --example robust_table [SIGMA] [DELAY]`
//! (SIGMA: torque noise of the identification data, N·m, default 0.1; DELAY default 1.0).

use std::path::Path;

use symdyn_experiments::robust_study::{Case, Method, Setup, excitation, run_case};
use symdyn_experiments::task::baxter_pick_and_place;
use symdyn_generated::Robot;
use symdyn_generated::baxter_left::BaxterLeft;
use symdyn_model::{Embedded, load_robot_file_from};

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a number"))
        .collect();
    let sigma = args.first().copied().unwrap_or(0.1);
    let delay = args.get(1).copied().unwrap_or(1.0);
    let robot = BaxterLeft;
    let compiled = symdyn_generated::robot("baxter_left").expect("baxter_left is compiled in");
    let files: Vec<(&str, &str)> = compiled
        .source_files()
        .iter()
        .map(|f| (f.path, f.text))
        .collect();
    let model = load_robot_file_from(Path::new(compiled.source()), &Embedded(&files)).unwrap();
    let task = baxter_pick_and_place(robot.joint_names(), robot.limits()).unwrap();
    let setup = Setup {
        nominal: &robot,
        compiled,
        model: &model,
        task: &task,
        sigma,
        excitation_seconds: 30.0,
    };
    let t0 = std::time::Instant::now();
    let traj = excitation(compiled, setup.excitation_seconds).unwrap();
    eprintln!("excitation designed in {:?}", t0.elapsed());
    println!("D = {delay} s, identification noise σ = {sigma} N·m; max |e1| over the last second (rad), 'div@t' = diverged");
    print!("{:<28}", "case");
    for m in Method::ALL {
        print!("{:>24}", m.name());
    }
    println!();
    for case in Case::targets() {
        let row = run_case(&setup, case, &Method::ALL, delay, &traj).unwrap();
        print!("{:<28}", row.label);
        for c in &row.cells {
            let s = &c.summary;
            let v = match (s.diverged_at, s.max_err_window) {
                (Some(t), _) => format!("div@{t:.1}"),
                (None, Some(e)) => format!("{e:.2e}"),
                (None, None) => "-".into(),
            };
            print!("{v:>24}");
        }
        println!();
        if let Some(id) = &row.identified {
            eprintln!(
                "  identified: rms {:.3} N·m, file residual {:.1e}, viscous {:?}, coulomb {:?}; step µs {:?}",
                id.rms,
                id.file_residual,
                id.viscous.map(|x| (x * 1e3).round() / 1e3),
                id.coulomb.map(|x| (x * 1e3).round() / 1e3),
                row.cells.iter().map(|c| c.step_us.round()).collect::<Vec<_>>()
            );
        }
    }
    eprintln!("total {:?}", t0.elapsed());
}
