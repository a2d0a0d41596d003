//! Every robot file in generated/robots/ loads and passes validation, and the published
//! figures copied into the new ones survive parsing.

use crate::common::robots;
use symdyn_model::load_robot_file;

#[test]
fn every_robot_file_validates() {
    let mut n = 0;
    for entry in std::fs::read_dir(robots()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let m = load_robot_file(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(m.dof() >= 1);
            n += 1;
        }
    }
    assert!(
        n >= 4,
        "expected baxter_left, baxter_left_urdf, ur5, panda; found {n}"
    );
}

#[test]
fn ur5_figures() {
    let m = load_robot_file(&robots().join("ur5.toml")).unwrap();
    assert_eq!(m.dof(), 6);
    let total: f64 = m.joints().iter().map(|j| j.body.mass).sum();
    assert!((total - (3.7 + 8.393 + 2.33 + 1.219 + 1.219 + 0.1879)).abs() < 1e-12);
}

#[test]
fn panda_figures() {
    let m = load_robot_file(&robots().join("panda.toml")).unwrap();
    assert_eq!(m.dof(), 7);
    // Modified DH: body frames are the DH frames, so the COMs are the published ones.
    let j = &m.joints()[3];
    assert_eq!(j.body.mass, 3.587895);
    assert_eq!(j.body.com.y, 1.04419e-01);
    // Joint 4's origin: Rx(pi/2) Tx(0.0825) Rz(0) Tz(0).
    assert!((j.origin.translation.x - 0.0825).abs() < 1e-15);
    assert_eq!(j.limits.upper, -0.0698);
}
