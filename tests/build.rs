//! 1. Generates `robots/planar_two_link.toml`, the point-mass UR5 fixtures (singular, and
//!    regular with armature) and the arms with mimic joints (`planar_mimic`, `mimic_slider`)
//!    into OUT_DIR through the downstream `Builder`
//!    flow (runtime `::symdyn_runtime`), so the tests can `include!` and call the compiled
//!    functions (`symdyn_tests::planar`).
//! 2. Writes `OUT_DIR/for_each_robot.rs`: a macro `for_each_robot!(m)` that expands to
//!    `m!(module, Type, DOF);` for every robot file in `generated/robots/`, so the typed
//!    tests (`Robot<N>` functions: bias, forward_dynamics, ...) cover new robots automatically.
//!    The tests assert that this list matches `symdyn_generated::ROBOTS`.

use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("run by cargo"));
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("run by cargo"));
    let result = symdyn_codegen::Builder::new()
        .runtime("::symdyn_runtime")
        .source_base(&manifest)
        .robot(manifest.join("robots/planar_two_link.toml"))
        .robot(manifest.join("robots/ur5_point_mass.toml"))
        .robot(manifest.join("robots/ur5_point_mass_armature.toml"))
        .robot(manifest.join("robots/mimic/planar_mimic.toml"))
        .robot(manifest.join("robots/mimic/mimic_slider.toml"))
        .generate();
    if let Err(e) = result {
        for line in e.to_string().lines() {
            println!("cargo::error={line}");
        }
        return;
    }

    let robots = manifest.join("../generated/robots");
    println!("cargo::rerun-if-changed={}", robots.display());
    let mut files: Vec<PathBuf> = std::fs::read_dir(&robots)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.retain(|p| p.extension().is_some_and(|x| x == "toml"));
    files.sort();
    let mut body = String::new();
    for f in &files {
        println!("cargo::rerun-if-changed={}", f.display());
        // A bad robot file fails symdyn-generated's own build; nothing to add here.
        if let Ok(m) = symdyn_codegen::model::load_robot_file(f) {
            body.push_str(&format!(
                "        $m!({}, {}, {});\n",
                m.name(),
                symdyn_codegen::emit::type_name(m.name()),
                m.dof()
            ));
        }
    }
    let text = format!(
        "/// `m!(module, Type, DOF)` for every robot in generated/robots/.\n\
         #[macro_export]\nmacro_rules! for_each_robot {{\n    ($m:ident) => {{\n{body}    }};\n}}\n\n\
         /// Number of robots `for_each_robot!` visits.\npub const FOR_EACH_ROBOT_COUNT: usize = {};\n",
        files.len()
    );
    let path = out.join("for_each_robot.rs");
    if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
        std::fs::write(&path, text).expect("write for_each_robot.rs");
    }
}
