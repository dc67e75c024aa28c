//! The KL8/I console teletype interface and its ASR-33 (device codes 03 and 04).
//!
//! # IOTs
//! The 8/I interface gives each IOP pulse one meaning and applies them in the order the
//! processor issues them (IOP1, IOP2, IOP4), so every code in the group does the combination:
//!
//! | code 03 (keyboard/reader) | | code 04 (printer/punch) | |
//! |---|---|---|---|
//! | IOP1 | skip if the keyboard flag is set | IOP1 | skip if the printer flag is set |
//! | IOP2 | clear AC and the keyboard flag; advance the reader | IOP2 | clear the printer flag |
//! | IOP4 | OR the keyboard buffer into AC | IOP4 | load the buffer from AC, print |
//!
//! Hence KSF 6031, KCC 6032, KRS 6034, KRB 6036 (= KCC then KRS), and also 6033 (skip, then
//! clear), 6035 (skip, OR the buffer), 6037 (skip, then KRB); TSF 6041, TCF 6042, TPC 6044,
//! TLS 6046 (= TCF then TPC), and 6043 (skip, then clear), 6045 (skip, print), 6047 (skip,
//! then TLS). The skip is sampled at IOP1, before the same instruction's IOP2 clears the flag.
//! 6030 and 6040 issue no pulse and do nothing.
//!
//! The 8/I has no KCF, KIE, TFL or TSK: both flags always request an interrupt. The 8/E's
//! KL8-E adds them; [`Kl8Variant::Kl8E`] decodes 6030 KCF (clear the keyboard flag only),
//! 6035 KIE (AC bit 11 sets the interrupt enable of keyboard and printer together; on after
//! initialize), 6040 TFL (set the printer flag) and 6045 TSK (skip if the keyboard or printer
//! is requesting an interrupt) as whole codes, and every other code as on the 8/I.
//!
//! # Timing (ASR-33, 110 baud, 11 units per character = exactly 100 ms)
//! - Printer: the flag rises exactly [`CHARACTER_TIME`] after the TPC/TLS pulse. A TPC while
//!   a character is still printing restarts the character with the new code (the one in
//!   progress is lost and counted in [`Teletype::printer_overruns`]).
//! - Keyboard and reader share one serial line into the keyboard buffer: one frame at a time,
//!   each taking [`CHARACTER_TIME`]; the flag rises at the end of the frame.
//! - Keyboard pacing ([`KeyboardPacing`]): a *polite typist* starts the next key only after the
//!   program has read the previous one (KCC/KRB, any IOP2 on code 03) and never sooner than
//!   100 ms after the previous frame began; *overrun* sends at a steady 10 characters/s and
//!   unread characters are overwritten (counted in [`Teletype::keyboard_overruns`]).
//! - Reader (ASR-33 low-speed reader under program control): a *reader run* request is set by
//!   every IOP2 on code 03 (KCC, KRB) and cleared by initialize. A frame starts when the
//!   request is set, the reader is on and has tape, and the line is idle; starting a frame
//!   consumes the request (as the start bit releases the reader's run control), and the frame
//!   arrives 100 ms later. So the first frame comes 100 ms after the later of the program's
//!   first KCC and the reader being turned on: DEC's RIM loader (KCC; KSF/JMP .-1; KRB; ...;
//!   KSF/JMP .-1; KRS; ...; back to the KCC) and BIN loader (KCC at BEGIN, then KSF/JMP .-1;
//!   KRB per frame) both read every frame exactly once, whichever the operator did first. At
//!   the end of the tape the flag simply never rises again. The reader has priority over the
//!   keyboard for the line (do not type while a tape is being read).
//!
//! A character is taken from the keyboard queue or the tape when it *arrives* in the buffer,
//! so an initialize (which cancels a frame in flight) loses nothing the host supplied.
//!
//! # Host side
//! Keystrokes ([`Teletype::type_text`], [`Teletype::queue_key`]) and tape control take the
//! [`Bus`] because they may start a frame. Printed characters wait in a queue with the time
//! each finished ([`Teletype::take_printed`], [`Teletype::take_output`]); with
//! [`Teletype::set_wake_on_output`] each finished character asks the run loop to stop, and with
//! [`Teletype::set_wake_on_input`] a program starving for input does.
//!
//! # Confidence
//! The IOT meanings and the 100 ms character come from DEC's documentation as transcribed in
//! the project's research notes (PDP-12 manual, SIMH for the KL8-E). Two points are our own
//! reading, not quoted 8/I facts: that the keyboard flag rises at the *end* of the 100 ms frame
//! (a serial receiver may flag half a unit earlier, about 86 ms after the start bit), and the
//! reader-run request model above (KCC advancing the reader is documented; how a KCC during a
//! frame behaves is inferred from how such a run control works).

