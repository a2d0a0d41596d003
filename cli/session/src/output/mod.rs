//! Writing results without ever deleting or overwriting a file of the user's.
//!
//! - **Inputs are protected by identity** ([`Inputs`], [`FileId`]): every file a command read
//!   (its robot file and the URDF that file points at, data, trajectory and task files) is
//!   recognised by device and inode, however the output path spells it (`../x`, an absolute
//!   path, a symbolic link to its folder, a hard link to the file).
//! - **One path, one output** ([`Outputs`]): two outputs of one command at one place are refused
//!   before anything is written, whether the file exists or not.
//! - **Files are staged** ([`stage`], [`StagedFile`]): written whole to a temporary file beside
//!   the target and renamed into place by [`StagedFile::commit`], after the command has printed
//!   its report; a command that fails (a full standard output included) leaves nothing behind.
//! - **Folders are staged and swapped** ([`StagedDir`]): a folder symdyn wrote carries a
//!   manifest ([`MANIFEST`]); a rerun may replace it only if the folder holds nothing but regular
//!   files its manifest lists, every manifest line is a plain name directly inside the folder,
//!   and no input of the run lies inside. Everything is checked before anything moves; the old
//!   folder is moved aside whole, the new one moved in, and only then are the old folder's listed
//!   files removed.

mod file;
mod folder;
mod identity;

pub use file::{
    StagedFile, check_output_file, check_output_path, stage, write_atomically, write_staged,
};
pub use folder::{
    Committed, MANIFEST, MAX_MANIFEST_BYTES, StagedDir, check_output_folder, remove_pending,
};
pub use identity::{FileId, Inputs, Outputs};
