//! States-file bytes → the streaming reader of `symdyn eval`: an error naming the file, or
//! states whose every entry is a finite number of the robot's length; never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use symdyn_session::states::{Item, stream_states};

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("symdyn-fuzz-states-{}.json", std::process::id()));
    if std::fs::write(&path, data).is_err() {
        return;
    }
    let n = 1 + data.first().map_or(0, |b| (b % 7) as usize);
    let mut count = 0usize;
    let result = stream_states(&path, n, &mut |item| {
        if let Item::State(i, s, _) = item {
            assert_eq!(i, count, "states out of order");
            count += 1;
            for v in [&s.q, &s.qd, &s.qdd] {
                assert_eq!(v.len(), n);
                assert!(v.iter().all(|x| x.is_finite()), "a non-finite state was accepted");
            }
        }
        Ok(())
    });
    if let Err(e) = result {
        assert!(!e.to_string().is_empty());
    }
});
