//! The KE8/I extended arithmetic element's operations (group 3, bits 8–10).
//!
//! Not implemented yet: the codes SCL, MUY, DVI, NMI, SHL, ASR and LSR currently do nothing
//! beyond the CLA/MQA/MQL/SCA part handled in [`super::Cpu::group3`], and their operand word
//! is not skipped. The EAE is off by default.

use super::{Cpu, FIELD_WORDS};
use crate::model::Timing;
use crate::time::Nanos;

/// Runs the EAE operation selected by bits 8–10 of `ir`.
pub(super) fn operate(
    cpu: &mut Cpu,
    ir: u16,
    mem: &mut [u16; FIELD_WORDS],
    t: &Timing,
    now: &mut Nanos,
) {
    let _ = (cpu, ir, mem, t, now);
}
