#!/usr/bin/env bash
# Scaling of symdyn with chain length: op counts and generation time (from the `scaling`
# example) and `cargo build --release` time of the generated code for n = 2 … 12, each
# chain compiled alone in a throwaway crate under target/scaling (after one warm-up build
# of the dependencies, so that the time is the generated code's).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work="$root/target/scaling"
mkdir -p "$work/robots"
cargo run -q --release -p symdyn-codegen --example scaling -- "$work/robots"
crate="$work/crate"
mkdir -p "$crate/src"
cat > "$crate/Cargo.toml" <<TOML
[package]
name = "symdyn-scaling-probe"
version = "0.0.0"
edition = "2024"
publish = false
[workspace]
[dependencies]
symdyn-runtime = { path = "$root/generated/runtime", features = ["std"] }
[build-dependencies]
symdyn-codegen = { path = "$root/codegen" }
[profile.release.package.symdyn-codegen]
opt-level = 3
TOML
cat > "$crate/build.rs" <<'RS'
fn main() {
    let robot = std::env::var("SYMDYN_ROBOT").expect("SYMDYN_ROBOT");
    println!("cargo::rerun-if-env-changed=SYMDYN_ROBOT");
    if let Err(e) = symdyn_codegen::Builder::new().robot(&robot).generate() {
        println!("cargo::error={e}");
    }
}
RS
echo 'include!(concat!(env!("OUT_DIR"), "/robots.rs"));' > "$crate/src/lib.rs"
export CARGO_TARGET_DIR="$work/target"
# Warm up (dependencies, build script) on a chain the loop rebuilds anyway.
SYMDYN_ROBOT="$work/robots/chain12.toml" cargo build -q --release --manifest-path "$crate/Cargo.toml"
echo
echo "| n | cargo build --release of the generated code (s) |"
echo "|---|---|"
for n in $(seq 2 12); do
  start=$(date +%s.%N)
  SYMDYN_ROBOT="$work/robots/chain$n.toml" cargo build -q --release --manifest-path "$crate/Cargo.toml"
  end=$(date +%s.%N)
  printf '| %d | %s |\n' "$n" "$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')"
done
