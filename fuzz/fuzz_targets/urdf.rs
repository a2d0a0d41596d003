//! URDF text → scan, parse, reduce to a chain, validate: an error, or a model whose dynamics
//! are finite; never a panic, a hang or a stack overflow.
//!
//! Input: the first line names the base and tip links (`base tip`), the rest is the URDF.
#![no_main]

use libfuzzer_sys::fuzz_target;
use symdyn_model::{Embedded, numeric};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (head, urdf) = text.split_once('\n').unwrap_or((text, ""));
    let mut names = head.split_whitespace();
    let (Some(base), Some(tip)) = (names.next(), names.next()) else {
        return;
    };
    let robot = format!(
        "name = \"fuzz\"\nurdf = \"r.urdf\"\nbase_link = {base:?}\ntip_link = {tip:?}\n"
    );
    let files = [("r.toml", robot.as_str()), ("r.urdf", urdf)];
    let Ok(model) = symdyn_model::load_robot_file_from("r.toml".as_ref(), &Embedded(&files))
    else {
        return;
    };
    let n = model.dof();
    let mut ws = numeric::Workspace::new(&model);
    let mut m = vec![0.0; n * n];
    let mut g = vec![0.0; n];
    for x in [0.0, 0.7] {
        let q: Vec<f64> = (0..n).map(|i| x * (1.0 + i as f64 * 0.1)).collect();
        numeric::mass_matrix(&model, &mut ws, &q, &mut m).expect("M of a validated model");
        numeric::gravity(&model, &mut ws, &q, &mut g).expect("G of a validated model");
        assert!(
            m.iter().chain(&g).all(|v| v.is_finite()),
            "M or G not finite for a validated model"
        );
    }
});
