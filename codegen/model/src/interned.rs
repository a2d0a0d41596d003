//! Values the runtime's traits hand out as `&'static` (a robot's name, its joint names and
//! limits) for robots made at run time from a robot file. Each distinct value is leaked once and
//! kept in a registry: a process that opens the same robot a thousand times (a Python session, a
//! fuzzer) holds one copy, and every copy stays reachable, so nothing is lost track of. The
//! session's run-time robots and the controller's `NumericRobot` share it.

use std::any::Any;
use std::sync::Mutex;

/// Every value handed out, at most one per distinct value of each type.
static VALUES: Mutex<Vec<&'static (dyn Any + Send + Sync)>> = Mutex::new(Vec::new());

/// `value` with a `'static` lifetime: the registered copy if an equal one exists, else `value`,
/// registered.
pub fn interned<T: Any + Send + Sync + PartialEq>(value: T) -> &'static T {
    // A panic elsewhere while the lock was held leaves the list itself intact.
    let mut values = VALUES.lock().unwrap_or_else(|e| e.into_inner());
    let existing = values
        .iter()
        .find_map(|v| v.downcast_ref::<T>().filter(|v| **v == value));
    if let Some(v) = existing {
        return v;
    }
    let v: &'static T = Box::leak(Box::new(value));
    values.push(v);
    v
}

/// A string with a `'static` lifetime ([`interned`]).
pub fn interned_str(s: &str) -> &'static str {
    interned(s.to_string()).as_str()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_values_share_one_copy_and_different_ones_do_not() {
        let a = interned_str("interned_test_arm");
        let b = interned_str(&String::from("interned_test_arm"));
        assert!(std::ptr::eq(a, b));
        assert!(!std::ptr::eq(a, interned_str("interned_test_arm_2")));
        let x = interned([1.0_f64, 2.0]);
        assert!(std::ptr::eq(x, interned([1.0_f64, 2.0])));
        assert!(!std::ptr::eq(x, interned([1.0_f64, 3.0])));
        // The same bits under another type are another value.
        assert_eq!(*interned([1.0_f32, 2.0]), [1.0_f32, 2.0]);
    }
}
