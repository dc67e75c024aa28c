//! A test bench that drives one device the way the machine's run loop will.
//!
//! The bench owns everything a [`Bus`] borrows (a [`Scheduler`], the [`InterruptRequests`], the
//! stop flag) and a clock `now`, and holds a single device. Tests (here and in other crates, for
//! example the rig's interface devices) use it to issue IOTs at exact emulated times, let time
//! pass, and watch the interrupt line, without a CPU.
//!
//! Its timing rules are the run loop's:
//! - events are delivered only at instruction boundaries, each with `bus.now()` equal to the
//!   event's scheduled time, earliest first (ties in scheduling order);
//! - an IOT instruction starting at `t` first lets every event due at or before `t` happen,
//!   then hands the device `bus.now() == t + pulse_offset` (one memory cycle: the fetch), and
//!   ends at `t + iot_time`. The defaults are the PDP-8/I's 1.5 µs and 4.25 µs.
//!
//! Non-IOT instructions are represented by [`Bench::spend`], which simply lets their time pass,
//! so a test states the program's timing explicitly.

use crate::device::{Bus, Device, DeviceId, InterruptRequests, IotResult, Pulses};
use crate::time::Nanos;

/// The PDP-8/I memory cycle: the IOP pulses of an IOT begin this long after its start (the
/// model's own figure, [`crate::model::PDP8I_CYCLE`]).
pub const PDP8I_MEMORY_CYCLE: Nanos = crate::model::PDP8I_CYCLE;
/// The PDP-8/I IOT instruction time, any IOP combination ([`crate::model::PDP8I_IOT`]).
pub const PDP8I_IOT_TIME: Nanos = crate::model::PDP8I_IOT;

/// One event the bench delivered: when, and the device's token.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Delivered {
    /// The event's scheduled time (also `bus.now()` during its delivery).
    pub at: Nanos,
    /// The token the device scheduled.
    pub token: u32,
}

/// A device on a bench: a scheduler, interrupt lines, a stop flag and a clock.
pub struct Bench<D: Device> {
    device: D,
    id: DeviceId,
    /// The device's bus, and in it the event queue, the interrupt lines and the stop flag.
    bus: Bus<'static>,
    now: Nanos,
    pulse_offset: Nanos,
    iot_time: Nanos,
    delivered: Vec<Delivered>,
}

impl<D: Device> Bench<D> {
    /// A bench at time 0 holding `device` as `DeviceId(0)`, with PDP-8/I IOT timing.
    ///
    /// The device is *not* initialized: call [`Bench::initialize`] to model power-up if the
    /// device's constructor does not already leave it in its power-up state.
    pub fn new(device: D) -> Self {
        Self::with_device_id(device, DeviceId(0))
    }

    /// Like [`Bench::new`] but with the device at slot `id` (to check it raises its own line).
    pub fn with_device_id(device: D, id: DeviceId) -> Self {
        Self {
            device,
            id,
            bus: Bus::new(),
            now: 0,
            pulse_offset: PDP8I_MEMORY_CYCLE,
            iot_time: PDP8I_IOT_TIME,
            delivered: Vec::new(),
        }
    }

    /// Changes the IOT timing (for another processor model): pulses begin `pulse_offset` after
    /// the instruction's start, and the instruction takes `iot_time`.
    pub fn set_iot_timing(&mut self, pulse_offset: Nanos, iot_time: Nanos) {
        self.pulse_offset = pulse_offset;
        self.iot_time = iot_time.max(pulse_offset);
    }

    /// The device.
    pub fn device(&self) -> &D {
        &self.device
    }

    /// The device, mutably (for host settings that need no bus).
    pub fn device_mut(&mut self) -> &mut D {
        &mut self.device
    }

    /// The device's slot.
    pub fn id(&self) -> DeviceId {
        self.id
    }

    /// The current time: the next instruction boundary.
    pub fn now(&self) -> Nanos {
        self.now
    }

