//! One test per construct. Every expected word is worked out by hand from the PAL-8 rules
//! (octal throughout), not taken from pal8's own output.

use pal8::{Assembly, Options, Record, Severity, Source, assemble};

fn asm_with(text: &str, options: &Options) -> Assembly {
    assemble(&[Source::new("t.pa", text)], options)
}

/// The options for palbart mode.
fn palbart() -> Options {
    Options {
        palbart: true,
        ..Options::default()
    }
}

fn asm(text: &str) -> Assembly {
    asm_with(text, &Options::default())
}

/// Assemble and insist on no errors.
fn clean(text: &str) -> Assembly {
    let a = asm(text);
    let errs: Vec<String> = a
        .diagnostics
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .map(|d| d.render())
        .collect();
    assert!(errs.is_empty(), "unexpected errors:\n{}", errs.join("\n"));
    a
}

fn word(a: &Assembly, addr: u16) -> Option<u16> {
    a.image.get(0, addr)
}

/// Words from 0200 upward, for programs that start at the default origin.
fn from_200(text: &str, n: u16) -> Vec<u16> {
    let a = clean(text);
    (0..n)
        .map(|i| word(&a, 0o200 + i).unwrap_or(0o17777))
        .collect()
}

fn codes(a: &Assembly) -> Vec<&'static str> {
    a.diagnostics.iter().map(|d| d.code).collect()
}

fn error_codes(a: &Assembly) -> Vec<&'static str> {
    a.diagnostics
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .map(|d| d.code)
        .collect()
}

// ----- statements ------------------------------------------------------------------------

#[test]
fn current_page_reference() {
    // TAD B with B at 0201 on page 0200: 1000 | 0200 | 0001.
    assert_eq!(from_200("A,\tTAD B\nB,\t0\n$\n", 2), vec![0o1201, 0o0000]);
}

#[test]
fn page_zero_and_indirect_references() {
    let a = clean("*20\nX,\t0\n*200\n\tTAD X\n\tJMP I X\n\tDCA I 177\n$\n");
    assert_eq!(word(&a, 0o200), Some(0o1020));
    assert_eq!(word(&a, 0o201), Some(0o5420));
    assert_eq!(word(&a, 0o202), Some(0o3577));
}

#[test]
fn several_labels_semicolons_and_dot() {
    let a = clean("*200\nA, B,\tCLA; HLT\n\t.+2\n\tJMP .-1\n$\n");
    assert_eq!(a.symbol("A").map(|s| s.value), Some(0o200));
    assert_eq!(a.symbol("B").map(|s| s.value), Some(0o200));
    assert_eq!(word(&a, 0o200), Some(0o7200));
    assert_eq!(word(&a, 0o201), Some(0o7402));
    assert_eq!(word(&a, 0o202), Some(0o0204)); // . is 0202
    assert_eq!(word(&a, 0o203), Some(0o5202)); // JMP 0202, current page
}

#[test]
fn six_significant_characters_and_case_folding() {
    let a = clean("*200\nabcdefgh,\t0\n\tTAD ABCDEFXX\n$\n");
    assert_eq!(word(&a, 0o201), Some(0o1200));
    assert_eq!(a.symbol("ABCDEF").map(|s| s.value), Some(0o200));
}

#[test]
fn equates_are_plain_values() {
    // ZZ=TAD makes a plain symbol: ZZ 300 is 1000|0300 with no page logic.
    let a = clean("A=5\nZZ=TAD\n*200\n\tA\n\tZZ 300\n\tTAD A\n$\n");
    assert_eq!(word(&a, 0o200), Some(0o0005));
    assert_eq!(word(&a, 0o201), Some(0o1300));
    assert_eq!(word(&a, 0o202), Some(0o1005));
    assert_eq!(
        a.symbol("A").map(|s| s.kind),
        Some(pal8::SymbolKind::Equate)
    );
}

#[test]
fn forward_reference_in_equate_resolves_in_pass_two() {
    let a = clean("X=Y+1\n*200\n\tX\nY,\t0\n$\n");
    assert_eq!(word(&a, 0o200), Some(0o0202));
}

#[test]
fn dollar_ends_assembly() {
    let a = clean("*200\n\tHLT\n$\n\tGARBAGE IGNORED +++\n");
    assert_eq!(word(&a, 0o200), Some(0o7402));
    assert_eq!(a.image.len(), 1);
}

// ----- expressions -----------------------------------------------------------------------

#[test]
fn operators_are_left_to_right() {
    // 7&3 = 3, 3!10 = 13; (2+3)^2 = 12 octal; 1-2 wraps; 7%2 = 3; x%0 = 0.
    let v = from_200(
        "A=2\nB=3\n\t7&3!10\n\tA+B^2\n\t1-2\n\t-1\n\t7%2\n\t5%0\n$\n",
        6,
    );
    assert_eq!(v, vec![0o0013, 0o0012, 0o7777, 0o7777, 0o0003, 0o0000]);
}

