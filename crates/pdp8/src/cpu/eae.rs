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
//! Checked against DEC's MAINDEC-8I-D0AA (instruction test 3A, which exercises SCL, SCA, NMI,
//! SHL, ASR, LSR, MQA and MQL but not MUY/DVI): it passes, and its NMI check fixed the
//! 6000'0000 stop. On the 8/E with `eae` on, the same mode-A operations run (8/E mode B is
//! not modelled).
//!
//! **UNVERIFIED** (no KE8/I manual text was available): the divide-overflow result (we set L
//! and leave AC and MQ unchanged; MAINDEC-8I-D0BA is known to expect something other than
//! SIMH's result), the link after ASR (sign) and LSR (cleared), NMI on AC'MQ = 0 (stops at
//! once), and all times. Times charged: every operand costs one memory cycle after the fetch;
//! MUY and DVI take 6.0 µs in all (\[GUNKIES-8I\] gives 6.0 µs for a 12 × 12 multiply; the
//! divide is assumed equal); the shifts and NMI take no time beyond their cycles.

use super::{Cpu, FIELD_WORDS, WORD_MASK};
use crate::model::Timing;
use crate::time::Nanos;

/// Whole-instruction time of MUY and DVI on the 8/I (\[GUNKIES-8I\]; DVI assumed equal).
pub const KE8I_MULTIPLY_DIVIDE: Nanos = 6_000;

/// Runs the EAE operation selected by bits 8–10 of `ir`; the group-3 fetch time has already
/// been counted.
pub(super) fn operate(
    cpu: &mut Cpu,
    ir: u16,
    mem: &mut [u16; FIELD_WORDS],
    t: &Timing,
    now: &mut Nanos,
) {
    let code = (ir >> 1) & 7;
    if code == 0 {
        return;
    }
    if code == 4 {
        normalize(cpu);
        return;
    }
    let operand = mem[usize::from(cpu.pc & WORD_MASK)];
    cpu.pc = (cpu.pc + 1) & WORD_MASK;
    *now += t.execute;
    let count = (operand & 0o37) + 1;
    match code {
        1 => cpu.sc = (!operand & 0o37) as u8,
        2 => {
            let product = u32::from(cpu.mq) * u32::from(operand) + u32::from(cpu.ac);
            cpu.ac = ((product >> 12) as u16) & WORD_MASK;
            cpu.mq = (product as u16) & WORD_MASK;
            cpu.link = false;
            cpu.sc = 12;
            *now += KE8I_MULTIPLY_DIVIDE.saturating_sub(t.group3 + t.execute);
        }
        3 => {
            if cpu.ac >= operand {
                cpu.link = true;
            } else {
                let dividend = (u32::from(cpu.ac) << 12) | u32::from(cpu.mq);
                let divisor = u32::from(operand);
                cpu.mq = (dividend / divisor) as u16 & WORD_MASK;
                cpu.ac = (dividend % divisor) as u16 & WORD_MASK;
                cpu.link = false;
            }
            cpu.sc = 13;
            *now += KE8I_MULTIPLY_DIVIDE.saturating_sub(t.group3 + t.execute);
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
/// 7777'7777), or AC'MQ is 0; SC = the number of shifts.
fn normalize(cpu: &mut Cpu) {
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
}
