//! Generation time of robot files, expansion and emission apart, the minimum of several runs.
//!
//! `cargo run --release -p symdyn-codegen --example gen_time -- [--reps R] [--batch]
//! [--out DIR] ROBOT.toml…` prints, per robot, the smallest expansion and emission times of R
//! runs (3 by default) of [`symdyn_codegen::generate`] with the options of `symdyn stats`
//! (`--batch`: with the batched lanes too, as `generated/build.rs` asks for Baxter and the UR5;
//! `--embed`: through `generate_loaded`, which embeds the input files as `Builder` does, so
//! that `tests/golden/planar_two_link.rs` can be compared from `tests/`).
//! With `--out` it writes each robot's generated code to `DIR/<robot>.rs`, so that two builds
//! of the generator can be compared byte for byte.

use std::path::PathBuf;
use std::time::Duration;

use symdyn_codegen::emit::EmitOptions;

fn main() {
    let mut reps = 3;
    let mut batch = false;
    let mut embed = false;
    let mut out: Option<PathBuf> = None;
    let mut robots = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--reps" => reps = args.next().and_then(|r| r.parse().ok()).expect("--reps R"),
            "--batch" => batch = true,
            "--embed" => embed = true,
            "--out" => out = Some(args.next().expect("--out DIR").into()),
            _ => robots.push(PathBuf::from(a)),
        }
    }
    println!("| robot | n | graph nodes | expand (s) | emit (s) | total (s) |");
    println!("|---|---|---|---|---|---|");
    for path in &robots {
        let model = symdyn_codegen::model::load_robot_file(path).expect("robot file loads");
        let opts = EmitOptions {
            source: path.display().to_string(),
            batch,
            ..EmitOptions::default()
        };
        let (mut expand, mut emit) = (Duration::MAX, Duration::MAX);
        let mut last = None;
        for _ in 0..reps {
            let g = if embed {
                symdyn_codegen::generate_loaded(&model, path, &opts)
            } else {
                symdyn_codegen::generate(&model, &opts)
            };
            let g = g.expect("generates");
            expand = expand.min(g.stats.expand_time);
            emit = emit.min(g.stats.emit_time);
            last = Some(g);
        }
        let g = last.expect("at least one run");
        println!(
            "| {} | {} | {} | {:.3} | {:.3} | {:.3} |",
            g.module,
            g.stats.dof,
            g.stats.graph_nodes,
            expand.as_secs_f64(),
            emit.as_secs_f64(),
            (expand + emit).as_secs_f64()
        );
        if let Some(dir) = &out {
            std::fs::create_dir_all(dir).expect("create output folder");
            std::fs::write(dir.join(format!("{}.rs", g.module)), &g.code).expect("write code");
        }
    }
}
