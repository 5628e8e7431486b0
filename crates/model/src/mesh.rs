//! Collision meshes: STL files read as the vertex set of a convex hull.

use std::path::{Path, PathBuf};

use nalgebra::{Point3, Vector3};

/// Candidate locations of a URDF mesh reference: `package://pkg/rest` is looked for as `rest` in the
/// URDF's folder and its two parents (and as `pkg/rest` in those parents); `file://` is absolute;
/// anything else is relative to the URDF's folder.
fn candidates(filename: &str, base_dir: &Path) -> Vec<PathBuf> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (pkg, inner) = rest.split_once('/').unwrap_or((rest, ""));
        let mut out = Vec::new();
        let mut dir = Some(base_dir);
        for _ in 0..3 {
            let Some(d) = dir else { break };
            out.push(d.join(inner));
            out.push(d.join(pkg).join(inner));
            dir = d.parent();
        }
        out
    } else if let Some(abs) = filename.strip_prefix("file://") {
        vec![PathBuf::from(abs)]
    } else {
        vec![base_dir.join(filename)]
    }
}

/// The scaled vertices of the STL mesh `filename`, or why it cannot be used.
pub(crate) fn convex_hull_points(filename: &str, base_dir: &Path, scale: Vector3<f64>) -> Result<Vec<Point3<f64>>, String> {
    let extension = Path::new(filename).extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let tried = candidates(filename, base_dir);
    let Some(path) = tried.iter().find(|p| p.is_file()) else {
        let list: Vec<String> = tried.iter().map(|p| p.display().to_string()).collect();
        return Err(format!("is missing (looked for {})", list.join(", ")));
    };
    if extension != "stl" {
        return Err(format!("at {}: format '.{extension}' is not supported for collisions (use STL or a primitive shape)", path.display()));
    }
    let mut file = std::fs::File::open(path).map_err(|e| format!("at {}: {e}", path.display()))?;
    let mesh = stl_io::read_stl(&mut file).map_err(|e| format!("at {}: not a readable STL file: {e}", path.display()))?;
    let points: Vec<Point3<f64>> = mesh
        .vertices
        .iter()
        .map(|v| Point3::new(v[0] as f64 * scale.x, v[1] as f64 * scale.y, v[2] as f64 * scale.z))
        .collect();
    if points.len() < 4 || points.iter().any(|p| !p.coords.iter().all(|c| c.is_finite())) {
        return Err(format!("at {}: fewer than 4 vertices, or a non-finite one", path.display()));
    }
    Ok(points)
}
