//! Test-only: the real processor (`crate::cpu`) stepped against a device bench instead of a
//! machine, so that device tests can run DEC's loader code with the 8/I's instruction times
//! (direct MRI 3.0 µs, indirect 4.5 µs, JMP 1.5/3.0 µs, operate 1.5 µs, IOT 4.25 µs through the
//! bench) while watching the device through the bench.

use super::bench::Bench;
use crate::cpu::{Core, Cpu, Features, Flow, WORD_MASK, new_core};
use crate::device::Device;
use crate::model::{Model, Timing};
use crate::time::Nanos;

/// DEC's low-speed (ASR-33) RIM loader, 7756–7776, as printed on the 8/I front panel.
pub(crate) const RIM_LOW_SPEED: [u16; 17] = [
    0o6032, 0o6031, 0o5357, 0o6036, 0o7106, 0o7006, 0o7510, 0o5357, 0o7006, 0o6031, 0o5367, 0o6034,
    0o7420, 0o3776, 0o3376, 0o5356, 0o0000,
];

/// DEC's high-speed (PR8/I) RIM loader, 7756–7776.
pub(crate) const RIM_HIGH_SPEED: [u16; 17] = [
    0o6014, 0o6011, 0o5357, 0o6016, 0o7106, 0o7006, 0o7510, 0o5374, 0o7006, 0o6011, 0o5367, 0o6016,
    0o7420, 0o3776, 0o3376, 0o5357, 0o0000,
];

/// A 4K PDP-8/I whose IOTs go to a bench.
pub(crate) struct MiniCpu {
    pub mem: Box<Core>,
    pub pc: u16,
    pub ac: u16,
    pub link: bool,
    pub halted: bool,
    /// The switch register, for OSR.
    pub sr: u16,
}

impl MiniCpu {
    pub fn new() -> Self {
        Self {
            mem: new_core(),
            pc: 0,
            ac: 0,
            link: false,
            halted: false,
            sr: 0,
        }
    }

    /// Stores `words` from `origin` on.
    pub fn load(&mut self, origin: u16, words: &[u16]) {
        for (i, w) in words.iter().enumerate() {
            self.mem[(usize::from(origin) + i) & 0o7777] = *w & WORD_MASK;
        }
    }

    /// Runs one instruction starting at the bench's current time: an IOT through the bench
    /// (which times it), anything else by the processor, its time then spent on the bench.
    pub fn step<D: Device>(&mut self, bench: &mut Bench<D>) {
        let mut cpu = Cpu {
            ac: self.ac,
            link: self.link,
            pc: self.pc,
            sr: self.sr,
            run: true,
            ..Cpu::default()
        };
        let mut spent: Nanos = 0;
        let flow = cpu.execute(
            &mut self.mem,
            &Timing::PDP8I,
            Features::new(Model::Pdp8I, false),
            &mut spent,
        );
        if let Flow::Iot(ir) = flow {
            let r = bench.iot_op(ir, cpu.ac);
            cpu.ac = r.ac;
            if r.skip {
                cpu.pc = (cpu.pc + 1) & WORD_MASK;
            }
        } else {
            bench.spend(spent);
        }
        self.ac = cpu.ac;
        self.link = cpu.link;
        self.pc = cpu.pc;
        self.halted = !cpu.run;
    }
}
