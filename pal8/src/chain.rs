//! PAL8's expression chain (the default mode).
//!
//! PAL8.PA's `EXP` reads one strictly left-to-right chain of operands and operators, and a
//! blank is just another operator: `OPTABL` sends SPACE and `!` to the same handler ("`!` AND
//! SPACE AS INCLUSIVE OR"). So `SZA CLA-CLA` is `(SZA!CLA)-CLA` = 0440 and `CDF 40-50` is
//! `(6201!40)-50` = 6171, as DEC's SET.SV and FCOM45.BN hold them. (palbart instead ORs
//! blank-separated expressions, which `expr` keeps for `--palbart`.) The rules, from `EXP`,
//! `EXP3`, `ENDCHK`, `ALPHA0`–`ALPHA6` and `LIT`:
//!
//! - A `+` or `-` sign is taken only at the start of a chain (a statement, a literal, an MRI's
//!   address). Anywhere else an operand must follow each operator: `A -B` is IC, and then
//!   `A!B`, since the `-` is skipped as an illegal character. A blank right after an operator
//!   is IC too (`A+ B`).
//! - A chain ends at end of line, `/`, `;`, `)`, `]`, `<` or `>`; a blank before the end is
//!   harmless, any other operator there is IC. (pal8 also stops at `=` and `,` so that the
//!   statement code can say what is wrong with them.)
//! - An MRI-type symbol (`AND`…`JMP`, FIXMRI names) that *begins* a chain and is followed by a
//!   blank starts an instruction: any number of `I`/`Z` (the permanent ones) follow, then the
//!   rest of the chain, a full chain of its own (without the MRI rule), is the address. The
//!   instruction ends the whole expression. This is also what `*` evaluates, so
//!   `*TAD FENT&177` sets the origin to 1007 (U/W FOCAL relies on it).
//! - `I` and `Z` are not MRIs to PAL8 (only their flag counts, right after an MRI): a lone `I`
//!   is 0400, and `TAD 10 I` addresses 0410.
//! - An MRI-type symbol later in a chain is a plain value, but PAL8 swallows the blanks after
//!   it, so an operand right after them is IC (`1 TAD 5`); its characters are skipped up to
//!   the next operator.

use crate::engine::{Engine, is_blank, is_letter};
use crate::expr::{GOPR, ListValue, apply, is_iz, is_operator, starts_operand};

/// What a chain gives (before the MRI rule or the undefined-is-0 rule of its caller).
struct Chain {
    value: u16,
    defined: bool,
    /// At least one operand was read.
    any: bool,
    /// The first operand that is an operate symbol: column and value (for the `TAD CLA`
    /// warning when the chain is an MRI's address).
    operate: Option<(usize, u16)>,
    /// Column of the first operand.
    col: usize,
}

