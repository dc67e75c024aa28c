//! The `pal8` command line: outputs, error format, exit status.

use std::path::PathBuf;
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pal8-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn pal8() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pal8"))
}

#[test]
fn clean_program_writes_bin_listing_json() {
    let dir = scratch("ok");
    let src = dir.join("p.pa");
    std::fs::write(&src, "*200\nSTART,\tCLA CLL\n\tJMP START\n$\n").expect("write");
    let out = pal8()
        .arg(&src)
        .arg("-o")
        .arg(dir.join("p.bin"))
        .arg("--list")
        .arg(dir.join("p.lst"))
        .arg("--json")
        .arg(dir.join("p.json"))
        .arg("--symbols")
        .output()
        .expect("run pal8");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bin = std::fs::read(dir.join("p.bin")).expect("bin");
    // leader, origin 0200 (pass start), origin 0200 (*200), 7300, 5200, checksum, trailer.
    // Checksum: 0102 + 0102 + 073 + 052 = 0351, punched as 03 51.
    assert_eq!(
        &bin[240..252],
        &[
            0o102, 0, 0o102, 0, 0o073, 0o000, 0o052, 0o000, 0o003, 0o051, 0o200, 0o200
        ]
    );
    let lst = std::fs::read_to_string(dir.join("p.lst")).expect("lst");
    assert!(lst.contains("00200  7300"), "{lst}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("p.json")).expect("json"))
            .expect("valid json");
    assert_eq!(json["image"][0]["address"], 0o200);
    assert_eq!(json["image"][0]["word"], 0o7300);
    assert_eq!(json["source_map"][1]["line"], 3);
    assert_eq!(json["symbols"][0]["name"], "START");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("START  00200"), "{stdout}");
}

#[test]
fn errors_are_reported_with_position_and_fail() {
    let dir = scratch("err");
    let src = dir.join("bad.pa");
    std::fs::write(&src, "*200\n\tTAD FOO\n\tRAL SZA\n$\n").expect("write");
    let out = pal8()
        .arg(&src)
        .arg("-o")
        .arg(dir.join("bad.bin"))
        .output()
        .expect("run pal8");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let name = src.display().to_string();
    assert!(
        err.contains(&format!("{name}:2:6: error[US]: undefined symbol FOO")),
        "{err}"
    );
    assert!(err.contains(&format!("{name}:3:6: error[OC]")), "{err}");
    assert!(err.contains("\tTAD FOO\n    \t    ^"), "{err}");
}

#[test]
fn rim_output_and_no_links() {
    let dir = scratch("rim");
    let src = dir.join("r.pa");
    std::fs::write(&src, "*7756\n\tKCC\n$\n").expect("write");
    let out = pal8()
        .arg(&src)
        .arg("--rim")
        .arg("-o")
        .arg(dir.join("r.rim"))
        .output()
        .expect("run pal8");
    assert!(out.status.success());
    let rim = std::fs::read(dir.join("r.rim")).expect("rim");
    assert_eq!(&rim[240..244], &[0o177, 0o056, 0o060, 0o032]);
    std::fs::write(&src, "*200\n\tJMP 1000\n$\n").expect("write");
    let out = pal8()
        .arg(&src)
        .arg("--no-links")
        .arg("-o")
        .arg(dir.join("r.bin"))
        .output()
        .expect("run pal8");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("error[LG]"));
}

#[test]
fn oc_option_makes_the_operate_check_a_warning_or_nothing() {
    // CREF's genuine slip: SZL CLL = 7430|7100 = 7530 (SPA SZL), a group 2 + group 1 mix.
    let dir = scratch("oc");
    let src = dir.join("c.pa");
    std::fs::write(&src, "*200\n\tSZL CLL\n$\n").expect("write");
    let run = |oc: Option<&str>| {
        let mut cmd = pal8();
        cmd.arg(&src).arg("-o").arg(dir.join("c.bin"));
        if let Some(oc) = oc {
            cmd.arg("--oc").arg(oc);
        }
        let out = cmd.output().expect("run pal8");
        let bin = std::fs::read(dir.join("c.bin")).expect("bin");
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
            bin,
        )
    };
    let (ok, err, bin_error) = run(None);
    assert!(!ok && err.contains("error[OC]"), "{err}");
    let (ok, err, bin_warn) = run(Some("warn"));
    assert!(ok && err.contains("warning[OC]"), "{err}");
    let (ok, err, bin_off) = run(Some("off"));
    assert!(ok && !err.contains("OC"), "{err}");
    // The word is 7530 whatever the check says: data frames 75 30 after the two origins.
    assert_eq!(&bin_error[244..246], &[0o75, 0o30]);
    assert_eq!(bin_error, bin_warn);
    assert_eq!(bin_error, bin_off);
    let (ok, err, _) = run(Some("loud"));
    assert!(!ok && err.contains("loud"), "{err}");
}
