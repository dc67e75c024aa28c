//! One entry of the machine's device table: the standard devices by their own type, any other
//! device behind the [`Device`] trait object.
//!
//! Why: an IOT is the commonest instruction of a waiting program (`KSF; JMP .-1`), and through a
//! `Box<dyn Device>` every one of them was an indirect call the compiler could not see into, so
//! the hot loop saved its registers around it and the device's own decoding ran out of line:
//! half the time of an `IOT; JMP .-1` loop. The devices `System` fits (KL8/I, PR8/I, PP8/I,
//! KW8/I) are known to this crate, so the table holds them by value and [`Slot::iot`] calls
//! them statically; their skip tests then compile into the run loop as a few loads and a
//! compare. A device from outside the crate (the rig's, a test's) is recognised by nothing
//! and keeps the trait object: the same [`Device`] contract, one virtual call. Its box lives
//! in the machine's extension table (`Io`'s, by device index), not in its slot: the hot loop
//! reaches it with one load instead of the slot's bounds test, its size times the index and
//! its variant test (three host instructions of about fifty per poll IOT), and the table is
//! never empty (see [`Extension`]), so the box needs no test either; the slot only says
//! "extension".
//!
//! Which kind a device is gets decided once, when it is added ([`Slot::new`], by its type), so
//! nothing changes for a caller of [`crate::machine::Machine::add_device`] or
//! [`crate::machine::Machine::device`].

use std::any::Any;

use crate::device::{Bus, Device, IotResult, Pulses};
use crate::devices::{HighSpeedPunch, HighSpeedReader, LineClock, Teletype};

/// What IOP1 alone (the skip IOT) does on one device code, for the hot loop's inline answer
/// ([`Slot::flag_test`]).
///
/// `Extension` is the first variant, 0, so that the hot loop's first test of the kind (is it
/// an extension device?) is a test for zero; the flag kinds come last.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FlagKind {
    /// A device from outside the crate: call its `iot` through its vtable.
    Extension,
    /// A standard device whose skip IOT has side effects (the clock's): run its `iot`.
    None,
    /// No device on the code: the IOT does nothing.
    Absent,
    /// The teletype's printer flag (TSF).
    Printer,
    /// The teletype's keyboard flag (KSF).
    Keyboard,
    /// The reader's flag (RSF).
    Reader,
    /// The punch's flag (PSF).
    Punch,
}

/// A device in the machine's table.
pub(crate) enum Slot {
    /// The KL8/I (or KL8-E) console teletype.
    Teletype(Teletype),
    /// The PR8/I high-speed reader.
    Reader(HighSpeedReader),
    /// The PP8/I high-speed punch.
    Punch(HighSpeedPunch),
    /// The KW8/I line clock.
    Clock(LineClock),
    /// Any other device, called through its vtable; the box is in the machine's extension
    /// table at the same index (see the module's comment).
    Extension,
}

/// Runs `$body` with `$d` bound to the slot's device by its own type (a static call for the
/// standard devices, a virtual one for an extension, whose box is `$ext`: its entry in the
/// extension table: a [`Vacant`] one, which the machine never pairs with an extension slot,
/// answers as an absent device would).
macro_rules! on_device {
    ($slot:expr, $ext:expr, $d:ident => $body:expr) => {
        match $slot {
            Slot::Teletype($d) => $body,
            Slot::Reader($d) => $body,
            Slot::Punch($d) => $body,
            Slot::Clock($d) => $body,
            Slot::Extension => {
                let $d = $ext;
                $body
            }
        }
    };
}

/// An entry of the extension table: the box of an extension device, or of [`Vacant`] where
/// there is none (a standard device's index, or beyond the last device).
///
/// Never empty, so that the hot loop calls the box its route names without testing it first
/// (an `Option` cost a test and a branch at every extension IOT); `Vacant` is a zero-sized
/// type, so its boxes allocate nothing.
pub(crate) type Extension = Box<dyn Device>;

/// What the extension table holds where there is no extension device. No route leads to it
/// (a route of kind [`FlagKind::Extension`] is made only for an extension's own codes); it
/// answers as an absent device would.
pub(crate) struct Vacant;

