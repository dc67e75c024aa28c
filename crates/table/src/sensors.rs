//! The jaws' sensors: where they are, what they read, and the readings handed to the rig.
//!
//! Layout (fingers 0.25 × 0.75 in by default; `fw`, `fh` are the finger's width along x and
//! height along y; positions are relative to the finger's centre):
//!
//! | index | finger | face | along the face | faces |
//! |---|---|---|---|---|
//! | 0 | west | west (outer) | y = +fh/3 (north third) | −x |
//! | 1 | west | west (outer) | y = 0 | −x |
//! | 2 | west | west (outer) | y = −fh/3 (south third) | −x |
//! | 3 | west | north | x = 0 | +y |
//! | 4 | west | south | x = 0 | −y |
//! | 5 | east | east (outer) | y = +fh/3 | +x |
//! | 6 | east | east (outer) | y = 0 | +x |
//! | 7 | east | east (outer) | y = −fh/3 | +x |
//! | 8 | east | north | x = 0 | +y |
//! | 9 | east | south | x = 0 | −y |
//! | 10 | west | NW corner (option) | corner point | −x +y |
//! | 11 | west | SW corner (option) | corner point | −x −y |
//! | 12 | east | NE corner (option) | corner point | +x +y |
//! | 13 | east | SE corner (option) | corner point | +x −y |
//!
//! Each on-off sensor is a strip 1/8 in long lying on its face; it is closed while any wall or
//! block is within [`CONTACT_EPS_IN`] of the strip. Corner sensors are points at the outer
//! corners with the same tolerance.
//!
//! Pressure channels 0–2 are the west finger's inner (east) face at y = +fh/3, 0, −fh/3;
//! channels 3–5 the east finger's inner (west) face at the same heights. Each is 3/16 in long.

use serde::Serialize;

/// How close (inches) a body must come to an on-off sensor to close it: a little over one
/// pulse (0.01 in). The stall rule judges the commanded pose and lets a finger stop anywhere up
/// to 0.009 in short of a wall (faces need not lie on the pulse grid), and the firmware learns
/// of a collision only from the contact flag: at this range the sensor closes within 4 ms of the
/// pulse that brings the commanded gap within range (a pulse is covered in 4 ms), before the
/// next pulse at 200 pulses/s could be lost, or could move a block before it is sensed.
pub const CONTACT_EPS_IN: f64 = 0.012;
/// Length of an on-off contact sensor along its face, inches (≈ 1/8 in).
pub const CONTACT_SENSOR_LEN_IN: f64 = 0.125;
/// Length of a pressure sensor along the inner face, inches (≈ 3/16 in).
pub const PRESSURE_SENSOR_LEN_IN: f64 = 0.1875;
/// Number of on-off contact sensors without the corner option.
pub const CONTACT_SENSORS: usize = 10;
/// Number of on-off contact sensors with the corner option.
pub const CONTACT_SENSORS_WITH_CORNERS: usize = 14;
/// Pressure channels: three per finger.
pub const PRESSURE_CHANNELS: usize = 6;
/// A pressure channel's full scale, grams-force: the rubber's "maximum load over 500 grams"
/// (Appendix II). Readings are clamped here; the rig's 10-bit A/D maps 0..=this to 0..=1023.
pub const PRESSURE_FULL_SCALE_GF: f32 = 500.0;
/// The potentiometer's full scale, inches of opening (the jaw motor's travel).
pub const POT_FULL_SCALE_IN: f32 = 1.5;

/// Limit-switch bit: carriage at its west end (x = 0).
pub const LIMIT_X_MINUS: u8 = 1 << 0;
/// Limit-switch bit: carriage at its east end.
pub const LIMIT_X_PLUS: u8 = 1 << 1;
/// Limit-switch bit: carriage at its south end (y = 0).
pub const LIMIT_Y_MINUS: u8 = 1 << 2;
/// Limit-switch bit: carriage at its north end.
pub const LIMIT_Y_PLUS: u8 = 1 << 3;
/// Limit-switch bit: jaw motor at its shut end (opening 0).
pub const LIMIT_JAW_SHUT: u8 = 1 << 4;
/// Limit-switch bit: jaw motor at its wide end (opening 1.5 in).
pub const LIMIT_JAW_WIDE: u8 = 1 << 5;

/// Which finger a sensor is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Finger {
    /// The finger on the jaws' west (−x) side.
    West,
    /// The finger on the jaws' east (+x) side.
    East,
}

impl Finger {
    /// 0 for west, 1 for east.
    pub fn index(self) -> usize {
        match self {
            Finger::West => 0,
            Finger::East => 1,
        }
    }
}

/// The geometry of one on-off sensor, in the finger's own frame (inches from its centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSensorSpec {
    /// Which finger.
    pub finger: Finger,
    /// Centre of the strip (or the corner point), finger frame.
    pub centre: [f64; 2],
    /// Half-extent of the strip along x and y (0 across the face; 0 for a corner point).
    pub half: [f64; 2],
    /// Outward direction the sensor faces (unit or diagonal), for documentation and tests.
    pub facing: [i8; 2],
}

