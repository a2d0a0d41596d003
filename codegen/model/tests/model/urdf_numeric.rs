//! M, C and G through the numeric reference (RNEA/CRBA): the URDF and DH descriptions of the
//! same robot must give the same joint-space dynamics.

use crate::common::{Rng, fixtures, max_diff, robots};
use symdyn_model::numeric::{Workspace, coriolis_matrix, gravity, mass_matrix};
use symdyn_model::{Model, load_robot_file, parse_robot_str};

fn dynamics(m: &Model, q: &[f64], qd: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = m.dof();
    let mut ws = Workspace::new(m);
    let (mut mm, mut c, mut g) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n]);
    mass_matrix(m, &mut ws, q, &mut mm).unwrap();
    coriolis_matrix(m, &mut ws, q, qd, &mut c).unwrap();
    gravity(m, &mut ws, q, &mut g).unwrap();
    (mm, c, g)
}

fn assert_same(a: &Model, b: &Model, seed: u64, tol: f64) {
    let mut rng = Rng::new(seed);
    for _ in 0..20 {
        let q = rng.vec(a.dof(), -2.0, 2.0);
        let qd = rng.vec(a.dof(), -2.0, 2.0);
        let (ma, ca, ga) = dynamics(a, &q, &qd);
        let (mb, cb, gb) = dynamics(b, &q, &qd);
        assert!(max_diff(&ma, &mb) < tol, "M: {} vs {}", a.name(), b.name());
        assert!(max_diff(&ca, &cb) < tol, "C: {} vs {}", a.name(), b.name());
        assert!(
            max_diff(&ga, &gb) < tol * 10.0,
            "G: {} vs {}",
            a.name(),
            b.name()
        );
    }
}

#[test]
fn baxter_urdf_and_dh_have_the_same_dynamics() {
    let dh = load_robot_file(&robots().join("baxter_left.toml")).unwrap();
    let ur = load_robot_file(&robots().join("baxter_left_urdf.toml")).unwrap();
    assert_same(&dh, &ur, 5, 1e-11);
}

#[test]
fn rpr_urdf_matches_its_lumped_structure_numerically() {
    let toml =
        "name = \"rpr_urdf\"\nurdf = \"rpr_arm.urdf\"\nbase_link = \"base\"\ntip_link = \"l3\"\n";
    let ur = parse_robot_str("rpr_urdf.toml", &fixtures(), toml).unwrap();
    // Against the geometric-Jacobian mass matrix of the test helpers.
    let mut rng = Rng::new(9);
    for _ in 0..10 {
        let q = rng.vec(3, -2.0, 2.0);
        let (m, _, _) = dynamics(&ur, &q, &[0.0; 3]);
        let h = crate::common::mass_matrix(&ur, &q);
        let h: Vec<f64> = (0..9).map(|k| h[(k / 3, k % 3)]).collect();
        assert!(max_diff(&m, &h) < 1e-12);
    }
}
