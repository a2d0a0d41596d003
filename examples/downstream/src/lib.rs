//! An example downstream crate: `build.rs` calls `symdyn_codegen::Builder` on
//! `arms/scara.toml`, and this file includes the result. The arm is then available as
//! `scara::mass_matrix(&q)` etc., as `scara::Scara` implementing `symdyn_runtime::Robot<4>`,
//! and through the registry `ROBOTS`.

include!(concat!(env!("OUT_DIR"), "/robots.rs"));
