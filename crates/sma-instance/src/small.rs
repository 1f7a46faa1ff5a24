//! A list kept on the stack up to `N` items. The getters and setters of a
//! co-simulation loop run every communication step with a few value
//! references each; resolving them and computing their values must not
//! allocate (issue 11: zero heap allocations per step through the C ABI).
//! Longer lists fall back to a `Vec`.

use std::ops::Deref;

/// Items the inline part holds.
pub const INLINE: usize = 16;

/// A list of at most [`INLINE`] items on the stack, or a `Vec`.
#[derive(Clone, Debug)]
pub enum Small<T> {
    Inline([T; INLINE], usize),
    Heap(Vec<T>),
}

impl<T: Copy> Small<T> {
    /// Collects `items`, stopping at the first error. `fill` pads the
    /// unused inline slots (never read).
    pub fn try_collect<E, I>(items: I, fill: T) -> Result<Self, E>
    where
        I: ExactSizeIterator<Item = Result<T, E>>,
    {
        if items.len() > INLINE {
            return items.collect::<Result<Vec<T>, E>>().map(Small::Heap);
        }
        let mut buffer = [fill; INLINE];
        let mut n = 0;
        for item in items {
            buffer[n] = item?;
            n += 1;
        }
        Ok(Small::Inline(buffer, n))
    }
}

impl<T> Deref for Small<T> {
    type Target = [T];

    fn deref(&self) -> &[T] {
        match self {
            Small::Inline(buffer, n) => &buffer[..*n],
            Small::Heap(items) => items,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_lists_stay_inline_long_ones_use_the_heap() {
        let short = Small::try_collect((0..3).map(Ok::<u32, ()>), 0).unwrap();
        assert!(matches!(short, Small::Inline(_, 3)));
        assert_eq!(&*short, &[0, 1, 2]);
        let long = Small::try_collect((0..40).map(Ok::<u32, ()>), 0).unwrap();
        assert!(matches!(long, Small::Heap(_)));
        assert_eq!(long.len(), 40);
        assert_eq!(long[39], 39);
    }

    #[test]
    fn the_first_error_is_returned() {
        let items = [Ok(1), Err("two"), Err("three")].into_iter();
        assert_eq!(Small::try_collect(items, 0).unwrap_err(), "two");
        let empty = Small::try_collect(std::iter::empty::<Result<u8, ()>>(), 0).unwrap();
        assert!(empty.is_empty());
    }
}
