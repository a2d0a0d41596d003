//! Generation cost of synthetic serial chains with n = 2 … 12 joints.
//!
//! `cargo run --release -p symdyn-codegen --example scaling [-- OUT_DIR]` prints op counts and
//! generation times; with OUT_DIR it also writes each chain as a robot file there (for
//! `scripts/scaling.sh`, which measures `cargo build --release` of the generated code).

use std::fmt::Write as _;
use std::time::Instant;

use symdyn_codegen::emit::EmitOptions;
use symdyn_model::parse_robot_str;

/// A robot file for an n-joint chain: twists alternate ±π/2 like an anthropomorphic arm,
/// with every fourth joint prismatic-free revolute, and link figures that vary with i so
/// nothing cancels by accident.
fn chain(n: usize) -> String {
    let mut s =
        format!("name = \"chain{n}\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n");
    for i in 0..n {
        let f = i as f64;
        let alpha = if i % 2 == 0 {
            -std::f64::consts::FRAC_PI_2
        } else {
            std::f64::consts::FRAC_PI_2
        };
        let m = 3.0 - 0.15 * f;
        let _ = write!(
            s,
            "\n[[link]]\njoint = \"j{i}\"\ntype = \"revolute\"\na = {a}\nd = {d}\nalpha = {alpha}\ntheta_offset = 0.0\n\
             mass = {m}\ncom = [{cx}, {cy}, {cz}]\n\
             inertia = [[{ix}, 0.001, 0.0005], [0.001, {iy}, 0.0007], [0.0005, 0.0007, {iz}]]\n\
             limits = {{ position = [-2.5, 2.5], velocity = 2.0, effort = 50.0 }}\n",
            a = 0.05 + 0.01 * f,
            d = if i % 2 == 0 { 0.2 + 0.01 * f } else { 0.0 },
            cx = 0.01 * (f + 1.0),
            cy = -0.02 + 0.003 * f,
            cz = 0.05 - 0.004 * f,
            ix = 0.03 - 0.001 * f,
            iy = 0.028 - 0.001 * f,
            iz = 0.02 - 0.0005 * f,
        );
    }
    s
}

fn main() {
    let out = std::env::args().nth(1);
    println!(
        "| n | M mul/add | C mul/add | G mul/add | M⁻¹ mul/add | all ops | graph nodes | generate (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for n in 2..=12 {
        let text = chain(n);
        if let Some(dir) = &out {
            std::fs::create_dir_all(dir).expect("create output folder");
            std::fs::write(format!("{dir}/chain{n}.toml"), &text).expect("write robot file");
        }
        let t = Instant::now();
        let model = parse_robot_str(&format!("chain{n}"), ".".as_ref(), &text)
            .expect("synthetic chain is valid");
        let g = symdyn_codegen::generate(&model, &EmitOptions::default()).expect("generates");
        let secs = t.elapsed().as_secs_f64();
        let ops = |f: &str| g.stats.ops(f).expect("function exists");
        let (m, c, gr, mi, all) = (
            ops("mass_matrix"),
            ops("coriolis_matrix"),
            ops("gravity"),
            ops("mass_matrix_inverse"),
            ops("dynamics"),
        );
        println!(
            "| {n} | {}/{} | {}/{} | {}/{} | {}/{} | {} | {} | {secs:.3} |",
            m.mul,
            m.add,
            c.mul,
            c.add,
            gr.mul,
            gr.add,
            mi.mul,
            mi.add,
            all.total(),
            g.stats.graph_nodes
        );
    }
}
