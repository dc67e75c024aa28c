//! Build script for the manip8 binary and its integration tests.
//!
//! It finds DEC's diagnostic tapes (third-party, never in the repository): `MAINDEC_DIR` if set,
//! else `../shared/maindec` beside the checkout. When the folder is there the tests get
//! `cfg(maindec)` and the folder's path in `MANIP8_MAINDEC_DIR`; when it is not, the MAINDEC
//! tests are compiled as ignored, so a run without the tapes says so instead of passing.

use std::env;
use std::path::PathBuf;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(maindec)");
    println!("cargo::rerun-if-env-changed=MAINDEC_DIR");
    let manifest =
        PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let dir = env::var_os("MAINDEC_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| manifest.join("../shared/maindec"));
    println!("cargo::rerun-if-changed={}", dir.display());
    if dir.join("README.md").is_file() {
        let dir = dir.canonicalize().unwrap_or(dir);
        println!("cargo::rustc-cfg=maindec");
        println!("cargo::rustc-env=MANIP8_MAINDEC_DIR={}", dir.display());
    }
}
