//! With feature `ffi`, gives this package's tests, examples and binaries an rpath to the
//! folder holding `libmujoco.so` (`MUJOCO_DYNAMIC_LINK_DIR`, which mujoco-rs links against),
//! so they run without `LD_LIBRARY_PATH`. Nothing happens without the feature.

fn main() {
    println!("cargo:rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var_os("CARGO_FEATURE_FFI").is_none() {
        return;
    }
    match std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        Ok(dir) if !dir.is_empty() => println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}"),
        _ => println!(
            "cargo:warning=cojump-mujoco: feature `ffi` without MUJOCO_DYNAMIC_LINK_DIR; run \
             `eval \"$(bash scripts/setup-mujoco.sh)\"` (installs PyPI's mujoco==3.17.0 and \
             prints the exports)"
        ),
    }
}
