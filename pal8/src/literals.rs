//! Literal pools: one per page of the current field, filled from the top of the page down.
//!
//! Links for off-page references share the pools. Entries stay after they are dumped, so a
//! later literal with the same value reuses the dumped word and a return visit to a page keeps
//! allocating below the old literals (both PAL8 and palbart do this).

/// One page's pool.
#[derive(Debug, Clone)]
pub(crate) struct Pool {
    words: [u16; 128],
    /// Lowest offset in use; 128 when empty.
    low: u16,
    /// Lowest offset already dumped; 128 when nothing is dumped.
    dumped: u16,
}

impl Default for Pool {
    fn default() -> Self {
        Pool {
            words: [0; 128],
            low: 128,
            dumped: 128,
        }
    }
}

impl Pool {
    /// The offset of `value` in this pool, adding it at the bottom if new. `None` when the pool
    /// already fills the whole page.
    pub(crate) fn insert(&mut self, value: u16) -> Option<u16> {
        // Search from the top, as palbart does (the first match wins).
        if let Some(i) = (self.low..128)
            .rev()
            .find(|&i| self.words[usize::from(i)] == value)
        {
            return Some(i);
        }
        if self.low == 0 {
            return None;
        }
        self.low -= 1;
        self.words[usize::from(self.low)] = value;
        Some(self.low)
    }

    /// Lowest offset in use (128 when empty).
    pub(crate) fn low(&self) -> u16 {
        self.low
    }

    /// Take the words not yet dumped, as (first offset, words in ascending order).
    pub(crate) fn take_undumped(&mut self) -> Option<(u16, Vec<u16>)> {
        if self.low >= self.dumped {
            return None;
        }
        let words = self.words[usize::from(self.low)..usize::from(self.dumped)].to_vec();
        let first = self.low;
        self.dumped = self.low;
        Some((first, words))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn top_down_with_dedup_and_dump() {
        let mut p = Pool::default();
        assert_eq!(p.insert(5), Some(0o177));
        assert_eq!(p.insert(6), Some(0o176));
        assert_eq!(p.insert(5), Some(0o177));
        assert_eq!(p.take_undumped(), Some((0o176, vec![6, 5])));
        assert_eq!(p.take_undumped(), None);
        // A dumped value is still found; a new one goes below.
        assert_eq!(p.insert(6), Some(0o176));
        assert_eq!(p.insert(7), Some(0o175));
        assert_eq!(p.take_undumped(), Some((0o175, vec![7])));
    }

    #[test]
    fn full_page() {
        let mut p = Pool::default();
        for v in 0..128 {
            assert!(p.insert(v).is_some());
        }
        assert_eq!(p.insert(999), None);
        assert_eq!(p.insert(3), Some(127 - 3));
    }
}
