//! The error monitor's parts: the accumulated corrections, the back-off, and their constants.

/// How far (`|δq| + Ts |δq̇|`, max norm, summed) the trajectory may move at a step's start
/// before that step's Jacobian is recomputed at the moved state: 1e-3. A Jacobian taken where
/// the trajectory no longer is leaves an error first order in the correction it propagates;
/// this bounds it to about 1e-3 of the correction (the Jacobian's relative change over 1e-3
/// rad on an arm).
pub const JACOBIAN_DRIFT: f64 = 1e-3;

/// At most this many drifted Jacobians are retaken per step (the oldest first): 2. Under a
/// steady mismatch every Jacobian drifts; retaking them all would cost more than the full
/// re-simulation, and the error they leave is the monitor's to catch.
pub const MAX_RETAKES: usize = 2;

/// A step whose correction is more than this many times the largest correction of the
/// steps the last measurement followed is not extrapolated from that measurement (its estimate
/// is then the corrections' sum, so unless they are within the tolerance it runs the full
/// re-simulation): 2.
pub const JUMP: f64 = 2.0;

/// The corrections accumulated over steps: each step's largest correction along the window
/// (`|δq| + Ts |δq̇|`, max norm), summed, squared and summed, and the largest.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Accumulated {
    pub(super) sum: f64,
    pub(super) squares: f64,
    pub(super) peak: f64,
}

impl Accumulated {
    pub(super) fn add(&mut self, x: f64) {
        self.sum += x;
        self.squares += x * x;
        self.peak = self.peak.max(x);
    }
}

/// After this many consecutive steps whose estimate asked for the full re-simulation, the
/// incremental update is suspended (it only added its cost): 4.
pub const BACKOFF_AFTER: usize = 4;

/// The first suspension lasts this many steps, each next one twice as long up to
/// [`MAX_SUSPENSION`], until [`BACKOFF_AFTER`] consecutive steps are accepted again: 8.
pub const FIRST_SUSPENSION: usize = 8;

/// The longest suspension (steps): 64. Resuming costs a full re-simulation and the whole
/// window's Jacobians (about five full re-simulations on Baxter), so this bounds what probing
/// a plant that stays mismatched adds to the re-simulation to a few percent.
pub const MAX_SUSPENSION: usize = 64;

/// When the incremental update keeps failing its estimate, it is suspended for a while: the
/// steps are then the plain re-simulation, and resuming starts afresh.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Backoff {
    /// Consecutive steps refused (or accepted, counting towards the reset).
    refused_in_a_row: usize,
    accepted_in_a_row: usize,
    /// Steps left in the current suspension.
    pub(super) suspended: usize,
    /// The next suspension's length.
    next: usize,
}

impl Default for Backoff {
    fn default() -> Self {
        Self {
            refused_in_a_row: 0,
            accepted_in_a_row: 0,
            suspended: 0,
            next: FIRST_SUSPENSION,
        }
    }
}

impl Backoff {
    pub(super) fn accepted(&mut self) {
        self.refused_in_a_row = 0;
        self.accepted_in_a_row += 1;
        if self.accepted_in_a_row >= BACKOFF_AFTER {
            self.next = FIRST_SUSPENSION;
        }
    }

    /// Counts a refused step; true when that starts a suspension.
    pub(super) fn refused(&mut self) -> bool {
        self.accepted_in_a_row = 0;
        self.refused_in_a_row += 1;
        if self.refused_in_a_row < BACKOFF_AFTER {
            return false;
        }
        self.refused_in_a_row = 0;
        self.suspended = self.next;
        self.next = (2 * self.next).min(MAX_SUSPENSION);
        true
    }
}

/// Measured errors below this (rad) count as this in the estimate: 1e-12, the rounding of a
/// re-simulation's joint angles, which does not grow with the correction.
pub const ROUNDING: f64 = 1e-12;
