//! Axis-aligned bounds of a collision mesh file (STL, binary or ASCII, and Wavefront OBJ): the
//! loader replaces a mesh collision by this box. Other formats (e.g. COLLADA) are not read.

use std::path::{Path, PathBuf};

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use crate::spatial::Vec3;

/// Where a mesh `filename` of a URDF points, if the file is there: `package://PKG/REL` is
/// looked up in each of `package_dirs` (as `DIR/PKG/REL`, or `DIR/REL` when `DIR` is named
/// `PKG`) and then in the ancestors of `base` (the URDF file's folder) the same way;
/// `file://` and plain paths are taken relative to `base`.
pub(crate) fn resolve(
    filename: &str,
    base: Option<&Path>,
    package_dirs: &[PathBuf],
) -> Option<PathBuf> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (pkg, rel) = rest.split_once('/')?;
        let ancestors = base.into_iter().flat_map(Path::ancestors);
        for dir in package_dirs.iter().map(PathBuf::as_path).chain(ancestors) {
            let named_pkg = dir.file_name().is_some_and(|n| n == pkg);
            let candidates = [
                Some(dir.join(pkg).join(rel)),
                named_pkg.then(|| dir.join(rel)),
            ];
            if let Some(p) = candidates.into_iter().flatten().find(|p| p.is_file()) {
                return Some(p);
            }
        }
        return None;
    }
    let path = Path::new(filename.strip_prefix("file://").unwrap_or(filename));
    let full = if path.is_absolute() {
        path.to_path_buf()
    } else {
        base?.join(path)
    };
    full.is_file().then_some(full)
}

/// `(min, max)` corners of the vertices of a mesh file, in the file's units and frame.
pub(crate) fn bounds(path: &Path) -> Result<(Vec3, Vec3), String> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let vertices = match ext.as_str() {
        "stl" => stl_vertices(&bytes)?,
        "obj" => obj_vertices(&String::from_utf8_lossy(&bytes))?,
        other => return Err(format!("the .{other} format is not read")),
    };
    let mut it = vertices.into_iter();
    let first = it.next().ok_or("it has no vertices")?;
    let (lo, hi) = it.fold((first, first), |(lo, hi), p| (lo.inf(&p), hi.sup(&p)));
    if !(lo.iter().all(|x| x.is_finite()) && hi.iter().all(|x| x.is_finite())) {
        return Err("a vertex is not finite".to_string());
    }
    Ok((lo, hi))
}

fn stl_vertices(b: &[u8]) -> Result<Vec<Vec3>, String> {
    // Binary STL: 80-byte header, u32 triangle count, 50 bytes per triangle (normal, three
    // vertices as f32, attribute u16). ASCII files start with "solid" too, so the size decides.
    if b.len() >= 84 {
        let n = u32::from_le_bytes([b[80], b[81], b[82], b[83]]) as usize;
        if n.checked_mul(50).and_then(|x| x.checked_add(84)) == Some(b.len()) {
            let f = |o: usize| f32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]) as f64;
            let mut out = Vec::with_capacity(3 * n);
            for t in 0..n {
                for k in 0..3 {
                    let o = 84 + 50 * t + 12 + 12 * k;
                    out.push(Vec3::new(f(o), f(o + 4), f(o + 8)));
                }
            }
            return Ok(out);
        }
    }
    let text = String::from_utf8_lossy(b);
    if !text.trim_start().starts_with("solid") {
        return Err("not a binary or ASCII STL file".to_string());
    }
    let out = text
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("vertex"))
        .map(three_floats)
        .collect::<Result<Vec<_>, _>>()?;
    Ok(out)
}

fn obj_vertices(text: &str) -> Result<Vec<Vec3>, String> {
    text.lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(three_floats)
        .collect()
}

fn three_floats(s: &str) -> Result<Vec3, String> {
    let mut it = s.split_whitespace().map(str::parse::<f64>);
    match (it.next(), it.next(), it.next()) {
        (Some(Ok(x)), Some(Ok(y)), Some(Ok(z))) => Ok(Vec3::new(x, y, z)),
        _ => Err(format!("malformed vertex \"{}\"", s.trim())),
    }
}
