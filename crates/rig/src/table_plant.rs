//! The rapier2d plotting table ([`table::Table`]) as the rig's [`Plant`].
//!
//! The mapping is direct: the rig's motors and directions are the table's; a pulse moved unless
//! the table reports it lost (a stall); the ten contact bits are the table's sensors 0–9 (the
//! same layout as [`crate::fake`]'s); the limit bits are the same bits; channels 0–5 are the
//! pressure channels quantised by the table (0–500 gf full scale, rounded to 0–1023), channel
//! 6 the potentiometer (0–1.5 inch, rounded to 0–1023); the table is active until it has
//! settled.
//!
//! The table's optional corner sensors (its bits 10–13, present with the scenario option
//! `corner_sensors`) are passed on as the rig's corner bits, read on code 34 when the rig has
//! [`crate::RigOptions::corner_sensors`].
//!
//! The table steps its physics on its own absolute 1 ms grid of its own clock, and the rig
//! keeps that clock equal to emulated time (the rig is built at time 0 with the table, steps
//! on the same grid and advances an idle table over idle gaps), so each of the rig's steps is
//! exactly one of the table's.

use pdp8::time::Nanos;
use table::{PulseOutcome, Table};

use crate::plant::{
    CONTACT_MASK, CORNER_MASK, Direction, LIMIT_MASK, Motor, POTENTIOMETER_CHANNEL, Plant,
};

fn table_motor(motor: Motor) -> table::Motor {
    match motor {
        Motor::X => table::Motor::X,
        Motor::Y => table::Motor::Y,
        Motor::Jaw => table::Motor::Jaw,
    }
}

fn table_direction(direction: Direction) -> table::Direction {
    match direction {
        Direction::Plus => table::Direction::Positive,
        Direction::Minus => table::Direction::Negative,
    }
}

impl Plant for Table {
    fn pulse(&mut self, motor: Motor, direction: Direction) -> bool {
        Table::pulse(self, table_motor(motor), table_direction(direction)) == PulseOutcome::Moved
    }

    fn advance(&mut self, dt: Nanos) {
        // The offset of the first contact change inside the interval is not needed: the rig
        // advances the table one 1 ms step at a time and samples after each.
        let _ = Table::advance(self, dt);
    }

    fn contacts(&self) -> u16 {
        self.sensors().contacts & (CONTACT_MASK | CORNER_MASK)
    }

    fn limits(&self) -> u8 {
        self.sensors().limits & LIMIT_MASK
    }

    fn analog(&self, channel: u8) -> u16 {
        let s = self.sensors();
        match channel {
            0..=5 => s.pressure_counts(usize::from(channel)),
            POTENTIOMETER_CHANNEL => s.opening_counts(),
            _ => 0,
        }
    }

    fn is_active(&self) -> bool {
        !self.is_settled()
    }
}
