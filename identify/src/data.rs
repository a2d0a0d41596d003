//! Measured samples: a state `(q, q̇, q̈)` and the joint torques τ measured there.

use std::fmt;

use serde::{Deserialize, Serialize};

/// One measured sample of an n-joint arm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Joint positions (rad or m).
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
    /// Measured joint torques (N·m or N).
    pub tau: Vec<f64>,
}

/// A field of a [`Sample`], for error messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Field {
    /// `q`.
    Q,
    /// `qd`.
    Qd,
    /// `qdd`.
    Qdd,
    /// `tau`.
    Tau,
}

impl Field {
    /// The four fields in file order.
    pub const ALL: [Field; 4] = [Field::Q, Field::Qd, Field::Qdd, Field::Tau];

    /// The field's name as the files spell it.
    pub fn name(self) -> &'static str {
        match self {
            Field::Q => "q",
            Field::Qd => "qd",
            Field::Qdd => "qdd",
            Field::Tau => "tau",
        }
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Sample {
    /// The values of `field`.
    pub fn field(&self, field: Field) -> &[f64] {
        match field {
            Field::Q => &self.q,
            Field::Qd => &self.qd,
            Field::Qdd => &self.qdd,
            Field::Tau => &self.tau,
        }
    }
}

/// Why a sample is unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DataError {
    /// A field does not hold one number per joint.
    #[error(
        "sample {}: `{field}` has {found} numbers, expected {expected} (one per joint)",
        .index + 1
    )]
    Length {
        /// The sample's index (0-based).
        index: usize,
        /// The field.
        field: Field,
        /// The number of joints.
        expected: usize,
        /// The number found.
        found: usize,
    },
    /// A field holds a NaN or an infinity.
    #[error(
        "sample {}: `{field}{}` is {value:?}, expected a finite number",
        .index + 1, .element + 1
    )]
    NotFinite {
        /// The sample's index (0-based).
        index: usize,
        /// The field.
        field: Field,
        /// The joint (0-based).
        element: usize,
        /// The offending value.
        value: f64,
    },
}

/// Checks that every sample holds `n` finite numbers in each field.
pub(crate) fn validate(samples: &[Sample], n: usize) -> Result<(), DataError> {
    for (index, s) in samples.iter().enumerate() {
        for field in Field::ALL {
            let v = s.field(field);
            if v.len() != n {
                return Err(DataError::Length {
                    index,
                    field,
                    expected: n,
                    found: v.len(),
                });
            }
            if let Some((element, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return Err(DataError::NotFinite {
                    index,
                    field,
                    element,
                    value,
                });
            }
        }
    }
    Ok(())
}
