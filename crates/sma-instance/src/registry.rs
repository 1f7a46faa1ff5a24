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
//!
//! The generations start at a nonce a registry draws at its first insert,
//! once per load of the library ([`draw_nonce`]: std's `RandomState`, keyed
//! from the system's random source, hashing the time, the process id and a
//! stack address). A library unloaded and loaded again (where the loader did
//! unload it; see `super::pin`), or a second extracted copy of the `.fmu` in
//! the same process, counts from elsewhere: its handles differ from the
//! earlier ones, and a stale handle of the earlier load is refused, not taken
//! for a new object (unless the two runs of generations overlap: for n
//! handles a chance of about 2n in 2^44, in 2^24 on 32-bit targets). Handing
//! out a handle also keeps the library loaded ([`super::pin::keep_loaded`]).

use super::pin;
use libc::c_void;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, OnceLock, PoisonError, TryLockError};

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
    /// The first generation of this load (drawn at the first insert).
    nonce: OnceLock<usize>,
    /// How many generations were drawn since.
    next: AtomicUsize,
    live: Mutex<BTreeMap<usize, Entry<T>>>,
}

impl<T> Registry<T> {
    /// An empty registry whose handles carry `tag` in their high bits.
    pub const fn new(tag: u16) -> Self {
        let width = usize::BITS - TAG_SHIFT;
        Self {
            tag: ((tag as usize) & ((1 << width) - 1)) << TAG_SHIFT,
            nonce: OnceLock::new(),
            next: AtomicUsize::new(0),
            live: Mutex::new(BTreeMap::new()),
        }
    }

    /// A registry whose generations start at `nonce` (the tests' stand-in
    /// for a load).
    #[cfg(test)]
    fn with_nonce(tag: u16, nonce: usize) -> Self {
        let r = Self::new(tag);
        r.nonce.set(nonce).expect("fresh");
        r
    }

    /// The table; every update is a single insert or remove, so a panic
    /// while it was held cannot leave it inconsistent: poisoning is ignored.
    fn table(&self) -> MutexGuard<'_, BTreeMap<usize, Entry<T>>> {
        self.live.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Registers `object` (allocated by `owner`) and returns its handle.
    pub fn insert(&self, object: T, owner: u64) -> *mut c_void {
        pin::keep_loaded();
        let nonce = *self.nonce.get_or_init(draw_nonce);
        let mut table = self.table();
        let handle = loop {
            let count = self.next.fetch_add(1, Ordering::Relaxed);
            let generation = nonce.wrapping_add(count) & GENERATION_MASK;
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

/// A fresh nonce: SipHash with random keys (std's `RandomState`: from the
/// system's random source, other keys at each call) over the wall-clock time, the
/// process id and an address on this stack. Not the address of a static: a
/// reloaded library is often mapped at the same base.
fn draw_nonce() -> usize {
    use std::hash::{BuildHasher, Hash, Hasher};
    use std::time::{SystemTime, UNIX_EPOCH};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    let now = SystemTime::now().duration_since(UNIX_EPOCH);
    now.map_or(0, |d| d.as_nanos()).hash(&mut h);
    std::process::id().hash(&mut h);
    let local = 0u8;
    std::ptr::addr_of!(local).addr().hash(&mut h);
    // Truncated to the pointer width (the generation mask keeps less).
    h.finish() as usize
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

    #[test]
    fn handles_are_tagged_multiples_of_16_and_not_addresses() {
        let r: Registry<u32> = Registry::new(0x5AC7);
        let tag = 0x5AC7 & ((1 << (usize::BITS - TAG_SHIFT)) - 1);
        for k in 0..100 {
            let h = r.insert(k, 0).addr();
            assert_eq!(h % 16, 0, "{h:#x}");
            assert_eq!(h >> TAG_SHIFT, tag, "{h:#x}");
            #[cfg(target_pointer_width = "64")]
            assert!(
                !matches!(h >> 47, 0 | 0x1_FFFF),
                "{h:#x} is a canonical address"
            );
        }
    }

    #[test]
    fn generations_start_at_the_nonce_and_wrap_past_zero() {
        let r: Registry<u32> = Registry::with_nonce(0x5AC7, GENERATION_MASK);
        let tag = r.tag;
        assert_eq!(r.insert(1, 0).addr(), tag | GENERATION_MASK << ALIGN_SHIFT);
        assert_eq!(r.insert(2, 0).addr(), tag | 1 << ALIGN_SHIFT, "0 skipped");
        let r: Registry<u32> = Registry::with_nonce(0x5AC7, 0x1234);
        assert_eq!(r.insert(1, 0).addr(), tag | 0x1234 << ALIGN_SHIFT);
        assert_eq!(r.insert(2, 0).addr(), tag | 0x1235 << ALIGN_SHIFT);
    }

    #[test]
    fn another_load_refuses_the_handles_of_the_earlier_one() {
        // Two loads of the library: the same tag, each its own nonce.
        let earlier: Registry<u32> = Registry::with_nonce(0x5AC7, 1000);
        let later: Registry<u32> = Registry::with_nonce(0x5AC7, 5000);
        let stale: Vec<_> = (0..10).map(|k| earlier.insert(k, 0)).collect();
        let fresh: Vec<_> = (0..10).map(|k| later.insert(k, 0)).collect();
        for h in &stale {
            assert!(later.get(*h).is_none(), "stale {h:?} refused");
            assert!(later.remove(*h).is_none());
            assert!(!fresh.contains(h), "{h:?} handed out again");
        }
        assert_eq!(
            fresh.iter().filter(|h| later.get(**h).is_some()).count(),
            10
        );
    }

    #[test]
    fn a_foreign_kind_is_refused_whatever_the_nonce() {
        let instances: Registry<u32> = Registry::with_nonce(0x5AC7, 42);
        let states: Registry<u32> = Registry::with_nonce(0x5AC5, 42);
        let (i, s) = (instances.insert(1, 0), states.insert(2, 0));
        assert_ne!(i, s);
        assert!(states.get(i).is_none());
        assert!(instances.get(s).is_none());
    }

    #[test]
    fn each_load_draws_its_own_nonce() {
        let draws: std::collections::BTreeSet<usize> =
            (0..16).map(|_| draw_nonce() & GENERATION_MASK).collect();
        assert_eq!(draws.len(), 16, "{draws:x?}");
        // Two fresh registries of one tag, as two loads have: other handles.
        let (a, b) = (Registry::new(0x5AC7), Registry::new(0x5AC7));
        let (ha, hb) = (a.insert(1u32, 0), b.insert(2u32, 0));
        assert_ne!(ha, hb);
        assert!(b.get(ha).is_none() && a.get(hb).is_none());
    }
}