#[test]
fn blank_is_inclusive_or() {
    assert_eq!(
        from_200("\tCLA CLL\n\tSMA SZA SNL\n\tCLA!CLL\n$\n", 3),
        vec![0o7300, 0o7560, 0o7300]
    );
}

#[test]
fn character_constants_and_radix() {
    // "A = 0200|0101; DECIMAL 10 = 0012; "; and "<space> are allowed.
    let v = from_200(
        "\t\"A\n\t\"a\n\tDECIMAL\n\t10\n\tOCTAL\n\t10\n\t\" \n$\n",
        5,
    );
    assert_eq!(v, vec![0o0301, 0o0341, 0o0012, 0o0010, 0o0240]);
}

#[test]
fn octal_digit_eight_is_ic() {
    let a = asm("*200\n\t18\n$\n");
    assert_eq!(error_codes(&a), vec!["IC"]);
}

#[test]
fn blank_after_operator_is_ic() {
    let a = asm("A=1\nB=2\n*200\n\tA+ B\n$\n");
    assert!(error_codes(&a).contains(&"IC"));
}

#[test]
fn undefined_symbol_suggests_a_near_name() {
    let a = asm("*200\nSTART,\tJMP STRAT\n$\n");
    assert_eq!(
        a.diagnostics[0].message,
        "undefined symbol STRAT (did you mean START?)"
    );
}

#[test]
fn undefined_symbol_is_us_with_position() {
    let a = asm("*200\n\tTAD FOO\n$\n");
    assert_eq!(error_codes(&a), vec!["US"]);
    let d = &a.diagnostics[0];
    assert_eq!((d.line, d.column), (2, 6));
    assert!(
        d.render()
            .starts_with("t.pa:2:6: error[US]: undefined symbol FOO")
    );
    assert!(d.render().ends_with("\t    ^"), "{}", d.render());
    // The undefined address is 0: TAD 0.
    assert_eq!(word(&a, 0o200), Some(0o1000));
    assert!(a.symbol("FOO").is_some_and(|s| s.undefined));
}

// ----- permanent symbols -----------------------------------------------------------------

#[test]
fn combined_operate_and_iot_symbols() {
    let src =
        "\tCIA\n\tSTL\n\tGLK\n\tSTA\n\tLAS\n\tMQL\n\tMQA\n\tSWP\n\tCAM\n\tACL\n\tSKP\n\tNOP\n$\n";
    assert_eq!(
        from_200(src, 12),
        vec![
            0o7041, 0o7120, 0o7204, 0o7240, 0o7604, 0o7421, 0o7501, 0o7521, 0o7621, 0o7701, 0o7410,
            0o7000
        ]
    );
    let src = "\tCDF 10\n\tCIF CDF 20\n\tRDF\n\tRMF\n\tION\n\tKSF\n\tTLS\n\tRSF\n\tPLS\n$\n";
    assert_eq!(
        from_200(src, 9),
        vec![
            0o6211, 0o6223, 0o6214, 0o6244, 0o6001, 0o6031, 0o6046, 0o6011, 0o6026
        ]
    );
    let src = "\tMUY\n\tDVI\n\tNMI\n\tSHL\n\tASR\n\tLSR\n\tSCL\n\tSCA\n$\n";
    assert_eq!(
        from_200(src, 8),
        vec![
            0o7405, 0o7407, 0o7411, 0o7413, 0o7415, 0o7417, 0o7403, 0o7441
        ]
    );
}

#[test]
fn legal_operate_combinations_are_silent() {
    let a = clean(
        "*200\n\tSZA CLA\n\tCLA MQL\n\tCLA CLL CMA IAC\n\tSMA SZA SNL CLA\n\tTAD (IAC-SKP\n$\n",
    );
    assert_eq!(word(&a, 0o200), Some(0o7640));
    assert_eq!(word(&a, 0o201), Some(0o7621));
    assert_eq!(word(&a, 0o202), Some(0o7341));
    assert_eq!(word(&a, 0o203), Some(0o7760));
    // IAC-SKP is arithmetic: 7001-7410 = -0407 = 7371, a constant in the literal pool.
    assert_eq!(word(&a, 0o377), Some(0o7371));
    assert!(a.diagnostics.is_empty(), "{:?}", codes(&a));
}

