//! A cycle-exact DEC PDP-8/I.
//!
//! The machine counts emulated time in nanoseconds from DEC's 8/I timing (1.5 µs memory cycle,
//! 4.25 µs IOT) and delivers device events at exact emulated times. It has no host I/O: the
//! console teletype, paper-tape reader and punch are devices with queues that a host adapter
//! fills and drains.
//!
//! Module map:
//! - [`time`], [`scheduler`], [`device`]: emulated time, the event queue, the device contract.
//! - [`model`]: the processor models (PDP-8/I, and PDP-8/E as a second model) and their timing.
//! - [`cpu`]: registers and the instruction set; [`machine`]: CPU + memory + devices + run loop;
//!   [`panel`]: front-panel operations; [`trace`]: instruction history.
//! - [`devices`]: KL8/I console teletype with its ASR-33 reader, PR8/I reader, PP8/I punch,
//!   KW8/I line clock.
//! - [`system`]: the standard configuration (console, reader, punch, clock) with handles.
//! - [`tape`]: BIN and RIM paper-tape formats; [`loaders`]: the RIM loader and the boot path;
//!   [`disasm`]: the disassembler.

pub mod cpu;
pub mod device;
pub mod devices;
pub mod disasm;
pub mod loaders;
pub mod machine;
pub mod model;
pub mod panel;
pub mod scheduler;
pub mod system;
pub mod tape;
pub mod time;
pub mod trace;
