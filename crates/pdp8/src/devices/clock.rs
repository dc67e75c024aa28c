//! The KW8/I real-time clock option in its line-frequency form (device code 13).
//!
//! # IOTs
//! The KW8/I decodes whole codes, not pulses (6133 is "skip and clear", not "enable" plus
//! "disable"):
//!
//! | code | name | action | source |
//! |---|---|---|---|
//! | 6133 | CSCF | skip if the flag is set, and clear it | DEC TSS/8 (`param.pal`, 8/I configuration) |
//! | 6137 | CECI | clear the flag, enable the clock and its interrupt | DEC TSS/8 |
//! | 6131 | — | enable the clock and its interrupt | FPGA re-implementation (`pdp8_kw.v`) |
//! | 6132 | CCFF | clear the flag, disable the clock and its interrupt | FPGA re-implementation |
//! | 6136 | CCEC | enable the clock (interrupt unchanged) | FPGA re-implementation |
//!
//! 6133 and 6137 are the codes DEC's own 8/I software uses and are reliable; 6131, 6132 and
//! 6136 come from a modern FPGA model of the KW8/I and are **lower confidence**. (The FPGA
//! model leaves the flag alone at 6137; this model follows TSS/8's description, "clear and
//! enable", and clears it.) 6130, 6134 and 6135 do nothing.
//!
//! # Timing
//! The clock counts mains cycles, so its ticks are locked to the line, not to the moment the
//! program enabled it: tick `n` is at `phase + floor(n * 10^9 / frequency)` ns (60 Hz by
//! default, 50 Hz as an option), exact and without drift. Enabling the clock arms the first
//! tick strictly after the enabling pulse.
//!
//! # Flag and interrupt
//! While the clock is enabled every tick sets the flag, whether or not the interrupt is
//! enabled; the flag requests an interrupt only while the interrupt is enabled. That is how the
//! FPGA model is wired (the flag is set from the tick counter gated only by the clock enable;
//! the interrupt line is flag AND interrupt enable), and it is what makes 6136 useful at all:
//! a program that enables only the clock polls the flag with CSCF. SIMH's 8/E clock also
//! keeps setting its flag with the interrupt disabled. A disabled clock does not tick.
//! Initialize (power-up, START) clears the flag and disables clock and interrupt.

use crate::device::{Bus, Device, IotResult, Pulses};
use crate::time::{Nanos, SECOND};

/// The clock's device code.
pub const CLOCK_CODE: u8 = 0o13;

const TOKEN_TICK: u32 = 0;

/// The KW8/I line clock.
#[derive(Debug, Clone)]
pub struct LineClock {
    frequency: u32,
    phase: Nanos,
    clock_enable: bool,
    interrupt_enable: bool,
    flag: bool,
    next_tick: u64,
    ticks: u64,
    missed: u64,
}

impl Default for LineClock {
    fn default() -> Self {
        Self::new()
    }
}

impl LineClock {
    /// A 60 Hz clock, mains phase 0, disabled (power-up state).
    pub fn new() -> Self {
        Self::with_frequency(60)
    }

    /// A clock on a `frequency`-Hz line (50 or 60; any value from 1 Hz is accepted, 0 is
    /// taken as 1).
    pub fn with_frequency(frequency: u32) -> Self {
        Self {
            frequency: frequency.max(1),
            phase: 0,
            clock_enable: false,
            interrupt_enable: false,
            flag: false,
            next_tick: 0,
            ticks: 0,
            missed: 0,
        }
    }

    /// Sets the time of mains tick 0 (the line's phase relative to power-up). Takes effect the
    /// next time the clock is enabled.
    pub fn set_phase(&mut self, phase: Nanos) {
        self.phase = phase;
    }

    /// The line frequency in Hz.
    pub fn frequency(&self) -> u32 {
        self.frequency
    }

    /// The time of mains tick `n`.
    pub fn tick_time(&self, n: u64) -> Nanos {
        let offset = u128::from(n) * u128::from(SECOND) / u128::from(self.frequency);
        self.phase
            .saturating_add(Nanos::try_from(offset).unwrap_or(Nanos::MAX))
    }

    /// The clock flag.
    pub fn flag(&self) -> bool {
        self.flag
    }

    /// Whether the clock is enabled (ticking).
    pub fn clock_enabled(&self) -> bool {
        self.clock_enable
    }

    /// Whether the clock's interrupt is enabled.
    pub fn interrupt_enabled(&self) -> bool {
        self.interrupt_enable
    }

    /// Whether the clock is requesting an interrupt (flag and interrupt enable).
    pub fn interrupt_condition(&self) -> bool {
        self.flag && self.interrupt_enable
    }

    /// How many ticks have set the flag since construction.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// How many ticks came while the flag was still set (the program missed a tick).
    pub fn missed_ticks(&self) -> u64 {
        self.missed
    }

    #[inline(never)]
    fn enable_clock(&mut self, bus: &mut Bus<'_>) {
        if self.clock_enable {
            return;
        }
        self.clock_enable = true;
        let now = bus.now();
        // First mains tick strictly after now: start from the floor estimate and step on.
        let elapsed = now.saturating_sub(self.phase);
        let mut n =
            u64::try_from(u128::from(elapsed) * u128::from(self.frequency) / u128::from(SECOND))
                .unwrap_or(u64::MAX);
        while self.tick_time(n) <= now && n < u64::MAX {
            n += 1;
        }
        self.next_tick = n;
        bus.schedule_at(self.tick_time(n), TOKEN_TICK);
    }

    #[inline(never)]
    fn disable_clock(&mut self, bus: &mut Bus<'_>) {
        self.clock_enable = false;
        bus.cancel(TOKEN_TICK);
    }
}

impl Device for LineClock {
    fn name(&self) -> &'static str {
        "KW8/I"
    }

    fn device_codes(&self) -> &[u8] {
        &[CLOCK_CODE]
    }

    #[inline(always)]
    fn iot(&mut self, _code: u8, pulses: Pulses, ac: u16, bus: &mut Bus<'_>) -> IotResult {
        let mut result = IotResult::unchanged(ac);
        match pulses.0 {
            1 => {
                self.interrupt_enable = true;
                self.enable_clock(bus);
            }
            2 => {
                self.flag = false;
                self.interrupt_enable = false;
                self.disable_clock(bus);
            }
            3 => {
                result.skip = self.flag;
                self.flag = false;
            }
            6 => self.enable_clock(bus),
            7 => {
                self.flag = false;
                self.interrupt_enable = true;
                self.enable_clock(bus);
            }
            _ => {}
        }
        bus.set_interrupt_request(self.interrupt_condition());
        result
    }

    /// CSCF (6133) with the flag clear: no skip, and clearing a clear flag changes nothing.
    fn is_pure_poll(&self, _code: u8, pulses: Pulses, _ac: u16) -> bool {
        pulses.0 == 3 && !self.flag
    }

    fn event(&mut self, token: u32, bus: &mut Bus<'_>) {
        if token != TOKEN_TICK || !self.clock_enable {
            return;
        }
        if self.flag {
            self.missed += 1;
        }
        self.flag = true;
        self.ticks += 1;
        self.next_tick = self.next_tick.saturating_add(1);
        bus.schedule_at(self.tick_time(self.next_tick), TOKEN_TICK);
        bus.set_interrupt_request(self.interrupt_condition());
    }

    fn initialize(&mut self, bus: &mut Bus<'_>) {
        self.flag = false;
        self.interrupt_enable = false;
        self.disable_clock(bus);
        bus.set_interrupt_request(false);
    }
}

#[cfg(test)]
mod tests;
