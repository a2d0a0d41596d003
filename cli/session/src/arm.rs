//! Running generic controller code on an arm chosen at run time: Baxter through its own
//! generated type (the fast path), any other compiled-in arm through the registry and any robot
//! file through the JIT, both as an [`crate::Erased`] at the arm's joint count.

use std::sync::Arc;

use crate::{Error, Evaluator, select};

/// The most joints the controller commands drive (every joint count from 1 up is compiled, one
/// instantiation of the controller each).
pub const MAX_CONTROLLED_JOINTS: usize = 10;

/// The arm `arg` names (a compiled-in robot or a robot file) on its fastest backend: the
/// compiled code, else the JIT (the interpreter where the JIT does not run).
pub fn controlled_arm(arg: &str) -> Result<Arc<Evaluator>, Error> {
    Ok(Arc::new(Evaluator::of(select(arg)?, false)?))
}

/// The error of an arm whose joint count the controller commands are not compiled for.
pub fn unsupported_joint_count(name: &str, n: usize) -> Error {
    Error::Usage(format!(
        "robot `{name}` has {n} joints; the controller commands drive arms of 1 to \
         {MAX_CONTROLLED_JOINTS} joints"
    ))
}

/// Runs `$body` with `$r` bound to `Erased::<N>` over the evaluator `$ev` for each joint count
/// listed (an internal step of [`with_any_arm!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __with_joint_count {
    ($ev:expr, |$r:ident| $body:expr; $($n:literal)*) => {{
        let ev: ::std::sync::Arc<$crate::Evaluator> = $ev;
        match ev.dof {
            $($n => match $crate::Erased::<$n>::new(ev) {
                Ok(arm) => {
                    let $r = &arm;
                    $body
                }
                Err(e) => Err(e.into()),
            },)*
            n => Err($crate::unsupported_joint_count(ev.name, n).into()),
        }
    }};
}

/// Runs `$body` (an expression returning `Result<T, E>` with `E: From<symdyn_session::Error>`)
/// with `$r` bound to the arm `$name` names: a compiled-in robot or a robot file, of 1 to
/// [`MAX_CONTROLLED_JOINTS`] joints.
#[macro_export]
macro_rules! with_any_arm {
    ($name:expr, |$r:ident| $body:expr) => {{
        let name: &str = $name;
        if name == "baxter_left" {
            let $r = &$crate::__generated::baxter_left::BaxterLeft;
            $body
        } else {
            match $crate::controlled_arm(name) {
                Err(e) => Err(e.into()),
                Ok(ev) => $crate::__with_joint_count!(ev, |$r| $body; 1 2 3 4 5 6 7 8 9 10),
            }
        }
    }};
}

/// Runs `$body` with `$r` bound to the named 7-joint arm (the paper's studies), a compiled-in
/// robot or a robot file.
#[macro_export]
macro_rules! with_arm {
    ($name:expr, |$r:ident| $body:expr) => {{
        let name: &str = $name;
        if name == "baxter_left" {
            let $r = &$crate::__generated::baxter_left::BaxterLeft;
            $body
        } else {
            match $crate::controlled_arm(name) {
                Err(e) => Err(e.into()),
                Ok(ev) => $crate::__with_joint_count!(ev, |$r| $body; 7),
            }
        }
    }};
}
