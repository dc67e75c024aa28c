//! Expressions: operands, left-to-right operators, blank-separated lists, the MRI operand rule
//! with page and link resolution, and the operate-group check (pal8's own `OC` error).

use crate::engine::{Engine, Name, is_letter};
use crate::permanent;
use crate::{OperateCheck, SymbolKind};

/// Operate/IOT classes of the permanent symbols in a term, for the combination check.
const G1: u8 = 1;
const G2: u8 = 2;
const G3: u8 = 4;
const GIOT: u8 = 8;
/// Any operate symbol, including the group-neutral NOP and CLA (only for the MRI check).
pub(crate) const GOPR: u8 = 16;

/// How deeply literals may nest before error BE (also bounds the recursion).
const MAX_LITERAL_DEPTH: u32 = 32;

/// One blank-free expression.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Term {
    /// The value before masking to 12 bits (palbart computes in C ints and masks late; in
    /// PAL8 mode this is always already 12 bits).
    pub(crate) value: i32,
    pub(crate) defined: bool,
    /// A lone symbol of MRI type (`TAD`, `I`, `Z`, a FIXMRI symbol).
    pub(crate) mri: bool,
    /// The lone symbol was `Z`.
    pub(crate) zero: bool,
    /// The lone symbol was the permanent `I` or `Z` (which PAL8 flags as such, not as MRIs).
    pub(crate) iz: bool,
    /// Operate/IOT classes of the permanent symbols used.
    pub(crate) groups: u8,
    /// Column of the first character.
    pub(crate) col: usize,
    /// The operand was a literal `(…)` or `[…]`.
    pub(crate) literal: bool,
}

/// The value of an expression list.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ListValue {
    pub(crate) value: u16,
    /// The unmasked value (differs from `value` only in palbart mode), which IFZERO/IFNZRO test.
    pub(crate) raw: i32,
    pub(crate) defined: bool,
    /// A link was generated for an off-page reference.
    pub(crate) link: bool,
}

impl ListValue {
    /// A 12-bit word, whose unmasked value is the word itself.
    pub(crate) fn word(value: u16, defined: bool, link: bool) -> Self {
        ListValue {
            value,
            raw: i32::from(value),
            defined,
            link,
        }
    }

    /// An unmasked value (palbart's wider arithmetic) and its 12-bit word; no link.
    pub(crate) fn raw(raw: i32, defined: bool) -> Self {
        ListValue {
            value: mask(raw),
            raw,
            defined,
            link: false,
        }
    }
}

/// The operate class of a permanent symbol's value (0 for neutral ones: NOP/OPR and CLA,
/// which are legal in every group).
fn group_of(v: u16) -> u8 {
    match v & 0o7000 {
        0o7000 => {
            if v == 0o7000 || v == 0o7200 {
                0
            } else if v & 0o400 == 0 {
                G1
            } else if v & 1 == 0 {
                G2
            } else {
                G3
            }
        }
        0o6000 => GIOT,
        _ => 0,
    }
}

pub(crate) fn group_name(g: u8) -> &'static str {
    match g {
        G1 => "group 1 operate",
        G2 => "group 2 operate",
        G3 => "group 3 operate",
        _ => "IOT",
    }
}

/// Apply a binary operator. PAL8 works in unsigned 12 bits throughout (division by zero gives
/// 0); palbart works in C ints, so `%` of a negative difference is a signed division and a sum
/// may carry past 12 bits until the value is used.
pub(crate) fn apply(op: char, a: i32, b: i32, palbart: bool) -> i32 {
    let v = match op {
        '+' => a.wrapping_add(b),
        '-' => a.wrapping_sub(b),
        '!' => a | b,
        '&' => a & b,
        '^' => a.wrapping_mul(b),
        '%' => a.checked_div(b).unwrap_or(0),
        _ => a,
    };
    if palbart {
        // palbart's values are C shorts.
        i32::from(v as i16)
    } else {
        v & 0o7777
    }
}

