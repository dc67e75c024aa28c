//! manip8: the command-line program (placeholder until the machine lands).

fn main() {}
