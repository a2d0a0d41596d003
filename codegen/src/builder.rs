//! A prost-build style builder for `build.rs` scripts.

use std::path::{Path, PathBuf};

use crate::emit::EmitOptions;
use crate::generate::{GenerateError, Generated, generate_file};

/// Why a build-script generation failed.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// A robot file was rejected or could not be generated.
    #[error(transparent)]
    Generate(#[from] GenerateError),
    /// The output directory is unknown (`OUT_DIR` unset and no `out_dir` given).
    #[error("no output directory: set `out_dir` or run from a build script (OUT_DIR)")]
    NoOutDir,
    /// A robot folder could not be listed.
    #[error("{}: cannot list robot files: {source}", dir.display())]
    ListDir {
        /// The folder.
        dir: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Two robot files define the same robot name.
    #[error("{first} and {second} both define robot `{name}`")]
    DuplicateRobot {
        /// The robot name.
        name: String,
        /// One file.
        first: String,
        /// The other.
        second: String,
    },
    /// An output file could not be written.
    #[error("{}: cannot write: {source}", file.display())]
    Write {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// Generates dynamics modules for robot files into a directory (by default `OUT_DIR`).
///
/// ```no_run
/// // build.rs
/// fn main() -> Result<(), Box<dyn std::error::Error>> {
///     symdyn_codegen::Builder::new().robot("arms/my_arm.toml").generate()?;
///     Ok(())
/// }
/// // src/lib.rs: include!(concat!(env!("OUT_DIR"), "/robots.rs"));
/// // then my_arm::mass_matrix(&q), my_arm::MyArm as symdyn_runtime::Robot<N>, ROBOTS, ...
/// ```
///
/// Every robot becomes `<out>/<name>.rs`; `<out>/robots.rs` declares `pub mod <name>` for each
/// and a registry `ROBOTS: &[&dyn AnyRobot]`. All files are generated in memory first, so a bad
/// robot file leaves nothing half-written.
#[derive(Debug, Clone, Default)]
pub struct Builder {
    robots: Vec<PathBuf>,
    out_dir: Option<PathBuf>,
    runtime: Option<String>,
    max_ops: Option<usize>,
    cargo_directives: bool,
    source_base: Option<PathBuf>,
    batched: Vec<String>,
    generic: Option<bool>,
}

impl Builder {
    /// A builder with no robots, writing to `OUT_DIR`, printing cargo `rerun-if-changed` lines.
    pub fn new() -> Builder {
        Builder {
            cargo_directives: true,
            ..Builder::default()
        }
    }

    /// Adds a robot file.
    pub fn robot(mut self, path: impl AsRef<Path>) -> Builder {
        self.robots.push(path.as_ref().to_path_buf());
        self
    }

    /// Adds every `*.toml` file in a folder (sorted by name).
    pub fn robot_dir(mut self, dir: impl AsRef<Path>) -> Result<Builder, BuildError> {
        let dir = dir.as_ref();
        let list = std::fs::read_dir(dir).map_err(|source| BuildError::ListDir {
            dir: dir.to_path_buf(),
            source,
        })?;
        let mut files: Vec<PathBuf> = list
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        self.robots.extend(files);
        if self.cargo_directives {
            println!("cargo::rerun-if-changed={}", dir.display());
        }
        Ok(self)
    }

    /// Writes into `dir` instead of `OUT_DIR`.
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Builder {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// Path of the runtime crate in generated code (default `::symdyn_runtime`).
    pub fn runtime(mut self, path: &str) -> Builder {
        self.runtime = Some(path.to_string());
        self
    }

    /// Largest number of operations per emitted function (default 1500).
    pub fn max_ops_per_function(mut self, ops: usize) -> Builder {
        self.max_ops = Some(ops);
        self
    }

    /// Whether to print `cargo::rerun-if-changed` lines (default true): one for every robot
    /// file and every file it reads (a URDF), and one for each robot folder.
    pub fn cargo_directives(mut self, on: bool) -> Builder {
        self.cargo_directives = on;
        self
    }

    /// Also generates the batched (lanes, runtime-dispatched) and single-precision functions for
    /// the robot files with these stems (`baxter_left` for `robots/baxter_left.toml`): the
    /// `<f>_batch` and `<f>_batch_f32` entry points of every function in the emitter's batched
    /// list (M, C, G, M⁻¹ together; forward and inverse dynamics; bias; gravity; M; tool pose
    /// and Jacobian; base regressor). They cost compile time (about 8 s of CPU per 6–7-joint
    /// arm in a release build), so only the robots that are evaluated in bulk should have them.
    pub fn batched<'a>(mut self, stems: impl IntoIterator<Item = &'a str>) -> Builder {
        self.batched.extend(stems.into_iter().map(str::to_string));
        self
    }

    /// Whether every robot gets its `generic` module (every function generic over the runtime's
    /// `Scalar`; on by default). Robots generated with [`batched`](Self::batched) have at least
    /// the functions their f32 batches fall back to, whatever this says.
    pub fn generic(mut self, on: bool) -> Builder {
        self.generic = Some(on);
        self
    }

    /// Records robot-file paths relative to this folder in headers and `AnyRobot::source`.
    pub fn source_base(mut self, dir: impl AsRef<Path>) -> Builder {
        self.source_base = Some(dir.as_ref().to_path_buf());
        self
    }

    /// Generates every robot in memory, then writes the files. Returns what was generated.
    pub fn generate(self) -> Result<Vec<Generated>, BuildError> {
        let out = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or(BuildError::NoOutDir)?,
        };
        let mut opts = EmitOptions::default();
        if let Some(rt) = &self.runtime {
            opts.runtime = rt.clone();
        }
        if let Some(m) = self.max_ops {
            opts.max_ops_per_function = m.max(16);
        }
        if let Some(on) = self.generic {
            opts.generic = on;
        }
        let mut generated: Vec<(Generated, String)> = Vec::new();
        for path in &self.robots {
            if self.cargo_directives {
                println!("cargo::rerun-if-changed={}", path.display());
            }
            let shown = match &self.source_base {
                Some(base) => path
                    .strip_prefix(base)
                    .unwrap_or(path)
                    .display()
                    .to_string(),
                None => path.display().to_string(),
            };
            let mut o = opts.clone();
            o.source = shown.clone();
            o.batch = path
                .file_stem()
                .is_some_and(|s| self.batched.iter().any(|b| s == b.as_str()));
            let g = generate_file(path, &o)?;
            if let Some((_, first)) = generated.iter().find(|(x, _)| x.module == g.module) {
                return Err(BuildError::DuplicateRobot {
                    name: g.module.clone(),
                    first: first.clone(),
                    second: shown,
                });
            }
            if self.cargo_directives {
                // The robot file itself was printed above (before it could fail to load).
                for input in g.stats.provenance.inputs.iter().filter(|i| &i.path != path) {
                    println!("cargo::rerun-if-changed={}", input.path.display());
                }
                print_warnings(&g, &shown);
            }
            generated.push((g, shown));
        }
        let rt = &opts.runtime;
        let mut index =
            String::from("// @generated by symdyn-codegen: one module per robot file.\n\n");
        for (g, shown) in &generated {
            index.push_str(&format!(
                "#[doc = \"Dynamics of `{}`, generated from `{}`.\"]\n#[allow(clippy::all)]\npub mod {} {{\n    include!(concat!(env!(\"OUT_DIR\"), \"/{}.rs\"));\n}}\n\n",
                g.module, shown, g.module, g.module
            ));
        }
        let entries: Vec<String> = generated
            .iter()
            .map(|(g, _)| format!("&{}::{}", g.module, g.type_name))
            .collect();
        index.push_str(&format!(
            "/// Every generated robot, in robot-file order.\npub static ROBOTS: &[&dyn {rt}::AnyRobot] = &[{}];\n\n\
             /// The generated robot called `name`, if any.\npub fn robot(name: &str) -> Option<&'static dyn {rt}::AnyRobot> {{\n    ROBOTS.iter().copied().find(|r| r.name() == name)\n}}\n",
            entries.join(", ")
        ));
        let write = |file: PathBuf, text: &str| -> Result<(), BuildError> {
            // Unchanged files keep their mtime, so cargo does not recompile needlessly.
            if std::fs::read_to_string(&file).ok().as_deref() == Some(text) {
                return Ok(());
            }
            std::fs::write(&file, text).map_err(|source| BuildError::Write { file, source })
        };
        for (g, _) in &generated {
            write(out.join(format!("{}.rs", g.module)), &g.code)?;
        }
        write(out.join("robots.rs"), &index)?;
        Ok(generated.into_iter().map(|(g, _)| g).collect())
    }
}

/// Prints a robot's warnings and why its mass matrix is singular as `cargo::warning=` lines:
/// warnings are never silent, cargo shows them for every build of the crate. Only a kind the
/// robot file acknowledges (`acknowledge_warnings`) is left out, and each warning says how to
/// acknowledge it.
fn print_warnings(g: &Generated, shown: &str) {
    for w in &g.stats.warnings {
        println!(
            "cargo::warning={w} (if the figure is known and documented, the robot file's \
             `acknowledge_warnings = [\"{}\"]` accepts it)",
            w.code()
        );
    }
    if let Some(why) = &g.stats.singularity {
        println!("cargo::warning={shown}: {why}");
    }
}
