//! Compiles a robot file with the JIT and prints the compile time per function, then times the
//! mass matrix through the JIT and through the interpreter at the same random states.
//!
//! `cargo run --release -p symdyn-jit --example jit_compile -- generated/robots/baxter_left.toml`

use std::time::Instant;

use symdyn_codegen::dynamics::{GraphInputs, expand};
use symdyn_jit::{JitRobot, OptLevel, Options};
use symdyn_runtime::Function;

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "generated/robots/baxter_left.toml".into());
    let model = symdyn_model::load_robot_file(std::path::Path::new(&path)).expect("robot file");
    let t = Instant::now();
    let e = expand(&model);
    println!("expansion      {:8.1} ms", t.elapsed().as_secs_f64() * 1e3);
    for (label, opts) in [
        ("speed", Options::default()),
        (
            "none",
            Options {
                opt_level: OptLevel::None,
                ..Options::default()
            },
        ),
        (
            "speed, one part",
            Options {
                max_ops_per_part: usize::MAX,
                ..Options::default()
            },
        ),
        (
            "speed, 4000/part",
            Options {
                max_ops_per_part: 4000,
                ..Options::default()
            },
        ),
    ] {
        let t = Instant::now();
        let jit = JitRobot::with_options(&e, "robot", &opts).expect("compiles");
        let wall = t.elapsed();
        println!(
            "JIT ({label}): {:.1} ms wall for {} functions (linking {:.2} ms)",
            wall.as_secs_f64() * 1e3,
            jit.jit().len(),
            jit.jit().finalize_time().as_secs_f64() * 1e3
        );
        if label == "speed" {
            for (f, j) in jit.functions() {
                println!(
                    "  {:<30} {:>7} ops {:>3} parts {:>8.2} ms",
                    f.name(),
                    j.ops(),
                    j.parts(),
                    j.compile_time().as_secs_f64() * 1e3
                );
            }
        }
        let n = e.n;
        let mut rng = 0x1234_5678_9abc_def0u64;
        let mut next = move || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64 * 3.0 - 1.5
        };
        let states: Vec<Vec<f64>> = (0..16)
            .map(|_| (0..4 * n).map(|_| next()).collect())
            .collect();
        let m = jit.function(Function::MassMatrix).expect("M");
        let mut out = vec![0.0; n * n];
        let reps = 20_000;
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let t = Instant::now();
            for _ in 0..reps / 16 {
                for s in &states {
                    m.call(std::hint::black_box(s), &mut out).expect("lengths");
                    std::hint::black_box(&out);
                }
            }
            best = best.min(t.elapsed().as_secs_f64() * 1e9 / (reps / 16 * 16) as f64);
        }
        println!("  M per state (JIT, flat call): {best:.1} ns");
    }
    let roots = e.m.clone();
    let n = e.n;
    let q: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
    let reps = 200;
    let t = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(
            e.evaluate(
                &roots,
                &GraphInputs {
                    q: &q,
                    ..Default::default()
                },
            )
            .ok(),
        );
    }
    println!(
        "M per state (interpreter): {:.1} ns",
        t.elapsed().as_secs_f64() * 1e9 / reps as f64
    );
}
