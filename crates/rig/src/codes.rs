//! The rig's device codes, IOT words and register bit layouts (the device map as built).
//!
//! Bits are given as accumulator values (PDP-8 bit 11 is `0o0001`, bit 0 is `0o4000`).

use crate::plant::{Direction, Motor};
use pdp8::time::{MICROSECOND, Nanos};

/// Pulse clock device code.
pub const PULSE_CLOCK_CODE: u8 = 0o30;
/// Motor register device code.
pub const MOTOR_CODE: u8 = 0o31;
/// Contact sensors device code.
pub const CONTACT_CODE: u8 = 0o32;
/// Limit switches device code.
pub const LIMIT_CODE: u8 = 0o33;
/// Corner sensors device code (only with [`crate::RigOptions::corner_sensors`]).
pub const CORNER_CODE: u8 = 0o34;
/// A/D converter device code.
pub const AD_CODE: u8 = 0o53;
/// A/D multiplexer device code.
pub const MUX_CODE: u8 = 0o54;
/// Every code the rig answers without the corner sensors.
pub const RIG_CODES: [u8; 6] = [
    PULSE_CLOCK_CODE,
    MOTOR_CODE,
    CONTACT_CODE,
    LIMIT_CODE,
    AD_CODE,
    MUX_CODE,
];
/// Every code the rig answers with the corner sensors fitted.
pub const RIG_CODES_WITH_CORNERS: [u8; 7] = [
    PULSE_CLOCK_CODE,
    MOTOR_CODE,
    CONTACT_CODE,
    LIMIT_CODE,
    CORNER_CODE,
    AD_CODE,
    MUX_CODE,
];

/// Skip if the pulse clock flag is set.
pub const PCSF: u16 = 0o6301;
/// Clear the pulse clock flag.
pub const PCCF: u16 = 0o6302;
/// Load the pulse clock interval from AC (100 µs units, 0 stops it) and clear AC.
pub const PCLI: u16 = 0o6304;
/// Clear the motor register (all motors off).
pub const MRCL: u16 = 0o6312;
/// OR AC into the motor register.
pub const MROR: u16 = 0o6314;
/// Clear, then load the motor register from AC.
pub const MRLD: u16 = 0o6316;
/// Skip if the contact flag is set.
pub const CSSF: u16 = 0o6321;
/// Clear the contact flag.
pub const CSCF: u16 = 0o6322;
/// OR the ten contact sensor bits into AC.
pub const CSRD: u16 = 0o6324;
/// Skip if any limit switch is closed.
pub const LSSK: u16 = 0o6331;
/// OR the six limit switch bits into AC.
pub const LSRD: u16 = 0o6334;
/// Skip if any corner sensor is closed (corner option).
pub const CCSK: u16 = 0o6341;
/// OR the four corner sensor bits into AC bits 8–11 (corner option).
pub const CCRD: u16 = 0o6344;
/// Skip if the A/D done flag is set.
pub const ADSF: u16 = 0o6531;
/// Start an A/D conversion.
pub const ADST: u16 = 0o6532;
/// Read the A/D result into AC and clear the done flag.
pub const ADRB: u16 = 0o6534;
/// Select the multiplexer channel from AC bits 9–11.
pub const ADSC: u16 = 0o6541;

/// The pulse clock's unit: its interval register counts 100 µs periods of a crystal.
pub const PULSE_CLOCK_UNIT: Nanos = 100 * MICROSECOND;
/// The A/D conversion time.
pub const CONVERSION_TIME: Nanos = 20 * MICROSECOND;

/// Motor register: x motor enabled.
pub const X_ENABLE: u16 = 0o0001;
/// Motor register: x direction plus (east); clear is minus (west).
pub const X_PLUS: u16 = 0o0002;
/// Motor register: y motor enabled.
pub const Y_ENABLE: u16 = 0o0010;
/// Motor register: y direction plus (north); clear is minus (south).
pub const Y_PLUS: u16 = 0o0020;
/// Motor register: jaw motor enabled.
pub const JAW_ENABLE: u16 = 0o0100;
/// Motor register: jaw direction plus (opening); clear is minus (closing).
pub const JAW_OPEN: u16 = 0o0200;
/// The bits the motor register holds; other AC bits are ignored.
pub const MOTOR_REGISTER_MASK: u16 = X_ENABLE | X_PLUS | Y_ENABLE | Y_PLUS | JAW_ENABLE | JAW_OPEN;

/// The motor register's enable and direction bits for `motor`.
pub fn motor_bits(motor: Motor) -> (u16, u16) {
    match motor {
        Motor::X => (X_ENABLE, X_PLUS),
        Motor::Y => (Y_ENABLE, Y_PLUS),
        Motor::Jaw => (JAW_ENABLE, JAW_OPEN),
    }
}

/// The motors a motor register value enables, with their directions, in x, y, jaw order.
pub fn enabled_motors(register: u16) -> impl Iterator<Item = (Motor, Direction)> {
    Motor::ALL.into_iter().filter_map(move |m| {
        let (enable, plus) = motor_bits(m);
        (register & enable != 0).then_some((
            m,
            if register & plus != 0 {
                Direction::Plus
            } else {
                Direction::Minus
            },
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_motor_has_its_own_octal_digit() {
        // 0o0233: x east, y north, jaw (digit 2 = direction only) not enabled.
        let v: Vec<_> = enabled_motors(0o0233).collect();
        assert_eq!(
            v,
            vec![(Motor::X, Direction::Plus), (Motor::Y, Direction::Plus)]
        );
        let v: Vec<_> = enabled_motors(0o0101).collect();
        assert_eq!(
            v,
            vec![(Motor::X, Direction::Minus), (Motor::Jaw, Direction::Minus)]
        );
        assert_eq!(MOTOR_REGISTER_MASK, 0o0333);
    }
}
