//! The permanent symbol table: PAL8 V13's defaults plus the 8/I extras and palbart's additions.
//!
//! Values are from the PAL8 V13 source and the PDP-8/I manuals (see
//! `/work/shared/research/pal8-language.md` §6). Every name is at most six characters, because
//! only six are significant.

/// What a permanent symbol is, which decides how an expression list treats it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PermKind {
    /// A memory-reference instruction (or `I`/`Z`): gets MRI operand handling.
    Mri,
    /// Any other permanent symbol (operate, IOT, constants).
    Plain,
}

/// The permanent symbols: (name, value, kind).
pub(crate) const PERMANENT: &[(&str, u16, PermKind)] = &[
    // Memory reference.
    ("AND", 0o0000, PermKind::Mri),
    ("TAD", 0o1000, PermKind::Mri),
    ("ISZ", 0o2000, PermKind::Mri),
    ("DCA", 0o3000, PermKind::Mri),
    ("JMS", 0o4000, PermKind::Mri),
    ("JMP", 0o5000, PermKind::Mri),
    ("I", 0o0400, PermKind::Mri),
    ("Z", 0o0000, PermKind::Mri),
    // Operate group 1.
    ("NOP", 0o7000, PermKind::Plain),
    ("OPR", 0o7000, PermKind::Plain),
    ("IAC", 0o7001, PermKind::Plain),
    ("BSW", 0o7002, PermKind::Plain),
    ("RAL", 0o7004, PermKind::Plain),
    ("RTL", 0o7006, PermKind::Plain),
    ("RAR", 0o7010, PermKind::Plain),
    ("RTR", 0o7012, PermKind::Plain),
    ("CML", 0o7020, PermKind::Plain),
    ("CMA", 0o7040, PermKind::Plain),
    ("CLL", 0o7100, PermKind::Plain),
    ("CLA", 0o7200, PermKind::Plain),
    ("CIA", 0o7041, PermKind::Plain),
    ("STL", 0o7120, PermKind::Plain),
    ("GLK", 0o7204, PermKind::Plain),
    ("STA", 0o7240, PermKind::Plain),
    // Operate group 2.
    ("HLT", 0o7402, PermKind::Plain),
    ("OSR", 0o7404, PermKind::Plain),
    ("SKP", 0o7410, PermKind::Plain),
    ("SNL", 0o7420, PermKind::Plain),
    ("SZL", 0o7430, PermKind::Plain),
    ("SZA", 0o7440, PermKind::Plain),
    ("SNA", 0o7450, PermKind::Plain),
    ("SMA", 0o7500, PermKind::Plain),
    ("SPA", 0o7510, PermKind::Plain),
    ("LAS", 0o7604, PermKind::Plain),
    // Operate group 3 (MQ) and the KE8/I EAE.
    ("MQL", 0o7421, PermKind::Plain),
    ("MQA", 0o7501, PermKind::Plain),
    ("SWP", 0o7521, PermKind::Plain),
    ("CAM", 0o7621, PermKind::Plain),
    ("ACL", 0o7701, PermKind::Plain),
    ("SCL", 0o7403, PermKind::Plain),
    ("MUY", 0o7405, PermKind::Plain),
    ("DVI", 0o7407, PermKind::Plain),
    ("NMI", 0o7411, PermKind::Plain),
    ("SHL", 0o7413, PermKind::Plain),
    ("ASR", 0o7415, PermKind::Plain),
    ("LSR", 0o7417, PermKind::Plain),
    ("SCA", 0o7441, PermKind::Plain),
    // Interrupt.
    ("IOT", 0o6000, PermKind::Plain),
    ("SKON", 0o6000, PermKind::Plain),
    ("ION", 0o6001, PermKind::Plain),
    ("IOF", 0o6002, PermKind::Plain),
    ("SRQ", 0o6003, PermKind::Plain),
    ("GTF", 0o6004, PermKind::Plain),
    ("RTF", 0o6005, PermKind::Plain),
    ("SGT", 0o6006, PermKind::Plain),
    ("CAF", 0o6007, PermKind::Plain),
    // Console keyboard and teleprinter.
    ("KCF", 0o6030, PermKind::Plain),
    ("KSF", 0o6031, PermKind::Plain),
    ("KCC", 0o6032, PermKind::Plain),
    ("KRS", 0o6034, PermKind::Plain),
    ("KIE", 0o6035, PermKind::Plain),
    ("KRB", 0o6036, PermKind::Plain),
    ("TFL", 0o6040, PermKind::Plain),
    ("TSF", 0o6041, PermKind::Plain),
    ("TCF", 0o6042, PermKind::Plain),
    ("TPC", 0o6044, PermKind::Plain),
    ("TSK", 0o6045, PermKind::Plain),
    ("TLS", 0o6046, PermKind::Plain),
    // High-speed paper tape reader and punch.
    ("RPE", 0o6010, PermKind::Plain),
    ("RSF", 0o6011, PermKind::Plain),
    ("RRB", 0o6012, PermKind::Plain),
    ("RFC", 0o6014, PermKind::Plain),
    ("RCC", 0o6016, PermKind::Plain),
    ("PCE", 0o6020, PermKind::Plain),
    ("PSF", 0o6021, PermKind::Plain),
    ("PCF", 0o6022, PermKind::Plain),
    ("PPC", 0o6024, PermKind::Plain),
    ("PLS", 0o6026, PermKind::Plain),
    // Memory extension.
    ("CDF", 0o6201, PermKind::Plain),
    ("CIF", 0o6202, PermKind::Plain),
    ("CDI", 0o6203, PermKind::Plain),
    ("RDF", 0o6214, PermKind::Plain),
    ("RIF", 0o6224, PermKind::Plain),
    ("RIB", 0o6234, PermKind::Plain),
    ("RMF", 0o6244, PermKind::Plain),
    // palbart: FPP interpreter instructions.
    ("FEXT", 0o0000, PermKind::Mri),
    ("FADD", 0o1000, PermKind::Mri),
    ("FSUB", 0o2000, PermKind::Mri),
    ("FMPY", 0o3000, PermKind::Mri),
    ("FDIV", 0o4000, PermKind::Mri),
    ("FGET", 0o5000, PermKind::Mri),
    ("FPUT", 0o6000, PermKind::Mri),
    ("FNOR", 0o7000, PermKind::Plain),
    ("SQUARE", 0o0001, PermKind::Plain),
    ("SQROOT", 0o0002, PermKind::Plain),
    // palbart: TC01 DECtape.
    ("DTRA", 0o6761, PermKind::Plain),
    ("DTCA", 0o6762, PermKind::Plain),
    ("DTXA", 0o6764, PermKind::Plain),
    ("DTLA", 0o6766, PermKind::Plain),
    ("DTSF", 0o6771, PermKind::Plain),
    ("DTRB", 0o6772, PermKind::Plain),
    ("DTLB", 0o6774, PermKind::Plain),
    // palbart: DF32 / RF08 disk.
    ("DCMA", 0o6601, PermKind::Plain),
    ("DMAR", 0o6603, PermKind::Plain),
    ("DMAW", 0o6605, PermKind::Plain),
    ("DCEA", 0o6611, PermKind::Plain),
    ("DCIM", 0o6611, PermKind::Plain),
    ("DSAC", 0o6612, PermKind::Plain),
    ("DEAL", 0o6615, PermKind::Plain),
    ("DIML", 0o6615, PermKind::Plain),
    ("DEAC", 0o6616, PermKind::Plain),
    ("DIMA", 0o6616, PermKind::Plain),
    ("DFSE", 0o6621, PermKind::Plain),
    ("DFSC", 0o6622, PermKind::Plain),
    ("DISK", 0o6623, PermKind::Plain),
    ("DMAC", 0o6626, PermKind::Plain),
    ("DCXA", 0o6641, PermKind::Plain),
    ("DXAL", 0o6643, PermKind::Plain),
    ("DXAC", 0o6645, PermKind::Plain),
    ("DMMT", 0o6646, PermKind::Plain),
    // palbart: memory parity (MP8/I and the 8/E option).
    ("DPI", 0o6100, PermKind::Plain),
    ("SMP", 0o6101, PermKind::Plain),
    ("SNP", 0o6101, PermKind::Plain),
    ("EPI", 0o6103, PermKind::Plain),
    ("CMP", 0o6104, PermKind::Plain),
    ("CNP", 0o6104, PermKind::Plain),
    ("CEP", 0o6106, PermKind::Plain),
    ("SPO", 0o6107, PermKind::Plain),
    // palbart: TU60 cassette.
    ("KCLR", 0o6700, PermKind::Plain),
    ("KSDR", 0o6701, PermKind::Plain),
    ("KSEN", 0o6702, PermKind::Plain),
    ("KSBF", 0o6703, PermKind::Plain),
    ("KLSA", 0o6704, PermKind::Plain),
    ("KSAF", 0o6705, PermKind::Plain),
    ("KGOA", 0o6706, PermKind::Plain),
    ("KRSB", 0o6707, PermKind::Plain),
    // palbart: 680I terminal multiplexer.
    ("TTINCR", 0o6401, PermKind::Plain),
    ("TTI", 0o6402, PermKind::Plain),
    ("TTO", 0o6404, PermKind::Plain),
    ("TTCL", 0o6411, PermKind::Plain),
    ("TTSL", 0o6412, PermKind::Plain),
    ("TTRL", 0o6414, PermKind::Plain),
    ("TTSKP", 0o6421, PermKind::Plain),
    ("TTXOF", 0o6422, PermKind::Plain),
    ("TTXON", 0o6424, PermKind::Plain),
];

