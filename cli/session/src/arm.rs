//! Running generic controller code on an arm chosen by name at run time: Baxter through its own
//! generated type (the fast path), any other compiled-in arm through the registry
//! ([`crate::Erased`]) at its joint count.

/// Runs `$body` (an expression returning `Result<T, E>` with `E: From<symdyn_session::Error>`)
/// with `$r` bound to the named compiled-in arm of 6 or 7 joints.
#[macro_export]
macro_rules! with_any_arm {
    ($name:expr, |$r:ident| $body:expr) => {{
        let name: &str = $name;
        if name == "baxter_left" {
            let $r = &$crate::__generated::baxter_left::BaxterLeft;
            $body
        } else {
            match $crate::__generated::robot(name) {
                None => Err($crate::Error::UnknownRobot(name.to_string()).into()),
                Some(any) => match any.dof() {
                    6 => match $crate::Erased::<6>::new(any) {
                        Ok(arm) => {
                            let $r = &arm;
                            $body
                        }
                        Err(e) => Err(e.into()),
                    },
                    7 => match $crate::Erased::<7>::new(any) {
                        Ok(arm) => {
                            let $r = &arm;
                            $body
                        }
                        Err(e) => Err(e.into()),
                    },
                    n => Err($crate::Error::Usage(format!(
                        "robot `{name}` has {n} joints; the controller commands drive 6- and 7-joint arms"
                    ))
                    .into()),
                },
            }
        }
    }};
}

/// Runs `$body` with `$r` bound to the named compiled-in 7-joint arm (the paper's studies).
#[macro_export]
macro_rules! with_arm {
    ($name:expr, |$r:ident| $body:expr) => {{
        let name: &str = $name;
        if name == "baxter_left" {
            let $r = &$crate::__generated::baxter_left::BaxterLeft;
            $body
        } else {
            match $crate::__generated::robot(name) {
                None => Err($crate::Error::UnknownRobot(name.to_string()).into()),
                Some(any) => match $crate::Erased::<7>::new(any) {
                    Err(e) => Err(e.into()),
                    Ok(arm) => {
                        let $r = &arm;
                        $body
                    }
                },
            }
        }
    }};
}
