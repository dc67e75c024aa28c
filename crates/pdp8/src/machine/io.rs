//! The I/O side of the machine: the device table, the event queue, the interrupt requests and
//! the IOT dispatch (device 00, the interrupt system, is decoded here too).

use super::slot::{Extension, FlagKind, Slot, vacant};
use crate::cpu::{Cpu, Features, WORD_MASK};
use crate::device::{Bus, Device, DeviceId, IotResult, Pulses};
use crate::model::Model;
use crate::time::Nanos;
use std::any::Any;

/// No device on this code.
const NO_DEVICE: u8 = u8::MAX;

/// How the hot loop reaches the device on one code: its index in the device table and what
/// IOP1 alone does there (decided when the device is added). One table, so that an IOT finds
/// both with one load.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Route {
    kind: FlagKind,
    index: u8,
}

/// What [`Io::loop_iot`] did.
#[derive(Debug, Clone, Copy)]
pub(crate) enum LoopIot {
    /// A flag test answered inline: whether it skips. AC and everything else are unchanged.
    Answered(bool),
    /// The device ran: its AC (not masked to 12 bits: the caller's
    /// [`crate::cpu::Regs::set_ac`] does that, once) and skip.
    Ran(IotResult),
}

/// Devices, their codes, events and requests, kept apart from the CPU and memory so the hot
/// loop can borrow both at once.
///
/// `repr(C)` with the extension table first: the table's address is then the `Io`'s own,
/// which the hot loop holds anyway (otherwise the compiler kept the table's address as one
/// more value, spilled to the stack and reloaded at every extension IOT).
#[repr(C)]
pub(crate) struct Io {
    /// The extension devices' boxes, at their device index (a zero-sized `Vacant` for a
    /// standard device and beyond the last device, see [`Extension`]). 256 entries, so that a
    /// route's `u8` index reaches its entry with no bounds test; filled only by [`Io::add`],
    /// with the slot.
    extensions: [Extension; 256],
    /// The devices, the standard ones by value (see [`Slot`]).
    pub(crate) devices: Vec<Slot>,
    /// How each 6-bit device code is reached.
    routes: [Route; 64],
    /// The bus every device is called with, and in it the event queue, the interrupt request
    /// lines and the stop request (see [`Bus`]).
    pub(crate) bus: Bus<'static>,
}

impl Io {
    pub(crate) fn new() -> Self {
        Self {
            devices: Vec::new(),
            extensions: std::array::from_fn(|_| vacant()),
            routes: [Route {
                kind: FlagKind::Absent,
                index: NO_DEVICE,
            }; 64],
            bus: Bus::new(),
        }
    }

    /// The device answering `code`, if any.
    pub(crate) fn device_for_code(&self, code: u8) -> Option<DeviceId> {
        match self.routes.get(usize::from(code)) {
            Some(r) if r.index != NO_DEVICE => Some(DeviceId(usize::from(r.index))),
            _ => None,
        }
    }

    /// Adds the device `slot` with its extension table entry `ext` (see [`Slot::new`]) as the
    /// next device (the caller has checked there is room).
    pub(crate) fn add(&mut self, (slot, ext): (Slot, Extension)) -> DeviceId {
        let id = DeviceId(self.devices.len());
        self.devices.push(slot);
        self.extensions[id.0] = ext;
        id
    }

    /// The device `id` as a trait object, if there is one.
    pub(crate) fn device(&self, id: DeviceId) -> Option<&dyn Device> {
        Some(self.devices.get(id.0)?.device(&self.extensions[id.0]))
    }

    /// The device `id` as `Any`, for getting it back by its own type.
    pub(crate) fn device_any(&self, id: DeviceId) -> Option<&dyn Any> {
        Some(self.devices.get(id.0)?.as_any(&self.extensions[id.0]))
    }

    /// The device `id` as writable `Any`.
    pub(crate) fn device_any_mut(&mut self, id: DeviceId) -> Option<&mut dyn Any> {
        Some(
            self.devices
                .get_mut(id.0)?
                .as_any_mut(&mut self.extensions[id.0]),
        )
    }