/// The names in DEC PAL8 V13's own permanent table (from PAL8.PA). Only these (and symbols the
/// program FIXTABs) draw RD when `=` changes them; the extras above are ordinary names to PAL8.
pub(crate) const PAL8_V13: &[&str] = &[
    "AND", "TAD", "ISZ", "DCA", "JMS", "JMP", "I", "Z", "NOP", "OPR", "IAC", "BSW", "RAL", "RTL",
    "RAR", "RTR", "CML", "CMA", "CLL", "CLA", "HLT", "OSR", "SKP", "SNL", "SZL", "SZA", "SNA",
    "SMA", "SPA", "CIA", "STL", "GLK", "STA", "LAS", "MQL", "MQA", "SWP", "IOT", "SKON", "ION",
    "IOF", "SRQ", "GTF", "RTF", "SGT", "CAF", "KCF", "KSF", "KCC", "KRS", "KIE", "KRB", "TFL",
    "TSF", "TCF", "TPC", "TSK", "TLS", "RPE", "RSF", "RRB", "RFC", "PCE", "PSF", "PCF", "PPC",
    "PLS", "CDF", "CIF", "RDF", "RIF", "RIB", "RMF",
];

/// pal8's additions that palbart's table lacks: left out in palbart mode, where a forward
/// reference to a label of one of these names must be undefined in pass 1 (0), not the
/// instruction, or pass 1's literal pools would differ from palbart's.
pub(crate) const NOT_IN_PALBART: &[&str] = &[
    "CAM", "SCL", "MUY", "DVI", "NMI", "SHL", "ASR", "LSR", "SCA",
];

