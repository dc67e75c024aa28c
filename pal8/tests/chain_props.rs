//! Properties of PAL8's left-to-right chain (default mode) against palbart's blank-separated
//! lists, on random operands: the formulas are PAL8.PA's OP5 (blank = `!`) applied strictly
//! left to right, and palbart's OR of whole expressions.

use pal8::{Options, Source, assemble};
use proptest::prelude::*;

fn word(text: &str, palbart: bool) -> Option<u16> {
    let options = Options {
        palbart,
        ..Options::default()
    };
    let a = assemble(&[Source::new("p.pa", text)], &options);
    assert!(!a.has_errors(), "{text:?}: {:?}", a.diagnostics);
    a.image.get(0, 0o200)
}

proptest! {
    #[test]
    fn blank_then_operator_is_left_to_right(a in 0u16..0o10000, b in 0u16..0o10000,
                                              c in 0u16..0o10000, op in 0usize..4) {
        let sym = ['+', '-', '&', '!'][op];
        let f = |x: u16, y: u16| match sym {
            '+' => x.wrapping_add(y),
            '-' => x.wrapping_sub(y),
            '&' => x & y,
            _ => x | y,
        };
        let src = format!("*200\n\t{a:o} {b:o}{sym}{c:o}\n$\n");
        prop_assert_eq!(word(&src, false), Some(f(a | b, c) & 0o7777));
        prop_assert_eq!(word(&src, true), Some(a | (f(b, c) & 0o7777)));
    }

    #[test]
    fn origin_is_the_whole_chain(a in 0o200u16..0o7000, b in 0u16..0o10) {
        // `*a b` then a word: PAL8 puts it at a!b; palbart at a, with b assembled there first.
        let src = format!("*{a:o} {b:o}\n\t7\n$\n");
        let pal8 = assemble(&[Source::new("p.pa", src.as_str())], &Options::default());
        prop_assert_eq!(pal8.image.get(0, a | b), Some(7));
        prop_assert_eq!(pal8.image.len(), 1);
    }
}
