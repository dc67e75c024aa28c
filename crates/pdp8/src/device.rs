//! The contract between the processor and its I/O devices.
//!
//! A device answers IOT instructions on one or more 6-bit device codes and may ask for events at
//! absolute emulated times (see [`crate::scheduler`]). Everything a device may do to the rest of
//! the machine goes through the [`Bus`] it is handed: read the time, schedule or cancel its own
//! events, raise or drop its interrupt request line, and ask the run loop to return to the host
//! (for example when a character has been printed and the host should see it).
//!
//! Devices hold no host resources: a terminal, a script or a capture buffer is an adapter outside
//! the core that feeds the device's input queue and drains its output.

use std::any::Any;
use std::marker::PhantomData;

use crate::scheduler::Scheduler;
use crate::time::Nanos;

/// The index of a device in its machine's device table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct DeviceId(pub usize);

/// The most devices one machine can hold (one interrupt request bit each).
pub const MAX_DEVICES: usize = 64;

/// The IOP pulses an IOT instruction issues: its low three bits (IOP1 = 1, IOP2 = 2, IOP4 = 4).
///
/// On the 8/I the pulses come in the order IOP1, IOP2, IOP4 within one 4.25 µs instruction; a
/// device that gives each pulse its own meaning (skip, clear, load by DEC convention) must apply
/// them in that order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pulses(pub u8);

impl Pulses {
    /// Whether IOP1 is issued (instruction bit 11).
    #[inline]
    pub fn iop1(self) -> bool {
        self.0 & 1 != 0
    }
    /// Whether IOP2 is issued (instruction bit 10).
    #[inline]
    pub fn iop2(self) -> bool {
        self.0 & 2 != 0
    }
    /// Whether IOP4 is issued (instruction bit 9).
    #[inline]
    pub fn iop4(self) -> bool {
        self.0 & 4 != 0
    }
}

/// What a device gives back to the processor at the end of an IOT.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IotResult {
    /// The accumulator after the IOT (12 bits).
    pub ac: u16,
    /// Whether the processor skips the next instruction.
    pub skip: bool,
}

impl IotResult {
    /// The accumulator as it was, no skip: what an IOT a device does not decode does.
    pub fn unchanged(ac: u16) -> Self {
        Self { ac, skip: false }
    }
}

/// The interrupt request lines of all devices, one bit per [`DeviceId`].
///
/// The 8/I has a single interrupt line: it is asserted while any bit is set.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct InterruptRequests(u64);

impl InterruptRequests {
    /// Sets or clears the request of `device`.
    #[inline]
    pub fn set(&mut self, device: DeviceId, on: bool) {
        let bit = 1u64 << device.0;
        if on {
            self.0 |= bit;
        } else {
            self.0 &= !bit;
        }
    }

    /// Whether `device` is requesting an interrupt.
    #[inline]
    pub fn is_set(&self, device: DeviceId) -> bool {
        self.0 & (1u64 << device.0) != 0
    }

    /// Whether any device is requesting an interrupt.
    #[inline]
    pub fn any(&self) -> bool {
        self.0 != 0
    }

    /// Drops every request (the I/O bus initialize pulse clears all device flags).
    pub fn clear_all(&mut self) {
        self.0 = 0;
    }
}

/// What a device reaches through its [`Bus`]: the event queue, the interrupt request lines and
/// the stop request, kept together (the machine's, or a test bench's) so that a bus is one
/// reference, and with a note of whether a device changed any of them.
///
/// The note is what lets the run loop call a device for an IOT and carry on without looking at
/// anything else when the device only answered (a skip test, a read): the next event, the
/// interrupt request and the stop request can only have changed if `changed` is set. It is set
/// by every [`Bus`] operation that changes one of them (a request line set to what it already
/// was changes nothing), and cleared by whoever has looked.
#[derive(Debug, Clone, Default)]
pub(crate) struct Lines {
    pub(crate) scheduler: Scheduler,
    pub(crate) requests: InterruptRequests,
    pub(crate) stop_requested: bool,
    /// The first device that asked to stop since the request was last taken.
    pub(crate) stop_device: Option<DeviceId>,
    pub(crate) changed: bool,
}

/// A device's view of the machine while it handles an IOT or an event.
///
/// The machine (or a test bench) holds one bus, with its [`Lines`] inside it, for all its
/// devices, and points it at a device and a time before each call ([`Bus::at`]): an IOT then
/// writes two words and passes the bus's address, where a bus built for each call over a
/// reference to the lines took three stores, a reload of the lines' address and the address
/// of the new bus (the hot loop's extension IOT). The lifetime parameter means nothing now;
/// it stays so that every `Device` implementation (`bus: &mut Bus<'_>`) is unchanged.
#[derive(Debug)]
pub struct Bus<'a> {
    now: Nanos,
    device: DeviceId,
    pub(crate) lines: Lines,
    _unchanged_signature: PhantomData<&'a mut Lines>,
}

