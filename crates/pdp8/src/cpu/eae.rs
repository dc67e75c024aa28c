//! The KE8/I extended arithmetic element's operations (group 3, bits 8–10).
//!
//! The 8/I EAE is what the 8/E calls "mode A" (`simh-pdp8-notes.md` (a)). Bits 8–10 select:
//! 1 SCL, 2 MUY, 3 DVI, 4 NMI, 5 SHL, 6 ASR, 7 LSR. All but NMI take an operand from the word
//! after the instruction (an immediate value, not an address), which is then skipped. The
//! CLA/MQA/SCA/MQL part has already run in [`super::Cpu::group3`].
//!
//! Semantics: MUY adds AC to MQ × operand (AC'MQ = 24-bit result), L cleared, SC = 12; DVI
//! divides AC'MQ by the operand (quotient MQ, remainder AC, L cleared, SC = 13); shifts move
//! L'AC'MQ by (operand & 037) + 1 places and leave SC = 0; NMI shifts L'AC'MQ left until AC
//! bits 0 and 1 differ or AC'MQ is 0, counting the shifts in SC.
//!
//! Checked against DEC's MAINDEC-8I-D0AA (instruction test 3A: SCL, SCA, NMI, SHL, ASR, LSR,
//! MQA, MQL) and MAINDEC-8I-D0BA (test 3B: MUY, DVI with overflow, NMI, the shifts), which both
//! pass, and against the gate-level model of the 8/I drawn from DEC's schematics
//! (`tools/gate/`, `crates/pdp8/tests/gate/`), which gives every result and time below:
//!
//! - DVI overflow (AC ≥ divisor, including 0 ÷ 0): L = 1, SC = 0, MQ unchanged, and AC = the
//!   ones' complement of AC − divisor (the divider's first trial subtraction, left in AC).
//! - ASR fills with the sign and leaves it in L; LSR clears L; NMI of 0 stops at once (SC = 0).
//! - Times beyond the memory cycles (fetch, and the operand's cycle), from the KE8/I's own
//!   timing chain: MUY 3.04 µs, DVI 3.58 µs (0.07 µs on overflow), SHL/ASR/LSR with operand n
//!   0.07 + 0.27·n µs (n + 1 places), NMI of k shifts 0.08 + 0.27·(k − 1) µs (none for k = 0).
//!   So MUY is 6.04 µs in all (\[GUNKIES-8I\] rounds it to 6.0) and DVI 6.58 µs.
//!
//! On the 8/E with `eae` on, the same mode-A operations and extra times apply (8/E mode B is
//! not modelled, and the 8/E's KE8-E times are not checked against anything).

use super::{Core, Cpu, WORD_MASK};
use crate::model::Timing;
use crate::time::Nanos;

/// MUY's time beyond its two memory cycles (gate model: 304 ticks of 10 ns).
pub const KE8I_MUY_EXTRA: Nanos = 3_040;
/// DVI's time beyond its two memory cycles when it divides (gate model: 358 ticks).
pub const KE8I_DVI_EXTRA: Nanos = 3_580;
/// DVI's time beyond its two memory cycles on a divide overflow (gate model: 7 ticks).
pub const KE8I_DVI_OVERFLOW_EXTRA: Nanos = 70;
/// SHL/ASR/LSR with operand 0 (one place): time beyond the two memory cycles (7 ticks).
pub const KE8I_SHIFT_EXTRA: Nanos = 70;
/// Each further place of SHL/ASR/LSR, and each NMI shift after the first (27 ticks).
pub const KE8I_SHIFT_STEP: Nanos = 270;
/// NMI's first shift, beyond its one memory cycle (8 ticks).
pub const KE8I_NMI_FIRST_SHIFT: Nanos = 80;

