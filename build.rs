//! With the `mujoco` feature, embed the folder of libmujoco (from `scripts/setup-mujoco.sh`,
//! passed as `MUJOCO_DYNAMIC_LINK_DIR`) as the binaries' rpath, so that `cojump` finds the
//! library at run time without `LD_LIBRARY_PATH`.
fn main() {
    println!("cargo:rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    if std::env::var_os("CARGO_FEATURE_MUJOCO").is_some() {
        if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
            println!("cargo:rustc-link-arg-bins=-Wl,-rpath,{dir}");
            println!("cargo:rustc-link-arg-tests=-Wl,-rpath,{dir}");
            println!("cargo:rustc-link-arg-examples=-Wl,-rpath,{dir}");
        }
    }
}
