//! Live objects handed to the importer (instances, FMU states) as opaque
//! handles, looked up here before anything is touched.
//!
//! A handle is not an address: it is a registry's tag in the high bits and
//! a generation number below (times 16), so the FMU never dereferences a
//! pointer the importer passes. A foreign or freed handle is simply not in
//! the table; a freed handle is never handed out again (the generation
//! counts up: on 64-bit targets 2^44 handles per registry before it wraps,
//! on 32-bit ones 2^24, and a wrapped counter skips handles still live). On 64-bit
//! targets a handle is a non-canonical address, so no real pointer equals
//! one. Each object sits behind its own mutex, shared with the call using
//! it: an object freed while another thread still uses it (which the
//! standard forbids anyway) lives until that call ends.

use libc::c_void;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError, TryLockError};

#[cfg(target_pointer_width = "64")]
const TAG_SHIFT: u32 = 48;
#[cfg(not(target_pointer_width = "64"))]
const TAG_SHIFT: u32 = 28;
/// Handles are multiples of 16 (like heap addresses): an address a few
/// bytes off a handle is none.
const ALIGN_SHIFT: u32 = 4;
const GENERATION_MASK: usize = (1 << (TAG_SHIFT - ALIGN_SHIFT)) - 1;

/// A live object, shared between the registry and the call using it.
pub type Shared<T> = Arc<Mutex<T>>;

struct Entry<T> {
    object: Shared<T>,
    /// Who allocated it (for FMU states: the id of the instance).
    owner: u64,
}

/// The live objects of one kind, by handle.
pub struct Registry<T> {
    tag: usize,
    next: AtomicUsize,
    live: Mutex<BTreeMap<usize, Entry<T>>>,
}

impl<T> Registry<T> {
    /// An empty registry whose handles carry `tag` in their high bits.
    pub const fn new(tag: u16) -> Self {
        let width = usize::BITS - TAG_SHIFT;
        Self {
            tag: ((tag as usize) & ((1 << width) - 1)) << TAG_SHIFT,
            next: AtomicUsize::new(1),
            live: Mutex::new(BTreeMap::new()),
        }
    }

    /// The table; every update is a single insert or remove, so a panic
    /// while it was held cannot leave it inconsistent: poisoning is ignored.
    fn table(&self) -> MutexGuard<'_, BTreeMap<usize, Entry<T>>> {
        self.live.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Registers `object` (allocated by `owner`) and returns its handle.
    pub fn insert(&self, object: T, owner: u64) -> *mut c_void {
        let mut table = self.table();
        let handle = loop {
            let generation = self.next.fetch_add(1, Ordering::Relaxed) & GENERATION_MASK;
            let handle = self.tag | generation << ALIGN_SHIFT;
            if generation != 0 && !table.contains_key(&handle) {
                break handle;
            }
        };
        let object = Arc::new(Mutex::new(object));
        table.insert(handle, Entry { object, owner });
        // A number, not an address: it has no provenance to dereference.
        std::ptr::without_provenance_mut(handle)
    }

    /// The live object behind `handle`, if it is one of this registry's.
    pub fn get(&self, handle: *mut c_void) -> Option<Shared<T>> {
        let table = self.table();
        table.get(&handle.addr()).map(|e| Arc::clone(&e.object))
    }

    /// Unregisters `handle`; the object lives on while a call still uses it.
    pub fn remove(&self, handle: *mut c_void) -> Option<Shared<T>> {
        self.table().remove(&handle.addr()).map(|e| e.object)
    }

    /// Unregisters every object `owner` allocated; returns how many.
    pub fn remove_owned_by(&self, owner: u64) -> usize {
        let mut table = self.table();
        let before = table.len();
        table.retain(|_, e| e.owner != owner);
        before - table.len()
    }
}

/// Locks an object; a panic during an earlier call (which made it
/// fmi2Fatal or was caught by the instance) does not make it unusable.
pub fn lock<T>(object: &Shared<T>) -> MutexGuard<'_, T> {
    object.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Locks an object unless a call on it is running (re-entered from the
/// logger or from another thread): then `None`, never a deadlock.
pub fn try_lock<T>(object: &Shared<T>) -> Option<MutexGuard<'_, T>> {
    match object.try_lock() {
        Ok(guard) => Some(guard),
        Err(TryLockError::Poisoned(p)) => Some(p.into_inner()),
        Err(TryLockError::WouldBlock) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn handles_are_unique_and_foreign_ones_unknown() {
        let r: Registry<u32> = Registry::new(0x5AC0);
        let a = r.insert(1, 7);
        let b = r.insert(2, 8);
        assert_ne!(a, b);
        assert_eq!(*lock(&r.get(a).unwrap()), 1);
        let mut local = 0u64;
        assert!(r.get(std::ptr::addr_of_mut!(local).cast()).is_none());
        assert!(r.get(std::ptr::null_mut()).is_none());
        assert!(r.remove(a).is_some());
        assert!(r.get(a).is_none(), "freed");
        let c = r.insert(3, 7);
        assert_ne!(a, c, "a freed handle is not handed out again");
        assert_eq!(r.remove_owned_by(7), 1);
        assert!(r.get(c).is_none());
        assert!(r.get(b).is_some());
    }
}
