//! Issue 22 item 3: max |e₁| over the last second, every target case against every method
//! (Baxter, D = 1 s, torque mode, servo off):
//! `cargo run --release -p symdyn-experiments --features numeric --example robust_table -- [table|curve|timing] [SIGMA] [DELAY]`
//! (SIGMA: torque noise of the identification data, N·m, default 0.1; DELAY default 1.0).
//! `curve`: the largest parameter error, viscous friction and payload that meet 1e-2 rad at
//! D = 0.2, 0.5, 0.8, 1.0 s per method; `timing`: the control step on Baxter per mode;
//! `incremental`: the incremental predictor against the full re-simulation on every target case
//! (tolerance `SYMDYN_TOL`, default 1e-6 rad).

use std::path::Path;

use symdyn_experiments::baxter_pick_and_place;
use symdyn_experiments::robust_study::{Case, Method, Setup, excitation, run_case};
use symdyn_generated::baxter_left::BaxterLeft;
use symdyn_generated::{InverseDynamics, Robot};
use symdyn_model::{Embedded, load_robot_file_from};

fn main() {
    let mut argv: Vec<String> = std::env::args().skip(1).collect();
    let what = if argv.first().is_some_and(|a| a.parse::<f64>().is_err()) {
        argv.remove(0)
    } else {
        "table".to_string()
    };
    let args: Vec<f64> = argv.iter().map(|a| a.parse().expect("a number")).collect();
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
        scheme: symdyn_controller::Scheme::default(),
    };
    if what == "timing" {
        timing(&robot, &task);
        return;
    }
    let t0 = std::time::Instant::now();
    let traj = excitation(compiled, setup.excitation_seconds).unwrap();
    eprintln!("excitation designed in {:?}", t0.elapsed());
    if what == "bound" {
        bound(&setup);
        return;
    }
    if what == "incremental" {
        incremental(&setup, delay, &traj);
        return;
    }
    let rows = if what == "extra" {
        vec![
            Case::Friction(0.1, 0.0),
            Case::Friction(0.0, 0.1),
            Case::Pickup(0.05, 3.0),
            Case::Pickup(0.1, 3.0),
            Case::Pickup(0.2, 3.0),
        ]
    } else {
        Case::targets()
    };
    if what == "curve" {
        curve(&setup, &traj);
        return;
    }
    table(&setup, rows, delay, &traj);
    eprintln!("total {:?}", t0.elapsed());
}

/// The table: every case of `rows` against every method, max |e₁| over the last second.
fn table(
    setup: &Setup<'_, BaxterLeft>,
    rows: Vec<Case>,
    delay: f64,
    traj: &[symdyn_identify::TrajectoryPoint],
) {
    let sigma = setup.sigma;
    println!(
        "D = {delay} s, identification noise σ = {sigma} N·m; max |e1| over the last second (rad), 'abort@t' = e-stop at π rad"
    );
    print!("{:<28}", "case");
    for m in Method::ALL {
        print!("{:>24}", m.name());
    }
    println!();
    for case in rows {
        let row = run_case(setup, case, &Method::ALL, delay, traj).unwrap();
        print!("{:<28}", row.label);
        for c in &row.cells {
            let s = &c.summary;
            // Aborted: the run reached π rad (e-stop) at that time.
            let v = match (s.aborted, s.max_err_window) {
                (true, _) => format!("abort@{:.1}", s.duration),
                (false, Some(e)) => format!("{e:.2e}"),
                (false, None) => "-".into(),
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
                row.cells
                    .iter()
                    .map(|c| c.step_us.round())
                    .collect::<Vec<_>>()
            );
        }
    }
}

