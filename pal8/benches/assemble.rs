//! Assembly speed: a generated ~7000-line program, timed with `std::time::Instant`.

use std::fmt::Write;
use std::time::Instant;

/// A program of `pages` pages, each with labels, literals, links and operate instructions.
fn generate(pages: usize) -> String {
    let mut s = String::from("/ generated benchmark source\n*200\n");
    for p in 0..pages {
        let _ = writeln!(s, "PAGE");
        for i in 0..100 {
            let _ = writeln!(s, "L{p}X{i},\tTAD (\"A+{i})\t/ literal");
            if i % 5 == 0 {
                let _ = writeln!(s, "\tJMS I [SUB{}]", (p + 1) % pages);
            } else {
                let _ = writeln!(s, "\tCLA CLL IAC RAL");
            }
        }
        let _ = writeln!(s, "SUB{p},\t0\n\tISZ L{p}X1\n\tJMP I SUB{p}");
    }
    s.push_str("$\n");
    s
}

#[allow(clippy::print_stdout)]
fn main() {
    let text = generate(34);
    let lines = text.lines().count();
    let src = [pal8::Source::new("bench.pa", text)];
    let opts = pal8::Options::default();
    // Warm up once, then time several runs and report the best.
    let _ = pal8::assemble(&src, &opts);
    let mut best = f64::MAX;
    let mut words = 0;
    for _ in 0..10 {
        let t = Instant::now();
        let asm = pal8::assemble(&src, &opts);
        best = best.min(t.elapsed().as_secs_f64() * 1000.0);
        words = asm.image.len();
    }
    println!("assemble: {lines} lines, {words} words, best of 10: {best:.2} ms");
    // A real program too, when the palbart corpus is at hand (Kermit-12, 6,714 lines).
    if let Ok(dir) = std::env::var("PAL_CORPUS_DIR") {
        let path = std::path::Path::new(&dir).join("bench/bench7k.pal");
        if let Ok(bytes) = std::fs::read(&path) {
            let text: String = bytes.iter().map(|&b| char::from(b & 0x7f)).collect();
            let lines = text.lines().count();
            let src = [pal8::Source::new("bench7k.pal", text)];
            let mut best = f64::MAX;
            for _ in 0..10 {
                let t = Instant::now();
                let _ = pal8::assemble(&src, &opts);
                best = best.min(t.elapsed().as_secs_f64() * 1000.0);
            }
            println!(
                "assemble {}: {lines} lines, best of 10: {best:.2} ms",
                path.display()
            );
        }
    }
}
