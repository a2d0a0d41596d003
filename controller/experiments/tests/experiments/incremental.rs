//! The incremental predictor on the robustness cases against the full re-simulation it
//! approximates (its audit at every step): within a few times its tolerance of it wherever it
//! updates, the same closed loop, and the fallback where the model is far from the plant.

use std::path::Path;

use symdyn_controller::incremental::IncrementalSettings;
use symdyn_experiments::baxter_pick_and_place;
use symdyn_experiments::robust_study::incremental::compare;
use symdyn_experiments::robust_study::{Case, Method, Setup};
use symdyn_generated::InverseDynamics;
use symdyn_generated::baxter_left::BaxterLeft;

fn baxter_model() -> symdyn_model::Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../generated/robots/baxter_left.toml");
    symdyn_model::load_robot_file(&p).unwrap()
}

#[test]
fn on_the_robustness_cases_it_stays_near_the_full_resimulation() {
    let robot = BaxterLeft;
    let model = baxter_model();
    let task = baxter_pick_and_place(robot.joint_names(), robot.limits()).unwrap();
    let setup = Setup {
        nominal: &robot,
        compiled: symdyn_generated::robot("baxter_left").unwrap(),
        model: &model,
        task: &task,
        sigma: 0.0,
        excitation_seconds: 0.0,
        scheme: symdyn_controller::Scheme::default(),
    };
    let tolerance = 1e-6;
    let settings = IncrementalSettings {
        tolerance,
        ..IncrementalSettings::default()
    };
    let cases = [Case::ParamError(0.1, 1), Case::Payload(0.5)];
    let methods = [Method::Paper, Method::Exact];
    let cells = compare(&setup, &cases, &methods, 1.0, &[], settings).unwrap();
    assert_eq!(cells.len(), 4);
    for c in &cells {
        let (a, b, s) = (&c.resimulation, &c.incremental, &c.stats);
        let name = format!("{} / {}", c.case, c.method.name());
        eprintln!("{name}: {s:?}");
        assert!(b.incremental.is_some() && a.incremental.is_none(), "{name}");
        assert_eq!(s.steps, (b.duration / 0.01).round() as usize + 1, "{name}");
        // Where the update was used, the audit measured its gap to the full re-simulation:
        // at most 5.8 tolerances on every robustness case (release, the guide).
        if s.steps > s.full + s.suspended {
            let gap = s.max_audited.expect("audited");
            assert!(gap < 10.0 * tolerance, "{name}: {gap:e}");
        }
        // The same closed loop: the same abort time, or the same error to a thousandth.
        assert_eq!((a.aborted, a.duration), (b.aborted, b.duration), "{name}");
        let (x, y) = (a.max_err_window, b.max_err_window);
        assert_eq!(x.is_some(), y.is_some(), "{name}");
        if let (Some(x), Some(y)) = (x, y) {
            assert!((x - y).abs() <= 1e-3 * x + 1e-9, "{name}: {x} vs {y}");
        }
    }
    // The exact model: nearly every step is the update (its Jacobian, one RK4 step).
    let exact = cells.iter().find(|c| c.method == Method::Exact).unwrap();
    assert!(
        exact.stats.full * 20 < exact.stats.steps,
        "{:?}",
        exact.stats
    );
    // The paper's model on a 0.5 kg payload: far from the plant, the update backs off.
    let paper = cells
        .iter()
        .find(|c| c.method == Method::Paper && c.case.contains("payload"))
        .unwrap();
    assert!(
        paper.stats.suspended * 2 > paper.stats.steps,
        "{:?}",
        paper.stats
    );
}