impl Device for Vacant {
    fn name(&self) -> &'static str {
        "(none)"
    }
    fn device_codes(&self) -> &[u8] {
        &[]
    }
    fn iot(&mut self, _: u8, _: Pulses, ac: u16, _: &mut Bus<'_>) -> IotResult {
        IotResult::unchanged(ac)
    }
}

/// A [`Vacant`] entry.
pub(crate) fn vacant() -> Extension {
    Box::new(Vacant)
}

/// Moves `device` out of `holder` if it is a `T` (the standard devices are recognised by
/// their type, without `unsafe`: through `Any` on an `Option` that can be emptied).
fn take_as<T: Device, D: Device>(holder: &mut Option<D>) -> Option<T> {
    let any: &mut dyn Any = holder;
    any.downcast_mut::<Option<T>>().and_then(Option::take)
}

impl Slot {
    /// The slot for `device` and its extension table entry: by value in the slot if it is one
    /// of the standard devices (the entry empty), boxed in the entry otherwise.
    pub(crate) fn new<D: Device>(device: D) -> (Slot, Extension) {
        let mut holder = Some(device);
        if let Some(d) = take_as::<Teletype, D>(&mut holder) {
            return (Slot::Teletype(d), vacant());
        }
        if let Some(d) = take_as::<HighSpeedReader, D>(&mut holder) {
            return (Slot::Reader(d), vacant());
        }
        if let Some(d) = take_as::<HighSpeedPunch, D>(&mut holder) {
            return (Slot::Punch(d), vacant());
        }
        if let Some(d) = take_as::<LineClock, D>(&mut holder) {
            return (Slot::Clock(d), vacant());
        }
        match holder {
            Some(d) => (Slot::Extension, Box::new(d)),
            // Every branch above that emptied the holder returned.
            None => unreachable!("a device is moved out of its holder only to be returned"),
        }
    }

    /// The device as a trait object (for the host's rare calls); `ext` is the slot's entry in
    /// the extension table (as for every method here that reaches the device).
    pub(crate) fn device<'a>(&'a self, ext: &'a Extension) -> &'a dyn Device {
        on_device!(self, ext, d => d.as_ref_dyn())
    }

    /// The device as a writable trait object.
    pub(crate) fn device_mut<'a>(&'a mut self, ext: &'a mut Extension) -> &'a mut dyn Device {
        on_device!(self, ext, d => d.as_mut_dyn())
    }

    /// The device as `Any`, for getting it back by its concrete type.
    pub(crate) fn as_any<'a>(&'a self, ext: &'a Extension) -> &'a dyn Any {
        on_device!(self, ext, d => d.as_any_ref())
    }

    /// The device as writable `Any`.
    pub(crate) fn as_any_mut<'a>(&'a mut self, ext: &'a mut Extension) -> &'a mut dyn Any {
        on_device!(self, ext, d => d.as_any_mut())
    }

    /// [`Device::iot`], called statically for the standard devices. Inlined into its callers
    /// (the hot loop calls an extension's `iot` itself, see `Io::loop_iot`).
    #[inline(always)]
    pub(crate) fn iot(
        &mut self,
        ext: &mut Extension,
        code: u8,
        pulses: Pulses,
        ac: u16,
        bus: &mut Bus<'_>,
    ) -> IotResult {
        on_device!(self, ext, d => d.iot(code, pulses, ac, bus))
    }

    /// Which flag IOP1 alone tests on `code` of this device, as far as the hot loop may
    /// answer it without the device (see [`FlagKind`]); decided once, when the device is added.
    pub(crate) fn flag_kind(&self, code: u8) -> FlagKind {
        match self {
            Slot::Teletype(_) if code == crate::devices::teletype::PRINTER_CODE => {
                FlagKind::Printer
            }
            Slot::Teletype(_) if code == crate::devices::teletype::KEYBOARD_CODE => {
                FlagKind::Keyboard
            }
            Slot::Reader(_) => FlagKind::Reader,
            Slot::Punch(_) => FlagKind::Punch,
            Slot::Extension => FlagKind::Extension,
            // The clock's skips (CSCF, CSF) clear the flag they test.
            _ => FlagKind::None,
        }
    }

