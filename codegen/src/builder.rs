//! A prost-build style builder for `build.rs` scripts.

use std::path::{Path, PathBuf};

use crate::emit::{EmitOptions, IndexEntry};
use crate::generate::{GenerateError, Generated, generate_loaded};
use crate::model::{Model, load_robot_file};

mod cache;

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
/// robot file leaves nothing half-written; unchanged files are not rewritten (their mtimes
/// stay). With [`skip_unchanged`](Self::skip_unchanged), a robot whose files did not change
/// since the last run is not expanded again.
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
    batched_derivatives: bool,
    skip_unchanged: bool,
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

    /// Whether the [`batched`](Self::batched) robots' derivative batches
    /// (`inverse_dynamics_derivatives_batch`, `forward_dynamics_derivatives_batch` and their
    /// twins) run on lanes (off by default). Off, those entry points run the scalar code state
    /// by state; on, they are 2–4.6× faster per state (by instruction set and robot) and the robots' release build takes
    /// about half as long again (five lane copies of two functions of 4–6 thousand operations).
    pub fn batched_derivatives(mut self, on: bool) -> Builder {
        self.batched_derivatives = on;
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

    /// Skips robots whose output in the output directory is up to date (default false): a
    /// robot is expanded and emitted again only if its robot file, a file it reads (a URDF),
    /// the options or the generator changed since the run that wrote its module. The key of
    /// each module is kept beside it (`<out>/<name>.key`). Skipped robots are still read (their
    /// warnings are printed and their names checked) and listed in `robots.rs`, but they are
    /// left out of what [`generate`](Self::generate) returns.
    pub fn skip_unchanged(mut self, on: bool) -> Builder {
        self.skip_unchanged = on;
        self
    }

    /// Generates every robot in memory, then writes the files. Returns what was generated
    /// (with [`skip_unchanged`](Self::skip_unchanged), only the robots that were out of date).
    pub fn generate(self) -> Result<Vec<Generated>, BuildError> {
        let out = self.output_dir()?;
        let opts = self.emit_options();
        let generator = if self.skip_unchanged {
            cache::generator_fingerprint()
        } else {
            None
        };
        let mut robots: Vec<Robot> = Vec::new();
        for path in &self.robots {
            let loaded = self.load(path, &opts)?;
            check_unique(&robots, &loaded)?;
            if self.cargo_directives {
                print_directives(&loaded);
            }
            robots.push(loaded.generate(&out, generator)?);
        }
        write_outputs(&out, &robots, &opts.runtime)?;
        Ok(robots.into_iter().filter_map(|r| r.generated).collect())
    }

    /// Where to write: `out_dir`, or `OUT_DIR`.
    fn output_dir(&self) -> Result<PathBuf, BuildError> {
        match &self.out_dir {
            Some(d) => Ok(d.clone()),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or(BuildError::NoOutDir),
        }
    }

    /// The emit options every robot shares.
    fn emit_options(&self) -> EmitOptions {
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
        opts.batch_derivatives = self.batched_derivatives;
        opts
    }

    /// The robot file at `path` as shown in headers and `AnyRobot::source`.
    fn shown(&self, path: &Path) -> String {
        match &self.source_base {
            Some(base) => path
                .strip_prefix(base)
                .unwrap_or(path)
                .display()
                .to_string(),
            None => path.display().to_string(),
        }
    }

    /// Reads and validates one robot file (printing its `rerun-if-changed` first, so that a
    /// bad file is read again once it is fixed) and chooses its emit options.
    fn load(&self, path: &Path, opts: &EmitOptions) -> Result<Loaded, BuildError> {
        if self.cargo_directives {
            println!("cargo::rerun-if-changed={}", path.display());
        }
        let shown = self.shown(path);
        let mut opts = opts.clone();
        opts.source = shown.clone();
        opts.batch = path
            .file_stem()
            .is_some_and(|s| self.batched.iter().any(|b| s == b.as_str()));
        let model = load_robot_file(path).map_err(GenerateError::from)?;
        Ok(Loaded {
            path: path.to_path_buf(),
            shown,
            opts,
            model,
        })
    }
}

/// A robot file, read and validated, with its emit options.
struct Loaded {
    path: PathBuf,
    shown: String,
    opts: EmitOptions,
    model: Model,
}