#[test]
fn illegal_operate_combinations_are_oc() {
    for src in ["\tRAL SZA\n", "\tCLL SZA\n", "\tSMA MQL\n", "\tIAC!SKP\n"] {
        let a = asm(&format!("*200\n{src}$\n"));
        assert_eq!(error_codes(&a), vec!["OC"], "{src:?}");
    }
    // An operate name as an MRI's address is only a warning (real code does it on purpose).
    let a = asm("*200\n\tTAD CLA\n$\n");
    assert_eq!(codes(&a), vec!["OC", "LG"]);
    assert!(!a.has_errors());
    assert_eq!(word(&a, 0o200), Some(0o1777)); // linked through 0377, which holds 7200
    assert_eq!(word(&a, 0o377), Some(0o7200));
}

// ----- literals and links ----------------------------------------------------------------

#[test]
fn current_page_literals_top_down_with_dedup() {
    let a = clean("*200\n\tTAD (5)\n\tTAD (6)\n\tTAD (5\n\tTAD [7]\n$\n");
    assert_eq!(word(&a, 0o200), Some(0o1377));
    assert_eq!(word(&a, 0o201), Some(0o1376));
    assert_eq!(word(&a, 0o202), Some(0o1377));
    assert_eq!(word(&a, 0o203), Some(0o1177));
    assert_eq!(word(&a, 0o377), Some(0o0005));
    assert_eq!(word(&a, 0o376), Some(0o0006));
    assert_eq!(word(&a, 0o177), Some(0o0007));
}

#[test]
fn nested_literals_and_instruction_literals() {
    // ((5 stores 5 at 0377, then the address 0377 at 0376.
    let a = clean("*200\n\tTAD ((5\n\tTAD (JMP I 0\n\tTAD (CDF 10)\n$\n");
    assert_eq!(word(&a, 0o377), Some(0o0005));
    assert_eq!(word(&a, 0o376), Some(0o0377));
    assert_eq!(word(&a, 0o200), Some(0o1376));
    assert_eq!(word(&a, 0o375), Some(0o5400));
    assert_eq!(word(&a, 0o374), Some(0o6211));
}

#[test]
fn literal_after_operand() {
    // (5)+1 is the literal's address plus one.
    let a = clean("*200\n\t(5)+1\n$\n");
    assert_eq!(word(&a, 0o200), Some(0o0400));
}

#[test]
fn off_page_reference_generates_a_link() {
    let a = asm("*200\n\tJMP FAR\n\tJMS I (FAR\n*1000\nFAR,\tHLT\n$\n");
    // The link for 1000 goes to 0377; JMS I (FAR shares it.
    assert_eq!(word(&a, 0o200), Some(0o5777));
    assert_eq!(word(&a, 0o201), Some(0o4777));
    assert_eq!(word(&a, 0o377), Some(0o1000));
    assert_eq!(a.links, 1);
    assert_eq!(codes(&a), vec!["LG"]);
    assert!(!a.has_errors());
    assert!(a.listing_text(true).contains("5777'"));
}

#[test]
fn link_on_page_zero_uses_the_page_bit() {
    // palbart (and PAL8's BOOT listing) set the current-page bit: JMP I 0177 from page 0 = 5777.
    let a = asm("*1\n\tJMP FAR\n*1000\nFAR,\tHLT\n$\n");
    assert_eq!(word(&a, 1), Some(0o5777));
    assert_eq!(word(&a, 0o177), Some(0o1000));
}

#[test]
fn links_disabled_is_lg_error() {
    let options = Options {
        links: false,
        ..Options::default()
    };
    let a = asm_with("*200\n\tJMP FAR\n*1000\nFAR,\tHLT\n$\n", &options);
    assert_eq!(error_codes(&a), vec!["LG"]);
    assert_eq!(word(&a, 0o200), Some(0o5000));
}

#[test]
fn indirect_off_page_is_ii() {
    let a = asm("*200\n\tJMP I FAR\n*1000\nFAR,\tHLT\n$\n");
    assert_eq!(error_codes(&a), vec!["II"]);
}

#[test]
fn z_off_page_zero_is_iz() {
    let a = asm("*200\n\tTAD Z 300\n$\n");
    assert_eq!(error_codes(&a), vec!["IZ"]);
    let b = asm_with("*200\n\tTAD Z 300\n$\n", &palbart());
    assert!(!b.has_errors());
}

#[test]
fn literals_dump_at_page_change_in_palbart_order() {
    let a = clean("*200\n\tTAD (1\n\tTAD [2\n*400\n\tTAD (3\n$\n");
    // *400 dumps page 1's pool (0377); $ dumps page 2 (0577) then page 0 (0177).
    let r = &a.records;
    let expected = [
        Record::Origin(0o200),
        Record::Origin(0o200),
        Record::Data(0o1377),
        Record::Data(0o1177),
        Record::Origin(0o377),
        Record::Data(0o0001),
        Record::Origin(0o400),
        Record::Data(0o1377),
        Record::Origin(0o577),
        Record::Data(0o0003),
        Record::Origin(0o177),
        Record::Data(0o0002),
    ];
    assert_eq!(r.as_slice(), &expected);
}

