//! The regressor `Y(q, q̇, q̈)` of the rigid-body torques: `τ = Y π` with π the standard
//! inertial parameters of every body (`symdyn_model::parameters`: ten per body, mass, first
//! moment and inertia about the body origin, in the body frame).
//!
//! The Newton–Euler recursion is linear in the bodies' spatial inertias, so column `10i + k`
//! of Y is the recursion run with body i's parameter k set to one and every other parameter
//! zero. The smart constructors fold the zero bodies away and the graph shares the forward
//! (velocity, acceleration) pass between all columns: what remains is each column's body
//! wrench `A(vᵢ, aᵢ) eₖ` carried back to the joints inboard of body i, the textbook
//! construction of the regressor.

use crate::expr::{Graph, Id};
use crate::model::Model;
use crate::model::parameters::PER_BODY;

use super::kinematics::LinkTransform;
use super::mass::SpatialInertia;

/// The body inertia whose only non-zero parameter is `k` (in the order of
/// `symdyn_model::parameters`), equal to one.
fn unit_inertia(g: &mut Graph, k: usize) -> SpatialInertia {
    let (zero, one) = (g.zero(), g.one());
    let mut p = [zero; PER_BODY];
    p[k] = one;
    SpatialInertia {
        mass: p[0],
        h: [p[1], p[2], p[3]],
        inertia: [[p[4], p[5], p[7]], [p[5], p[6], p[8]], [p[7], p[8], p[9]]],
    }
}

/// Y(q, q̇, q̈), row-major n × 10n: entry `(j, 10i + k)` is ∂τⱼ/∂πᵢₖ (zero for bodies i
/// outboard of nothing joint j moves, i < j).
pub fn regressor(
    g: &mut Graph,
    model: &Model,
    links: &[LinkTransform],
    qd: &[Id],
    qdd: &[Id],
) -> Vec<Id> {
    let n = model.dof();
    let cols = PER_BODY * n;
    let zero = g.zero();
    let massless = SpatialInertia {
        mass: zero,
        h: [zero; 3],
        inertia: [[zero; 3]; 3],
    };
    let mut y = vec![zero; n * cols];
    for body in 0..n {
        for k in 0..PER_BODY {
            let mut own = vec![massless.clone(); n];
            own[body] = unit_inertia(g, k);
            let tau = super::bias::inverse_dynamics(g, model, links, &own, qd, qdd);
            for (j, t) in tau.into_iter().enumerate() {
                y[j * cols + PER_BODY * body + k] = t;
            }
        }
    }
    y
}
