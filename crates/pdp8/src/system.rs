//! A PDP-8 as it was commonly ordered: processor, 4K of core, the console teletype (an ASR-33
//! with its low-speed reader and punch), the high-speed reader and punch, and the line clock.
//!
//! Everything that runs DEC tapes (the `manip8 tape` command, the diagnostics harness, the rig)
//! builds on this one configuration, so the device codes and variants are decided in one place.

use crate::devices::{HighSpeedPunch, HighSpeedReader, Kl8Variant, LineClock, Teletype};
use crate::machine::{DeviceHandle, Machine, MachineOptions};
use crate::model::Model;

/// A machine with the standard peripherals attached, and typed handles to them.
#[derive(Debug)]
pub struct System {
    /// The machine itself.
    pub machine: Machine,
    /// KL8/I (or KL8-E on the 8/E model) console teletype, codes 03 and 04.
    pub console: DeviceHandle<Teletype>,
    /// PR8/I high-speed paper-tape reader, code 01.
    pub reader: DeviceHandle<HighSpeedReader>,
    /// PP8/I high-speed paper-tape punch, code 02.
    pub punch: DeviceHandle<HighSpeedPunch>,
    /// KW8/I line clock, code 13, 60 Hz.
    pub clock: DeviceHandle<LineClock>,
}

impl System {
    /// Builds the standard configuration for `options`.
    ///
    /// The console interface follows the model: the 8/E's KL8-E has the extra IOTs (KCF, KIE,
    /// TFL, TSK) that 8/E diagnostics use, the 8/I's KL8/I has not.
    pub fn new(options: MachineOptions) -> System {
        let mut machine = Machine::with_options(options);
        let variant = match options.model {
            Model::Pdp8I => Kl8Variant::Kl8I,
            Model::Pdp8E => Kl8Variant::Kl8E,
        };
        // The four devices use distinct fixed codes, far below the device limit, so adding them
        // to a fresh machine cannot fail; a failure here is a bug in the device definitions.
        let console = machine
            .add_device(Teletype::with_variant(variant))
            .expect("console codes 03/04 are free on a new machine");
        let reader = machine
            .add_device(HighSpeedReader::new())
            .expect("reader code 01 is free on a new machine");
        let punch = machine
            .add_device(HighSpeedPunch::new())
            .expect("punch code 02 is free on a new machine");
        let clock = machine
            .add_device(LineClock::new())
            .expect("clock code 13 is free on a new machine");
        System {
            machine,
            console,
            reader,
            punch,
            clock,
        }
    }

    /// The console teletype.
    pub fn console(&self) -> &Teletype {
        self.machine.device(self.console)
    }

    /// Queues `text` on the console keyboard as an operator would type it; returns how many
    /// characters were accepted (characters an ASR-33 cannot send are dropped).
    pub fn type_text(&mut self, text: &str) -> usize {
        self.machine
            .with_device(self.console, |tty, bus| tty.type_text(text, bus))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_standard_devices_sit_on_their_dec_codes() {
        let system = System::new(MachineOptions::default());
        let m = &system.machine;
        for (code, id) in [
            (0o01, system.reader.id()),
            (0o02, system.punch.id()),
            (0o03, system.console.id()),
            (0o04, system.console.id()),
            (0o13, system.clock.id()),
        ] {
            assert_eq!(m.device_on_code(code), Some(id), "device code {code:02o}");
        }
        assert_eq!(m.device_on_code(0o30), None);
    }

    #[test]
    fn the_console_interface_follows_the_model() {
        let e = System::new(MachineOptions {
            model: Model::Pdp8E,
            eae: false,
        });
        assert_eq!(e.console().variant(), Kl8Variant::Kl8E);
        let i = System::new(MachineOptions::default());
        assert_eq!(i.console().variant(), Kl8Variant::Kl8I);
    }
}
