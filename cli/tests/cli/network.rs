//! The link to the robot on the command line (issue #22, items 2 and 4): `--network-delay`,
//! `--delay-jitter`, `--packet-loss`, `--measurement-delay` and `--command-rate-limit` reach
//! the run and its summary, and bad values are usage errors with nothing written.

use crate::common::*;

#[test]
fn bad_link_flags_are_errors_and_write_nothing() {
    simulate_refuses_and_writes_nothing(
        "link-flags",
        &[
            (&["--delay-jitter", "-0.01"][..], "--delay-jitter"),
            (&["--delay-jitter", "nan"], "--delay-jitter"),
            (&["--delay-jitter", "0.11"], "exceeds the input delay"),
            (
                &["--network-delay", "0.05", "--delay-jitter", "0.06"],
                "largest network delay",
            ),
            (&["--network-delay", "-1"], "--network-delay"),
            (&["--packet-loss", "1"], "--packet-loss"),
            (&["--packet-loss", "-0.1"], "--packet-loss"),
            (&["--packet-loss", "nan"], "--packet-loss"),
            (&["--measurement-delay", "0.015"], "whole number of samples"),
            (&["--measurement-delay", "-0.01"], "--measurement-delay"),
            (&["--measurement-delay", "inf"], "--measurement-delay"),
            (&["--command-rate-limit", "0"], "--command-rate-limit"),
            (&["--command-rate-limit", "-5"], "--command-rate-limit"),
            (&["--command-rate-limit", "nan"], "--command-rate-limit"),
        ],
    );
}

#[test]
fn the_summary_reports_the_link_settings() {
    let o = symdyn(&[
        "simulate",
        "--delay",
        "0.1",
        "--duration",
        "0.5",
        "--network-delay",
        "0.02",
        "--delay-jitter",
        "0.05",
        "--packet-loss",
        "0.05",
        "--seed",
        "4",
        "--measurement-delay",
        "0.03",
        "--command-rate-limit",
        "1000",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let p = &v["plant"];
    assert_eq!(
        p["network"],
        serde_json::json!({"min_delay": 0.02, "jitter": 0.05, "loss": 0.05, "seed": 4}),
        "{p}"
    );
    assert_eq!(p["measurement_delay"], 0.03);
    assert_eq!(p["command_rate_limit"], 1000.0);
    // --delay is the input delay; the controller compensates it and the measurement delay.
    assert_eq!(p["plant_delay"], 0.1);
    let total = v["summary"]["delay"].as_f64().unwrap();
    assert!((total - 0.13).abs() < 1e-12, "{total}");
    // Without the flags: no network, no measurement delay, no limit.
    let o = symdyn(&["simulate", "--delay", "0.1", "--duration", "0.3"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let p = &v["plant"];
    assert!(
        p["network"].is_null() && p["command_rate_limit"].is_null(),
        "{p}"
    );
    assert_eq!(p["measurement_delay"], 0.0);
}
