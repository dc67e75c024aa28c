//! Build script for the manip8 binary and its integration tests.
//!
//! - Assembles the PAL-8 programs the binary embeds (`firmware/`) with pal8, so that
//!   `cargo run --release` needs nothing but Rust; an assembly error fails the build with pal8's
//!   own messages (file:line:column and a caret).
//! - Turns the DEC-tape tests on when the tapes are present (see crates/pdp8/build_support.rs).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

include!("crates/pdp8/build_support.rs");

fn main() {
    let manifest = PathBuf::from(
        std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"),
    );
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    detect_maindec(&manifest, "MANIP8_MAINDEC_DIR");
    detect_focal(&manifest);
    embed_program(
        &[manifest.join("firmware/demo/demo.pa")],
        "START",
        &out,
        "demo",
    );
    // The rig demonstration, with the rig's IOT names in front (as `manip8 run` assembles
    // every `.pa` firmware).
    embed_program(
        &[
            manifest.join("firmware/rig-demo/rigdefs.pa"),
            manifest.join("firmware/rig-demo/rigdemo.pa"),
        ],
        "START",
        &out,
        "rigdemo",
    );
    // The planner (docs/firmware.md): its sources in the order of firmware/planner/order.txt.
    let planner = manifest.join("firmware/planner");
    let order = planner.join("order.txt");
    println!("cargo::rerun-if-changed={}", order.display());
    let order = std::fs::read_to_string(&order)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", order.display()));
    let planner_sources: Vec<PathBuf> = order
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(|l| planner.join(l))
        .collect();
    embed_program(&planner_sources, "START", &out, "planner");
    // The thesis-map build (docs/firmware.md, "The option page"): the same sources without the
    // option of ours (its switch and its page) and without Chapter V (`ch5*.pa`, beyond the
    // thesis: docs/chapter5.md), every word inside the thesis's map.
    let thesis_sources: Vec<PathBuf> = planner_sources
        .iter()
        .filter(|p| {
            !p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| PLANNER_OPTION.contains(&n) || n.starts_with("ch5"))
        })
        .cloned()
        .collect();
    embed_program(&thesis_sources, "START", &out, "planner_thesis");
}

/// The option of ours: its switch (assembled first) and its page (7400–7577), the two files
/// the thesis-map build leaves out.
const PLANNER_OPTION: [&str; 2] = ["optdefs.pa", "option.pa"];

