//! Where DEC's tapes are, as the build script found them (see build_support.rs).

use std::path::PathBuf;

/// The folder holding DEC's tapes. Only tests marked
/// `#[cfg_attr(not(maindec), ignore = ...)]` call this, so without `cfg(maindec)` it is never
/// reached.
#[cfg(maindec)]
pub fn maindec_dir() -> PathBuf {
    PathBuf::from(env!("PDP8_MAINDEC_DIR"))
}

/// Without the tapes the tests that would call this are ignored.
#[cfg(not(maindec))]
pub fn maindec_dir() -> PathBuf {
    unreachable!("tests that read DEC tapes are ignored when the build script found none")
}
