//! The queue of device events at absolute emulated times.
//!
//! Devices never poll: a device that wants to act later (a printer finishing a character, a
//! clock tick, a reader delivering a frame) asks for an event at an absolute time, and the
//! machine delivers it at the first instruction boundary at or after that time, telling the
//! device the *scheduled* time so that chains of events never drift.
//!
//! Few events are ever pending at once (one or two per device), so a small vector kept in
//! order is both the simplest and the fastest structure; the earliest due time is cached so
//! the CPU's hot loop compares one number per instruction.

use crate::device::DeviceId;
use crate::time::Nanos;

/// One pending event: device `device` wants `token` delivered at `at`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Event {
    /// When the event is due.
    pub at: Nanos,
    /// Which device receives it.
    pub device: DeviceId,
    /// The device's own tag for the event (its meaning is the device's business).
    pub token: u32,
    /// Order of scheduling, so that events due at the same time fire in a fixed order.
    seq: u64,
}

/// Pending device events, ordered by due time and then by scheduling order.
///
/// Kept sorted, the latest first, so that the next event is the last one: taking it is a
/// `pop` and the next due time is the new last one's (the hot loop delivers an event every few
/// dozen instructions on a polled device, and a search for the earliest at every delivery,
/// with its copies, was a third of the delivery's host instructions). Scheduling inserts in
/// order; with one or two events pending that is as cheap as the push it replaces.
#[derive(Debug, Clone, Default)]
pub struct Scheduler {
    /// Sorted by (due time, sequence number), latest first.
    pending: Vec<Event>,
    next_seq: u64,
    next_due: Option<Nanos>,
}

impl Scheduler {
    /// An empty queue.
    pub fn new() -> Self {
        Self::default()
    }

    /// Schedules `token` for `device` at `at`, replacing any pending event with the same
    /// device and token (a device re-arming a timer moves it rather than doubling it).
    #[inline]
    pub fn schedule(&mut self, device: DeviceId, token: u32, at: Nanos) {
        let seq = self.next_seq;
        self.next_seq += 1;
        if self.pending.is_empty() && self.pending.capacity() > 0 {
            // The common case (a device that re-arms once its event has come: nothing else
            // is pending): nothing to replace, nowhere else to put it, and (room known)
            // nothing to allocate. Inline, with the rest out of line: the search, the
            // ordered insert and the refresh that this case does not need, and the
            // registers they save, were two thirds of a schedule's host instructions.
            self.pending.push(Event {
                at,
                device,
                token,
                seq,
            });
            self.next_due = Some(at);
            return;
        }
        self.schedule_among_others(device, token, at, seq);
    }

    /// [`Scheduler::schedule`] when events are pending: replaces this device's event with
    /// `token` if there is one, and inserts in order.
    #[inline(never)]
    fn schedule_among_others(&mut self, device: DeviceId, token: u32, at: Nanos, seq: u64) {
        self.remove(device, token);
        // The new event has the highest sequence number, so it goes after (nearer the front
        // than) every event due at the same time or earlier, before every one due later.
        let index = self.pending.partition_point(|e| e.at > at);
        self.pending.insert(
            index,
            Event {
                at,
                device,
                token,
                seq,
            },
        );
        self.refresh();
    }

    /// Cancels the pending event of `device` with `token`, if any.
    pub fn cancel(&mut self, device: DeviceId, token: u32) {
        self.remove(device, token);
        self.refresh();
    }

    /// Removes the pending event of `device` with `token` (there is at most one: scheduling
    /// replaces), keeping the order.
    fn remove(&mut self, device: DeviceId, token: u32) {
        if let Some(i) = self
            .pending
            .iter()
            .position(|e| e.device == device && e.token == token)
        {
            self.pending.remove(i);
        }
    }

    /// Cancels every pending event of `device`.
    pub fn cancel_all(&mut self, device: DeviceId) {
        self.pending.retain(|e| e.device != device);
        self.refresh();
    }

    /// When the pending event of `device` with `token` is due, if one is pending.
    pub fn due_time(&self, device: DeviceId, token: u32) -> Option<Nanos> {
        self.pending
            .iter()
            .find(|e| e.device == device && e.token == token)
            .map(|e| e.at)
    }

    /// The due time of the earliest pending event.
    #[inline]
    pub fn next_due(&self) -> Option<Nanos> {
        self.next_due
    }

    /// Removes and returns the earliest event due at or before `now`, if any.
    #[inline]
    pub fn pop_due(&mut self, now: Nanos) -> Option<Event> {
        if self.next_due.is_none_or(|t| t > now) {
            return None;
        }
        let event = self.pending.pop();
        self.refresh();
        event
    }

    /// How many events are pending.
    pub fn len(&self) -> usize {
        self.pending.len()
    }

    /// Whether no event is pending.
    pub fn is_empty(&self) -> bool {
        self.pending.is_empty()
    }

    #[inline]
    fn refresh(&mut self) {
        self.next_due = self.pending.last().map(|e| e.at);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: DeviceId = DeviceId(0);
    const B: DeviceId = DeviceId(1);

    #[test]
    fn events_come_out_in_time_order_then_scheduling_order() {
        let mut s = Scheduler::new();
        s.schedule(A, 1, 500);
        s.schedule(B, 7, 100);
        s.schedule(A, 2, 500);
        assert_eq!(s.next_due(), Some(100));
        assert_eq!(s.pop_due(99), None);
        let order: Vec<_> = std::iter::from_fn(|| s.pop_due(1_000))
            .map(|e| (e.device, e.token, e.at))
            .collect();
        assert_eq!(order, vec![(B, 7, 100), (A, 1, 500), (A, 2, 500)]);
        assert!(s.is_empty());
        assert_eq!(s.next_due(), None);
    }

    #[test]
    fn rescheduling_the_same_token_moves_the_event() {
        let mut s = Scheduler::new();
        s.schedule(A, 1, 500);
        s.schedule(A, 1, 900);
        assert_eq!(s.len(), 1);
        assert_eq!(s.due_time(A, 1), Some(900));
        s.cancel(A, 1);
        assert!(s.is_empty());
    }

    #[test]
    fn cancel_all_leaves_other_devices_alone() {
        let mut s = Scheduler::new();
        s.schedule(A, 1, 5);
        s.schedule(A, 2, 6);
        s.schedule(B, 1, 7);
        s.cancel_all(A);
        assert_eq!(s.len(), 1);
        assert_eq!(s.next_due(), Some(7));
    }
}
