//! Instruction history: the last N instructions with the registers before each ran.
//!
//! Like SIMH's `SHOW CPU HISTORY`, but with emulated time. It is off by default; when it is off
//! the machine runs its fast loop and the history costs nothing. When it is on, every
//! instruction goes through the machine's one-instruction path, which records an entry first.
//! Entries are raw data; turning them into text (with the disassembler) is left to the caller.

use std::collections::VecDeque;

use crate::time::Nanos;

/// One executed instruction, with the state *before* it ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TraceEntry {
    /// Emulated time at the start of the instruction.
    pub time: Nanos,
    /// Address the instruction was fetched from.
    pub pc: u16,
    /// The instruction word.
    pub ir: u16,
    /// Accumulator before.
    pub ac: u16,
    /// Link before.
    pub link: bool,
    /// MQ before.
    pub mq: u16,
    /// Effective address for a memory-reference instruction (through the pointer if indirect,
    /// already incremented if auto-indexed); `None` for IOT and OPR.
    pub ea: Option<u16>,
}

impl std::fmt::Display for TraceEntry {
    /// `time PC L AC MQ IR \[EA\]` in octal (the time in ns). The disassembly is added by the
    /// caller, which owns the disassembler.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:>14} {:04o} {} {:04o} {:04o} {:04o}",
            self.time,
            self.pc,
            u8::from(self.link),
            self.ac,
            self.mq,
            self.ir
        )?;
        match self.ea {
            Some(ea) => write!(f, " {ea:04o}"),
            None => write!(f, "     "),
        }
    }
}

/// A ring buffer of the most recent [`TraceEntry`]s.
#[derive(Debug, Clone)]
pub struct History {
    entries: VecDeque<TraceEntry>,
    capacity: usize,
}

impl History {
    /// A history that keeps the last `capacity` instructions (at least one).
    pub fn new(capacity: usize) -> Self {
        let capacity = capacity.max(1);
        Self {
            entries: VecDeque::with_capacity(capacity),
            capacity,
        }
    }

    /// Adds an entry, dropping the oldest when full.
    pub fn push(&mut self, entry: TraceEntry) {
        if self.entries.len() == self.capacity {
            self.entries.pop_front();
        }
        self.entries.push_back(entry);
    }

    /// The entries, oldest first.
    pub fn entries(&self) -> impl DoubleEndedIterator<Item = &TraceEntry> + ExactSizeIterator {
        self.entries.iter()
    }

    /// How many entries are held.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no instruction has been recorded.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The most entries kept.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Forgets every entry.
    pub fn clear(&mut self) {
        self.entries.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(pc: u16) -> TraceEntry {
        TraceEntry {
            time: u64::from(pc) * 1_500,
            pc,
            ir: 0o7000,
            ac: 0,
            link: false,
            mq: 0,
            ea: None,
        }
    }

    #[test]
    fn keeps_only_the_most_recent_entries() {
        let mut h = History::new(3);
        for pc in 0..5 {
            h.push(entry(pc));
        }
        let pcs: Vec<u16> = h.entries().map(|e| e.pc).collect();
        assert_eq!(pcs, vec![2, 3, 4]);
        assert_eq!(h.len(), 3);
        h.clear();
        assert!(h.is_empty());
    }

    #[test]
    fn entries_display_in_octal() {
        let e = TraceEntry {
            time: 4_500,
            pc: 0o200,
            ir: 0o1410,
            ac: 0o7,
            link: true,
            mq: 0o1234,
            ea: Some(0o400),
        };
        assert_eq!(e.to_string(), "          4500 0200 1 0007 1234 1410 0400");
    }

    #[test]
    fn zero_capacity_still_keeps_one() {
        let mut h = History::new(0);
        h.push(entry(1));
        h.push(entry(2));
        assert_eq!(h.entries().next().map(|e| e.pc), Some(2));
    }
}
