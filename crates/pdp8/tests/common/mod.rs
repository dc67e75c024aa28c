//! Shared helpers for the machine tests: a program loader and a scriptable test device.
#![allow(dead_code)]

use pdp8::device::{Bus, Device, IotResult, Pulses};
use pdp8::machine::{Machine, MachineOptions};
use pdp8::model::{MajorState, Model};
use pdp8::time::Nanos;

/// A PDP-8/I with `image` loaded, PC at `pc`, started (RUN set, AC/L clear).
pub fn machine_at(model: Model, image: &[(u16, u16)], pc: u16) -> Machine {
    let mut m = Machine::new(model);
    m.load_image(image);
    m.load_address(pc);
    m.start();
    m
}

/// An 8/I with the EAE option.
pub fn eae_machine(image: &[(u16, u16)], pc: u16) -> Machine {
    let mut m = Machine::with_options(MachineOptions {
        model: Model::Pdp8I,
        eae: true,
    });
    m.load_image(image);
    m.load_address(pc);
    m.start();
    m
}

/// Runs `m` one memory cycle at a time until `n` instructions have run and the next cycle is
/// a fetch (the reference the faster paths are compared with).
pub fn run_cycles(m: &mut Machine, n: u64) {
    while m.instructions() < n || m.next_major_state() != MajorState::Fetch {
        m.single_step();
    }
}

/// One IOT as the test device saw it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeenIot {
    pub at: Nanos,
    pub code: u8,
    pub pulses: u8,
    pub ac: u16,
}

/// A device on codes 50 and 51:
/// - 6501 skip if flag; 6502 clear flag; 6504 AC := AC | buffer (IOP order 1, 2, 4);
/// - 6511 schedule token 1 (sets the flag) `delay` ns after the pulse time;
/// - 6512 AC := 7777 (replaces AC).
///
/// Event token 1 sets the flag (and the request) and, if `stop_on_event`, asks to stop.
/// Every IOT, event and initialize is logged with its bus time.
#[derive(Debug, Default)]
pub struct TestDevice {
    pub flag: bool,
    pub buffer: u16,
    pub delay: Nanos,
    pub stop_on_event: bool,
    pub iots: Vec<SeenIot>,
    pub events: Vec<(Nanos, u32)>,
    pub initialized: Vec<Nanos>,
    /// When non-zero, token 2 re-arms itself every `period` ns (a clock).
    pub period: Nanos,
}

impl TestDevice {
    /// Raises the flag from the host side.
    pub fn set_flag(&mut self, bus: &mut Bus<'_>) {
        self.flag = true;
        bus.set_interrupt_request(true);
    }
}

impl Device for TestDevice {
    fn name(&self) -> &'static str {
        "TEST"
    }

    fn device_codes(&self) -> &[u8] {
        &[0o50, 0o51]
    }

    fn iot(&mut self, code: u8, pulses: Pulses, ac: u16, bus: &mut Bus<'_>) -> IotResult {
        self.iots.push(SeenIot {
            at: bus.now(),
            code,
            pulses: pulses.0,
            ac,
        });
        let mut r = IotResult::unchanged(ac);
        if code == 0o50 {
            if pulses.iop1() && self.flag {
                r.skip = true;
            }
            if pulses.iop2() {
                self.flag = false;
                bus.set_interrupt_request(false);
            }
            if pulses.iop4() {
                r.ac |= self.buffer;
            }
        } else {
            if pulses.iop1() {
                bus.schedule_in(self.delay, 1);
            }
            if pulses.iop2() {
                r.ac = 0o7777;
            }
        }
        r
    }

    fn event(&mut self, token: u32, bus: &mut Bus<'_>) {
        self.events.push((bus.now(), token));
        if token == 1 {
            self.flag = true;
            bus.set_interrupt_request(true);
            if self.stop_on_event {
                bus.request_stop();
            }
        } else if token == 2 && self.period > 0 {
            self.flag = true;
            bus.set_interrupt_request(true);
            bus.schedule_in(self.period, 2);
        }
    }

    fn initialize(&mut self, bus: &mut Bus<'_>) {
        self.initialized.push(bus.now());
        self.flag = false;
    }
}
