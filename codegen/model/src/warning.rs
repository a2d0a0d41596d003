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
    /// An inertia entry below [`crate::bounds::INERTIA_NOISE_FLOOR`] in magnitude, read as 0.
    #[error(
        "{value:e} kg·m² is below the noise floor of {floor:e} kg·m² and is read as 0 \
         (see docs/src/reference/limits.md)"
    )]
    InertiaNoise {
        /// The entry as written.
        value: f64,
        /// The floor.
        floor: f64,
    },
    /// A joint limit that bounds nothing sensible (a position range `[x, x]`, a velocity or
    /// effort limit that is not positive), and what was made of it.
    #[error("{limit}")]
    DegenerateLimit {
        /// Which limit, its figures and what it was read as.
        limit: DegenerateLimit,
    },
}

/// A degenerate joint limit ([`WarningKind::DegenerateLimit`]). URDF's `lower` and `upper`
/// default to 0, so `<limit effort="…" velocity="…"/>` on a revolute joint is `[0, 0]`: the
/// writer meant no position limit, and that is how it is read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DegenerateLimit {
    /// `lower == upper`: the joint would have no range; read as no position limit (±∞).
    Position {
        /// The lower limit as written.
        lower: f64,
        /// The upper limit as written.
        upper: f64,
    },
    /// A velocity limit that is not positive; read as no velocity limit (+∞).
    Velocity {
        /// The limit as written.
        value: f64,
    },
    /// An effort limit that is not positive; read as no effort limit (+∞).
    Effort {
        /// The limit as written.
        value: f64,
    },
}

impl std::fmt::Display for DegenerateLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DegenerateLimit::Position { lower, upper } => write!(
                f,
                "position limits [{lower}, {upper}] leave the joint no range; \
                 read as no position limit (±∞)"
            ),
            DegenerateLimit::Velocity { value } => write!(
                f,
                "velocity limit {value} is not positive; read as no velocity limit (+∞)"
            ),
            DegenerateLimit::Effort { value } => write!(
                f,
                "effort limit {value} is not positive; read as no effort limit (+∞)"
            ),
        }
    }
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

/// The kind of a [`Warning`] without its figures: what the robot-file key
/// `acknowledge_warnings` names.
///
/// A robot file whose unusual figures are known and documented (a published model that lumps a
/// link's inertia about one axis, say) lists their kinds:
///
/// ```toml
/// # Link 1's figures are the source's: m1 = 0 with I1 = diag(0, 0.35, 0).
/// acknowledge_warnings = ["massless_with_inertia", "triangle_inequality"]
/// ```
///
/// Warnings of a listed kind are still detected but not reported ([`crate::Model::warnings`]
/// leaves them out, [`crate::Model::acknowledged_warnings`] has them) and `strict = true` does
/// not refuse them; warnings of every other kind are reported as before. A name that is not a
/// kind is an error naming the file and the key ([`crate::InvalidReason::UnknownWarningKind`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum WarningCode {
    /// [`WarningKind::TriangleInequality`]: `"triangle_inequality"`.
    TriangleInequality,
    /// [`WarningKind::MasslessWithInertia`]: `"massless_with_inertia"`.
    MasslessWithInertia,
    /// [`WarningKind::PointMass`]: `"point_mass"`.
    PointMass,
    /// [`WarningKind::InertiaNoise`]: `"inertia_noise"`.
    InertiaNoise,
    /// [`WarningKind::DegenerateLimit`]: `"degenerate_limit"`.
    DegenerateLimit,
}

impl WarningCode {
    /// Every kind, in declaration order.
    pub const ALL: [WarningCode; 5] = [
        WarningCode::TriangleInequality,
        WarningCode::MasslessWithInertia,
        WarningCode::PointMass,
        WarningCode::InertiaNoise,
        WarningCode::DegenerateLimit,
    ];

    /// The name a robot file uses in `acknowledge_warnings`.
    pub const fn name(self) -> &'static str {
        match self {
            WarningCode::TriangleInequality => "triangle_inequality",
            WarningCode::MasslessWithInertia => "massless_with_inertia",
            WarningCode::PointMass => "point_mass",
            WarningCode::InertiaNoise => "inertia_noise",
            WarningCode::DegenerateLimit => "degenerate_limit",
        }
    }

    /// The kind called `name` (as in `acknowledge_warnings`), if any.
    pub fn from_name(name: &str) -> Option<WarningCode> {
        WarningCode::ALL.into_iter().find(|c| c.name() == name)
    }

    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

impl std::fmt::Display for WarningCode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl WarningKind {
    /// This warning's kind, as `acknowledge_warnings` names it.
    pub fn code(&self) -> WarningCode {
        match self {
            WarningKind::TriangleInequality { .. } => WarningCode::TriangleInequality,
            WarningKind::MasslessWithInertia => WarningCode::MasslessWithInertia,
            WarningKind::PointMass { .. } => WarningCode::PointMass,
            WarningKind::InertiaNoise { .. } => WarningCode::InertiaNoise,
            WarningKind::DegenerateLimit { .. } => WarningCode::DegenerateLimit,
        }
    }
}

impl Warning {
    /// This warning's kind, as `acknowledge_warnings` names it.
    pub fn code(&self) -> WarningCode {
        self.kind.code()
    }
}

/// A set of [`WarningCode`]s: the kinds a robot file acknowledges
/// ([`crate::ModelOptions::acknowledge`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct WarningCodes(u8);

impl WarningCodes {
    /// No kind.
    pub const NONE: WarningCodes = WarningCodes(0);

    /// This set and `code`.
    #[must_use]
    pub const fn with(self, code: WarningCode) -> WarningCodes {
        WarningCodes(self.0 | code.bit())
    }

    /// Whether `code` is in the set.
    pub const fn contains(self, code: WarningCode) -> bool {
        self.0 & code.bit() != 0
    }

    /// Whether the set is empty.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The kinds in the set, in [`WarningCode::ALL`] order.
    pub fn iter(self) -> impl Iterator<Item = WarningCode> {
        WarningCode::ALL
            .into_iter()
            .filter(move |c| self.contains(*c))
    }

    /// The robot-file key `acknowledge_warnings` of file `context`: every name must be a
    /// [`WarningCode::name`], or the error names the file, the key and the name.
    pub fn parse<S: AsRef<str>>(
        context: &str,
        names: &[S],
    ) -> Result<WarningCodes, crate::ModelError> {
        names.iter().try_fold(WarningCodes::NONE, |set, name| {
            let name = name.as_ref();
            match WarningCode::from_name(name) {
                Some(code) => Ok(set.with(code)),
                None => Err(crate::ModelError::invalid(
                    context,
                    "robot",
                    ACKNOWLEDGE_KEY,
                    crate::InvalidReason::UnknownWarningKind {
                        found: name.to_string(),
                    },
                )),
            }
        })
    }
}

impl FromIterator<WarningCode> for WarningCodes {
    fn from_iter<I: IntoIterator<Item = WarningCode>>(iter: I) -> WarningCodes {
        iter.into_iter()
            .fold(WarningCodes::NONE, WarningCodes::with)
    }
}

/// The robot-file key that lists acknowledged warning kinds.
pub const ACKNOWLEDGE_KEY: &str = "acknowledge_warnings";
