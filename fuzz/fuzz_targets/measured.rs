//! Sample-file bytes (JSON or CSV) → the readers of `symdyn identify`: an error naming the
//! file, or at least one sample whose every field is n finite numbers; never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use symdyn_session::measured::read_samples;

fuzz_target!(|data: &[u8]| {
    // The first byte picks the extension (JSON, CSV, or none: sniffed) and the joint count.
    let ext = ["json", "csv", "txt"][data.first().map_or(0, |b| (b % 3) as usize)];
    let path = std::env::temp_dir().join(format!("symdyn-fuzz-measured-{}.{ext}", std::process::id()));
    if std::fs::write(&path, data).is_err() {
        return;
    }
    let n = 1 + data.first().map_or(0, |b| (b / 3 % 7) as usize);
    match read_samples(&path, n) {
        Ok(samples) => {
            assert!(!samples.is_empty());
            for s in &samples {
                for v in [&s.q, &s.qd, &s.qdd, &s.tau] {
                    assert_eq!(v.len(), n);
                    assert!(v.iter().all(|x| x.is_finite()), "a non-finite sample was accepted");
                }
            }
        }
        Err(e) => assert!(e.to_string().contains("symdyn-fuzz-measured")),
    }
});