impl Loaded {
    /// Expands and emits the robot, unless `generator` is given and the module in `out` was
    /// generated from the same inputs (see [`cache`]).
    fn generate(self, out: &Path, generator: Option<u64>) -> Result<Robot, BuildError> {
        let key = match generator {
            Some(g) => Some(cache::key(g, &self.model, &self.opts).map_err(GenerateError::from)?),
            None => None,
        };
        let name = self.model.name();
        let current = key
            .as_ref()
            .is_some_and(|k| cache::is_current(out, name, k));
        let generated = if current {
            None
        } else {
            Some(generate_loaded(&self.model, &self.path, &self.opts)?)
        };
        Ok(Robot {
            entry: IndexEntry {
                module: name.to_string(),
                type_name: crate::emit::type_name(name),
                source: self.shown,
            },
            generated,
            key,
        })
    }
}

/// A robot of the index, generated now or up to date in the output directory.
struct Robot {
    entry: IndexEntry,
    /// `None` if the module in the output directory is up to date.
    generated: Option<Generated>,
    /// The module's cache key ([`Builder::skip_unchanged`]).
    key: Option<String>,
}

/// An error if `next` defines a robot name that one of `robots` already does.
fn check_unique(robots: &[Robot], next: &Loaded) -> Result<(), BuildError> {
    let name = next.model.name();
    match robots.iter().find(|r| r.entry.module == name) {
        Some(first) => Err(BuildError::DuplicateRobot {
            name: name.to_string(),
            first: first.entry.source.clone(),
            second: next.shown.clone(),
        }),
        None => Ok(()),
    }
}

/// `rerun-if-changed` for every file the robot was read from but the robot file itself
/// (printed before it was read), then the robot's warnings.
fn print_directives(robot: &Loaded) {
    let inputs = &robot.model.provenance().inputs;
    for input in inputs.iter().filter(|i| i.path != robot.path) {
        println!("cargo::rerun-if-changed={}", input.path.display());
    }
    print_warnings(&robot.model, &robot.shown);
}

/// Writes every generated module (with its key, or without a stale one) and `robots.rs`.
/// Unchanged files keep their mtime, so cargo does not recompile needlessly.
fn write_outputs(out: &Path, robots: &[Robot], runtime: &str) -> Result<(), BuildError> {
    for r in robots {
        let Some(g) = &r.generated else { continue };
        let key_file = cache::key_file(out, &g.module);
        if r.key.is_none() && key_file.exists() {
            // Generated without a key: an old key must not vouch for the new file.
            std::fs::remove_file(&key_file).map_err(|source| BuildError::Write {
                file: key_file.clone(),
                source,
            })?;
        }
        write_if_changed(&out.join(format!("{}.rs", g.module)), &g.code)?;
        if let Some(key) = &r.key {
            write_if_changed(&key_file, key)?;
        }
    }
    let entries: Vec<IndexEntry> = robots.iter().map(|r| r.entry.clone()).collect();
    write_if_changed(&out.join("robots.rs"), &robots_rs(&entries, runtime)?)
}

/// The text of `robots.rs` ([`crate::emit::emit_index`]).
fn robots_rs(entries: &[IndexEntry], runtime: &str) -> Result<String, BuildError> {
    let file: syn::File =
        syn::parse2(crate::emit::emit_index(entries, runtime)).map_err(|err| {
            GenerateError::Emit {
                robot: "robots.rs".to_string(),
                message: err.to_string(),
            }
        })?;
    Ok(format!(
        "// @generated by symdyn-codegen: one module per robot file.\n\n{}",
        prettyplease::unparse(&file)
    ))
}

/// Writes `text` to `file` unless it already holds exactly that.
fn write_if_changed(file: &Path, text: &str) -> Result<(), BuildError> {
    if std::fs::read_to_string(file).ok().as_deref() == Some(text) {
        return Ok(());
    }
    std::fs::write(file, text).map_err(|source| BuildError::Write {
        file: file.to_path_buf(),
        source,
    })
}

/// Prints a robot's warnings and why its mass matrix is singular as `cargo::warning=` lines:
/// warnings are never silent, cargo shows them for every build of the crate. Only a kind the
/// robot file acknowledges (`acknowledge_warnings`) is left out, and each warning says how to
/// acknowledge it.
fn print_warnings(model: &Model, shown: &str) {
    for w in model.warnings() {
        println!(
            "cargo::warning={w} (if the figure is known and documented, the robot file's \
             `acknowledge_warnings = [\"{}\"]` accepts it)",
            w.code()
        );
    }
    if let Some(why) = model.singularity() {
        println!("cargo::warning={shown}: {why}");
    }
}