impl Bus<'_> {
    /// A bus over empty lines (no event, no request, no stop), pointed at device 0 at time 0:
    /// the one a machine or a test bench holds. Not public: a bus comes from a machine.
    pub(crate) fn new() -> Self {
        Self {
            now: 0,
            device: DeviceId(0),
            lines: Lines::default(),
            _unchanged_signature: PhantomData,
        }
    }

    /// Points the bus at `device` at time `now`, for one IOT, event or host call.
    #[inline(always)]
    pub(crate) fn at(&mut self, now: Nanos, device: DeviceId) -> &mut Self {
        self.now = now;
        self.device = device;
        self
    }

    /// The emulated time of this IOT pulse train or event.
    ///
    /// During an IOT this is the moment the IOP pulses begin: the instruction's start plus one
    /// memory cycle (the fetch). During an event it is the event's scheduled time, so timers
    /// that re-arm themselves from it never drift.
    #[inline]
    pub fn now(&self) -> Nanos {
        self.now
    }

    /// Which device this bus belongs to.
    #[inline]
    pub fn device(&self) -> DeviceId {
        self.device
    }

    /// Asks for `token` to be delivered to this device at absolute time `at`, replacing any
    /// pending event of this device with the same token.
    pub fn schedule_at(&mut self, at: Nanos, token: u32) {
        self.lines.changed = true;
        self.lines.scheduler.schedule(self.device, token, at);
    }

    /// Asks for `token` to be delivered `delay` nanoseconds after [`Bus::now`].
    pub fn schedule_in(&mut self, delay: Nanos, token: u32) {
        self.schedule_at(self.now + delay, token);
    }

    /// Cancels this device's pending event with `token`, if any.
    pub fn cancel(&mut self, token: u32) {
        self.lines.changed = true;
        self.lines.scheduler.cancel(self.device, token);
    }

    /// When this device's event with `token` is due, if one is pending.
    pub fn due_time(&self, token: u32) -> Option<Nanos> {
        self.lines.scheduler.due_time(self.device, token)
    }

    /// Raises (`true`) or drops (`false`) this device's interrupt request.
    ///
    /// Every 8/I device flag requests an interrupt while it is set, so a device normally calls
    /// this with "any of my flags is set" whenever a flag changes.
    #[inline]
    pub fn set_interrupt_request(&mut self, on: bool) {
        if self.lines.requests.is_set(self.device) != on {
            self.lines.changed = true;
            self.lines.requests.set(self.device, on);
        }
    }

    /// Asks the run loop to return to the host after the current instruction or event, for
    /// example because output is ready or input is wanted.
    #[inline]
    pub fn request_stop(&mut self) {
        self.lines.changed = true;
        self.lines.stop_requested = true;
        if self.lines.stop_device.is_none() {
            self.lines.stop_device = Some(self.device);
        }
    }
}

/// An I/O device on the PDP-8 bus.
///
/// `Any` is a supertrait so that the machine can hand a device back to the host by its concrete
/// type (to feed a keyboard, drain a printer, load a tape).
pub trait Device: Any {
    /// A short name for traces and errors, such as `"KL8/I"`.
    fn name(&self) -> &'static str;

    /// The 6-bit device codes this device answers (the keyboard and printer of a console
    /// teletype are one device on codes 03 and 04).
    fn device_codes(&self) -> &[u8];

    /// Handles an IOT `6<code><pulses>` with the accumulator `ac`.
    fn iot(&mut self, code: u8, pulses: Pulses, ac: u16, bus: &mut Bus<'_>) -> IotResult;

    /// Whether issuing IOT `6<code><pulses>` again and again with AC = `ac`, with no event in
    /// between, gives the same AC and skip each time and changes nothing (or only what the
    /// issue just made already changed). Asked right after such an IOT ran and did not skip;
    /// `ac` is the AC it left.
    ///
    /// The run loop uses it to fast-forward a wait loop `IOT; JMP .-1` exactly: once one
    /// whole iteration has run for real, it moves time and the instruction count over the
    /// iterations that would change nothing, up to (never across) the next event or limit.
    /// Answer `true` only when sure; the default, `false`, always runs every iteration. The
    /// answer may depend on the device's state (a skip IOT is pure while its flag is clear).
    fn is_pure_poll(&self, code: u8, pulses: Pulses, ac: u16) -> bool {
        let _ = (code, pulses, ac);
        false
    }

    /// Handles an event the device scheduled earlier. `bus.now()` is the scheduled time.
    fn event(&mut self, token: u32, bus: &mut Bus<'_>) {
        let _ = (token, bus);
    }

    /// The I/O bus initialize pulse (power-up and the START key): clear flags, stop activity.
    ///
    /// The machine has already dropped every interrupt request and cancelled every pending
    /// event of this device before calling this.
    fn initialize(&mut self, bus: &mut Bus<'_>) {
        let _ = bus;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pulses_decode_the_low_three_bits() {
        let p = Pulses(0o6);
        assert!(!p.iop1() && p.iop2() && p.iop4());
    }

    #[test]
    fn one_request_line_per_device() {
        let mut r = InterruptRequests::default();
        r.set(DeviceId(3), true);
        r.set(DeviceId(5), true);
        r.set(DeviceId(3), false);
        assert!(r.any() && r.is_set(DeviceId(5)) && !r.is_set(DeviceId(3)));
        r.clear_all();
        assert!(!r.any());
    }

    #[test]
    fn bus_schedules_for_its_own_device_relative_to_now() {
        let mut b = Bus::new();
        let bus = b.at(1_000, DeviceId(2));
        bus.schedule_in(500, 9);
        assert_eq!(bus.due_time(9), Some(1_500));
        assert!(b.lines.changed);
        // Pointed at another device, the bus schedules for that one.
        b.at(2_000, DeviceId(3)).schedule_in(1, 9);
        assert_eq!(b.lines.scheduler.due_time(DeviceId(3), 9), Some(2_001));
        assert_eq!(b.lines.scheduler.due_time(DeviceId(2), 9), Some(1_500));
        for (on, changed) in [(true, true), (true, false), (false, true)] {
            b.lines.changed = false;
            b.at(1_000, DeviceId(2)).set_interrupt_request(on);
            assert_eq!(b.lines.requests.is_set(DeviceId(2)), on);
            assert_eq!(
                b.lines.changed, changed,
                "a line set to what it was changes nothing"
            );
        }
        b.lines.changed = false;
        b.at(1_000, DeviceId(2)).request_stop();
        assert!(b.lines.stop_requested && b.lines.changed);
    }
}
