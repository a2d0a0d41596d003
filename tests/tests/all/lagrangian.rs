//! The generated inverse dynamics of every compiled-in robot agree with τ from the Lagrangian
//! by finite differences (`symdyn_tests::lagrangian`), a third implementation.

use symdyn_tests::{Rng, lagrangian, random_state, rel_err, robots};

#[test]
fn generated_inverse_dynamics_match_the_lagrangian() {
    for (r, model) in robots() {
        let n = r.dof();
        let mut rng = Rng::new(41);
        let mut worst = 0.0f64;
        for _ in 0..20 {
            let s = random_state(&mut rng, r.limits());
            let qdd: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
            let (mut m, mut c, mut g, mut minv) = (
                vec![0.0; n * n],
                vec![0.0; n * n],
                vec![0.0; n],
                vec![0.0; n * n],
            );
            r.dynamics_into(&s.q, &s.qd, &mut m, &mut c, &mut g, &mut minv)
                .unwrap();
            let tau: Vec<f64> = (0..n)
                .map(|i| {
                    g[i] + (0..n)
                        .map(|j| m[i * n + j] * qdd[j] + c[i * n + j] * s.qd[j])
                        .sum::<f64>()
                })
                .collect();
            let want = lagrangian::inverse_dynamics(&model, &s.q, &s.qd, &qdd);
            worst = worst.max(rel_err(&tau, &want, 1.0));
        }
        eprintln!("{}: worst {worst:e}", r.name());
        assert!(
            worst < 1e-8,
            "{}: generated τ vs Lagrangian: {worst:e}",
            r.name()
        );
    }
}

/// The Puma 560's rigid-body dynamics (its generated τ without the armature term) agree with the
/// Lagrangian of the model without drive terms: the textbook figures load and mean what they say.
#[test]
fn puma560_without_drive_terms_matches_the_lagrangian() {
    use symdyn_generated::InverseDynamics;
    use symdyn_generated::puma560::Puma560;
    let model = symdyn_tests::load_model(&Puma560);
    let rigid = model.without_drives();
    assert!(model.has_drive_terms() && !rigid.has_drive_terms());
    let mut rng = Rng::new(560);
    for _ in 0..20 {
        let s = random_state(&mut rng, symdyn_generated::AnyRobot::limits(&Puma560));
        let q: [f64; 6] = s.q.clone().try_into().unwrap();
        let qd: [f64; 6] = s.qd.clone().try_into().unwrap();
        let qdd: [f64; 6] = std::array::from_fn(|_| rng.uniform(-3.0, 3.0));
        let mut tau = Puma560.inverse_dynamics(&q, &qd, &qdd);
        for (i, j) in model.joints().iter().enumerate() {
            tau[i] -= j.drive.armature * qdd[i];
        }
        let want = lagrangian::inverse_dynamics(&rigid, &q, &qd, &qdd);
        let err = rel_err(&tau, &want, 1.0);
        assert!(err < 1e-8, "Puma 560 rigid τ vs Lagrangian: {err:e}");
    }
}
