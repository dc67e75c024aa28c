//! The permanent symbol table: PAL8 V13's defaults plus the 8/I extras and palbart's additions.
//!
//! Values are from the PAL8 V13 source and the PDP-8/I manuals (see
//! `/work/shared/research/pal8-language.md` §6). Every name is at most six characters, because
//! only six are significant.

use crate::SymbolKind;

/// The permanent symbols: (name, value, kind). The kind is [`SymbolKind::Mri`] for the
/// memory-reference instructions (and `I`/`Z`), which get MRI operand handling, and
/// [`SymbolKind::Permanent`] for the rest (operate, IOT, constants).
pub(crate) const PERMANENT: &[(&str, u16, SymbolKind)] = &[
    // Memory reference.
    ("AND", 0o0000, SymbolKind::Mri),
    ("TAD", 0o1000, SymbolKind::Mri),
    ("ISZ", 0o2000, SymbolKind::Mri),
    ("DCA", 0o3000, SymbolKind::Mri),
    ("JMS", 0o4000, SymbolKind::Mri),
    ("JMP", 0o5000, SymbolKind::Mri),
    ("I", 0o0400, SymbolKind::Mri),
    ("Z", 0o0000, SymbolKind::Mri),
    // Operate group 1.
    ("NOP", 0o7000, SymbolKind::Permanent),
    ("OPR", 0o7000, SymbolKind::Permanent),
    ("IAC", 0o7001, SymbolKind::Permanent),
    ("BSW", 0o7002, SymbolKind::Permanent),
    ("RAL", 0o7004, SymbolKind::Permanent),
    ("RTL", 0o7006, SymbolKind::Permanent),
    ("RAR", 0o7010, SymbolKind::Permanent),
    ("RTR", 0o7012, SymbolKind::Permanent),
    ("CML", 0o7020, SymbolKind::Permanent),
    ("CMA", 0o7040, SymbolKind::Permanent),
    ("CLL", 0o7100, SymbolKind::Permanent),
    ("CLA", 0o7200, SymbolKind::Permanent),
    ("CIA", 0o7041, SymbolKind::Permanent),
    ("STL", 0o7120, SymbolKind::Permanent),
    ("GLK", 0o7204, SymbolKind::Permanent),
    ("STA", 0o7240, SymbolKind::Permanent),
    // Operate group 2.
    ("HLT", 0o7402, SymbolKind::Permanent),
    ("OSR", 0o7404, SymbolKind::Permanent),
    ("SKP", 0o7410, SymbolKind::Permanent),
    ("SNL", 0o7420, SymbolKind::Permanent),
    ("SZL", 0o7430, SymbolKind::Permanent),
    ("SZA", 0o7440, SymbolKind::Permanent),
    ("SNA", 0o7450, SymbolKind::Permanent),
    ("SMA", 0o7500, SymbolKind::Permanent),
    ("SPA", 0o7510, SymbolKind::Permanent),
    ("LAS", 0o7604, SymbolKind::Permanent),
    // Operate group 3 (MQ) and the KE8/I EAE.
    ("MQL", 0o7421, SymbolKind::Permanent),
    ("MQA", 0o7501, SymbolKind::Permanent),
    ("SWP", 0o7521, SymbolKind::Permanent),
    ("CAM", 0o7621, SymbolKind::Permanent),
    ("ACL", 0o7701, SymbolKind::Permanent),
    ("SCL", 0o7403, SymbolKind::Permanent),
    ("MUY", 0o7405, SymbolKind::Permanent),
    ("DVI", 0o7407, SymbolKind::Permanent),
    ("NMI", 0o7411, SymbolKind::Permanent),
    ("SHL", 0o7413, SymbolKind::Permanent),
    ("ASR", 0o7415, SymbolKind::Permanent),
    ("LSR", 0o7417, SymbolKind::Permanent),
    ("SCA", 0o7441, SymbolKind::Permanent),
    // Interrupt.
    ("IOT", 0o6000, SymbolKind::Permanent),
    ("SKON", 0o6000, SymbolKind::Permanent),
    ("ION", 0o6001, SymbolKind::Permanent),
    ("IOF", 0o6002, SymbolKind::Permanent),
    ("SRQ", 0o6003, SymbolKind::Permanent),
    ("GTF", 0o6004, SymbolKind::Permanent),
    ("RTF", 0o6005, SymbolKind::Permanent),
    ("SGT", 0o6006, SymbolKind::Permanent),
    ("CAF", 0o6007, SymbolKind::Permanent),
    // Console keyboard and teleprinter.
    ("KCF", 0o6030, SymbolKind::Permanent),
    ("KSF", 0o6031, SymbolKind::Permanent),
    ("KCC", 0o6032, SymbolKind::Permanent),
    ("KRS", 0o6034, SymbolKind::Permanent),
    ("KIE", 0o6035, SymbolKind::Permanent),
    ("KRB", 0o6036, SymbolKind::Permanent),
    ("TFL", 0o6040, SymbolKind::Permanent),
    ("TSF", 0o6041, SymbolKind::Permanent),
    ("TCF", 0o6042, SymbolKind::Permanent),
    ("TPC", 0o6044, SymbolKind::Permanent),
    ("TSK", 0o6045, SymbolKind::Permanent),
    ("TLS", 0o6046, SymbolKind::Permanent),
    // High-speed paper tape reader and punch.
    ("RPE", 0o6010, SymbolKind::Permanent),
    ("RSF", 0o6011, SymbolKind::Permanent),
    ("RRB", 0o6012, SymbolKind::Permanent),
    ("RFC", 0o6014, SymbolKind::Permanent),
    ("RCC", 0o6016, SymbolKind::Permanent),
    ("PCE", 0o6020, SymbolKind::Permanent),
    ("PSF", 0o6021, SymbolKind::Permanent),
    ("PCF", 0o6022, SymbolKind::Permanent),
    ("PPC", 0o6024, SymbolKind::Permanent),
    ("PLS", 0o6026, SymbolKind::Permanent),
    // Memory extension.
    ("CDF", 0o6201, SymbolKind::Permanent),
    ("CIF", 0o6202, SymbolKind::Permanent),
    ("CDI", 0o6203, SymbolKind::Permanent),
    ("RDF", 0o6214, SymbolKind::Permanent),
    ("RIF", 0o6224, SymbolKind::Permanent),
    ("RIB", 0o6234, SymbolKind::Permanent),
    ("RMF", 0o6244, SymbolKind::Permanent),
    // palbart: FPP interpreter instructions.
    ("FEXT", 0o0000, SymbolKind::Mri),
    ("FADD", 0o1000, SymbolKind::Mri),
    ("FSUB", 0o2000, SymbolKind::Mri),
    ("FMPY", 0o3000, SymbolKind::Mri),
    ("FDIV", 0o4000, SymbolKind::Mri),
    ("FGET", 0o5000, SymbolKind::Mri),
    ("FPUT", 0o6000, SymbolKind::Mri),
    ("FNOR", 0o7000, SymbolKind::Permanent),
    ("SQUARE", 0o0001, SymbolKind::Permanent),
    ("SQROOT", 0o0002, SymbolKind::Permanent),
    // palbart: TC01 DECtape.
    ("DTRA", 0o6761, SymbolKind::Permanent),
    ("DTCA", 0o6762, SymbolKind::Permanent),
    ("DTXA", 0o6764, SymbolKind::Permanent),
    ("DTLA", 0o6766, SymbolKind::Permanent),
    ("DTSF", 0o6771, SymbolKind::Permanent),
    ("DTRB", 0o6772, SymbolKind::Permanent),
    ("DTLB", 0o6774, SymbolKind::Permanent),
    // palbart: DF32 / RF08 disk.
    ("DCMA", 0o6601, SymbolKind::Permanent),
    ("DMAR", 0o6603, SymbolKind::Permanent),
    ("DMAW", 0o6605, SymbolKind::Permanent),
    ("DCEA", 0o6611, SymbolKind::Permanent),
    ("DCIM", 0o6611, SymbolKind::Permanent),
    ("DSAC", 0o6612, SymbolKind::Permanent),
    ("DEAL", 0o6615, SymbolKind::Permanent),
    ("DIML", 0o6615, SymbolKind::Permanent),
    ("DEAC", 0o6616, SymbolKind::Permanent),
    ("DIMA", 0o6616, SymbolKind::Permanent),
    ("DFSE", 0o6621, SymbolKind::Permanent),
    ("DFSC", 0o6622, SymbolKind::Permanent),
    ("DISK", 0o6623, SymbolKind::Permanent),
    ("DMAC", 0o6626, SymbolKind::Permanent),
    ("DCXA", 0o6641, SymbolKind::Permanent),
    ("DXAL", 0o6643, SymbolKind::Permanent),
    ("DXAC", 0o6645, SymbolKind::Permanent),
    ("DMMT", 0o6646, SymbolKind::Permanent),
    // palbart: memory parity (MP8/I and the 8/E option).
    ("DPI", 0o6100, SymbolKind::Permanent),
    ("SMP", 0o6101, SymbolKind::Permanent),
    ("SNP", 0o6101, SymbolKind::Permanent),
    ("EPI", 0o6103, SymbolKind::Permanent),
    ("CMP", 0o6104, SymbolKind::Permanent),
    ("CNP", 0o6104, SymbolKind::Permanent),
    ("CEP", 0o6106, SymbolKind::Permanent),
    ("SPO", 0o6107, SymbolKind::Permanent),
    // palbart: TU60 cassette.
    ("KCLR", 0o6700, SymbolKind::Permanent),
    ("KSDR", 0o6701, SymbolKind::Permanent),
    ("KSEN", 0o6702, SymbolKind::Permanent),
    ("KSBF", 0o6703, SymbolKind::Permanent),
    ("KLSA", 0o6704, SymbolKind::Permanent),
    ("KSAF", 0o6705, SymbolKind::Permanent),
    ("KGOA", 0o6706, SymbolKind::Permanent),
    ("KRSB", 0o6707, SymbolKind::Permanent),
    // palbart: 680I terminal multiplexer.
    ("TTINCR", 0o6401, SymbolKind::Permanent),
    ("TTI", 0o6402, SymbolKind::Permanent),
    ("TTO", 0o6404, SymbolKind::Permanent),
    ("TTCL", 0o6411, SymbolKind::Permanent),
    ("TTSL", 0o6412, SymbolKind::Permanent),
    ("TTRL", 0o6414, SymbolKind::Permanent),
    ("TTSKP", 0o6421, SymbolKind::Permanent),
    ("TTXOF", 0o6422, SymbolKind::Permanent),
    ("TTXON", 0o6424, SymbolKind::Permanent),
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
pub(crate) fn pseudo(name: &[u8], palbart: bool) -> Option<Pseudo> {
    if !palbart && matches!(name, b"ASCII" | b"RIMPUN" | b"BINPUN" | b"SEGMNT") {
        return None;
    }
    Some(match name {
        b"DECIMA" => Pseudo::Decimal,
        b"OCTAL" => Pseudo::Octal,
        b"PAGE" => Pseudo::Page,
        b"FIELD" => Pseudo::Field,
        b"RELOC" => Pseudo::Reloc,
        b"ZBLOCK" => Pseudo::Zblock,
        b"TEXT" => Pseudo::Text,
        b"DEVICE" => Pseudo::Device,
        b"FILENA" => Pseudo::Filename,
        b"EXPUNG" => Pseudo::Expunge,
        b"FIXTAB" => Pseudo::Fixtab,
        b"FIXMRI" => Pseudo::Fixmri,
        b"IFDEF" => Pseudo::Ifdef,
        b"IFNDEF" => Pseudo::Ifndef,
        b"IFZERO" => Pseudo::Ifzero,
        b"IFNZRO" | b"IFNZER" => Pseudo::Ifnzro,
        b"NOPUNC" => Pseudo::Nopunch,
        b"ENPUNC" => Pseudo::Enpunch,
        b"XLIST" => Pseudo::Xlist,
        b"EJECT" => Pseudo::Eject,
        b"PAUSE" => Pseudo::Pause,
        b"DUBL" => Pseudo::Dubl,
        b"FLTG" => Pseudo::Fltg,
        b"ASCII" => Pseudo::Ascii,
        b"RIMPUN" | b"BINPUN" => Pseudo::Ignored,
        b"DTORG" | b"SEGMNT" => Pseudo::Unsupported,
        _ => return None,
    })
}