    /// When an IOT issued now would present its pulses to the device.
    pub fn next_pulse_time(&self) -> Nanos {
        self.now + self.pulse_offset
    }

    /// Executes the IOT `6<code><pulses>` with accumulator `ac` as an instruction starting at
    /// [`Bench::now`]: due events first, then the IOT at `now + pulse_offset`, then `now`
    /// moves to the instruction's end. A code the device does not answer leaves AC alone.
    pub fn iot(&mut self, code: u8, pulses: u8, ac: u16) -> IotResult {
        let start = self.now;
        self.advance_to(start);
        let at = start + self.pulse_offset;
        let result = if self.device.device_codes().contains(&(code & 0o77)) {
            let (device, bus) = self.parts(at);
            device.iot(code & 0o77, Pulses(pulses & 7), ac & 0o7777, bus)
        } else {
            IotResult::unchanged(ac & 0o7777)
        };
        self.now = start + self.iot_time;
        result
    }

    /// Executes the IOT instruction word `op` (6xxx) now; see [`Bench::iot`].
    pub fn iot_op(&mut self, op: u16, ac: u16) -> IotResult {
        self.iot(((op >> 3) & 0o77) as u8, (op & 7) as u8, ac)
    }

    /// Lets time pass to `start` (delivering due events), then executes the IOT `op` there.
    pub fn iot_op_at(&mut self, start: Nanos, op: u16, ac: u16) -> IotResult {
        self.advance_to(start);
        self.iot_op(op, ac)
    }

    /// Lets `duration` pass, as the program's non-IOT instructions would.
    pub fn spend(&mut self, duration: Nanos) {
        self.advance_to(self.now + duration);
    }

    /// Delivers, in order, every event due at or before `t`, each at its own scheduled time,
    /// then sets the clock to `t` (a time in the past leaves the clock where it is).
    pub fn advance_to(&mut self, t: Nanos) {
        while let Some(event) = self.bus.lines.scheduler.pop_due(t) {
            let (device, bus) = self.parts(event.at);
            device.event(event.token, bus);
            self.delivered.push(Delivered {
                at: event.at,
                token: event.token,
            });
        }
        self.now = self.now.max(t);
    }

    /// Runs the loop `IOT op; JMP .-1` (the JMP costing `jmp_time`) from now until the IOT
    /// skips, and returns the start time of the IOT that skipped; afterwards the clock is at the
    /// end of that IOT, where the instruction after the JMP begins. Gives up (returning `None`)
    /// once an IOT would start after `deadline`.
    pub fn wait_for_skip(
        &mut self,
        op: u16,
        ac: u16,
        jmp_time: Nanos,
        deadline: Nanos,
    ) -> Option<Nanos> {
        loop {
            if self.now > deadline {
                return None;
            }
            let start = self.now;
            if self.iot_op(op, ac).skip {
                return Some(start);
            }
            self.spend(jmp_time);
        }
    }

    /// The I/O bus initialize pulse, as the machine gives it: drop the device's interrupt
    /// request, cancel its pending events, then call [`Device::initialize`] at `now`.
    pub fn initialize(&mut self) {
        self.bus.lines.requests.set(self.id, false);
        self.bus.lines.scheduler.cancel_all(self.id);
        let (device, bus) = self.parts(self.now);
        device.initialize(bus);
    }