/// Assembles `sources` (one program, in order) and writes `<name>_image.rs` (a
/// `&[(address, word)]` literal),
/// `<name>_start.rs` (the value of the label `start_label`), `<name>.bin` (the BIN tape) and
/// `<name>.lst` (the listing) into `out`.
fn embed_program(sources: &[PathBuf], start_label: &str, out: &Path, name: &str) {
    let mut texts = Vec::new();
    for source in sources {
        println!("cargo::rerun-if-changed={}", source.display());
        let text = std::fs::read_to_string(source)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", source.display()));
        let shown = source
            .strip_prefix(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default())
            .unwrap_or(source)
            .display()
            .to_string();
        texts.push(pal8::Source::new(shown, text));
    }
    // Errors name the program by its last (main) file.
    let source = sources
        .last()
        .map(PathBuf::as_path)
        .unwrap_or(Path::new(name));
    let assembly = pal8::assemble(&texts, &pal8::Options::default());
    if assembly.has_errors() {
        let messages: Vec<String> = assembly.diagnostics.iter().map(|d| d.render()).collect();
        panic!(
            "{} does not assemble:\n{}",
            source.display(),
            messages.join("\n")
        );
    }
    let start = assembly
        .symbol(start_label)
        .unwrap_or_else(|| panic!("{} has no {start_label} label", source.display()))
        .value;
    let mut image = String::from("&[\n");
    for (location, word) in assembly.image.iter() {
        assert_eq!(
            location.field,
            0,
            "{}: the machine has field 0 only",
            source.display()
        );
        writeln!(image, "    (0o{:04o}, 0o{word:04o}),", location.address).expect("string write");
    }
    image.push(']');
    // The tape and the listing too, for loading elsewhere (SIMH, a real machine).
    std::fs::write(out.join(format!("{name}.bin")), assembly.bin())
        .unwrap_or_else(|e| panic!("cannot write {name}.bin: {e}"));
    write_file(
        &out.join(format!("{name}.lst")),
        &assembly.listing_text(false),
    );
    write_file(&out.join(format!("{name}_image.rs")), &image);
    write_file(
        &out.join(format!("{name}_start.rs")),
        &format!("0o{start:04o}"),
    );
    // The symbols the operator's console reads the firmware's beliefs through (docs/console.md),
    // as a `&[(name, value)]` literal; names the program does not define are left out.
    let mut symbols = String::from("&[\n");
    for wanted in CONSOLE_SYMBOLS.iter().chain(&FORD_SYMBOLS) {
        if let Some(symbol) = assembly.symbol(wanted) {
            writeln!(symbols, "    ({wanted:?}, 0o{:04o}),", symbol.value).expect("string write");
        }
    }
    symbols.push(']');
    write_file(&out.join(format!("{name}_symbols.rs")), &symbols);
    // Every label and equate, for the monitor (`E ALGRTM`, `BREAK GOPL`): (name, value, label).
    let mut labels = String::from("&[\n");
    for s in &assembly.symbols {
        let label = match s.kind {
            pal8::SymbolKind::Label => true,
            pal8::SymbolKind::Equate => false,
            _ => continue,
        };
        if !s.undefined && s.field == 0 {
            writeln!(labels, "    ({:?}, 0o{:04o}, {label}),", s.name, s.value)
                .expect("string write");
        }
    }
    labels.push(']');
    write_file(&out.join(format!("{name}_labels.rs")), &labels);
}

/// The symbols `manip8`'s console looks up in an embedded program (src/tui/belief.rs): the
/// tables it draws, the dialogue's state it explains a refused command by, and whether the
/// program has Chapter V's commands (C5TAB, docs/chapter5.md).
const CONSOLE_SYMBOLS: [&str; 14] = [
    "PATH", "OBTABL", "WALTBL", "OBCNT", "WALCNT", "STRTK", "PATHOK", "EQOK", "HASPTH", "STOPPD",
    "JAWS", "HELD", "LASTXY", "C5TAB",
];

/// The symbols `manip8 run --svg-passes` stops Ford's algorithm at and reads its sweep state
/// through (src/ford_frames.rs): the entry of ALGRTM, of each pass, the sweep order and the
/// pass's change count.
const FORD_SYMBOLS: [&str; 4] = ["ALGRTM", "PASS", "ORDER", "CHG"];

fn write_file(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}

/// Turns the FOCAL,1969 tests on (`cfg(focal)`, `MANIP8_FOCAL_TAPE` and `MANIP8_BIN_LOADER`)
/// when DEC's FOCAL tape (`DEC_TAPES_DIR`, else `../shared/tapes`) and BIN loader (beside the
/// MAINDECs) are there; third-party tapes never enter the repository.
fn detect_focal(checkout_root: &Path) {
    println!("cargo::rustc-check-cfg=cfg(focal)");
    println!("cargo::rerun-if-env-changed=DEC_TAPES_DIR");
    let tapes = dec_dir(checkout_root, "DEC_TAPES_DIR", "../shared/tapes");
    let maindec = dec_dir(checkout_root, "MAINDEC_DIR", "../shared/maindec");
    let focal = tapes.join("dec-08-ajae-pb");
    let loader = maindec.join("dec-08-lbaa-pm");
    println!("cargo::rerun-if-changed={}", tapes.display());
    if focal.is_file() && loader.is_file() {
        let absolute = |p: PathBuf| p.canonicalize().unwrap_or(p);
        println!("cargo::rustc-cfg=focal");
        println!(
            "cargo::rustc-env=MANIP8_FOCAL_TAPE={}",
            absolute(focal).display()
        );
        println!(
            "cargo::rustc-env=MANIP8_BIN_LOADER={}",
            absolute(loader).display()
        );
    }
}
