//! Test-only: just enough of a PDP-8/I processor to run DEC's loaders against a device bench.
//!
//! It executes memory-reference instructions (no auto-index), group 1 and group 2 operates and
//! IOTs, charging the 8/I's times (direct MRI 3.0 µs, indirect 4.5 µs, JMP 1.5/3.0 µs, operate
//! 1.5 µs, IOT 4.25 µs through the bench). It is not the real CPU (that is `crate::cpu`); it
//! exists so that device tests can run real loader code with honest instruction timing.

use super::bench::Bench;
use crate::device::Device;
use crate::time::Nanos;

const CYCLE: Nanos = 1_500;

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

/// A tiny 4K PDP-8/I for device tests.
pub(crate) struct MiniCpu {
    pub mem: Vec<u16>,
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
            mem: vec![0; 4096],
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
            self.mem[(usize::from(origin) + i) & 0o7777] = *w & 0o7777;
        }
    }

    /// Runs one instruction starting at the bench's current time.
    pub fn step<D: Device>(&mut self, bench: &mut Bench<D>) {
        let here = self.pc;
        let op = self.mem[usize::from(here)];
        self.pc = (here + 1) & 0o7777;
        let opcode = op >> 9;
        if opcode <= 5 {
            let page = if op & 0o200 != 0 { here & 0o7600 } else { 0 };
            let mut addr = page | (op & 0o177);
            let indirect = op & 0o400 != 0;
            if indirect {
                addr = self.mem[usize::from(addr)];
            }
            let a = usize::from(addr);
            let cycles = match (opcode, indirect) {
                (5, false) => 1,
                (5, true) => 2,
                (_, false) => 2,
                (_, true) => 3,
            };
            match opcode {
                0 => self.ac &= self.mem[a],
                1 => {
                    let sum = self.ac + self.mem[a];
                    if sum > 0o7777 {
                        self.link = !self.link;
                    }
                    self.ac = sum & 0o7777;
                }
                2 => {
                    self.mem[a] = (self.mem[a] + 1) & 0o7777;
                    if self.mem[a] == 0 {
                        self.pc = (self.pc + 1) & 0o7777;
                    }
                }
                3 => {
                    self.mem[a] = self.ac;
                    self.ac = 0;
                }
                4 => {
                    self.mem[a] = self.pc;
                    self.pc = (addr + 1) & 0o7777;
                }
                _ => self.pc = addr,
            }
            bench.spend(cycles * CYCLE);
        } else if opcode == 6 {
            let r = bench.iot_op(op, self.ac);
            self.ac = r.ac;
            if r.skip {
                self.pc = (self.pc + 1) & 0o7777;
            }
        } else {
            self.operate(op);
            bench.spend(CYCLE);
        }
    }

    fn operate(&mut self, op: u16) {
        if op & 0o400 == 0 {
            if op & 0o200 != 0 {
                self.ac = 0;
            }
            if op & 0o100 != 0 {
                self.link = false;
            }
            if op & 0o40 != 0 {
                self.ac ^= 0o7777;
            }
            if op & 0o20 != 0 {
                self.link = !self.link;
            }
            if op & 1 != 0 {
                let sum = self.ac + 1;
                if sum > 0o7777 {
                    self.link = !self.link;
                }
                self.ac = sum & 0o7777;
            }
            let times = if op & 2 != 0 { 2 } else { 1 };
            for _ in 0..times {
                if op & 0o4 != 0 {
                    let l = u16::from(self.link);
                    self.link = self.ac & 0o4000 != 0;
                    self.ac = ((self.ac << 1) | l) & 0o7777;
                }
                if op & 0o10 != 0 {
                    let l = u16::from(self.link);
                    self.link = self.ac & 1 != 0;
                    self.ac = (self.ac >> 1) | (l << 11);
                }
            }
        } else if op & 1 == 0 {
            let mut skip = (op & 0o100 != 0 && self.ac & 0o4000 != 0)
                || (op & 0o40 != 0 && self.ac == 0)
                || (op & 0o20 != 0 && self.link);
            if op & 0o10 != 0 {
                // With the reverse bit the tests are ANDed and inverted: SPA SNA SZL.
                let conds = [
                    (0o100, self.ac & 0o4000 == 0),
                    (0o40, self.ac != 0),
                    (0o20, !self.link),
                ];
                skip = conds.iter().all(|(bit, ok)| op & bit == 0 || *ok);
            }
            if skip {
                self.pc = (self.pc + 1) & 0o7777;
            }
            if op & 0o200 != 0 {
                self.ac = 0;
            }
            if op & 0o4 != 0 {
                self.ac |= self.sr;
            }
            if op & 2 != 0 {
                self.halted = true;
            }
        }
    }
}