#[test]
fn code_running_into_literals_is_pe_and_ze() {
    let a = asm("*200\n\tTAD (5\n\tZBLOCK 176\n\tHLT\n$\n");
    assert!(error_codes(&a).contains(&"PE"), "{:?}", codes(&a));
    let b = asm("*0\n\tTAD [5\n\tZBLOCK 176\n\tHLT\n$\n");
    assert!(error_codes(&b).contains(&"ZE"), "{:?}", codes(&b));
}

// ----- pseudo-ops ------------------------------------------------------------------------

#[test]
fn page_and_field() {
    let a = clean("*200\n\tHLT\n\tPAGE\n\tIAC\n\tPAGE 5\n\tCLA\n\tFIELD 1\n\tCML\n$\n");
    assert_eq!(word(&a, 0o400), Some(0o7001));
    assert_eq!(word(&a, 0o1200), Some(0o7200));
    assert_eq!(a.image.get(1, 0o200), Some(0o7020));
    assert!(a.records.contains(&Record::Field(1)));
}

#[test]
fn page_at_page_start_does_nothing() {
    let a = clean("\tPAGE\n\tHLT\n$\n");
    assert_eq!(a.records, vec![Record::Origin(0o200), Record::Data(0o7402)]);
}

#[test]
fn text_device_filename() {
    assert_eq!(
        from_200("\tTEXT /AB/\n\tTEXT \"ABC\"\n$\n", 4),
        vec![0o0102, 0o0000, 0o0102, 0o0300]
    );
    assert_eq!(
        from_200("\tDEVICE DSK\n\tFILENAME PIP.SV\n$\n", 6),
        vec![0o0423, 0o1300, 0o2011, 0o2000, 0o0000, 0o2326]
    );
}

#[test]
fn text_keeps_semicolons_and_slashes() {
    // ";" = 73 & 77 = 73, "/" = 57: /;// packs ;/ = 7357 and the terminator word.
    assert_eq!(from_200("\tTEXT |;/|\n$\n", 2), vec![0o7357, 0o0000]);
}

#[test]
fn zblock() {
    let a = clean("*200\n\tZBLOCK 3\n\tHLT\n$\n");
    assert_eq!(word(&a, 0o202), Some(0));
    assert_eq!(word(&a, 0o203), Some(0o7402));
}

#[test]
fn conditionals_nest_and_span_lines() {
    let src = "A=0\nIFZERO A <\n\t1\nIFNZRO A <\n\t2\n>\n\t3\n>\nIFDEF A <4>\nIFNDEF A <5>\nIFDEF NONE <6\n<7>\n>\n\t10\n$\n";
    assert_eq!(from_200(src, 4), vec![1, 3, 4, 0o10]);
}

#[test]
fn ifdef_sees_only_earlier_definitions() {
    // B is defined later: IFDEF B is false in both passes.
    let a = clean("IFDEF B <1>\n\t2\nB=1\n$\n");
    assert_eq!(word(&a, 0o200), Some(2));
}

#[test]
fn unclosed_conditional_is_ph() {
    let a = asm("IFZERO 1 <\n\tHLT\n$\n");
    // $ inside skipped text is skipped too (PAL8), so the end is reached inside the conditional.
    assert!(error_codes(&a).contains(&"PH"), "{:?}", codes(&a));
}

#[test]
fn expunge_fixmri_fixtab() {
    let a = asm("EXPUNGE\nFIXMRI LDA=1000\nFIXTAB\n*200\n\tLDA I 5\n\tCLA\n$\n");
    assert_eq!(word(&a, 0o200), Some(0o1405));
    assert_eq!(error_codes(&a), vec!["US"]); // CLA is gone
    assert_eq!(
        a.symbol("LDA").map(|s| (s.kind, s.value)),
        Some((pal8::SymbolKind::Mri, 0o1000))
    );
    assert!(a.symbol("TAD").is_none()); // built-ins are not listed
    let b = clean("FIXMRI FOO=4000\n*200\n\tFOO I 5\n$\n");
    assert_eq!(word(&b, 0o200), Some(0o4405));
}

#[test]
fn reloc_assembles_for_another_address() {
    let a = clean("*200\n\tRELOC 4000\nA,\tJMP A\n\tRELOC\nB,\t0\n$\n");
    assert_eq!(a.symbol("A").map(|s| s.value), Some(0o4000));
    assert_eq!(word(&a, 0o200), Some(0o5200)); // JMP 4000 on logical page 4000
    assert_eq!(a.symbol("B").map(|s| s.value), Some(0o201));
}

#[test]
fn nopunch_keeps_words_off_the_tape() {
    let a = clean("*200\n\t1\n\tNOPUNCH\n\t2\n\tENPUNCH\n\t3\n$\n");
    assert_eq!(
        a.records,
        vec![
            Record::Origin(0o200),
            Record::Origin(0o200),
            Record::Data(1),
            Record::Data(3),
        ]
    );
}

