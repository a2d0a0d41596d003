//! `--robot-file OUT.toml` of `symdyn identify`: the identified robot file, written beside the
//! results (the command wires it; this module reads the source robot file and writes OUT).

use std::path::Path;

use symdyn_identify::BaseRegressor;
use symdyn_identify::identify_robot_file;

use crate::Error;
use crate::output::{check_output_path, write_atomically};
use crate::source::Selected;

/// Writes the robot file whose figures reproduce `pi_b` (physically consistent, see
/// `symdyn_identify::physical_parameters`) to `out`, and returns the line to print: its name, residual and
/// adjusted links. The source text is the robot file on disk if there is one at `sel.path`, else
/// the one embedded in the compiled-in robot. Refuses `out` if it is an input (the robot file or
/// a data file) or not a regular file; writes nothing on error.
pub fn write_identified_robot_file(
    sel: &Selected,
    robot: &dyn BaseRegressor,
    pi_b: &[f64],
    data: &[&Path],
    out: &Path,
) -> Result<String, Error> {
    let mut inputs: Vec<&Path> = vec![&sel.path];
    inputs.extend_from_slice(data);
    check_output_path(out, &inputs)?;
    let text = if sel.path.is_file() {
        std::fs::read_to_string(&sel.path).map_err(|source| Error::Io {
            path: sel.path.clone(),
            source,
        })?
    } else {
        match sel.compiled.and_then(|r| r.source_files().first()) {
            Some(f) => f.text.to_string(),
            None => {
                return Err(Error::Usage(format!(
                    "{}: the robot file is not at hand",
                    sel.path.display()
                )));
            }
        }
    };
    let names: Vec<String> = data.iter().map(|p| p.display().to_string()).collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let source = sel.path.display().to_string();
    let (file, fit) = identify_robot_file(&text, robot, pi_b, &source, &names)
        .map_err(|e| Error::Usage(format!("--robot-file {}: {e}", out.display())))?;
    write_atomically(out, file.text.as_bytes())?;
    let adjusted: Vec<String> = (0..fit.links.len())
        .filter(|&i| fit.links[i].adjusted)
        .map(|i| (i + 1).to_string())
        .collect();
    let adjusted = if adjusted.is_empty() {
        "no link".to_string()
    } else {
        format!("links {}", adjusted.join(", "))
    };
    Ok(format!(
        "robot file {} ({}): residual |K pi - pi_b| / |pi_b| = {:.3e}, {adjusted} adjusted for physical consistency{}\n",
        out.display(),
        file.name,
        file.residual,
        if fit.converged {
            ""
        } else {
            " (no consistent parameters reproduce the identified ones exactly: best effort)"
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_a_loadable_file_and_refuses_inputs_and_urdf_robots() {
        let dir = tempfile::tempdir().unwrap();
        let sel = crate::source::select("puma560").unwrap();
        let robot = crate::regressor::select_regressor(&sel).unwrap();
        let k = robot.base_map();
        let p = robot.parameters();
        // The robot file's own base parameters (its link 1 is inconsistent: adjusted).
        let pi_b: Vec<f64> = (0..robot.base_count())
            .map(|r| (0..p.len()).map(|c| k[r * p.len() + c] * p[c]).sum())
            .collect();
        let data = dir.path().join("d.csv");
        std::fs::write(&data, "x").unwrap();
        let out = dir.path().join("id.toml");
        let line =
            write_identified_robot_file(&sel, robot.as_ref(), &pi_b, &[&data], &out).unwrap();
        assert!(line.contains("puma560_identified"), "{line}");
        let model = symdyn_model::load_robot_file(&out).unwrap();
        assert_eq!(model.name(), "puma560_identified");
        let e = write_identified_robot_file(&sel, robot.as_ref(), &pi_b, &[&data], &data);
        assert!(e.unwrap_err().to_string().contains("input"));
        assert_eq!(std::fs::read_to_string(&data).unwrap(), "x");

        let urdf = crate::source::select("baxter_left_urdf").unwrap();
        let robot = crate::regressor::select_regressor(&urdf).unwrap();
        let pi_b = vec![0.0; robot.base_count()];
        let out = dir.path().join("u.toml");
        let e = write_identified_robot_file(&urdf, robot.as_ref(), &pi_b, &[&data], &out);
        assert!(e.unwrap_err().to_string().contains("URDF"));
        assert!(!out.exists());
    }
}
