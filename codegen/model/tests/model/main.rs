//! symdyn-model's tests, in one binary (one link step instead of ten): robot files, URDF
//! reading and reduction, DH conventions, and the numeric reference against closed forms,
//! identities and the fixture of an independent library.

#[global_allocator]
static ALLOC: symdyn_test_support::CountingAlloc = symdyn_test_support::CountingAlloc;

// Test helpers shared by the modules; not every module uses every helper.
#[allow(dead_code)]
mod common;

mod acknowledge_warnings;
mod dh_equivalence;
mod dh_urdf_property;
mod drives_and_warnings;
mod numeric_alloc;
mod numeric_baxter;
mod numeric_closed_form;
mod numeric_derivative_conventions;
mod numeric_identities;
mod robot_files;
mod tool_frame;
mod urdf_errors;
mod urdf_load;
mod urdf_mimic;
mod urdf_numeric;
mod urdf_real;