#[test]
fn dubl_and_fltg() {
    // DUBL 1 = 0000 0001; DUBL -1 = 7777 7777; FLTG 1.0 = 0001 2000 0000.
    let a = clean("*200\n\tDUBL\n1\n-1\n\tFLTG\n1.0\n\tHLT\n$\n");
    let v: Vec<u16> = (0o200..0o210)
        .map(|x| word(&a, x).unwrap_or(0o17777))
        .collect();
    assert_eq!(v, vec![0, 1, 0o7777, 0o7777, 1, 0o2000, 0, 0o7402]);
}

#[test]
fn several_sources_are_one_program() {
    let a = assemble(
        &[
            Source::new("param.pa", "K=17\n"),
            Source::new("prog.pa", "*200\n\tTAD K\n$\n"),
        ],
        &Options::default(),
    );
    assert!(!a.has_errors());
    assert_eq!(a.image.get(0, 0o200), Some(0o1017));
    let t = a.listing_text(true);
    let (Some(first), Some(second)) = (t.find("param.pa"), t.find("prog.pa")) else {
        panic!("file headers missing:\n{t}");
    };
    assert!(first < second, "{t}");
    assert!(t.contains("    2 00200  1017"), "{t}");
}

// ----- errors ----------------------------------------------------------------------------

#[test]
fn duplicate_label_is_id() {
    let a = asm("*200\nA,\t0\nA,\t0\n$\n");
    assert_eq!(error_codes(&a), vec!["ID"]);
}

#[test]
fn undefined_origin_is_uo() {
    let a = asm("*FOO\n\tHLT\n$\n");
    assert!(error_codes(&a).contains(&"UO"));
}

#[test]
fn redefining_a_permanent_symbol_is_rd_in_pal8_mode() {
    let a = asm("CLA=7600\n$\n");
    assert_eq!(codes(&a), vec!["RD"]);
    assert!(!a.has_errors());
}

#[test]
fn location_overflow_is_ov() {
    let a = asm("*7777\n\tHLT\n\tHLT\n$\n");
    assert_eq!(error_codes(&a), vec!["OV"]);
    let b = asm("*200\n\tZBLOCK 7700\n$\n");
    assert_eq!(error_codes(&b), vec!["OV"]);
    let c = clean("*7777\n\tHLT\n$\n");
    assert_eq!(word(&c, 0o7777), Some(0o7402));
}

#[test]
fn all_errors_are_reported_in_one_run() {
    let a = asm("*200\n\tTAD X1\n\tTAD X2\n\tRAL SZA\n$\n");
    assert_eq!(error_codes(&a), vec!["US", "US", "OC"]);
    assert_eq!(a.error_count(), 3);
}

#[test]
fn bin_tape_starts_with_palbarts_origin() {
    // BIN: 240 leader frames, then origin 0200 for the pass, then *20's origin.
    let a = clean("*20\n\tHLT\n$\n");
    let t = a.bin();
    assert_eq!(&t[240..246], &[0o102, 0o000, 0o100, 0o020, 0o074, 0o002]);
}

#[test]
fn palbart_mode_quirks() {
    let p = palbart();
    // 4000+4000 is 10000 in palbart's 16-bit arithmetic, so IFNZRO is true; in PAL8 it is 0.
    let src = "IFNZRO 4000+4000 <1>\n\t2\n$\n";
    assert_eq!(asm_with(src, &p).image.get(0, 0o200), Some(1));
    assert_eq!(asm(src).image.get(0, 0o200), Some(2));
    // A difference divided is signed in palbart: (1-3)%2 = -1 = 7777; PAL8: 7776/2 = 3777.
    let src = "*200\n\t1-3%2\n$\n";
    assert_eq!(asm_with(src, &p).image.get(0, 0o200), Some(0o7777));
    assert_eq!(asm(src).image.get(0, 0o200), Some(0o3777));
}

#[test]
fn field_dumps_all_pools_then_sets_field_and_origin() {
    let a = clean("*200\n\tTAD (1\n\tTAD [2\n\tFIELD\n\tTAD (1\n$\n");
    // FIELD with no argument is the next field; page 1's pool, then page 0's, then the field
    // record and origin 0200; the new field starts with empty pools (the literal is new).
    let expected = [
        Record::Origin(0o200),
        Record::Origin(0o200),
        Record::Data(0o1377),
        Record::Data(0o1177),
        Record::Origin(0o377),
        Record::Data(1),
        Record::Origin(0o177),
        Record::Data(2),
        Record::Field(1),
        Record::Origin(0o200),
        Record::Data(0o1377),
        Record::Origin(0o377),
        Record::Data(1),
    ];
    assert_eq!(a.records.as_slice(), &expected);
    assert_eq!(a.image.get(1, 0o377), Some(1));
}