pub(crate) fn mask(v: i32) -> u16 {
    (v & 0o7777) as u16
}

pub(crate) fn starts_operand(c: char) -> bool {
    is_letter(c) || c.is_ascii_digit() || matches!(c, '.' | '"' | '(' | '[')
}

/// An operand, or the sign that may start an expression.
fn starts_expression(c: char) -> bool {
    starts_operand(c) || c == '-' || c == '+'
}

/// A binary operator (a blank is one too in PAL8's chain, handled there).
pub(crate) fn is_operator(c: char) -> bool {
    matches!(c, '+' | '-' | '!' | '&' | '^' | '%')
}

/// The permanent `I` and `Z`, which PAL8 flags as such (not as MRIs).
pub(crate) fn is_iz(name: Name, perm: bool) -> bool {
    perm && (name == "I" || name == "Z")
}

impl Engine<'_> {
    /// Evaluate an expression: in palbart mode a blank-separated list of expressions ORed
    /// together (palbart's model), in PAL8 mode [`Engine::eval_chain`]; up to a terminator (end of line, `/`,
    /// `;`, `)`, `]`, `<`, `=`). `None` when there is nothing to evaluate.
    pub(crate) fn eval_list(&mut self) -> Option<ListValue> {
        if !self.opts.palbart {
            // PAL8 has no lists: a blank is an operator in one chain.
            return self.eval_chain();
        }
        let mut terms: Vec<Term> = Vec::new();
        loop {
            self.skip_blanks();
            match self.peek() {
                None | Some('/' | ';' | ')' | ']' | '<' | '=' | ',') => break,
                Some(c) if starts_expression(c) => {
                    let t = self.eval_expr();
                    terms.push(t);
                }
                Some(c) if matches!(c, '!' | '&' | '^' | '%') && !terms.is_empty() => {
                    let last = terms.pop().unwrap_or_else(|| self.zero_term());
                    let t = self.continue_expr(last);
                    terms.push(t);
                }
                Some(c) => {
                    self.err(
                        "IC",
                        self.pos,
                        format!("illegal character `{c}` in expression"),
                    );
                    self.pos += 1;
                }
            }
        }
        let first = *terms.first()?;
        let defined = terms.iter().all(|t| t.defined);
        if first.mri {
            let mut op = mask(first.value);
            let mut addr = 0u16;
            let mut has_addr = false;
            let mut zero = first.zero;
            // MRI-type terms (`I`, `Z`) go into the opcode only before the address starts:
            // palbart ORs a later one into the address (`TAD 10 I` addresses 0410).
            for t in &terms[1..] {
                if t.mri && !has_addr {
                    op |= mask(t.value);
                    zero |= t.zero;
                } else {
                    addr |= mask(t.value);
                    has_addr = true;
                }
            }
            // An operate name as the address (`TAD CLA`) is usually a slip, but real sources
            // use such names as addresses on purpose (U/W FOCAL's `DCA CLA` stores into 7200),
            // so it is a warning; IOT names (`*RMF` ... `JMP I RMF`) pass silently.
            if let Some(bad) = terms[1..].iter().find(|t| t.groups & GOPR != 0) {
                self.operate_as_address(bad.col, mask(bad.value));
            }
            if !has_addr {
                return Some(ListValue::word(op & 0o7777, defined, false));
            }
            let addr_col = terms.iter().find(|t| !t.mri).map_or(first.col, |t| t.col);
            let (value, link) = self.resolve_mri(op, addr, zero, addr_col);
            return Some(ListValue::word(value, defined, link));
        }
        let mut value = 0i32;
        let mut seen = 0u8;
        for t in &terms {
            value |= t.value;
            if !defined {
                value = 0;
            }
            let groups = t.groups & !GOPR;
            let clash = seen != 0 && groups != 0 && (seen | groups).count_ones() > 1;
            if clash || groups.count_ones() > 1 {
                let mine = if groups.count_ones() > 1 {
                    groups & groups.wrapping_neg()
                } else {
                    groups
                };
                let other = if groups.count_ones() > 1 {
                    groups & !mine
                } else {
                    seen & !mine
                };
                let other = other & other.wrapping_neg();
                self.operate_clash(t.col, other, mine);
            }
            seen |= groups;
        }
        Some(ListValue::raw(value, defined))
    }

    /// Evaluate one blank-free expression (for `*` in palbart mode, which takes only one:
    /// palbart assembles the rest of `*TAD FENT&177` as a word at 1000).
    pub(crate) fn eval_single(&mut self) -> Option<ListValue> {
        self.skip_blanks();
        let c = self.peek()?;
        if !starts_expression(c) {
            return None;
        }
        let t = self.eval_expr();
        Some(ListValue::raw(t.value, t.defined))
    }

    /// Report an illegal operate combination (OC) as [`Options::operate_check`] says: an
    /// error by default, a warning, or nothing.
    ///
    /// [`Options::operate_check`]: crate::Options::operate_check
    pub(crate) fn operate_clash(&mut self, col: usize, other: u8, mine: u8) {
        let message = format!(
            "illegal combination: {} and {} microinstructions in one word",
            group_name(other),
            group_name(mine)
        );
        match self.opts.operate_check {
            OperateCheck::Error => self.err("OC", col, message),
            OperateCheck::Warn => self.warn("OC", col, message),
            OperateCheck::Off => {}
        }
    }

    /// An operate name used as an MRI's address (`TAD CLA`): a warning at most, since real
    /// sources do it on purpose (U/W FOCAL's `DCA CLA` stores into 7200); silent with
    /// `OperateCheck::Off`.
    pub(crate) fn operate_as_address(&mut self, col: usize, v: u16) {
        if self.opts.operate_check != OperateCheck::Off {
            self.warn(
                "OC",
                col,
                format!(
                    "operate instruction {v:04o} used as the address of a memory reference \
                     instruction"
                ),
            );
        }
    }

    /// A defined 0 at the cursor, with no flags: what an operand starts from.
    fn zero_term(&self) -> Term {
        Term {
            value: 0,
            defined: true,
            mri: false,
            zero: false,
            iz: false,
            groups: 0,
            col: self.pos,
            literal: false,
        }
    }

    /// Page-zero, current-page or linked addressing for an MRI.
    pub(crate) fn resolve_mri(
        &mut self,
        op: u16,
        addr: u16,
        zero: bool,
        col: usize,
    ) -> (u16, bool) {
        let addr = addr & 0o7777;
        let page = self.here() & 0o7600;
        if zero && addr >= 0o200 && !self.opts.palbart {
            self.err(
                "IZ",
                col,
                format!("`Z` with address {addr:04o}, which is not on page zero"),
            );
        }
        if addr < 0o200 {
            return (op | addr, false);
        }
        if addr & 0o7600 == page {
            return (op | 0o200 | (addr & 0o177), false);
        }
        if op & 0o400 != 0 {
            self.err(
                "II",
                col,
                format!(
                    "indirect reference to {addr:04o} is off page {page:04o}; no link can be made"
                ),
            );
            return (op, false);
        }
        if !self.opts.links {
            self.err(
                "LG",
                col,
                format!("reference to {addr:04o} is off page {page:04o} and links are disabled"),
            );
            return (op | (addr & 0o177), false);
        }
        let link = self.insert_literal(false, addr, col);
        if self.pass == 2 {
            self.links += 1;
        }
        self.warn(
            "LG",
            col,
            format!("link generated at {link:04o} for off-page reference to {addr:04o}"),
        );
        // The link is on the current page, so the page bit is set even on page zero (where
        // either form works): palbart does this, and so does the listing of PAL8's BOOT.
        (op | 0o600 | (link & 0o177), true)
    }

    /// One expression: optional unary sign, then operands joined by operators.
    fn eval_expr(&mut self) -> Term {
        let col = self.pos;
        let neg = match self.peek() {
            Some('-') => {
                self.pos += 1;
                true
            }
            Some('+') => {
                self.pos += 1;
                false
            }
            _ => {
                let mut t = self.operand();
                if self.opts.palbart {
                    // palbart masks the first operand to 12 bits, later ones not.
                    t.value &= 0o7777;
                }
                let t = self.continue_expr(t);
                self.last_expr = t.value;
                return t;
            }
        };
        if self.at_blank() {
            self.err("IC", self.pos, "illegal blank after a sign");
            self.skip_blanks();
        }
        let mut t = self.operand();
        t.col = col;
        if neg {
            // Even palbart masks a negated operand (`-X%2` divides the 12-bit value), while
            // a difference stays a signed C int (`A-B%2` is a signed division).
            t.value = apply('-', 0, t.value, false);
        }
        t.mri = false;
        t.zero = false;
        if neg {
            t.groups = 0;
        } else if self.opts.palbart {
            t.value &= 0o7777;
        }
        let t = self.continue_expr(t);
        self.last_expr = t.value;
        t
    }

    /// Apply any operators that follow `t`.
    fn continue_expr(&mut self, mut t: Term) -> Term {
        while let Some(op) = self.peek() {
            if !is_operator(op) {
                break;
            }
            self.pos += 1;
            if self.at_blank() {
                self.err("IC", self.pos, format!("illegal blank after `{op}`"));
                self.skip_blanks();
            }
            let r = self.operand();
            if r.literal && self.opts.palbart {
                // palbart keeps the running value of an expression in one global, which the
                // literal's own expressions overwrite: `0&(1&(2` is the literal 2, not 0.
                t.value = self.last_expr;
            }
            t.value = apply(op, t.value, r.value, self.opts.palbart);
            t.defined &= r.defined;
            if !t.defined {
                // An expression with an undefined part is 0 (in pass 1 this keeps literal
                // pools the same as palbart's: `[NODATE-1` dedups with other zeros).
                t.value = 0;
            }
            // Only an inclusive OR combines microinstructions; arithmetic such as `IAC-SKP`
            // makes a constant, not an instruction.
            t.groups = if op == '!' { t.groups | r.groups } else { 0 };
            t.mri = false;
            t.zero = false;
        }
        t
    }

    /// A symbol, number, `.`, `"c` or literal.
    pub(crate) fn operand(&mut self) -> Term {
        let col = self.pos;
        let mut t = self.zero_term();
        match self.peek() {
            Some(c) if is_letter(c) => {
                let name = self.read_symbol();
                match self.syms.get(&name) {
                    Some(s) => {
                        let s = s.clone();
                        self.symbol_soundness(name, &s, col);
                        t.value = i32::from(s.value & 0o7777);
                        t.mri = s.kind == SymbolKind::Mri;
                        t.zero = name == "Z" && s.perm;
                        t.iz = is_iz(name, s.perm);
                        if s.perm && s.kind == SymbolKind::Permanent {
                            t.groups = group_of(s.value);
                            if s.value & 0o7000 == 0o7000 {
                                t.groups |= GOPR;
                            }
                        }
                    }
                    None if permanent::pseudo(name.as_bytes(), self.opts.palbart).is_some() => {
                        self.err("IP", col, format!("pseudo-op {name} used in an expression"));
                    }
                    None => {
                        t.defined = false;
                        self.note_undefined(name);
                        if self.pass == 2 {
                            let hint = self
                                .similar_symbol(&name)
                                .map(|s| format!(" (did you mean {s}?)"))
                                .unwrap_or_default();
                            self.err("US", col, format!("undefined symbol {name}{hint}"));
                        }
                    }
                }
            }
            Some(c) if c.is_ascii_digit() => t.value = self.number(),
            Some('.') => {
                self.pos += 1;
                t.value = i32::from(self.here());
            }
            Some('"') => {
                self.pos += 1;
                match self.peek() {
                    Some(c) => {
                        self.pos += 1;
                        // palbart has expanded a tab to blanks before it sees `"`.
                        let c = if c == '\t' && self.opts.palbart {
                            ' '
                        } else {
                            c
                        };
                        t.value = i32::from(0o200 | (c as u16 & 0o177));
                    }
                    None => self.err("IC", col, "`\"` at end of line has no character"),
                }
            }
            Some(open @ ('(' | '[')) => {
                self.pos += 1;
                if self.literal_depth >= MAX_LITERAL_DEPTH {
                    // PAL8's push-down list is small; BE is its "tables overlapped" error.
                    self.err("BE", col, "literals nested too deeply");
                    self.pos = self.chars.len();
                    return t;
                }
                self.literal_depth += 1;
                let body = self.eval_list();
                if matches!(self.peek(), Some(')' | ']')) {
                    self.pos += 1;
                }
                self.literal_depth -= 1;
                let v = body.map_or(0, |b| b.value);
                t.value = i32::from(self.insert_literal(open == '[', v, col));
                t.literal = true;
            }
            Some(c) => {
                self.err("IC", col, format!("operand expected, found `{c}`"));
            }
            None => {
                self.err("IC", col, "operand expected at end of line");
            }
        }
        t
    }

    /// A defined symbol one edit away from `name` (a typo's likely intent), alphabetically
    /// first if several.
    fn similar_symbol(&self, name: &str) -> Option<String> {
        let mut best: Option<&str> = None;
        for candidate in self.syms.keys().map(Name::as_str) {
            if one_edit_apart(name, candidate) && best.is_none_or(|b| candidate < b) {
                best = Some(candidate);
            }
        }
        best.map(str::to_string)
    }

    /// A digit string in the current radix. An 8 or 9 in octal is IC (the value accumulates
    /// as palbart's does).
    fn number(&mut self) -> i32 {
        let col = self.pos;
        let mut v: u32 = 0;
        let mut bad = false;
        while let Some(d) = self.peek().and_then(|c| c.to_digit(10)) {
            if d >= self.radix {
                bad = true;
            }
            v = (v * self.radix + d) & 0xffff;
            self.pos += 1;
        }
        if bad {
            self.err("IC", col, "digit 8 or 9 in an octal number");
        }
        if self.peek().is_some_and(is_letter) {
            self.err("IC", self.pos, "a number cannot run into letters");
        }
        if self.opts.palbart {
            v as i32
        } else {
            (v & 0o7777) as i32
        }
    }
}