#[cfg(test)]
mod tests;

use std::collections::VecDeque;

use super::low_byte;
use crate::device::{Bus, Device, IotResult, Pulses};
use crate::time::{MILLISECOND, Nanos};

/// One ASR-33 character time at 110 baud: 11 units of 1/110 s.
pub const CHARACTER_TIME: Nanos = 100 * MILLISECOND;

/// The keyboard/reader device code.
pub const KEYBOARD_CODE: u8 = 0o03;
/// The printer/punch device code.
pub const PRINTER_CODE: u8 = 0o04;

const TOKEN_LINE: u32 = 0;
const TOKEN_PRINT: u32 = 1;

/// Which console interface the teletype is attached to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Kl8Variant {
    /// The PDP-8/I's interface: pulse-decoded codes, flags always interrupt.
    #[default]
    Kl8I,
    /// The PDP-8/E's KL8-E: adds KCF 6030, KIE 6035, TFL 6040 and TSK 6045.
    Kl8E,
}

/// How the host's queued keystrokes are sent down the line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KeyboardPacing {
    /// The next key starts only after the program read the previous one (and at least 100 ms
    /// after the previous frame began). Nothing is ever lost.
    #[default]
    Polite,
    /// A steady 10 characters per second; an unread character is overwritten by the next.
    Overrun,
}

/// A character the printer finished, with the emulated time it finished (the flag's rise).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PrintedChar {
    /// When the character was completely printed.
    pub at: Nanos,
    /// The full 8-bit code the program sent (parity bit included).
    pub code: u8,
}

/// Converts a character to the code an ASR-33 keyboard sends for it: 7-bit ASCII with lower
/// case folded to upper case (the ASR-33 has no lower case: 0140–0176 map to 0100–0136), and
/// bit 7 set (mark parity), so `'a'` and `'A'` both arrive as 0301. `None` for characters the
/// ASR-33 cannot send (anything outside 7-bit ASCII).
pub fn asr33_code(ch: char) -> Option<u8> {
    let c = u8::try_from(u32::from(ch)).ok().filter(|c| *c < 0o200)?;
    let folded = if (0o140..0o177).contains(&c) {
        c - 0o40
    } else {
        c
    };
    Some(folded | 0o200)
}

/// The key presses an ASR-33 operator makes to type `text`: each character as [`asr33_code`]
/// converts it, a line break (`'\n'`) as RETURN (0215), `"\r\n"` as one RETURN; characters the
/// ASR-33 cannot send are left out.
pub fn asr33_codes(text: &str) -> Vec<u8> {
    let mut codes = Vec::with_capacity(text.len());
    let mut previous = None;
    for ch in text.chars() {
        let code = match ch {
            '\n' if previous == Some('\r') => None,
            '\n' => Some(0o215),
            _ => asr33_code(ch),
        };
        previous = Some(ch);
        codes.extend(code);
    }
    codes
}

/// Where a frame on the line came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    Keyboard,
    Reader,
    /// A frame whose source was replaced while it was on the line (a new tape, cleared input):
    /// it still arrives, but takes nothing from the new source.
    Detached,
}

/// A frame travelling on the serial line into the keyboard buffer.
#[derive(Debug, Clone, Copy)]
struct Frame {
    code: u8,
    source: Source,
}

/// The KL8/I console teletype with its ASR-33 keyboard, printer, reader and punch.
#[derive(Debug, Clone)]
pub struct Teletype {
    variant: Kl8Variant,
    interrupt_enable: bool,
    // Keyboard side.
    keyboard_flag: bool,
    keyboard_buffer: u8,
    queue: VecDeque<u8>,
    pacing: KeyboardPacing,
    line: Option<Frame>,
    last_frame_start: Option<Nanos>,
    key_unread: bool,
    program_waiting: bool,
    keyboard_overruns: u64,
    wake_on_input: bool,
    input_wait_signalled: bool,
    // Reader.
    tape: Vec<u8>,
    tape_position: usize,
    reader_on: bool,
    reader_run: bool,
    // Printer side.
    printer_flag: bool,
    printer_buffer: u8,
    printing: bool,
    printer_overruns: u64,
    output: Vec<PrintedChar>,
    wake_on_output: bool,
    punch_on: bool,
    punched: Vec<u8>,
}

