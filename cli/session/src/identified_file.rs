//! `--robot-file OUT.toml` of `symdyn identify`: the identified robot file, written beside the
//! results (the command wires it; this module reads the source robot file and writes OUT).

use std::path::Path;

use symdyn_identify::{BaseRegressor, JointFriction, identify_robot_file};

use crate::Error;
use crate::output::{Inputs, StagedFile, stage};
use crate::source::Selected;

/// Stages the robot file whose figures reproduce `pi_b` (physically consistent, see
/// `symdyn_identify::physical`) and carry the identified drive terms `drives` beside `out`, and
/// returns it with the line to print: its name, residual and adjusted links. The source text is
/// the robot file on disk if there is one at `sel.path`, else the one embedded in the
/// compiled-in robot; the header names the `data` files. Refuses `out` if it is one of `inputs`
/// (by identity) or not a regular file; nothing is at `out` until the caller commits the file.
pub fn stage_identified_robot_file(
    sel: &Selected,
    robot: &dyn BaseRegressor,
    pi_b: &[f64],
    drives: &[JointFriction],
    data: &[&Path],
    inputs: &Inputs,
    out: &Path,
) -> Result<(StagedFile, String), Error> {
    crate::output::check_output_file(out, inputs)?;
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
    let (file, fit) = identify_robot_file(&text, robot, pi_b, drives, &source, &names)
        .map_err(|e| Error::Usage(format!("--robot-file {}: {e}", out.display())))?;
    let staged = stage(out, inputs, |w| w.write_all(file.text.as_bytes()))?;
    let adjusted: Vec<String> = (0..fit.links.len())
        .filter(|&i| fit.links[i].adjusted)
        .map(|i| (i + 1).to_string())
        .collect();
    let adjusted = if adjusted.is_empty() {
        "no link".to_string()
    } else {
        format!("links {}", adjusted.join(", "))
    };
    let note = format!(
        "robot file {} ({}): residual |K pi - pi_b| / |pi_b| = {:.3e}, {adjusted} adjusted for physical consistency{}\n",
        out.display(),
        file.name,
        file.residual,
        if fit.converged {
            ""
        } else {
            " (no consistent parameters reproduce the identified ones exactly: best effort)"
        },
    );
    Ok((staged, note))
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
        let mut inputs = Inputs::from_paths(&[&data]);
        inputs.add_selected(&sel);
        let (staged, line) =
            stage_identified_robot_file(&sel, robot.as_ref(), &pi_b, &[], &[&data], &inputs, &out)
                .unwrap();
        assert!(!out.exists(), "nothing in place before the commit");
        staged.commit().unwrap();
        assert!(line.contains("puma560_identified"), "{line}");
        let model = symdyn_model::load_robot_file(&out).unwrap();
        assert_eq!(model.name(), "puma560_identified");
        let e =
            stage_identified_robot_file(&sel, robot.as_ref(), &pi_b, &[], &[&data], &inputs, &data);
        assert!(e.unwrap_err().to_string().contains("input"));
        assert_eq!(std::fs::read_to_string(&data).unwrap(), "x");

        let urdf = crate::source::select("baxter_left_urdf").unwrap();
        let robot = crate::regressor::select_regressor(&urdf).unwrap();
        let pi_b = vec![0.0; robot.base_count()];
        let out = dir.path().join("u.toml");
        let e =
            stage_identified_robot_file(&urdf, robot.as_ref(), &pi_b, &[], &[&data], &inputs, &out);
        assert!(e.unwrap_err().to_string().contains("URDF"));
        assert!(!out.exists());
    }
}
