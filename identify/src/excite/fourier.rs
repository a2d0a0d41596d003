//! The finite Fourier series of an excitation trajectory and its analytic derivatives.

use serde::Serialize;

/// A periodic joint trajectory, per joint `i` (Swevers et al. 1997, Gautier's form):
///
/// `qᵢ(t) = qᵢ₀ + Σₗ aᵢₗ/(ω l) sin(ω l t) − bᵢₗ/(ω l) cos(ω l t)`, `l = 1…H`,
///
/// so that `q̇ᵢ(t) = Σₗ aᵢₗ cos(ω l t) + bᵢₗ sin(ω l t)` and
/// `q̈ᵢ(t) = Σₗ ω l (bᵢₗ cos(ω l t) − aᵢₗ sin(ω l t))`: the coefficients are velocity
/// amplitudes (rad/s or m/s), and position, velocity and acceleration are exact at any `t`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FourierSeries {
    /// Base angular frequency ω (rad/s); the period is 2π/ω.
    pub omega: f64,
    /// Number of harmonics H.
    pub harmonics: usize,
    /// Offsets qᵢ₀, one per joint.
    pub q0: Vec<f64>,
    /// Sine-of-velocity coefficients aᵢₗ, joint by joint (`a[i][l - 1]`).
    pub a: Vec<Vec<f64>>,
    /// Cosine-of-velocity coefficients bᵢₗ, joint by joint (`b[i][l - 1]`).
    pub b: Vec<Vec<f64>>,
}

impl FourierSeries {
    /// Degrees of freedom.
    pub fn dof(&self) -> usize {
        self.q0.len()
    }

    /// The period 2π/ω (s).
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.omega
    }

    /// Position, velocity and acceleration at time `t` into the three slices (length n each).
    pub fn state_into(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let h = self.harmonics;
        let trig: Vec<(f64, f64)> = (1..=h)
            .map(|l| (self.omega * l as f64 * t).sin_cos())
            .collect();
        for i in 0..self.dof() {
            let (mut p, mut v, mut acc) = (self.q0[i], 0.0, 0.0);
            for (l, &(s, c)) in trig.iter().enumerate() {
                let wl = self.omega * (l + 1) as f64;
                let (a, b) = (self.a[i][l], self.b[i][l]);
                p += (a * s - b * c) / wl;
                v += a * c + b * s;
                acc += wl * (b * c - a * s);
            }
            q[i] = p;
            qd[i] = v;
            qdd[i] = acc;
        }
    }
}

/// `sin(ω l tₖ)` and `cos(ω l tₖ)` on a grid of times, tabulated once so that evaluating a
/// candidate trajectory costs multiplications only.
pub(crate) struct TrigTable {
    /// The harmonics H.
    pub(crate) harmonics: usize,
    /// `(sin, cos)` of sample k, harmonic l at `[k * H + l - 1]`.
    pub(crate) values: Vec<(f64, f64)>,
}

impl TrigTable {
    /// The table over `samples` equispaced phases of one period (phase `θₖ = 2π k / samples`).
    pub(crate) fn new(samples: usize, harmonics: usize) -> TrigTable {
        let mut values = Vec::with_capacity(samples * harmonics);
        for k in 0..samples {
            let theta = std::f64::consts::TAU * k as f64 / samples as f64;
            for l in 1..=harmonics {
                values.push((theta * l as f64).sin_cos());
            }
        }
        TrigTable { harmonics, values }
    }

    /// Number of samples.
    pub(crate) fn samples(&self) -> usize {
        self.values.len() / self.harmonics
    }

    /// The zero-mean position part, velocity and acceleration of one joint at sample `k`, for
    /// velocity coefficients `a`, `b` (length H) and frequency ω.
    pub(crate) fn joint(&self, k: usize, omega: f64, a: &[f64], b: &[f64]) -> (f64, f64, f64) {
        let row = &self.values[k * self.harmonics..(k + 1) * self.harmonics];
        let (mut p, mut v, mut acc) = (0.0, 0.0, 0.0);
        for (l, &(s, c)) in row.iter().enumerate() {
            let wl = omega * (l + 1) as f64;
            p += (a[l] * s - b[l] * c) / wl;
            v += a[l] * c + b[l] * s;
            acc += wl * (b[l] * c - a[l] * s);
        }
        (p, v, acc)
    }
}