#[test]
fn reloc_literal_dump_differs_between_modes() {
    let src = "*200\n\tTAD (5\n\tRELOC 4000\n\tHLT\n\tRELOC\n$\n";
    // PAL8 dumps the literal at RELOC and re-origins the code; palbart dumps it at $.
    let a = clean(src);
    assert_eq!(
        a.records,
        vec![
            Record::Origin(0o200),
            Record::Origin(0o200),
            Record::Data(0o1377),
            Record::Origin(0o377),
            Record::Data(5),
            Record::Origin(0o201),
            Record::Data(0o7402),
        ]
    );
    let p = asm_with(src, &palbart());
    assert_eq!(
        p.records,
        vec![
            Record::Origin(0o200),
            Record::Origin(0o200),
            Record::Data(0o1377),
            Record::Data(0o7402),
            Record::Origin(0o377),
            Record::Data(5),
        ]
    );
    assert_eq!(a.image, p.image);
}

#[test]
fn tabs_in_text_and_after_quote() {
    let p = palbart();
    // palbart expands tabs to blanks first: in "\tTEXT /A\tB/" the second tab is at display
    // column 15 (0-based), so it becomes one blank (to column 16): "A B" = 0140 0200.
    let a = asm_with("\tTEXT /A\tB/\n\t\"\t\n$\n", &p);
    assert_eq!(a.image.get(0, 0o200), Some(0o0140)); // A, blank
    assert_eq!(a.image.get(0, 0o201), Some(0o0200)); // B, terminator
    assert_eq!(a.image.get(0, 0o202), Some(0o0240)); // "<tab> is a blank in palbart
    // PAL8 mode: the tab in TEXT is IC and skipped; "<tab> is 0211.
    let b = asm("\tTEXT /A\tB/\n\t\"\t\n$\n");
    assert_eq!(error_codes(&b), vec!["IC"]);
    assert_eq!(b.image.get(0, 0o200), Some(0o0102));
    assert_eq!(b.image.get(0, 0o202), Some(0o0211));
}

#[test]
fn xlist_leaves_lines_out_of_the_listing() {
    let a = clean("\t1\n\tXLIST\n\t2\n\tXLIST\n\t3\n$\n");
    let lines: Vec<usize> = a.listing.iter().map(|l| l.line).collect();
    assert_eq!(lines, vec![1, 5, 6]);
    assert_eq!(a.image.len(), 3);
}

#[test]
fn listing_text_has_words_symbols_and_totals() {
    let a = asm("*200\nA,\tTAD B\nB,\tJMP FAR\n*1000\nFAR,\tHLT\n$\n");
    let t = a.listing_text(true);
    assert!(t.contains("    2 00200  1201   A,\tTAD B"), "{t}");
    assert!(t.contains("    3 00201  5777'  B,\tJMP FAR"), "{t}");
    assert!(t.contains("      00377  1000"), "{t}");
    assert!(t.contains(" FAR    01000"), "{t}");
    assert!(t.contains("No detected errors"), "{t}");
    assert!(t.contains("1 link generated"), "{t}");
}

#[test]
fn forward_equate_is_defined_for_ifdef_in_both_passes() {
    // A=B with B later still defines A in pass 1 (palbart), so IFDEF A is true in both passes
    // and B's location agrees between them (no phase error).
    let a = clean("A=B\nIFDEF A <1>\nB,\t2\n\tTAD A\n$\n");
    assert_eq!(word(&a, 0o200), Some(1));
    assert_eq!(a.symbol("B").map(|s| s.value), Some(0o201));
    assert_eq!(word(&a, 0o202), Some(0o1201));
}

#[test]
fn i_after_the_address_is_part_of_the_address() {
    // TAD 10 I: the address is 10|400 = 0410, off page 0200, so a link (palbart and PAL8's
    // "rest of the line is the address" agree).
    let a = asm("*200\n\tTAD 10 I\n\tTAD I 10\n\tI\n$\n");
    assert_eq!(word(&a, 0o200), Some(0o1777));
    assert_eq!(word(&a, 0o377), Some(0o0410));
    assert_eq!(word(&a, 0o201), Some(0o1410));
    assert_eq!(word(&a, 0o202), Some(0o0400)); // a lone I is 0400
}

#[test]
fn dubl_constants_inside_a_false_conditional_are_skipped() {
    // The IFZERO line does not start with a number, so it ends DUBL mode; the skipped 5 is
    // not a constant, and 7 after the conditional is a plain word.
    let a = clean("\tDUBL\n2\nIFZERO 1 <\n5\n>\n7\n$\n");
    assert_eq!(word(&a, 0o200), Some(0));
    assert_eq!(word(&a, 0o201), Some(2));
    assert_eq!(word(&a, 0o202), Some(7));
    assert_eq!(a.image.len(), 3);
}

