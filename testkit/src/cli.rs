//! Running a binary of the workspace and scratch folders, for the command-line tests.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs the binary `exe` with `args` in the folder `dir`: `(exit code, stdout, stderr)`, the
/// code -1 where a signal ended it.
pub fn run(exe: impl AsRef<Path>, dir: impl AsRef<Path>, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(exe.as_ref())
        .args(args)
        .current_dir(dir)
        .output()
        .expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh, empty scratch folder `cojump-<test>-<pid>-<name>` under the temp dir (the process
/// id keeps concurrent test runs apart).
pub fn scratch(test: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cojump-{test}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes `contents` to `path`, creating its folders; a test fixture, so a failure panics
/// naming the path.
pub fn write(path: impl AsRef<Path>, contents: impl AsRef<[u8]>) {
    let path = path.as_ref();
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    }
    std::fs::write(path, contents).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

/// An interpreter that can `import {modules}`: `$var` or else `default`. `None` (with a
/// `SKIPPED` line on stderr) where there is none, so that the test passes without it; a panic
/// instead where `$require` is set (CI, where the reference must run). `setup` is the script
/// that installs it.
pub fn python_with(
    var: &str,
    default: impl AsRef<Path>,
    modules: &str,
    require: &str,
    setup: &str,
) -> Option<PathBuf> {
    let p = std::env::var_os(var)
        .map(PathBuf::from)
        .unwrap_or_else(|| default.as_ref().to_path_buf());
    let ok = p.exists()
        && Command::new(&p)
            .args(["-c", &format!("import {modules}")])
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false);
    if ok {
        Some(p)
    } else if std::env::var_os(require).is_some() {
        panic!(
            "{modules} required ({require}) but {} cannot import {modules}; run {setup}",
            p.display()
        );
    } else {
        eprintln!(
            "SKIPPED: no {modules} at {} (run {setup}, or set {var})",
            p.display()
        );
        None
    }
}