    /// IOP1 alone (the skip IOT: TSF, KSF, RSF, PSF) on the code whose [`FlagKind`] is `kind`:
    /// if, for this device in its present state, it is nothing but a test of a flag (it
    /// changes nothing, not even the interrupt request, and leaves AC as it is), whether it
    /// skips; `None` when it must be run by [`Slot::iot`].
    ///
    /// These are the IOTs with which every program waits for a device. The hot loop answers
    /// them from here, inline, instead of calling the device: no call, no bus, nothing to
    /// re-check after it. Each answer is the one the device's `iot` gives, from the same flag
    /// (a KSF that finds the keyboard flag down notes that the program waits for a key, so it
    /// is run); the unit tests below compare the two.
    #[inline(always)]
    pub(crate) fn flag_test(&self, kind: FlagKind) -> Option<bool> {
        match (kind, self) {
            (FlagKind::Printer, Slot::Teletype(d)) => Some(d.printer_flag()),
            (FlagKind::Keyboard, Slot::Teletype(d)) => d.keyboard_flag().then_some(true),
            (FlagKind::Reader, Slot::Reader(d)) => Some(d.flag()),
            (FlagKind::Punch, Slot::Punch(d)) => Some(d.flag()),
            _ => None,
        }
    }

    /// [`Device::is_pure_poll`].
    #[inline]
    pub(crate) fn is_pure_poll(&self, ext: &Extension, code: u8, pulses: Pulses, ac: u16) -> bool {
        on_device!(self, ext, d => d.is_pure_poll(code, pulses, ac))
    }

    /// [`Device::event`]. Inlined into the event delivery: out of line it was one more call
    /// at every event the hot loop delivers.
    #[inline(always)]
    pub(crate) fn event(&mut self, ext: &mut Extension, token: u32, bus: &mut Bus<'_>) {
        on_device!(self, ext, d => d.event(token, bus))
    }

    /// [`Device::initialize`].
    pub(crate) fn initialize(&mut self, ext: &mut Extension, bus: &mut Bus<'_>) {
        on_device!(self, ext, d => d.initialize(bus))
    }
}