fn curve<R: Robot<7>>(setup: &Setup<'_, R>, traj: &[symdyn_identify::TrajectoryPoint]) {
    use symdyn_experiments::robust_study::{Family, largest_tolerated};
    println!(
        "largest tolerated plant error for max |e1| <= 1e-2 rad over the last second ('<lo' = not even the smallest)"
    );
    for (family, range) in [
        (Family::ParamError, (0.001, 0.3)),
        (Family::Viscous, (0.001, 1.0)),
        (Family::Payload, (0.01, 5.0)),
    ] {
        for method in [
            Method::Paper,
            Method::PaperObserver,
            Method::Identified,
            Method::IdentifiedObserver,
        ] {
            print!("{:<12} {:<24}", format!("{family:?}"), method.name());
            for delay in [0.2, 0.5, 0.8, 1.0] {
                let v = largest_tolerated(setup, family, method, delay, range, 5, traj).unwrap();
                let v = v.map_or(format!("<{}", range.0), |x| format!("{x:.3}"));
                print!("  D={delay}: {v:>7}");
            }
            println!();
        }
    }
}

fn incremental(
    setup: &Setup<'_, BaxterLeft>,
    delay: f64,
    traj: &[symdyn_identify::TrajectoryPoint],
) {
    use symdyn_controller::incremental::IncrementalSettings;
    use symdyn_experiments::robust_study::incremental::{METHODS, compare};
    let tolerance = std::env::var("SYMDYN_TOL").map_or(1e-6, |t| t.parse().expect("a number"));
    let refresh_every =
        std::env::var("SYMDYN_REFRESH").map_or(100, |t| t.parse().expect("a count"));
    let settings = IncrementalSettings {
        tolerance,
        refresh_every,
        ..IncrementalSettings::default()
    };
    println!(
        "D = {delay} s, tolerance {tolerance:e} rad: case, method, max|e1| resim / incremental, audited gap, steps: updated / fully re-simulated / suspended, Jacobians"
    );
    let mut cases = Case::targets();
    if let Ok(i) = std::env::var("SYMDYN_CASE") {
        cases = vec![cases[i.parse::<usize>().expect("a case index")]];
    }
    let methods: Vec<_> = match std::env::var("SYMDYN_METHOD") {
        Ok(i) => vec![METHODS[i.parse::<usize>().expect("a method index")]],
        Err(_) => METHODS.to_vec(),
    };
    for c in compare(setup, &cases, &methods, delay, traj, settings).unwrap() {
        let e = |s: &symdyn_controller::Summary| match (s.aborted, s.max_err_window) {
            (true, _) => format!("abort@{:.1}", s.duration),
            (false, Some(e)) => format!("{e:.3e}"),
            (false, None) => "-".into(),
        };
        let st = c.stats;
        println!(
            "{:<28}{:<26}{:>12}{:>12}{:>12.2e}{:>6}{:>6}{:>6}{:>7}",
            c.case,
            c.method.name(),
            e(&c.resimulation),
            e(&c.incremental),
            st.max_audited.unwrap_or(0.0),
            st.steps - st.full - st.suspended,
            st.full,
            st.suspended,
            st.jacobians,
        );
    }
}