/// True if `a` and `b` differ by exactly one substitution, insertion, deletion or swap of
/// neighbours.
fn one_edit_apart(a: &str, b: &str) -> bool {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    if a == b {
        return false;
    }
    let (short, long) = if a.len() <= b.len() {
        (&a, &b)
    } else {
        (&b, &a)
    };
    match long.len() - short.len() {
        0 => {
            let diff: Vec<usize> = (0..a.len()).filter(|&i| a[i] != b[i]).collect();
            diff.len() == 1
                || (diff.len() == 2
                    && diff[1] == diff[0] + 1
                    && a[diff[0]] == b[diff[1]]
                    && a[diff[1]] == b[diff[0]])
        }
        1 => {
            let i = (0..short.len())
                .find(|&i| short[i] != long[i])
                .unwrap_or(short.len());
            short[i..] == long[i + 1..]
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::one_edit_apart;

    #[test]
    fn edit_distance_one() {
        assert!(one_edit_apart("STRAT", "START"));
        assert!(one_edit_apart("STAR", "START"));
        assert!(one_edit_apart("STARTX", "START"));
        assert!(one_edit_apart("STBRT", "START"));
        assert!(!one_edit_apart("START", "START"));
        assert!(!one_edit_apart("SRATX", "START"));
        assert!(!one_edit_apart("A", "ABC"));
    }
}
