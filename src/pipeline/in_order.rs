//! The reorder buffer of the collecting thread: batches finish in any order, their sums are
//! added in batch order, so that the tally after each batch is a prefix of whole batches
//! (what a checkpoint holds and `on_batch` reports).

use std::collections::BTreeMap;

pub struct InOrder<T> {
    pending: BTreeMap<u64, T>,
    next: u64,
}

impl<T> InOrder<T> {
    /// Expect batches from `first` on.
    pub fn new(first: u64) -> Self {
        Self {
            pending: BTreeMap::new(),
            next: first,
        }
    }

    /// The next batch id to be released.
    pub fn next(&self) -> u64 {
        self.next
    }

    pub fn push(&mut self, batch_id: u64, item: T) {
        self.pending.insert(batch_id, item);
    }

    /// The next batch in order, if it has arrived.
    pub fn pop_ready(&mut self) -> Option<T> {
        let item = self.pending.remove(&self.next)?;
        self.next += 1;
        Some(item)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn releases_in_order() {
        let mut q = InOrder::new(3);
        q.push(4, 'b');
        assert_eq!(q.pop_ready(), None);
        q.push(3, 'a');
        assert_eq!(
            (q.pop_ready(), q.pop_ready(), q.pop_ready()),
            (Some('a'), Some('b'), None)
        );
        assert_eq!(q.next(), 5);
    }
}