/// Views of a device by reference, the same for a device held by value and a boxed one (so
/// [`on_device!`] can bind either).
trait Views {
    fn as_ref_dyn(&self) -> &dyn Device;
    fn as_mut_dyn(&mut self) -> &mut dyn Device;
    fn as_any_ref(&self) -> &dyn Any;
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

impl<D: Device> Views for D {
    fn as_ref_dyn(&self) -> &dyn Device {
        self
    }
    fn as_mut_dyn(&mut self) -> &mut dyn Device {
        self
    }
    fn as_any_ref(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

impl Views for Box<dyn Device> {
    fn as_ref_dyn(&self) -> &dyn Device {
        self.as_ref()
    }
    fn as_mut_dyn(&mut self) -> &mut dyn Device {
        self.as_mut()
    }
    fn as_any_ref(&self) -> &dyn Any {
        let d: &dyn Device = self.as_ref();
        d
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        let d: &mut dyn Device = self.as_mut();
        d
    }
}

#[cfg(test)]
mod tests {
    use super::vacant as vacant_entry;
    use super::*;
    use crate::device::IotResult;

    struct Other;
    impl Device for Other {
        fn name(&self) -> &'static str {
            "OTHER"
        }
        fn device_codes(&self) -> &[u8] {
            &[0o50]
        }
        fn iot(&mut self, _: u8, _: Pulses, ac: u16, _: &mut Bus<'_>) -> IotResult {
            IotResult::unchanged(ac)
        }
    }

    /// Issues IOP1 alone on `code` of the bench's device and checks it against the inline
    /// answer: the same skip, AC kept, and nothing else changed (device state, interrupt
    /// request, events, stop) whenever the inline answer is given at all.
    fn check_flag_test<D: Device + Clone + std::fmt::Debug>(
        bench: &mut crate::devices::Bench<D>,
        code: u8,
        expect_answer: bool,
    ) {
        let (slot, _) = Slot::new(bench.device().clone());
        let answer = slot.flag_test(slot.flag_kind(code));
        assert_eq!(
            answer.is_some(),
            expect_answer,
            "{code:02o}: {bench:?}",
            bench = bench.device()
        );
        let before = format!("{:?}", bench.device());
        let (requests, next) = (bench.requests(), bench.next_event_time());
        let result = bench.iot(code, 1, 0o1234);
        if let Some(skip) = answer {
            assert_eq!(result, IotResult { ac: 0o1234, skip }, "{code:02o}");
            assert_eq!(format!("{:?}", bench.device()), before, "{code:02o}");
            assert_eq!(bench.requests(), requests);
            assert_eq!(bench.next_event_time(), next);
            assert!(!bench.take_stop());
        }
    }

    #[test]
    fn the_inline_flag_tests_answer_as_the_devices_do() {
        use crate::devices::Bench;
        use crate::devices::teletype::{KEYBOARD_CODE, PRINTER_CODE};
        let second = crate::time::SECOND;
        for variant in [
            crate::devices::Kl8Variant::Kl8I,
            crate::devices::Kl8Variant::Kl8E,
        ] {
            let mut tty = Bench::new(Teletype::with_variant(variant));
            check_flag_test(&mut tty, PRINTER_CODE, true);
            // A KSF with the flag down notes the wait: the device runs it.
            check_flag_test(&mut tty, KEYBOARD_CODE, false);
            tty.iot(PRINTER_CODE, 6, 0o301);
            tty.with_bus(|d, bus| d.type_text("A", bus));
            tty.spend(second);
            assert!(tty.device().printer_flag() && tty.device().keyboard_flag());
            check_flag_test(&mut tty, PRINTER_CODE, true);
            check_flag_test(&mut tty, KEYBOARD_CODE, true);
        }
        let mut reader = Bench::new(HighSpeedReader::new());
        check_flag_test(&mut reader, 0o01, true);
        reader.with_bus(|d, bus| d.load_tape(vec![1, 2, 3], bus));
        reader.iot(0o01, 4, 0);
        reader.spend(second);
        assert!(reader.device().flag());
        check_flag_test(&mut reader, 0o01, true);
        let mut punch = Bench::new(HighSpeedPunch::new());
        check_flag_test(&mut punch, 0o02, true);
        punch.iot(0o02, 6, 0o55);
        punch.spend(second);
        assert!(punch.device().flag());
        check_flag_test(&mut punch, 0o02, true);
        let (clock, _) = Slot::new(LineClock::new());
        assert_eq!(clock.flag_test(clock.flag_kind(0o13)), None);
        let (other, _) = Slot::new(Other);
        assert_eq!(other.flag_test(other.flag_kind(0o50)), None);
    }

    #[test]
    fn the_standard_devices_are_held_by_value_and_others_boxed() {
        let vacant = |ext: &Extension| {
            let any: &dyn Any = ext.as_any_ref();
            any.is::<Vacant>()
        };
        let (tty, none) = Slot::new(Teletype::new());
        assert!(matches!(tty, Slot::Teletype(_)) && vacant(&none));
        let (reader, none) = Slot::new(HighSpeedReader::new());
        assert!(matches!(reader, Slot::Reader(_)) && vacant(&none));
        let (punch, none) = Slot::new(HighSpeedPunch::new());
        assert!(matches!(punch, Slot::Punch(_)) && vacant(&none));
        let (clock, none) = Slot::new(LineClock::new());
        assert!(matches!(clock, Slot::Clock(_)) && vacant(&none));
        let (other, ext) = Slot::new(Other);
        assert!(matches!(other, Slot::Extension) && !vacant(&ext));
        assert_eq!(other.device(&ext).name(), "OTHER");
        assert!(other.as_any(&ext).downcast_ref::<Other>().is_some());
        // An extension slot with a vacant entry (which the machine never makes: it fills
        // both together) answers as no device would.
        let mut bus = Bus::new();
        let mut slot = Slot::Extension;
        assert_eq!(
            slot.iot(&mut vacant_entry(), 0o50, Pulses(1), 0o17, &mut bus),
            IotResult::unchanged(0o17)
        );
        assert!(tty.as_any(&none).downcast_ref::<Teletype>().is_some());
        assert_eq!(tty.device(&none).name(), "KL8/I");
    }
}
