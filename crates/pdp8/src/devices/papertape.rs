//! The PR8/I high-speed paper-tape reader (device code 01) and PP8/I punch (code 02).
//!
//! Both decode pulses in the 8/I way (IOP1, IOP2, IOP4 in that order, each with one meaning).
//!
//! # Reader, code 01
//! | pulse | action |
//! |---|---|
//! | IOP1 | skip if the reader flag is set (RSF 6011) |
//! | IOP2 | OR the reader buffer into AC and clear the flag (RRB 6012) |
//! | IOP4 | clear the flag and fetch the next frame (RFC 6014) |
//!
//! So 6016 is RRB then RFC ("read and fetch next", as DEC's high-speed RIM loader uses it).
//! There is no RPE (reader interrupt enable): that is the 8/E's PC8-E; the flag always
//! requests an interrupt. A fetch takes one frame time at 300 frames/s, then the frame is in
//! the buffer and the flag is set. To keep a whole tape's reading exact without drift, the
//! frame at tape position `p` takes `floor((p+1)·10^9/300) − floor(p·10^9/300)` ns
//! (3 333 333, 3 333 333, 3 333 334, repeating), so any 300 consecutive frames take exactly
//! 1 s. A fetch asked for while one is under way is absorbed by it; a fetch with no tape left
//! waits, and is served [`frame time`](HighSpeedReader::frame_time) after a tape is loaded.
//! At the end of the tape the flag simply never rises again.
//!
//! # Punch, code 02
//! | pulse | action |
//! |---|---|
//! | IOP1 | skip if the punch flag is set (PSF 6021) |
//! | IOP2 | clear the punch flag (PCF 6022) |
//! | IOP4 | punch AC bits 4–11 (PPC 6024; with IOP2, PLS 6026) |
//!
//! The flag rises exactly 20 ms (50 characters/s) after the punch pulse. A punch pulse while
//! the previous frame is still being punched replaces it (counted as an overrun).

use super::low_byte;
use crate::device::{Bus, Device, IotResult, Pulses};
use crate::time::{MILLISECOND, Nanos, SECOND};

/// The reader's device code.
pub const READER_CODE: u8 = 0o01;
/// The punch's device code.
pub const PUNCH_CODE: u8 = 0o02;
/// Reader speed in frames per second.
pub const READER_FRAMES_PER_SECOND: u64 = 300;
/// The punch's time per frame (50 characters per second).
pub const PUNCH_FRAME_TIME: Nanos = 20 * MILLISECOND;

const TOKEN_FRAME: u32 = 0;
const TOKEN_PUNCHED: u32 = 0;

/// The PR8/I high-speed paper-tape reader.
#[derive(Debug, Clone, Default)]
pub struct HighSpeedReader {
    tape: Vec<u8>,
    position: usize,
    buffer: u8,
    flag: bool,
    fetching: bool,
    waiting_for_tape: bool,
}

impl HighSpeedReader {
    /// A reader with no tape, flag clear.
    pub fn new() -> Self {
        Self::default()
    }

    /// Puts a tape in the reader (replacing any tape; position 0). A fetch waiting for tape is
    /// served one frame time later.
    pub fn load_tape(&mut self, tape: Vec<u8>, bus: &mut Bus<'_>) {
        self.tape = tape;
        self.position = 0;
        if self.waiting_for_tape && !self.fetching {
            self.waiting_for_tape = false;
            self.start_fetch(bus);
        }
    }

    /// How many frames have been read into the buffer.
    pub fn position(&self) -> usize {
        self.position
    }

    /// How many frames are left on the tape.
    pub fn remaining(&self) -> usize {
        self.tape.len().saturating_sub(self.position)
    }

    /// The reader flag.
    pub fn flag(&self) -> bool {
        self.flag
    }

    /// The reader buffer (the last frame read).
    pub fn buffer(&self) -> u8 {
        self.buffer
    }

    /// Whether a fetch is under way or waiting for tape.
    pub fn fetch_pending(&self) -> bool {
        self.fetching || self.waiting_for_tape
    }

    /// Whether the reader is requesting an interrupt (its flag: the PR8/I has no enable).
    pub fn interrupt_condition(&self) -> bool {
        self.flag
    }

    /// The time the frame at tape position `position` takes to arrive after its fetch.
    pub fn frame_time(position: usize) -> Nanos {
        let p = position as u128;
        let rate = u128::from(READER_FRAMES_PER_SECOND);
        let second = u128::from(SECOND);
        Nanos::try_from((p + 1) * second / rate - p * second / rate).unwrap_or(Nanos::MAX)
    }

    #[inline(never)]
    fn start_fetch(&mut self, bus: &mut Bus<'_>) {
        if self.fetching {
            return;
        }
        if self.position < self.tape.len() {
            self.fetching = true;
            bus.schedule_in(Self::frame_time(self.position), TOKEN_FRAME);
        } else {
            self.waiting_for_tape = true;
        }
    }
}

