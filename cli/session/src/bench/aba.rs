//! The same-run comparison of Baxter's two exact forward dynamics: the LDLᵀ solve behind
//! `forward_dynamics` and the articulated-body pass `forward_dynamics_aba`, as functions and
//! inside the control step.

use std::time::Duration;

use super::{Row, STATES, time_pair, time_per_call};

/// A 7-joint forward dynamics `(q, q̇, τ) → q̈`.
type Dynamics7 = fn(&[f64; 7], &[f64; 7], &[f64; 7]) -> [f64; 7];

/// Baxter's forward dynamics by the articulated-body algorithm (`forward_dynamics_aba`) on the
/// same states, and it and `forward_dynamics` (the LDLᵀ solve) timed in alternating rounds
/// (`forward_dynamics_vs_aba`: `fd_ns`, `aba_ns`, `ratio` = aba / fd): the same-run comparison
/// of the two exact forward dynamics.
pub(super) fn aba_rows(model: &symdyn_model::Model, states: &[f64], budget: Duration) -> Vec<Row> {
    use symdyn_generated::baxter_left as bl;
    const N: usize = 7;
    if model.name() != "baxter_left" {
        return Vec::new();
    }
    let run = |f: Dynamics7| {
        move || {
            let mut sum = 0.0;
            for s in states.chunks_exact(3 * N) {
                let x = |k: usize| -> &[f64; N] {
                    s[k * N..(k + 1) * N]
                        .try_into()
                        .expect("a state block has N entries")
                };
                let (q, qd, tau) = std::hint::black_box((x(0), x(1), x(2)));
                sum += std::hint::black_box(f(q, qd, tau))[0];
            }
            sum
        }
    };
    let aba_ns = time_per_call(STATES, budget, run(bl::forward_dynamics_aba));
    let (fd, aba) = time_pair(
        STATES,
        budget * 2,
        run(bl::forward_dynamics),
        run(bl::forward_dynamics_aba),
    );
    vec![
        Row {
            name: "forward_dynamics_aba".into(),
            generated_ns: aba_ns,
            numeric_ns: f64::NAN,
            extra: Vec::new(),
            instruction_set: None,
            ..Row::default()
        },
        Row {
            name: "forward_dynamics_vs_aba".into(),
            generated_ns: fd,
            numeric_ns: f64::NAN,
            extra: vec![("fd_ns", fd), ("aba_ns", aba), ("ratio", aba / fd)],
            instruction_set: None,
            ..Row::default()
        },
    ]
}

/// Baxter with forward dynamics by the articulated-body algorithm, everything else the
/// generated robot's: the same-run alternative of the `control_step` rows.
pub struct BaxterAba;

impl symdyn_generated::InverseDynamics<7> for BaxterAba {
    fn name(&self) -> &'static str {
        "baxter_left"
    }
    fn joint_names(&self) -> &'static [&'static str; 7] {
        symdyn_generated::InverseDynamics::joint_names(&symdyn_generated::baxter_left::BaxterLeft)
    }
    fn limits(&self) -> &'static [symdyn_generated::JointLimits; 7] {
        symdyn_generated::InverseDynamics::limits(&symdyn_generated::baxter_left::BaxterLeft)
    }
    fn mass_matrix(&self, q: &[f64; 7]) -> [[f64; 7]; 7] {
        symdyn_generated::baxter_left::mass_matrix(q)
    }
    fn coriolis_matrix(&self, q: &[f64; 7], qd: &[f64; 7]) -> [[f64; 7]; 7] {
        symdyn_generated::baxter_left::coriolis_matrix(q, qd)
    }
    fn gravity(&self, q: &[f64; 7]) -> [f64; 7] {
        symdyn_generated::baxter_left::gravity(q)
    }
    fn bias(&self, q: &[f64; 7], qd: &[f64; 7]) -> [f64; 7] {
        symdyn_generated::baxter_left::bias(q, qd)
    }
    fn friction(&self, qd: &[f64; 7]) -> [f64; 7] {
        symdyn_generated::baxter_left::friction(qd)
    }
    fn friction_smooth(&self, qd: &[f64; 7]) -> [f64; 7] {
        symdyn_generated::baxter_left::friction_smooth(qd)
    }
    fn inverse_dynamics(&self, q: &[f64; 7], qd: &[f64; 7], qdd: &[f64; 7]) -> [f64; 7] {
        symdyn_generated::baxter_left::inverse_dynamics(q, qd, qdd)
    }
}

impl symdyn_generated::Robot<7> for BaxterAba {
    fn mass_matrix_inverse(&self, q: &[f64; 7]) -> [[f64; 7]; 7] {
        symdyn_generated::baxter_left::mass_matrix_inverse(q)
    }
    fn forward_dynamics(&self, q: &[f64; 7], qd: &[f64; 7], tau: &[f64; 7]) -> [f64; 7] {
        symdyn_generated::baxter_left::forward_dynamics_aba(q, qd, tau)
    }
    fn dynamics(&self, q: &[f64; 7], qd: &[f64; 7]) -> symdyn_generated::Dynamics<7> {
        symdyn_generated::baxter_left::dynamics(q, qd)
    }
}