/// Runs the EAE operation selected by bits 8–10 of `ir`; the group-3 fetch time has already
/// been counted.
pub(super) fn operate(cpu: &mut Cpu, ir: u16, mem: &mut Core, t: &Timing, now: &mut Nanos) {
    let code = (ir >> 1) & 7;
    if code == 0 {
        return;
    }
    if code == 4 {
        let shifts = normalize(cpu);
        if shifts > 0 {
            *now += KE8I_NMI_FIRST_SHIFT + KE8I_SHIFT_STEP * Nanos::from(shifts - 1);
        }
        return;
    }
    let operand = mem[usize::from(cpu.pc & WORD_MASK)];
    cpu.pc = (cpu.pc + 1) & WORD_MASK;
    *now += t.execute;
    let count = (operand & 0o37) + 1;
    if code >= 5 {
        *now += KE8I_SHIFT_EXTRA + KE8I_SHIFT_STEP * Nanos::from(operand & 0o37);
    }
    match code {
        1 => cpu.sc = (!operand & 0o37) as u8,
        2 => {
            let product = u32::from(cpu.mq) * u32::from(operand) + u32::from(cpu.ac);
            cpu.ac = ((product >> 12) as u16) & WORD_MASK;
            cpu.mq = (product as u16) & WORD_MASK;
            cpu.link = false;
            cpu.sc = 12;
            *now += KE8I_MUY_EXTRA;
        }
        3 => {
            if cpu.ac >= operand {
                // Overflow: the quotient would not fit in 12 bits. The divider stops after its
                // first trial subtraction, whose complement stays in AC.
                cpu.link = true;
                cpu.ac = !cpu.ac.wrapping_sub(operand) & WORD_MASK;
                cpu.sc = 0;
                *now += KE8I_DVI_OVERFLOW_EXTRA;
            } else {
                let dividend = (u32::from(cpu.ac) << 12) | u32::from(cpu.mq);
                let divisor = u32::from(operand);
                cpu.mq = (dividend / divisor) as u16 & WORD_MASK;
                cpu.ac = (dividend % divisor) as u16 & WORD_MASK;
                cpu.link = false;
                cpu.sc = 13;
                *now += KE8I_DVI_EXTRA;
            }
        }
        5 => {
            for _ in 0..count {
                cpu.link = cpu.ac & 0o4000 != 0;
                cpu.ac = ((cpu.ac << 1) | (cpu.mq >> 11)) & WORD_MASK;
                cpu.mq = (cpu.mq << 1) & WORD_MASK;
            }
            cpu.sc = 0;
        }
        6 => {
            let sign = cpu.ac & 0o4000;
            for _ in 0..count {
                cpu.mq = (cpu.mq >> 1) | ((cpu.ac & 1) << 11);
                cpu.ac = (cpu.ac >> 1) | sign;
            }
            cpu.link = sign != 0;
            cpu.sc = 0;
        }
        _ => {
            for _ in 0..count {
                cpu.mq = (cpu.mq >> 1) | ((cpu.ac & 1) << 11);
                cpu.ac >>= 1;
            }
            cpu.link = false;
            cpu.sc = 0;
        }
    }
}

/// NMI: shift L'AC'MQ left until AC bits 0 and 1 differ, or AC'MQ is 6000'0000 (the
/// largest negative power of two, already normal; MAINDEC-8I-D0AA expects SC = 26 for
/// 7777'7777), or AC'MQ is 0; SC = the number of shifts, which it returns.
fn normalize(cpu: &mut Cpu) -> u8 {
    let mut shifts = 0u8;
    loop {
        let acmq = (u32::from(cpu.ac) << 12) | u32::from(cpu.mq);
        let normal = (cpu.ac & 0o4000 != 0) != (cpu.ac & 0o2000 != 0);
        if normal || acmq == 0 || acmq == 0o6000_0000 || shifts == 0o37 {
            break;
        }
        cpu.link = cpu.ac & 0o4000 != 0;
        cpu.ac = ((cpu.ac << 1) | (cpu.mq >> 11)) & WORD_MASK;
        cpu.mq = (cpu.mq << 1) & WORD_MASK;
        shifts += 1;
    }
    cpu.sc = shifts;
    shifts
}