impl Default for Teletype {
    fn default() -> Self {
        Self::new()
    }
}

impl Teletype {
    /// A KL8/I teletype at power-up: flags clear, polite keyboard, no tape, punch off.
    pub fn new() -> Self {
        Self::with_variant(Kl8Variant::Kl8I)
    }

    /// A teletype on the given console interface.
    pub fn with_variant(variant: Kl8Variant) -> Self {
        Self {
            variant,
            interrupt_enable: true,
            keyboard_flag: false,
            keyboard_buffer: 0,
            queue: VecDeque::new(),
            pacing: KeyboardPacing::Polite,
            line: None,
            last_frame_start: None,
            key_unread: false,
            program_waiting: false,
            keyboard_overruns: 0,
            wake_on_input: false,
            input_wait_signalled: false,
            tape: Vec::new(),
            tape_position: 0,
            reader_on: false,
            reader_run: false,
            printer_flag: false,
            printer_buffer: 0,
            printing: false,
            printer_overruns: 0,
            output: Vec::new(),
            wake_on_output: false,
            punch_on: false,
            punched: Vec::new(),
        }
    }

    /// The console interface this teletype models.
    pub fn variant(&self) -> Kl8Variant {
        self.variant
    }

    // ----- keyboard -----

    /// Sets how queued keystrokes are paced; takes effect from the next frame.
    pub fn set_pacing(&mut self, pacing: KeyboardPacing, bus: &mut Bus<'_>) {
        self.pacing = pacing;
        self.pump(bus);
    }

    /// The keyboard pacing in use.
    pub fn pacing(&self) -> KeyboardPacing {
        self.pacing
    }

    /// Queues one key press: the ASCII byte `key` converted as the ASR-33 sends it (upper
    /// case, mark parity; see [`asr33_code`]). Bytes above 0177 are queued unchanged.
    pub fn queue_key(&mut self, key: u8, bus: &mut Bus<'_>) {
        let code = asr33_code(char::from(key)).unwrap_or(key);
        self.queue_raw(code, bus);
    }

    /// Queues a byte exactly as it should arrive in the keyboard buffer (no conversion).
    pub fn queue_raw(&mut self, code: u8, bus: &mut Bus<'_>) {
        self.queue.push_back(code);
        self.input_wait_signalled = false;
        self.pump(bus);
    }

    /// Queues typed text, converting each character as the ASR-33 keyboard sends it. A line
    /// break (`'\n'`) is the RETURN key (0215); `"\r\n"` is one RETURN. Characters the ASR-33
    /// cannot send are skipped. Returns how many key presses were queued.
    pub fn type_text(&mut self, text: &str, bus: &mut Bus<'_>) -> usize {
        let codes = asr33_codes(text);
        let count = codes.len();
        self.queue.extend(codes);
        if count > 0 {
            self.input_wait_signalled = false;
        }
        self.pump(bus);
        count
    }

    /// How many queued keystrokes have not yet arrived in the keyboard buffer (including one
    /// on the line).
    pub fn queued_input(&self) -> usize {
        self.queue.len()
    }

    /// Whether the program is waiting for input that is not coming: nothing queued or on the
    /// line, the keyboard flag clear, the reader not feeding, and the program has shown it
    /// wants a character since the last one arrived (a KSF found the flag clear, or a KCC/KRB
    /// took the character). A scripted dialogue types its next line when this holds.
    pub fn input_wanted(&self) -> bool {
        self.program_waiting
            && self.queue.is_empty()
            && self.line.is_none()
            && !self.keyboard_flag
            && !self.reader_active()
    }

    /// Throws away queued keystrokes that have not arrived yet (one already on the line still
    /// arrives).
    pub fn clear_queued_input(&mut self) {
        self.queue.clear();
        self.detach_line(Source::Keyboard);
    }