// ----- PAL8's expression chain (default mode) ----------------------------------------------
// PAL8.PA's EXP reads one left-to-right chain in which a blank is the OR operator (OPTABL sends
// SPACE and `!` to OP5); palbart ORs blank-separated expressions instead.

#[test]
fn blank_is_an_or_operator_inside_the_chain() {
    // CDF 40-50: (6201!0040)-0050 = 6241-0050 = 6171 (DEC's FCOM45.BN); 1 2+3 = (1!2)+3 = 6;
    // 4 3&1 = (4!3)&1 = 1. The literals: (SZA CLA-CLA = (7440!7200)-7200 = 7640-7200 = 0440
    // and (SKP CLA-SZA = (7410!7200)-7440 = 7610-7440 = 0150 (DEC's SET.SV), at 0377, 0376.
    let src = "*200\n\tCDF 40-50\n\t1 2+3\n\t4 3&1\n\tTAD (SZA CLA-CLA\n\tTAD (SKP CLA-SZA\n$\n";
    let a = clean(src);
    let words: Vec<_> = (0o200..0o205).map(|x| word(&a, x)).collect();
    assert_eq!(
        words,
        [0o6171, 0o0006, 0o0001, 0o1377, 0o1376].map(Some).to_vec()
    );
    assert_eq!(word(&a, 0o377), Some(0o0440));
    assert_eq!(word(&a, 0o376), Some(0o0150));
    assert!(a.diagnostics.is_empty(), "{:?}", codes(&a));
    // palbart: 6201|(40-50) = 6201|7770 = 7771; 1|(2+3) = 5; 4|(3&1) = 5; 7440|(7200-7200)
    // = 7440 and 7410|(7200-7440) = 7410|7540 = 7550.
    let b = asm_with(src, &palbart());
    let words: Vec<_> = (0o200..0o203).map(|x| word(&b, x)).collect();
    assert_eq!(words, [0o7771, 0o0005, 0o0005].map(Some).to_vec());
    assert_eq!(word(&b, 0o377), Some(0o7440));
    assert_eq!(word(&b, 0o376), Some(0o7550));
}

#[test]
fn dot_minus_dot_after_a_blank_is_not_zero() {
    // CDF .-. at 3610 (MUSIC.PA, overwritten at run time): (6201!3610)-3610 = 7611-3610
    // = 4001 in PAL8, 6201|(3610-3610) = 6201 in palbart.
    let src = "*3610\n\tCDF .-.\n$\n";
    assert_eq!(clean(src).image.get(0, 0o3610), Some(0o4001));
    assert_eq!(asm_with(src, &palbart()).image.get(0, 0o3610), Some(0o6201));
}

#[test]
fn origin_takes_the_whole_expression() {
    // U/W FOCAL's instruction origins. FENT&177 = 3007&0177 = 0007, on page 0: TAD 7 = 1007.
    // CLA CLL RTL = 7200!7100!7006 = 7306. SM1 = CMA STL RAL = 7040!7120!7004 = 7164, and
    // CLA SM1 = 7364.
    let src = "FENT=3007\nSM1=CMA STL RAL\n*TAD FENT&177 /WIERD!\n\t1\n*CLA CLL RTL\n\t2\n\
               *CLA SM1\n\t3\n$\n";
    let a = clean(src);
    assert_eq!(word(&a, 0o1007), Some(1));
    assert_eq!(word(&a, 0o7306), Some(2));
    assert_eq!(word(&a, 0o7364), Some(3));
    assert_eq!(a.image.len(), 3);
    // palbart takes one blank-free expression and assembles the rest as a word there:
    // *TAD gives TAD's value 1000 as the origin, then FENT&177 = 0007 at 1000 and 1 at 1001.
    let b = asm_with(src, &palbart());
    assert_eq!(b.image.get(0, 0o1000), Some(0o0007));
    assert_eq!(b.image.get(0, 0o1001), Some(1));
    // *CLA: origin 7200, CLL RTL = 7106 at 7200, 2 at 7201; then *CLA again: SM1 = 7164 at
    // 7200 and 3 at 7201, over them (palbart's U/W FOCAL loses FLEX's words this way).
    assert_eq!(b.image.get(0, 0o7200), Some(0o7164));
    assert_eq!(b.image.get(0, 0o7201), Some(3));
    assert_eq!(b.image.get(0, 0o7306), None);
}

