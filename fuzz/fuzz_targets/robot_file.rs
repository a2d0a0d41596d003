//! Robot-file text → parse, validate, expand, generate: an error, or a model whose generated
//! code and interpreted dynamics are finite; never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let dir = std::env::temp_dir();
    let Ok(model) = symdyn_model::parse_robot_str("fuzz.toml", &dir, text) else {
        return;
    };
    let opts = symdyn_codegen::emit::EmitOptions::default();
    if symdyn_codegen::generate(&model, &opts).is_err() {
        return;
    }
    // A generated model's dynamics are finite at the zero state and a generic one.
    let e = symdyn_codegen::dynamics::expand(&model);
    let n = model.dof();
    for x in [0.0, 0.7] {
        let inputs: Vec<f64> = (0..3 * n).map(|i| x * (1.0 + i as f64 * 0.1)).collect();
        for (name, roots) in [("M", &e.m), ("G", &e.g), ("Minv", &e.minv)] {
            let v = e.graph.eval(roots, &inputs);
            assert!(
                v.iter().all(|x| x.is_finite()),
                "{name} not finite for a model that generated: {v:?}"
            );
        }
    }
});