fn timing(robot: &BaxterLeft, task: &symdyn_controller::QuinticTrajectory<7>) {
    use symdyn_controller::plant::{Adjusted, GravityCompensated};
    use symdyn_controller::robust::{COULOMB_SMOOTHING, FirmwareGravity, JointFriction};
    use symdyn_controller::{Controller, ControllerConfig, Gains, InitialInput, SampledDelay};
    let q0 = symdyn_controller::Trajectory::sample(task, 0.0).q;
    let cc = |observer: Option<f64>| {
        let mut cc = ControllerConfig::new(
            SampledDelay::new(1.0, 0.01).unwrap(),
            Gains::uniform(3.0, 3.0).unwrap(),
        );
        cc.initial_input = InitialInput::Zero;
        cc.prediction_observer = observer;
        cc
    };
    fn time<M: Robot<7>>(
        name: &str,
        model: &M,
        task: &symdyn_controller::QuinticTrajectory<7>,
        cc: ControllerConfig<7>,
        q0: &[f64; 7],
    ) {
        let mut c = Controller::new(model, task, cc, q0).unwrap();
        for k in 0..200 {
            std::hint::black_box(c.step(k as f64 * 0.01, q0, &[0.0; 7]));
        }
        let n = 1000;
        let t0 = std::time::Instant::now();
        for k in 200..200 + n {
            std::hint::black_box(c.step(k as f64 * 0.01, q0, &[0.0; 7]));
        }
        println!(
            "{name:<48} {:>8.1} µs per control step (D = 1 s, N = 100)",
            t0.elapsed().as_secs_f64() * 1e6 / n as f64
        );
    }
    let g = GravityCompensated::new(robot, true);
    time("generated Baxter, paper", &g, task, cc(None), &q0);
    time(
        "generated Baxter, paper + observer",
        &g,
        task,
        cc(Some(1.9)),
        &q0,
    );
    let friction = JointFriction {
        viscous: [0.1; 7],
        coulomb: [0.1; 7],
        smoothing: COULOMB_SMOOTHING,
    };
    let wf = Adjusted::with(robot, friction);
    let fw = Adjusted::with(&wf, FirmwareGravity { firmware: robot });
    let gf = GravityCompensated::new(&fw, true);
    time(
        "generated Baxter + friction + firmware, observer",
        &gf,
        task,
        cc(Some(1.9)),
        &q0,
    );
    let compiled = symdyn_generated::robot("baxter_left").unwrap();
    let files: Vec<(&str, &str)> = compiled
        .source_files()
        .iter()
        .map(|f| (f.path, f.text))
        .collect();
    let model = load_robot_file_from(Path::new(compiled.source()), &Embedded(&files)).unwrap();
    let num = symdyn_controller::numeric::NumericRobot::<7>::new(model).unwrap();
    let wf = Adjusted::with(&num, friction);
    let fw = Adjusted::with(&wf, FirmwareGravity { firmware: robot });
    let gn = GravityCompensated::new(&fw, true);
    time(
        "numeric reference (identified model), observer",
        &gn,
        task,
        cc(Some(1.9)),
        &q0,
    );
}

/// The closed-form bound: a torque change Δd at t0 is answered at t0 + D at the earliest
/// (every command acting before then was sent before t0), so the arm deviates from the
/// undisturbed run by the free response ½ M⁻¹Δd D² (to first order) whatever the controller.
fn bound<R: Robot<7>>(setup: &Setup<'_, R>) {
    use symdyn_controller::Trajectory;
    use symdyn_controller::numeric::NumericRobot;
    use symdyn_controller::perturb::{perturbed, with_payload};
    let report = |label: &str, plant: symdyn_model::Model, t0: f64| {
        let p = NumericRobot::<7>::new(plant).unwrap();
        let q = setup.task.sample(t0).q;
        let (gp, gn) = (p.gravity(&q), setup.nominal.gravity(&q));
        let dd: [f64; 7] = std::array::from_fn(|i| gp[i] - gn[i]);
        let minv = p.mass_matrix_inverse(&q);
        let a: Vec<f64> = (0..7)
            .map(|i| (0..7).map(|j| minv[i][j] * dd[j]).sum::<f64>())
            .collect();
        let amax = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        print!("{label:<26} max|M^-1 dG| = {amax:7.3} rad/s^2; 0.5 a D^2:");
        for d in [0.2, 0.5, 0.8, 1.0] {
            print!("  D={d}: {:.3} rad", 0.5 * amax * d * d);
        }
        println!();
    };
    for s in 1..=5 {
        report(
            &format!("params 10 % seed {s} (t=0)"),
            perturbed(setup.model, 0.1, s).unwrap(),
            0.0,
        );
    }
    report(
        "payload 0.5 kg (t=0)",
        with_payload(setup.model, 0.5).unwrap(),
        0.0,
    );
    for kg in [0.05, 0.1, 0.2, 1.0] {
        report(
            &format!("pick up {kg} kg (t=3)"),
            with_payload(setup.model, kg).unwrap(),
            3.0,
        );
    }
}