impl Device for HighSpeedReader {
    fn name(&self) -> &'static str {
        "PR8/I"
    }

    fn device_codes(&self) -> &[u8] {
        &[READER_CODE]
    }

    #[inline(always)]
    fn iot(&mut self, _code: u8, pulses: Pulses, mut ac: u16, bus: &mut Bus<'_>) -> IotResult {
        let skip = pulses.iop1() && self.flag;
        if pulses.iop2() {
            ac |= u16::from(self.buffer);
            self.flag = false;
        }
        if pulses.iop4() {
            self.flag = false;
            self.start_fetch(bus);
        }
        bus.set_interrupt_request(self.flag);
        IotResult { ac, skip }
    }

    /// RSF (IOP1 alone) while the flag is clear reads the flag and changes nothing (the
    /// request already follows the flag), so a program's `RSF; JMP .-1` wait, the BIN and RIM
    /// loaders' among them, may be fast-forwarded to the frame's arrival.
    fn is_pure_poll(&self, _code: u8, pulses: Pulses, _ac: u16) -> bool {
        pulses.0 == 1 && !self.flag
    }

    fn event(&mut self, token: u32, bus: &mut Bus<'_>) {
        if token != TOKEN_FRAME || !self.fetching {
            return;
        }
        self.fetching = false;
        if let Some(&frame) = self.tape.get(self.position) {
            self.buffer = frame;
            self.position += 1;
            self.flag = true;
        }
        bus.set_interrupt_request(self.flag);
    }

    /// Clears the flag and abandons a fetch under way (the tape stays where it is).
    fn initialize(&mut self, bus: &mut Bus<'_>) {
        bus.cancel(TOKEN_FRAME);
        self.flag = false;
        self.fetching = false;
        self.waiting_for_tape = false;
        bus.set_interrupt_request(false);
    }
}

/// The PP8/I high-speed paper-tape punch.
#[derive(Debug, Clone, Default)]
pub struct HighSpeedPunch {
    buffer: u8,
    flag: bool,
    punching: bool,
    overruns: u64,
    punched: Vec<u8>,
}

impl HighSpeedPunch {
    /// A punch with an empty tape, flag clear.
    pub fn new() -> Self {
        Self::default()
    }

    /// Drains the punched frames.
    pub fn take_punched(&mut self) -> Vec<u8> {
        std::mem::take(&mut self.punched)
    }

    /// The frames punched and not yet drained.
    pub fn punched(&self) -> &[u8] {
        &self.punched
    }

    /// The punch flag.
    pub fn flag(&self) -> bool {
        self.flag
    }

    /// Whether a frame is being punched.
    pub fn busy(&self) -> bool {
        self.punching
    }

    /// How many frames were replaced by a punch pulse before they were punched.
    pub fn overruns(&self) -> u64 {
        self.overruns
    }

    /// Whether the punch is requesting an interrupt (its flag: the PP8/I has no enable).
    pub fn interrupt_condition(&self) -> bool {
        self.flag
    }

    /// IOP4 (PPC, PLS): load the buffer and start punching. Out of line (it schedules), so the
    /// IOT's flag test inlines into the run loop.
    #[inline(never)]
    fn load(&mut self, ac: u16, bus: &mut Bus<'_>) {
        if self.punching {
            self.overruns += 1;
        }
        self.buffer = low_byte(ac);
        self.punching = true;
        bus.schedule_in(PUNCH_FRAME_TIME, TOKEN_PUNCHED);
    }
}

impl Device for HighSpeedPunch {
    fn name(&self) -> &'static str {
        "PP8/I"
    }

    fn device_codes(&self) -> &[u8] {
        &[PUNCH_CODE]
    }

    #[inline(always)]
    fn iot(&mut self, _code: u8, pulses: Pulses, ac: u16, bus: &mut Bus<'_>) -> IotResult {
        let skip = pulses.iop1() && self.flag;
        if pulses.iop2() {
            self.flag = false;
        }
        if pulses.iop4() {
            self.load(ac, bus);
        }
        bus.set_interrupt_request(self.flag);
        IotResult { ac, skip }
    }

    fn event(&mut self, token: u32, bus: &mut Bus<'_>) {
        if token != TOKEN_PUNCHED || !self.punching {
            return;
        }
        self.punching = false;
        self.punched.push(self.buffer);
        self.flag = true;
        bus.set_interrupt_request(true);
    }

    /// Clears the flag and abandons a frame being punched.
    fn initialize(&mut self, bus: &mut Bus<'_>) {
        bus.cancel(TOKEN_PUNCHED);
        self.flag = false;
        self.punching = false;
        bus.set_interrupt_request(false);
    }
}

#[cfg(test)]
mod tests;