#[test]
fn mri_rule_applies_only_at_the_start_of_the_chain() {
    // At 0200. TAD I 10 = 1000|0400|0010 = 1410; TAD Z 10 = 1010; TAD 5 3: the address is
    // the chain 5!3 = 7, so 1007; TAD 5-3 = 1002. TAD+1: no blank after TAD, so a plain sum
    // 1001. A lone TAD is 1000. I and Z are no MRIs to PAL8: I 5 = 0405, Z 5 = 0005.
    let v = from_200(
        "\tTAD I 10\n\tTAD Z 10\n\tTAD 5 3\n\tTAD 5-3\n\tTAD+1\n\tTAD\n\tI 5\n\tZ 5\n$\n",
        8,
    );
    assert_eq!(
        v,
        vec![
            0o1410, 0o1010, 0o1007, 0o1002, 0o1001, 0o1000, 0o0405, 0o0005
        ]
    );
    // Z with a current-page address is IZ; a current-page address gets the page bit:
    // TAD Z 300 at 0200 = 1000|0200|0100 = 1300 (with IZ).
    let a = asm("*200\n\tTAD Z 300\n$\n");
    assert_eq!(error_codes(&a), vec!["IZ"]);
    assert_eq!(word(&a, 0o200), Some(0o1300));
    // An MRI later in the chain is a plain value, and PAL8 swallows the blank after it, so
    // `1 TAD 5` is IC (the 5 is skipped): 0001!1000 = 1001.
    let a = asm("*200\n\t1 TAD 5\n$\n");
    assert_eq!(error_codes(&a), vec!["IC"]);
    assert_eq!(word(&a, 0o200), Some(0o1001));
    // An I with no address after it is IC; the word keeps the opcode and the I bit.
    let a = asm("*200\n\tJMP I\n$\n");
    assert_eq!(error_codes(&a), vec!["IC"]);
    assert_eq!(word(&a, 0o200), Some(0o5400));
}

#[test]
fn a_sign_after_a_blank_is_ic_in_pal8_mode() {
    // A=5, B=2. PAL8 takes a sign only at the start of a chain: in `A -B` the `-` is IC and
    // skipped, leaving A!B = 7; palbart reads A|(-B) = 5|7776 = 7777. The same holds in an
    // MRI's address: TAD 5 -3 addresses 5!3 = 7 (1007, IC).
    let src = "A=5\nB=2\n*200\n\tA -B\n\tTAD 5 -3\n$\n";
    let a = asm(src);
    assert_eq!(error_codes(&a), vec!["IC", "IC"]);
    assert_eq!(word(&a, 0o200), Some(0o0007));
    assert_eq!(word(&a, 0o201), Some(0o1007));
    let b = asm_with(src, &palbart());
    assert_eq!(b.image.get(0, 0o200), Some(0o7777));
    // A leading sign is fine, in a literal too: -B = 7776, (-1 = 7777 at 0377.
    assert_eq!(
        from_200("B=2\n\t-B\n\tTAD (-1\n$\n", 2),
        vec![0o7776, 0o1377]
    );
}

#[test]
fn chain_ends_at_brackets_and_an_operator_at_the_end_is_ic() {
    // A trailing blank before a comment is harmless; a trailing + is IC (the value so far
    // stays: 5). (3)+1: the literal's address 0377 plus 1 = 0400.
    let a = asm("*200\n\t5 /x\n\t5+\n\t(3)+1\n$\n");
    assert_eq!(error_codes(&a), vec!["IC"]);
    assert_eq!(word(&a, 0o200), Some(5));
    assert_eq!(word(&a, 0o201), Some(5));
    assert_eq!(word(&a, 0o202), Some(0o0400));
}

#[test]
fn operate_check_option() {
    // SZL CLL = 7430!7100 = 7530 (SPA SZL: 0100 is SMA in group 2), CREF's genuine slip.
    let src = "*200\n\tSZL CLL\n\tTAD CLA\n$\n";
    let with = |operate_check| Options {
        operate_check,
        ..Options::default()
    };
    let e = asm_with(src, &with(pal8::OperateCheck::Error));
    assert_eq!(error_codes(&e), vec!["OC"]);
    let w = asm_with(src, &with(pal8::OperateCheck::Warn));
    assert!(!w.has_errors());
    assert_eq!(codes(&w), vec!["OC", "OC", "LG"]);
    let o = asm_with(src, &with(pal8::OperateCheck::Off));
    assert_eq!(codes(&o), vec!["LG"]);
    for a in [&e, &w, &o] {
        assert_eq!(word(a, 0o200), Some(0o7530));
        assert_eq!(word(a, 0o201), Some(0o1777)); // TAD CLA via the link at 0377 (7200)
    }
    // Arithmetic makes a constant, not an instruction: no OC for SZA CLA-CLA or CDF 40-50.
    let a = clean("*200\n\tSZA CLA-CLA\n\tCDF 40-50\n\tIAC-SKP RAL\n$\n");
    assert!(a.diagnostics.is_empty(), "{:?}", codes(&a));
}
