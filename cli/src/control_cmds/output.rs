//! The control commands' output folders: the session's staged folders
//! ([`symdyn_session::output::StagedDir`], which never replaces a folder holding anything but
//! its own listed files), and their removal on SIGINT/SIGTERM ([`install_signal_cleanup`]).

use std::path::Path;

pub use symdyn_session::output::StagedDir;
use symdyn_session::output::{Committed, Inputs};

use super::ControlCmdError;

/// On SIGINT or SIGTERM, removes every staging folder (and the parents created for it) and
/// exits with status 130. Call once, before the first [`StagedDir`].
pub fn install_signal_cleanup() {
    let _ = ctrlc::set_handler(|| {
        symdyn_session::output::remove_pending();
        eprintln!("interrupted; removed the partial output");
        std::process::exit(130);
    });
}

/// An I/O error on `path`.
pub fn io(path: &Path, source: std::io::Error) -> ControlCmdError {
    ControlCmdError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The files a control command on the compiled-in `robot` reads (its robot file, where the
/// command runs in the source tree): its output folder must hold none of them.
pub fn robot_inputs(robot: &str) -> Inputs {
    let mut inputs = Inputs::new();
    if let Ok(sel) = symdyn_session::select(robot) {
        inputs.add_selected(&sel);
    }
    inputs
}

/// Reports a committed folder on standard error: where it is, and where the previous output
/// was kept if files symdyn did not write appeared in it while the command ran.
pub fn report(done: &Committed) {
    eprintln!("wrote {}", done.path.display());
    if let Some(kept) = &done.previous_kept {
        eprintln!(
            "warning: the previous output held files symdyn did not write; it was kept whole at {}",
            kept.display()
        );
    }
}
