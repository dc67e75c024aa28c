//! Placeholder: the I/O devices (filled in by the devices branch).
