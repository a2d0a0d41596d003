//! Unusual but possible figures: accepted, carried on the [`crate::Model`] and printed by every
//! tool (`symdyn stats`, `symdyn generate`, build scripts), or refused with `strict = true`.

/// Why a figure is unusual.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WarningKind {
    /// Principal moments with `a > b + c`: no rigid body has them (a textbook model may, e.g. a
    /// link whose inertia was lumped about one axis only).
    #[error("principal moments {a:.6e} > {b:.6e} + {c:.6e} violate the triangle inequality")]
    TriangleInequality {
        /// The largest moment.
        a: f64,
        /// Another moment.
        b: f64,
        /// The third moment.
        c: f64,
    },
    /// Zero mass but non-zero rotational inertia (e.g. the Puma 560's link 1, m₁ = 0).
    #[error("the body has zero mass but non-zero rotational inertia")]
    MasslessWithInertia,
    /// Mass but zero rotational inertia: a point mass at the centre of mass.
    #[error("the body has mass {mass} kg but zero rotational inertia (a point mass)")]
    PointMass {
        /// The body's mass.
        mass: f64,
    },
}

/// One warning, naming the file, the element (link or joint) and the field, like an error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {element}: field `{field}`: warning: {kind}")]
pub struct Warning {
    /// The file.
    pub file: String,
    /// The link or joint.
    pub element: String,
    /// The field.
    pub field: String,
    /// What is unusual.
    pub kind: WarningKind,
}