    /// When on, the device asks the run loop to return to the host once each time the keyboard
    /// becomes starved while the program is looking for input: at a KSF that finds the flag
    /// clear, or a KCC/KRB that takes the last character, with [`Teletype::input_wanted`].
    pub fn set_wake_on_input(&mut self, on: bool) {
        self.wake_on_input = on;
    }

    /// How many characters were overwritten in the keyboard buffer before being read (flag still
    /// set when the next one arrived).
    pub fn keyboard_overruns(&self) -> u64 {
        self.keyboard_overruns
    }

    /// The keyboard/reader flag.
    pub fn keyboard_flag(&self) -> bool {
        self.keyboard_flag
    }

    /// The keyboard buffer (the last character that arrived).
    pub fn keyboard_buffer(&self) -> u8 {
        self.keyboard_buffer
    }

    // ----- reader -----

    /// Puts a paper tape in the low-speed reader (replacing any tape; position 0).
    pub fn load_reader_tape(&mut self, tape: Vec<u8>, bus: &mut Bus<'_>) {
        self.detach_line(Source::Reader);
        self.tape = tape;
        self.tape_position = 0;
        self.pump(bus);
    }

    /// Turns the reader on (START) or off (STOP/FREE). A frame already on the line completes.
    pub fn set_reader_on(&mut self, on: bool, bus: &mut Bus<'_>) {
        self.reader_on = on;
        self.pump(bus);
    }

    /// Whether the reader is on.
    pub fn reader_on(&self) -> bool {
        self.reader_on
    }

    /// How many frames of the tape have arrived in the keyboard buffer.
    pub fn reader_position(&self) -> usize {
        self.tape_position
    }

    /// How many frames of the tape are still to be read.
    pub fn reader_remaining(&self) -> usize {
        self.tape.len().saturating_sub(self.tape_position)
    }

    /// Whether a reader-run request (from KCC/KRB) is waiting for the reader to send a frame.
    pub fn reader_run_requested(&self) -> bool {
        self.reader_run
    }

    // ----- printer and punch -----

    /// Drains the printed characters (full 8-bit codes) in order.
    pub fn take_output(&mut self) -> Vec<u8> {
        self.output.drain(..).map(|p| p.code).collect()
    }

    /// Drains the printed characters with the time each finished printing.
    pub fn take_printed(&mut self) -> Vec<PrintedChar> {
        std::mem::take(&mut self.output)
    }

    /// The printed characters not yet drained.
    pub fn pending_output(&self) -> &[PrintedChar] {
        &self.output
    }

    /// When on, each completed character asks the run loop to return to the host, so that the
    /// host can check the output promptly (for example for an expected text).
    pub fn set_wake_on_output(&mut self, on: bool) {
        self.wake_on_output = on;
    }

    /// The printer flag.
    pub fn printer_flag(&self) -> bool {
        self.printer_flag
    }

    /// Whether a character is being printed.
    pub fn printer_busy(&self) -> bool {
        self.printing
    }

    /// How many characters were cut short by a TPC/TLS while they were still printing.
    pub fn printer_overruns(&self) -> u64 {
        self.printer_overruns
    }

    /// Turns the ASR-33 punch on or off: while on, every printed character is also punched.
    pub fn set_punch_on(&mut self, on: bool) {
        self.punch_on = on;
    }

    /// Whether the punch is on.
    pub fn punch_on(&self) -> bool {
        self.punch_on
    }

    /// Drains the punched tape.
    pub fn take_punched(&mut self) -> Vec<u8> {
        std::mem::take(&mut self.punched)
    }

    /// Whether the interface is requesting an interrupt (either flag, gated by the 8/E's KIE).
    pub fn interrupt_condition(&self) -> bool {
        (self.keyboard_flag || self.printer_flag) && self.interrupt_enable
    }

    /// The KL8-E interrupt enable (always on for the KL8/I).
    pub fn interrupt_enable(&self) -> bool {
        self.interrupt_enable
    }

    // ----- internals -----

    fn detach_line(&mut self, source: Source) {
        if let Some(frame) = &mut self.line
            && frame.source == source
        {
            frame.source = Source::Detached;
        }
    }

    fn reader_active(&self) -> bool {
        self.reader_on && self.tape_position < self.tape.len()
    }

    fn update_interrupt(&self, bus: &mut Bus<'_>) {
        bus.set_interrupt_request(self.interrupt_condition());
    }

