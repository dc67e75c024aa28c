// Shared by the build scripts of `pdp8` and `manip8` (each `include!`s this file): finding DEC's
// diagnostic tapes, which are third-party and never in the repository.
//
// `MAINDEC_DIR` if set (relative to the checkout's root), else `shared/maindec` beside the
// checkout. When the folder is there,
// the crate's tests get `cfg(maindec)` and the folder's absolute path in the compile-time
// variable named `env_name`; when it is not, the tests that need the tapes are compiled as
// ignored (`#[cfg_attr(not(maindec), ignore = ...)]`), so a run without them says so instead of
// passing.

fn detect_maindec(checkout_root: &Path, env_name: &str) {
    println!("cargo::rustc-check-cfg=cfg(maindec)");
    println!("cargo::rerun-if-env-changed=MAINDEC_DIR");
    // A relative MAINDEC_DIR means relative to the checkout (where the user types
    // `MAINDEC_DIR=../shared/maindec cargo test`), not to each build script's own package.
    let dir = std::env::var_os("MAINDEC_DIR")
        .map(PathBuf::from)
        .map(|d| if d.is_relative() { checkout_root.join(d) } else { d })
        .unwrap_or_else(|| checkout_root.join("../shared/maindec"));
    println!("cargo::rerun-if-changed={}", dir.display());
    if dir.join("README.md").is_file() {
        let dir = dir.canonicalize().unwrap_or(dir);
        println!("cargo::rustc-cfg=maindec");
        println!("cargo::rustc-env={env_name}={}", dir.display());
    }
}