/// The contact-sensor layout for fingers of size `finger` (x, y), with or without corners.
pub fn contact_layout(finger: [f64; 2], corners: bool) -> Vec<ContactSensorSpec> {
    let [fw, fh] = finger;
    let (hw, hh) = (fw / 2.0, fh / 2.0);
    let l = CONTACT_SENSOR_LEN_IN / 2.0;
    let mut v = Vec::with_capacity(CONTACT_SENSORS_WITH_CORNERS);
    for (finger, side) in [(Finger::West, -1.0), (Finger::East, 1.0)] {
        for y in [fh / 3.0, 0.0, -fh / 3.0] {
            v.push(ContactSensorSpec {
                finger,
                centre: [side * hw, y],
                half: [0.0, l],
                facing: [side as i8, 0],
            });
        }
        for s in [1.0, -1.0] {
            v.push(ContactSensorSpec {
                finger,
                centre: [0.0, s * hh],
                half: [l, 0.0],
                facing: [0, s as i8],
            });
        }
    }
    if corners {
        for (finger, side) in [(Finger::West, -1.0), (Finger::East, 1.0)] {
            for s in [1.0, -1.0] {
                v.push(ContactSensorSpec {
                    finger,
                    centre: [side * hw, s * hh],
                    half: [0.0, 0.0],
                    facing: [side as i8, s as i8],
                });
            }
        }
    }
    v
}

/// The centres (finger-frame y, inches) of the three pressure sensors on each inner face.
pub fn pressure_layout(finger_height: f64) -> [f64; 3] {
    [finger_height / 3.0, 0.0, -finger_height / 3.0]
}

/// One sample of everything the rig can read from the table.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Sensors {
    /// On-off contact sensors: bit `i` set while sensor `i` (see the module table) is closed.
    pub contacts: u16,
    /// Limit switches: the `LIMIT_*` bits.
    pub limits: u8,
    /// Pressure channels 0–5 in grams-force, filtered, clamped to `0..=PRESSURE_FULL_SCALE_GF`.
    pub pressure_gf: [f32; PRESSURE_CHANNELS],
    /// Jaw potentiometer: the fingers' actual opening in inches, `0..=POT_FULL_SCALE_IN`.
    pub opening_in: f32,
}

impl Sensors {
    /// Pressure channel `ch` quantised to a 10-bit A/D count (0..=1023, full scale 500 gf).
    pub fn pressure_counts(&self, ch: usize) -> u16 {
        let v = self.pressure_gf.get(ch).copied().unwrap_or(0.0);
        ((v / PRESSURE_FULL_SCALE_GF).clamp(0.0, 1.0) * 1023.0).round() as u16
    }

    /// The potentiometer quantised to a 10-bit A/D count (0..=1023, full scale 1.5 in).
    pub fn opening_counts(&self) -> u16 {
        ((self.opening_in / POT_FULL_SCALE_IN).clamp(0.0, 1.0) * 1023.0).round() as u16
    }
}

/// Samples in the pressure channels' moving average (1 ms each).
pub const PRESSURE_AVERAGE_STEPS: usize = 20;

/// The pressure channels' signal path: the mean of the last [`PRESSURE_AVERAGE_STEPS`] raw
/// samples (the solver pushes a block in bursts and gives a one-step spike on impact; the mean
/// turns both into the force they carry on average), then a first-order low-pass with time
/// constant [`PRESSURE_TAU_STEPS`] physics steps (the rubber's lag).
#[derive(Debug, Clone, Default)]
pub(crate) struct PressureFilter {
    history: Vec<[f32; PRESSURE_CHANNELS]>,
    next: usize,
    out: [f32; PRESSURE_CHANNELS],
}

/// The pressure low-pass's time constant, in 1 ms physics steps.
pub const PRESSURE_TAU_STEPS: f32 = 5.0;

impl PressureFilter {
    /// Feeds one step's raw readings.
    pub(crate) fn push(&mut self, raw: [f32; PRESSURE_CHANNELS]) {
        if self.history.len() < PRESSURE_AVERAGE_STEPS {
            self.history
                .resize(PRESSURE_AVERAGE_STEPS, [0.0; PRESSURE_CHANNELS]);
        }
        self.history[self.next] = raw;
        self.next = (self.next + 1) % PRESSURE_AVERAGE_STEPS;
        for ch in 0..PRESSURE_CHANNELS {
            let same = self.history.iter().all(|h| h[ch] == raw[ch]);
            // Summed in a fixed order, so the result is the same on every run.
            let mean = if same {
                raw[ch]
            } else {
                self.history.iter().map(|h| h[ch]).sum::<f32>() / PRESSURE_AVERAGE_STEPS as f32
            };
            let out = &mut self.out[ch];
            let next = *out + (mean - *out) / PRESSURE_TAU_STEPS;
            // Snap when within a hundredth of a gram-force of a steady input, so it settles.
            *out = if same && (next - mean).abs() < 0.01 {
                mean
            } else {
                next
            };
        }
    }

    /// The filtered readings, clamped to full scale.
    pub(crate) fn output(&self) -> [f32; PRESSURE_CHANNELS] {
        self.out.map(|v| v.clamp(0.0, PRESSURE_FULL_SCALE_GF))
    }

    /// True when every channel has settled on the constant input `raw`.
    pub(crate) fn is_settled(&self, raw: [f32; PRESSURE_CHANNELS]) -> bool {
        (0..PRESSURE_CHANNELS)
            .all(|ch| self.out[ch] == raw[ch] && self.history.iter().all(|h| h[ch] == raw[ch]))
    }
}