/// The pseudo-operations, by their six significant characters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Pseudo {
    Decimal,
    Octal,
    Page,
    Field,
    Reloc,
    Zblock,
    Text,
    Device,
    Filename,
    Expunge,
    Fixtab,
    Fixmri,
    Ifdef,
    Ifndef,
    Ifzero,
    Ifnzro,
    Nopunch,
    Enpunch,
    Xlist,
    Eject,
    Pause,
    Dubl,
    Fltg,
    Ascii,
    /// Accepted and ignored: RIMPUN, BINPUN. (TITLE and BANK are palbart `-a` extras, and
    /// ordinary symbols otherwise, as sources use them as labels.)
    Ignored,
    /// Recognised but not supported: DTORG, SEGMNT.
    Unsupported,
}

/// Look up a pseudo-op by its (already truncated, upper-case) name. ASCII, RIMPUN, BINPUN
/// and SEGMNT are palbart's and only pseudo-ops in palbart mode: DEC sources use such names
/// as symbols (FUTIL's `ASCII`).
pub(crate) fn pseudo(name: &str, palbart: bool) -> Option<Pseudo> {
    if !palbart && matches!(name, "ASCII" | "RIMPUN" | "BINPUN" | "SEGMNT") {
        return None;
    }
    Some(match name {
        "DECIMA" => Pseudo::Decimal,
        "OCTAL" => Pseudo::Octal,
        "PAGE" => Pseudo::Page,
        "FIELD" => Pseudo::Field,
        "RELOC" => Pseudo::Reloc,
        "ZBLOCK" => Pseudo::Zblock,
        "TEXT" => Pseudo::Text,
        "DEVICE" => Pseudo::Device,
        "FILENA" => Pseudo::Filename,
        "EXPUNG" => Pseudo::Expunge,
        "FIXTAB" => Pseudo::Fixtab,
        "FIXMRI" => Pseudo::Fixmri,
        "IFDEF" => Pseudo::Ifdef,
        "IFNDEF" => Pseudo::Ifndef,
        "IFZERO" => Pseudo::Ifzero,
        "IFNZRO" | "IFNZER" => Pseudo::Ifnzro,
        "NOPUNC" => Pseudo::Nopunch,
        "ENPUNC" => Pseudo::Enpunch,
        "XLIST" => Pseudo::Xlist,
        "EJECT" => Pseudo::Eject,
        "PAUSE" => Pseudo::Pause,
        "DUBL" => Pseudo::Dubl,
        "FLTG" => Pseudo::Fltg,
        "ASCII" => Pseudo::Ascii,
        "RIMPUN" | "BINPUN" => Pseudo::Ignored,
        "DTORG" | "SEGMNT" => Pseudo::Unsupported,
        _ => return None,
    })
}