    /// Starts the next frame on the line if the line is idle and a source may send.
    fn pump(&mut self, bus: &mut Bus<'_>) {
        if self.line.is_some() {
            return;
        }
        let earliest = self
            .last_frame_start
            .map_or(0, |t| t + CHARACTER_TIME)
            .max(bus.now());
        let frame = if self.reader_run && self.reader_active() {
            self.reader_run = false;
            Frame {
                code: self.tape[self.tape_position],
                source: Source::Reader,
            }
        } else if let Some(&code) = self.queue.front()
            && (self.pacing == KeyboardPacing::Overrun || !self.key_unread)
        {
            Frame {
                code,
                source: Source::Keyboard,
            }
        } else {
            return;
        };
        self.line = Some(frame);
        self.last_frame_start = Some(earliest);
        bus.schedule_at(earliest + CHARACTER_TIME, TOKEN_LINE);
    }

    /// The frame on the line has arrived in the buffer.
    fn frame_arrived(&mut self, bus: &mut Bus<'_>) {
        let Some(frame) = self.line.take() else {
            return;
        };
        match frame.source {
            Source::Keyboard => {
                self.queue.pop_front();
                self.key_unread = true;
            }
            Source::Reader => self.tape_position += 1,
            // Politeness holds for a detached keystroke too; for a detached tape frame it only
            // makes the typist wait for the program's next read, which costs nothing.
            Source::Detached => self.key_unread = true,
        }
        self.program_waiting = false;
        if self.keyboard_flag {
            self.keyboard_overruns += 1;
        }
        self.keyboard_buffer = frame.code;
        self.keyboard_flag = true;
        self.update_interrupt(bus);
        self.pump(bus);
    }

    fn print_done(&mut self, bus: &mut Bus<'_>) {
        if !self.printing {
            return;
        }
        self.printing = false;
        self.printer_flag = true;
        self.output.push(PrintedChar {
            at: bus.now(),
            code: self.printer_buffer,
        });
        if self.punch_on {
            self.punched.push(self.printer_buffer);
        }
        self.update_interrupt(bus);
        if self.wake_on_output {
            bus.request_stop();
        }
    }

    /// Asks once to stop when the program wants input that is not coming (see
    /// [`Teletype::set_wake_on_input`]). The test of the option is inlined into the IOT; the
    /// rest is out of line.
    #[inline(always)]
    fn signal_input_wanted(&mut self, bus: &mut Bus<'_>) {
        if self.wake_on_input {
            self.signal_input_wanted_slow(bus);
        }
    }

    #[inline(never)]
    fn signal_input_wanted_slow(&mut self, bus: &mut Bus<'_>) {
        if !self.input_wait_signalled && self.input_wanted() {
            self.input_wait_signalled = true;
            bus.request_stop();
        }
    }

    /// IOP2 on code 03 (KCC, KRB): clear AC and the flag, advance the reader. Out of line: it
    /// may start a frame.
    #[inline(never)]
    fn keyboard_clear(&mut self, bus: &mut Bus<'_>) {
        self.keyboard_flag = false;
        self.key_unread = false;
        self.program_waiting = true;
        self.reader_run = true;
        self.pump(bus);
        self.signal_input_wanted(bus);
    }

    /// IOP4 on code 04 (TPC, TLS): load the buffer and start printing. Out of line: it
    /// schedules the character's end.
    #[inline(never)]
    fn printer_load(&mut self, ac: u16, bus: &mut Bus<'_>) {
        if self.printing {
            self.printer_overruns += 1;
        }
        self.printer_buffer = low_byte(ac);
        self.printing = true;
        bus.schedule_in(CHARACTER_TIME, TOKEN_PRINT);
    }

    /// Code 03 by pulses. Inlined (the machine calls the teletype statically), with the parts
    /// that start or schedule anything out of line, so a KSF is a flag test in the run loop.
    #[inline(always)]
    fn keyboard_iot(&mut self, pulses: Pulses, mut ac: u16, bus: &mut Bus<'_>) -> IotResult {
        let mut skip = false;
        if pulses.iop1() {
            skip = self.keyboard_flag;
            if !skip {
                self.program_waiting = true;
                self.signal_input_wanted(bus);
            }
        }
        if pulses.iop2() {
            ac = 0;
            self.keyboard_clear(bus);
        }
        if pulses.iop4() {
            ac |= u16::from(self.keyboard_buffer);
        }
        IotResult { ac, skip }
    }