    /// Runs a host action that needs the bus (queueing typed keys, starting a reader) at `now`,
    /// between instructions, as the machine's host interface will.
    pub fn with_bus<R>(&mut self, f: impl FnOnce(&mut D, &mut Bus<'_>) -> R) -> R {
        let (device, bus) = self.parts(self.now);
        f(device, bus)
    }

    /// Whether the device is requesting an interrupt.
    pub fn interrupt_requested(&self) -> bool {
        self.bus.lines.requests.is_set(self.id)
    }

    /// All interrupt request lines (only this device's can be set).
    pub fn requests(&self) -> InterruptRequests {
        self.bus.lines.requests
    }

    /// Whether the device asked the run loop to return to the host, clearing the request.
    pub fn take_stop(&mut self) -> bool {
        self.bus.lines.stop_device = None;
        std::mem::take(&mut self.bus.lines.stop_requested)
    }

    /// When the device's next event is due, if any.
    pub fn next_event_time(&self) -> Option<Nanos> {
        self.bus.lines.scheduler.next_due()
    }

    /// When the device's pending event with `token` is due, if one is pending.
    pub fn due_time(&self, token: u32) -> Option<Nanos> {
        self.bus.lines.scheduler.due_time(self.id, token)
    }

    /// Every event delivered so far, in delivery order.
    pub fn delivered(&self) -> &[Delivered] {
        &self.delivered
    }

    /// The device and a bus for it at time `now`, over the bench's scheduler, lines and stop
    /// flag (borrowed apart, so the device can be called with the bus).
    fn parts(&mut self, now: Nanos) -> (&mut D, &mut Bus<'static>) {
        let bus = self.bus.at(now, self.id);
        (&mut self.device, bus)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A device that schedules an event 10 ns after each IOT pulse and records what it saw.
    #[derive(Default)]
    struct Probe {
        seen: Vec<(&'static str, Nanos)>,
    }

    impl Device for Probe {
        fn name(&self) -> &'static str {
            "probe"
        }
        fn device_codes(&self) -> &[u8] {
            &[0o55]
        }
        fn iot(&mut self, _code: u8, pulses: Pulses, ac: u16, bus: &mut Bus<'_>) -> IotResult {
            self.seen.push(("iot", bus.now()));
            bus.schedule_in(10, u32::from(pulses.0));
            bus.set_interrupt_request(true);
            IotResult {
                ac: ac + 1,
                skip: pulses.iop1(),
            }
        }
        fn event(&mut self, _token: u32, bus: &mut Bus<'_>) {
            self.seen.push(("event", bus.now()));
            bus.request_stop();
        }
    }

    #[test]
    fn iot_pulses_come_one_memory_cycle_in_and_events_at_their_own_times() {
        let mut b = Bench::new(Probe::default());
        b.advance_to(100);
        let r = b.iot_op(0o6551, 7);
        assert_eq!(r, IotResult { ac: 8, skip: true });
        assert_eq!(b.now(), 100 + 4_250);
        // The event (due at 1_610) is delivered at the next boundary, told its own time.
        b.spend(1_500);
        assert_eq!(b.device().seen, vec![("iot", 1_600), ("event", 1_610)]);
        assert_eq!(
            b.delivered(),
            &[Delivered {
                at: 1_610,
                token: 1
            }]
        );
        assert!(b.take_stop() && !b.take_stop());
        assert!(b.interrupt_requested());
    }

    #[test]
    fn an_iot_to_a_code_the_device_does_not_answer_is_a_no_op() {
        let mut b = Bench::new(Probe::default());
        assert_eq!(b.iot_op(0o6031, 0o1234), IotResult::unchanged(0o1234));
        assert!(b.device().seen.is_empty());
        assert_eq!(b.now(), 4_250);
    }

    #[test]
    fn initialize_drops_the_line_and_pending_events() {
        let mut b = Bench::with_device_id(Probe::default(), DeviceId(5));
        b.iot_op(0o6552, 0);
        assert!(b.requests().is_set(DeviceId(5)));
        b.initialize();
        assert!(!b.interrupt_requested());
        assert_eq!(b.next_event_time(), None);
    }

    #[test]
    fn wait_for_skip_gives_up_after_the_deadline() {
        let mut b = Bench::new(Probe::default());
        // 6550 never skips (no IOP1): the loop stops once an IOT would start after 20 µs.
        assert_eq!(b.wait_for_skip(0o6550, 0, 1_500, 20_000), None);
        // IOTs at 0, 5_750, 11_500, 17_250; the next would start at 23_000.
        assert_eq!(b.now(), 23_000);
    }
}