    /// Claims `code` for device `id` (the caller has checked it is free and in range).
    pub(crate) fn claim(&mut self, code: u8, id: DeviceId, kind: FlagKind) {
        self.routes[usize::from(code)] = Route {
            kind,
            index: id.0 as u8,
        };
    }

    /// Runs `f` on device `id` (`None` if there is none) with a bus at time `now`.
    pub(crate) fn with_bus<R>(
        &mut self,
        id: DeviceId,
        now: Nanos,
        f: impl FnOnce(Option<&mut dyn Device>, &mut Bus<'_>) -> R,
    ) -> R {
        let device = self
            .devices
            .get_mut(id.0)
            .map(|slot| slot.device_mut(&mut self.extensions[id.0]));
        f(device, self.bus.at(now, id))
    }

    /// Delivers every event due at or before `now`, each at its own scheduled time.
    pub(crate) fn deliver_due(&mut self, now: Nanos) {
        self.deliver_due_inline(now);
    }

    /// [`Io::deliver_due`], inlined into [`Io::deliver_in_loop`]: a call fewer, and the
    /// saving and restoring of registers that came with it, at every event the hot loop
    /// delivers.
    #[inline(always)]
    fn deliver_due_inline(&mut self, now: Nanos) {
        while let Some(event) = self.bus.lines.scheduler.pop_due(now) {
            let id = event.device;
            let bus = self.bus.at(event.at, id);
            if let Some(slot) = self.devices.get_mut(id.0) {
                slot.event(&mut self.extensions[id.0], event.token, bus);
            }
        }
    }

    /// For the hot loop, at the time it stopped for (`now`, its stop time; the caller has
    /// checked the count limit): if it stopped for an event rather than the time limit,
    /// delivers what is due, as [`crate::machine::Machine::run`] would at this boundary, and
    /// gives the loop's next stop time, or `None` if it must return: at the time limit, or if
    /// a device asked to stop or an interrupt is now takeable (`ion`: the interrupt enable;
    /// the hot loop runs only when its delay is over), since those are `run`'s to handle.
    /// Carrying on saves leaving the loop and entering it again at every event (its registers
    /// stored and reloaded, `run`'s checks, the lamps), which for a device polled every few
    /// dozen instructions was a tenth of the host's time.
    ///
    /// Exact: `run` does nothing else at an event boundary here. The breakpoints, the history
    /// and the ION delay that make it take the slow path do not change during the hot loop
    /// (ION is an IOT, after which the loop leaves), and an event changes only the lines.
    #[inline(never)]
    pub(crate) fn deliver_in_loop(
        &mut self,
        now: Nanos,
        until: Option<Nanos>,
        ion: bool,
    ) -> Option<Nanos> {
        if until.is_some_and(|u| now >= u) {
            return None;
        }
        self.deliver_due_inline(now);
        self.bus.lines.changed = false;
        if self.bus.lines.stop_requested || (ion && self.bus.lines.requests.any()) {
            return None;
        }
        Some(super::next_stop(self.bus.lines.scheduler.next_due(), until))
    }

    /// The I/O bus initialize pulse: drops every request, cancels every event, and calls each
    /// device's `initialize`.
    pub(crate) fn initialize(&mut self, now: Nanos) {
        self.bus.lines.requests.clear_all();
        for i in 0..self.devices.len() {
            let id = DeviceId(i);
            self.bus.lines.scheduler.cancel_all(id);
            self.bus.lines.changed = true;
            let bus = self.bus.at(now, id);
            self.devices[i].initialize(&mut self.extensions[i], bus);
        }
    }

    /// Takes the pending stop request, if any.
    pub(crate) fn take_stop(&mut self) -> Option<DeviceId> {
        if !self.bus.lines.stop_requested {
            return None;
        }
        self.bus.lines.stop_requested = false;
        self.bus.lines.stop_device.take()
    }

    /// Executes IOT `ir` whose pulses start at `at`.
    pub(crate) fn iot(&mut self, cpu: &mut Cpu, ir: u16, at: Nanos, f: Features) {
        if ir & 0o770 == 0 {
            let pulses = Pulses((ir & 7) as u8);
            self.interrupt_iot(cpu, pulses, at, f.model);
            return;
        }
        let result = self.device_iot(ir, cpu.ac, at);
        cpu.ac = result.ac;
        if result.skip {
            cpu.pc = (cpu.pc + 1) & WORD_MASK;
        }
    }

    /// Executes IOT `ir` for a device (code 01–77; the caller handles 00) with AC = `ac`, its
    /// pulses starting at `at`: the new AC (masked to 12 bits) and whether to skip. An IOT to
    /// an absent device is answered by no one: AC kept, no skip.
    ///
    /// Values in and out, and inlined with the standard devices' own decoding (see [`Slot`]):
    /// the slow paths call it directly, the hot loop by [`Io::loop_iot`].
    #[inline(always)]
    pub(crate) fn device_iot(&mut self, ir: u16, ac: u16, at: Nanos) -> IotResult {
        let code = ((ir >> 3) & 0o77) as u8;
        let pulses = Pulses((ir & 7) as u8);
        let Some(id) = self.device_for_code(code) else {
            return IotResult::unchanged(ac);
        };
        let bus = self.bus.at(at, id);
        let result = match self.devices.get_mut(id.0) {
            Some(slot) => slot.iot(&mut self.extensions[id.0], code, pulses, ac, bus),
            None => IotResult::unchanged(ac),
        };
        IotResult {
            ac: result.ac & WORD_MASK,
            skip: result.skip,
        }
    }

    /// How device IOT `ir` reaches its device, and its code (01–77), for [`Io::loop_iot`]:
    /// one look-up serves both its test of the flag kind and its call of the device, and the
    /// code is worked out once for the look-up and the device's `iot`.
    #[inline(always)]
    pub(crate) fn route(&self, ir: u16) -> (Route, u8) {
        let code = (ir >> 3) & 0o77;
        (self.routes[usize::from(code)], code as u8)
    }

    /// If device IOT `ir` (code 01–77, reached by `route`) only tests a flag of a standard
    /// device (TSF, RSF, PSF, KSF with the flag up: see [`Slot::flag_test`]), or goes to no
    /// device at all, whether it skips: it changes nothing, so [`Io::loop_iot`] answers it
    /// inline and calls no device. `None`: the device must run it. (An extension's route,
    /// which `loop_iot` has taken first, never gets here.)
    #[inline(always)]
    fn flag_test(&self, route: Route, ir: u16) -> Option<bool> {
        match route.kind {
            FlagKind::Extension | FlagKind::None => None,
            FlagKind::Absent => Some(false),
            // The device table is reached through an opaque reference, so that the compiler
            // does not hoist its address and length into registers for the whole hot loop
            // (that cost every other instruction a reload at the top of the loop); only this
            // path pays for it, not an extension device's IOT.
            kind if ir & 7 == 1 => std::hint::black_box(&self.devices)
                .get(usize::from(route.index))?
                .flag_test(kind),
            _ => None,
        }
    }

    /// A device IOT (code 01–77, reached by `route`) for the hot loop and the idle probe,
    /// with AC = `ac`, its pulses at `at`: an extension device is called through its vtable
    /// from here, inlined into the loop (one virtual call, its box straight from the extension
    /// table); a standard device's flag test is answered inline ([`Io::flag_test`]); any other
    /// IOT of a standard device goes to [`Io::standard_iot`], out of line. The extension is
    /// tested first, so that its IOT pays for one test of the route's kind, not two.
    ///
    /// Whether anything the loop must re-check (the next event, an interrupt request, a stop
    /// request) changed is left in `self.bus.lines.changed`: an IOT that only answered leaves
    /// it alone, so the loop carries on at once.
    #[inline(always)]
    pub(crate) fn loop_iot(
        &mut self,
        (route, code): (Route, u8),
        ir: u16,
        ac: u16,
        at: Nanos,
    ) -> LoopIot {
        let index = usize::from(route.index);
        if route.kind == FlagKind::Extension {
            let bus = self.bus.at(at, DeviceId(index));
            return LoopIot::Ran(self.extensions[index].iot(code, Pulses((ir & 7) as u8), ac, bus));
        }
        match self.flag_test(route, ir) {
            Some(skip) => LoopIot::Answered(skip),
            None => LoopIot::Ran(self.standard_iot(ir, ac, at)),
        }
    }

    /// [`Io::device_iot`] for a standard device, its decoding inlined here. Out of line on
    /// purpose: inlined into the hot loop, the standard devices' decoding crowded its
    /// registers (measured: a TSF loop gained 15 % and every other loop lost 10-20 %).
    #[inline(never)]
    fn standard_iot(&mut self, ir: u16, ac: u16, at: Nanos) -> IotResult {
        self.device_iot(ir, ac, at)
    }

    /// Whether device IOT `ir` (code 01–77) with AC = `ac` is a pure poll (see
    /// [`Device::is_pure_poll`]). An absent device does nothing, so an IOT to it is pure.
    pub(crate) fn is_pure_poll(&self, ir: u16, ac: u16) -> bool {
        let code = ((ir >> 3) & 0o77) as u8;
        match self.device_for_code(code) {
            Some(id) => self.devices[id.0].is_pure_poll(
                &self.extensions[id.0],
                code,
                Pulses((ir & 7) as u8),
                ac,
            ),
            None => true,
        }
    }

    /// Device 00. On the 8/I only bit 11 = ION and bit 10 = IOF exist, decoded inside the
    /// processor with no IOP pulses; when both are set ION wins (6003 and 6007 end with
    /// interrupts on, as the gate-level model shows); bit 9 does nothing. ION delays
    /// interrupts by one instruction only when it turns them on. The 8/E decodes the whole
    /// instruction: SKON, ION, IOF, SRQ, GTF, RTF, SGT, CAF.
    ///
    /// Out of line: it is rare next to device IOTs, and CAF pulls in the whole initialize.
    #[inline(never)]
    fn interrupt_iot(&mut self, cpu: &mut Cpu, pulses: Pulses, at: Nanos, model: Model) {
        match model {
            Model::Pdp8I => {
                let was_on = cpu.ion;
                if pulses.iop2() {
                    cpu.ion = false;
                    cpu.ion_delay = false;
                }
                if pulses.iop1() {
                    // The one-instruction delay starts only when the instruction turns
                    // interrupts on: an ION (or 6003, 6007) while they are on does not put the
                    // interrupt off again (the gate-level model; DEC's manuals only describe
                    // the first case).
                    if !was_on {
                        cpu.ion_delay = true;
                    }
                    cpu.ion = true;
                }
            }
            Model::Pdp8E => match pulses.0 {
                0 => {
                    // SKON: skip if interrupts are on, and turn them off.
                    if cpu.ion {
                        cpu.pc = (cpu.pc + 1) & WORD_MASK;
                    }
                    cpu.ion = false;
                    cpu.ion_delay = false;
                }
                1 => {
                    cpu.ion = true;
                    cpu.ion_delay = true;
                }
                2 => {
                    cpu.ion = false;
                    cpu.ion_delay = false;
                }
                3 => {
                    // SRQ: skip if any request is pending.
                    if self.bus.lines.requests.any() {
                        cpu.pc = (cpu.pc + 1) & WORD_MASK;
                    }
                }
                4 => {
                    // GTF: L to bit 0, request to bit 2, ION to bit 4; GT and the save field
                    // are 0 (no EAE mode B, no memory extension).
                    cpu.ac = (u16::from(cpu.link) << 11)
                        | (u16::from(self.bus.lines.requests.any()) << 9)
                        | (u16::from(cpu.ion) << 7);
                }
                5 => {
                    // RTF: L from AC bit 0, interrupts on after the next instruction (the
                    // CIF inhibit of the real 8/E ends at the next JMP; with one field the
                    // return `JMP I 0` is that instruction).
                    cpu.link = cpu.ac & 0o4000 != 0;
                    cpu.ion = true;
                    cpu.ion_delay = true;
                }
                6 => {
                    // SGT: the GT flag only exists with the EAE in mode B; never set here.
                }
                _ => {
                    // CAF: clear AC, L, the interrupt system, and initialize the I/O bus.
                    cpu.ac = 0;
                    cpu.link = false;
                    cpu.ion = false;
                    cpu.ion_delay = false;
                    self.initialize(at);
                }
            },
        }
    }
}
