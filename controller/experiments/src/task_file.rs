//! Task files: a desired joint trajectory as TOML `[[waypoint]]` tables.
//!
//! ```toml
//! [[waypoint]]
//! t = 0.0                      # s; the first waypoint is at t = 0, times strictly increase
//! q = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]   # rad, one per joint
//! [[waypoint]]
//! t = 2.0
//! q = [0.4, -0.1, 0.2, -1.8, 0.1, 1.9, 0.6]
//! qd = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]    # optional (rad/s), default zero
//! qdd = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]   # optional (rad/s²), default zero
//! ```
//!
//! Quintic segments join the waypoints with the given (default zero) velocity and acceleration
//! at each. Every error names the file, the waypoint (1-based) and the field; the trajectory is
//! checked against the robot's joint position and velocity limits before it is returned.

use std::path::Path;

use serde::Deserialize;
use symdyn_controller::{ControlError, QuinticTrajectory};
use symdyn_runtime::JointLimits;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    #[serde(default)]
    waypoint: Vec<Waypoint>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Waypoint {
    t: f64,
    q: Vec<f64>,
    qd: Option<Vec<f64>>,
    qdd: Option<Vec<f64>>,
}

/// Where in a task file an error is.
struct At<'a> {
    file: &'a str,
}

impl At<'_> {
    fn err(&self, waypoint: usize, field: &str, msg: impl std::fmt::Display) -> ControlError {
        ControlError::InvalidTrajectory(format!(
            "{}: waypoint {waypoint}: `{field}`: {msg}",
            self.file
        ))
    }
}

/// Reads and checks the task file at `path` for an arm with joint `names` and `limits`.
pub fn load_task<const N: usize>(
    path: &Path,
    names: &'static [&'static str; N],
    limits: &[JointLimits; N],
) -> Result<QuinticTrajectory<N>, ControlError> {
    let file = path.display().to_string();
    let text =
        read_capped(path).map_err(|e| ControlError::InvalidTrajectory(format!("{file}: {e}")))?;
    parse_task(&file, &text, names, limits)
}

/// The largest task file read (4 MiB, about 40 000 waypoints of a 7-joint arm; parsing takes
/// about 40 bytes of memory per byte of TOML, 160 MB at the cap): a device or
/// an endless pipe (`--trajectory /dev/zero`) is refused after this many bytes instead of
/// filling memory.
pub const MAX_TASK_FILE_BYTES: u64 = 4 << 20;

/// The file's text, read once and at most [`MAX_TASK_FILE_BYTES`] + 1 bytes of it, so that the
/// cap is checked before anything larger is held.
fn read_capped(path: &Path) -> Result<String, String> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    file.take(MAX_TASK_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > MAX_TASK_FILE_BYTES {
        return Err(format!(
            "larger than the limit of {MAX_TASK_FILE_BYTES} bytes for task files"
        ));
    }
    String::from_utf8(bytes).map_err(|e| format!("not UTF-8 text: {e}"))
}

/// Parses and checks a task file's `text` (`file` names it in errors).
pub fn parse_task<const N: usize>(
    file: &str,
    text: &str,
    names: &'static [&'static str; N],
    limits: &[JointLimits; N],
) -> Result<QuinticTrajectory<N>, ControlError> {
    let at = At { file };
    let task: TaskFile = toml::from_str(text)
        .map_err(|e| ControlError::InvalidTrajectory(format!("{file}: {e}")))?;
    if task.waypoint.len() < 2 {
        return Err(ControlError::InvalidTrajectory(format!(
            "{file}: `waypoint`: need at least two [[waypoint]] tables, found {}",
            task.waypoint.len()
        )));
    }
    let (mut times, mut q, mut qd, mut qdd) = (vec![], vec![], vec![], vec![]);
    for (k, w) in task.waypoint.iter().enumerate() {
        let n = k + 1;
        if !w.t.is_finite() {
            return Err(at.err(n, "t", format!("{:?} is not a finite time", w.t)));
        }
        if k == 0 && w.t != 0.0 {
            return Err(at.err(
                n,
                "t",
                format!("the first waypoint must be at t = 0, not {:?}", w.t),
            ));
        }
        if let Some(&prev) = times.last()
            && w.t <= prev
        {
            return Err(at.err(
                n,
                "t",
                format!(
                    "{:?} s is not after the previous waypoint's {prev:?} s",
                    w.t
                ),
            ));
        }
        times.push(w.t);
        q.push(vector(&at, n, "q", Some(&w.q), names)?);
        qd.push(vector(&at, n, "qd", w.qd.as_deref(), names)?);
        qdd.push(vector(&at, n, "qdd", w.qdd.as_deref(), names)?);
        check_waypoint(&at, n, &q[k], &qd[k], names, limits)?;
    }
    let traj = QuinticTrajectory::with_derivatives(times, q, qd, qdd)?;
    traj.validate(names, limits)
        .map_err(|e| ControlError::InvalidTrajectory(format!("{file}: between waypoints: {e}")))?;
    Ok(traj)
}

fn vector<const N: usize>(
    at: &At<'_>,
    n: usize,
    field: &str,
    v: Option<&[f64]>,
    names: &[&str; N],
) -> Result<[f64; N], ControlError> {
    let Some(v) = v else {
        return Ok([0.0; N]);
    };
    let arr: [f64; N] = v.try_into().map_err(|_| {
        at.err(
            n,
            field,
            format!("has {} values; the arm has {N} joints", v.len()),
        )
    })?;
    if let Some(j) = (0..N).find(|&j| !arr[j].is_finite()) {
        return Err(at.err(
            n,
            field,
            format!("joint {} ({}) is {:?}, not finite", j + 1, names[j], arr[j]),
        ));
    }
    Ok(arr)
}

fn check_waypoint<const N: usize>(
    at: &At<'_>,
    n: usize,
    q: &[f64; N],
    qd: &[f64; N],
    names: &[&str; N],
    limits: &[JointLimits; N],
) -> Result<(), ControlError> {
    for j in 0..N {
        let l = &limits[j];
        if !(q[j] >= l.lower && q[j] <= l.upper) {
            return Err(at.err(
                n,
                "q",
                format!(
                    "joint {} ({}) = {:?} rad is outside its position limits [{:?}, {:?}]",
                    j + 1,
                    names[j],
                    q[j],
                    l.lower,
                    l.upper
                ),
            ));
        }
        if qd[j].abs() > l.velocity {
            return Err(at.err(
                n,
                "qd",
                format!(
                    "joint {} ({}) = {:?} rad/s exceeds its velocity limit {:?}",
                    j + 1,
                    names[j],
                    qd[j],
                    l.velocity
                ),
            ));
        }
    }
    Ok(())
}

/// Refuses a robot without the limits the controller needs (finite position range, velocity
/// and effort for every joint), naming the joint and the missing limit.
pub fn require_limits<const N: usize>(
    robot: &str,
    names: &[&str; N],
    limits: &[JointLimits; N],
) -> Result<(), ControlError> {
    for j in 0..N {
        let l = &limits[j];
        let missing = if !(l.lower.is_finite() && l.upper.is_finite()) {
            Some("position")
        } else if !l.velocity.is_finite() {
            Some("velocity")
        } else if !l.effort.is_finite() {
            Some("effort")
        } else {
            None
        };
        if let Some(m) = missing {
            return Err(ControlError::InvalidConfig(format!(
                "robot `{robot}`: joint {} ({}) has no {m} limit; the controller needs finite \
                 position, velocity and effort limits",
                j + 1,
                names[j]
            )));
        }
    }
    Ok(())
}