    /// Code 04 by pulses; inlined like [`Teletype::keyboard_iot`].
    #[inline(always)]
    fn printer_iot(&mut self, pulses: Pulses, ac: u16, bus: &mut Bus<'_>) -> IotResult {
        let skip = pulses.iop1() && self.printer_flag;
        if pulses.iop2() {
            self.printer_flag = false;
        }
        if pulses.iop4() {
            self.printer_load(ac, bus);
        }
        IotResult { ac, skip }
    }

    /// The KL8-E's whole-code IOTs; `None` when the code is decoded by pulses instead.
    #[inline(never)]
    fn kl8e_iot(&mut self, code: u8, pulses: Pulses, ac: u16) -> Option<IotResult> {
        if self.variant != Kl8Variant::Kl8E {
            return None;
        }
        let mut result = IotResult::unchanged(ac);
        match (code, pulses.0) {
            (KEYBOARD_CODE, 0) => {
                // KCF: clear the keyboard flag only (no AC clear, no reader advance).
                self.keyboard_flag = false;
                self.key_unread = false;
            }
            (KEYBOARD_CODE, 5) => self.interrupt_enable = ac & 1 != 0,
            (PRINTER_CODE, 0) => self.printer_flag = true,
            (PRINTER_CODE, 5) => result.skip = self.interrupt_condition(),
            _ => return None,
        }
        Some(result)
    }
}

impl Device for Teletype {
    fn name(&self) -> &'static str {
        match self.variant {
            Kl8Variant::Kl8I => "KL8/I",
            Kl8Variant::Kl8E => "KL8-E",
        }
    }

    fn device_codes(&self) -> &[u8] {
        &[KEYBOARD_CODE, PRINTER_CODE]
    }

    #[inline(always)]
    fn iot(&mut self, code: u8, pulses: Pulses, ac: u16, bus: &mut Bus<'_>) -> IotResult {
        let kl8e = if self.variant == Kl8Variant::Kl8E {
            self.kl8e_iot(code, pulses, ac)
        } else {
            None
        };
        let result = if let Some(r) = kl8e {
            if code == KEYBOARD_CODE && pulses.0 == 0 {
                // KCF read the character: a polite typist may send the next one.
                self.pump(bus);
            }
            r
        } else {
            match code {
                KEYBOARD_CODE => self.keyboard_iot(pulses, ac, bus),
                PRINTER_CODE => self.printer_iot(pulses, ac, bus),
                _ => IotResult::unchanged(ac),
            }
        };
        self.update_interrupt(bus);
        result
    }

    /// KSF and TSF (pulses IOP1 alone) while their flag is clear: they read the flag and
    /// change nothing, except that a KSF notes the program is waiting (and may ask once to
    /// stop); the first issue already did that, so issuing them again does nothing more.
    fn is_pure_poll(&self, code: u8, pulses: Pulses, _ac: u16) -> bool {
        pulses.0 == 1
            && match code {
                KEYBOARD_CODE => !self.keyboard_flag,
                PRINTER_CODE => !self.printer_flag,
                _ => false,
            }
    }

    fn event(&mut self, token: u32, bus: &mut Bus<'_>) {
        match token {
            TOKEN_LINE => self.frame_arrived(bus),
            TOKEN_PRINT => self.print_done(bus),
            _ => {}
        }
    }

    /// Clears both flags, stops the printer and the line (a frame in flight is dropped; its
    /// keystroke or tape frame stays queued), cancels the reader-run request and, on the
    /// KL8-E, turns the interrupt enable back on. Queued input and the tape position survive,
    /// and a polite typist resumes sending.
    fn initialize(&mut self, bus: &mut Bus<'_>) {
        bus.cancel(TOKEN_LINE);
        bus.cancel(TOKEN_PRINT);
        self.keyboard_flag = false;
        self.printer_flag = false;
        self.printing = false;
        self.line = None;
        self.key_unread = false;
        self.program_waiting = false;
        self.reader_run = false;
        self.interrupt_enable = true;
        self.input_wait_signalled = false;
        self.update_interrupt(bus);
        self.pump(bus);
    }
}