impl Engine<'_> {
    /// PAL8's `EXP`: one chain up to its end, with the MRI rule at its start. `None` when
    /// there is nothing to evaluate.
    pub(crate) fn eval_chain(&mut self) -> Option<ListValue> {
        self.skip_blanks_only();
        if self.at_chain_end() {
            return None;
        }
        if let Some(v) = self.instruction() {
            return Some(v);
        }
        let c = self.chain(true);
        if !c.any {
            return None;
        }
        let value = if c.defined { c.value } else { 0 };
        Some(ListValue::word(value, c.defined, false))
    }

    /// End of a chain (`ENDCHK`), plus `=` and `,` which the statement code reports.
    fn at_chain_end(&self) -> bool {
        matches!(
            self.peek(),
            None | Some('/' | ';' | ')' | ']' | '<' | '>' | '=' | ',')
        )
    }

    /// The MRI rule: if the chain starts with an MRI-type symbol followed by a blank, read
    /// `I`/`Z` and the address and combine them (`ALPHA0`–`ALPHA6`, then the page logic).
    /// Otherwise leave the cursor where it was and return `None`.
    fn instruction(&mut self) -> Option<ListValue> {
        let start = self.pos;
        if !self.peek().is_some_and(is_letter) {
            return None;
        }
        let name = self.read_symbol();
        let opcode = match self.syms.get(&name) {
            Some(s) if s.kind == crate::SymbolKind::Mri && !is_iz(name, s.perm) => s.value,
            _ => {
                self.pos = start;
                return None;
            }
        };
        if !self.at_blank() {
            self.pos = start;
            return None;
        }
        self.skip_blanks_only();
        if self.at_chain_end() {
            // A lone MRI is just its value.
            return Some(ListValue::word(opcode & 0o7777, true, false));
        }
        let mut op = opcode & 0o7777;
        let mut zero = false;
        let mut last_iz = None;
        while self.peek().is_some_and(is_letter) {
            let before = self.pos;
            let tag = self.read_symbol();
            if !self.syms.get(&tag).is_some_and(|s| is_iz(tag, s.perm)) {
                self.pos = before;
                break;
            }
            if tag == "I" {
                op |= 0o400;
            } else {
                zero = true;
            }
            last_iz = Some(tag);
            self.skip_blanks_only();
        }
        if self.at_chain_end() {
            // PAL8 flags an instruction with `I` or `Z` but no address as IC.
            let tag = last_iz.unwrap_or_default();
            self.err("IC", self.pos, format!("address expected after `{tag}`"));
            return Some(ListValue::word(op, true, false));
        }
        let addr = self.chain(false);
        if let Some((col, v)) = addr.operate {
            self.operate_as_address(col, v);
        }
        // An undefined address is 0 (`EXPXIT`), so the word is the bare opcode on page 0.
        let a = if addr.defined { addr.value } else { 0 };
        let (value, link) = self.resolve_mri(op, a, zero, addr.col);
        Some(ListValue::word(value, addr.defined, link))
    }

    /// One left-to-right chain (`EXP1A`/`EXP3`): operands joined by `+ - ! & ^ %` and blanks.
    /// `check_groups` makes the operate-combination check (off for an MRI's address).
    fn chain(&mut self, check_groups: bool) -> Chain {
        let mut out = Chain {
            value: 0,
            defined: true,
            any: false,
            operate: None,
            col: self.pos,
        };
        // The pending operator; the first operand is added to 0.
        let mut op = '+';
        let mut signed = false;
        if let Some(c @ ('+' | '-')) = self.peek() {
            op = c;
            signed = true;
            self.pos += 1;
        }
        // Operate classes ORed together so far (arithmetic makes a constant: none).
        let mut groups = 0u8;
        'operand: loop {
            // An operand is expected here.
            let Some(c) = self.peek() else {
                self.missing_operand(op, signed, &out);
                return out;
            };
            if !starts_operand(c) {
                if self.at_chain_end() {
                    self.missing_operand(op, signed, &out);
                    return out;
                }
                if is_blank(c) {
                    // Blanks are skipped after an operand, so this one follows an operator.
                    self.err("IC", self.pos, format!("illegal blank after `{op}`"));
                    self.skip_blanks_only();
                } else {
                    let msg = if op == ' ' && matches!(c, '+' | '-') {
                        format!(
                            "`{c}` after a blank: PAL8 takes a sign only at the start of an \
                             expression (the `{c}` is ignored, the blank is an OR)"
                        )
                    } else {
                        format!("illegal character `{c}` in expression")
                    };
                    self.err("IC", self.pos, msg);
                    self.pos += 1;
                    self.skip_blanks_only();
                }
                continue;
            }
            let t = self.operand();
            if !out.any {
                out.col = t.col;
            }
            if out.operate.is_none() && t.groups & GOPR != 0 {
                out.operate = Some((t.col, (t.value & 0o7777) as u16));
            }
            let first = !out.any;
            out.any = true;
            let how = if op == ' ' { '!' } else { op };
            out.value = (apply(how, i32::from(out.value), t.value, false) & 0o7777) as u16;
            out.defined &= t.defined;
            let mine = t.groups & !GOPR;
            groups = match op {
                '+' if first && !signed => mine,
                ' ' | '!' => {
                    if check_groups && groups != 0 && mine != 0 && (groups | mine).count_ones() > 1
                    {
                        let other = groups & !mine;
                        self.operate_clash(t.col, other & other.wrapping_neg(), mine);
                    }
                    groups | mine
                }
                _ => 0,
            };
            if t.mri && !t.iz && self.at_blank() {
                // `ALPHA0` skips the blanks after any MRI-type symbol before it knows that
                // the MRI rule does not apply, so what follows must be an operator or the end.
                self.skip_blanks_only();
                if !self.at_chain_end() && !self.peek().is_some_and(is_operator) {
                    self.err(
                        "IC",
                        self.pos,
                        "a memory reference instruction can only begin an expression",
                    );
                    while !self.at_chain_end() && !self.peek().is_some_and(is_operator) {
                        self.pos += 1;
                    }
                }
            }
            // An operator, a blank or the end must follow (`EXP3`).
            loop {
                match self.peek() {
                    Some(o) if is_operator(o) => {
                        op = o;
                        self.pos += 1;
                        continue 'operand;
                    }
                    Some(b) if is_blank(b) => {
                        self.skip_blanks_only();
                        op = ' ';
                        continue 'operand;
                    }
                    _ if self.at_chain_end() => return out,
                    Some(x) => {
                        self.err(
                            "IC",
                            self.pos,
                            format!("illegal character `{x}` in expression"),
                        );
                        self.pos += 1;
                    }
                    None => return out,
                }
            }
        }
    }

    /// The chain ended where an operand was expected: fine after a blank (or before
    /// anything), IC after an operator or sign.
    fn missing_operand(&mut self, op: char, signed: bool, out: &Chain) {
        if op != ' ' && (out.any || signed) {
            self.err("IC", self.pos, format!("operand expected after `{op}`"));
        }
    }
}
