//! Build script for the manip8 binary and its integration tests: turns the DEC-tape tests on
//! when the tapes are present (see crates/pdp8/build_support.rs).

include!("crates/pdp8/build_support.rs");

fn main() {
    let manifest = std::path::PathBuf::from(
        std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"),
    );
    detect_maindec(&manifest, "MANIP8_MAINDEC_DIR");
}
