//! What every exported function of either version does before it reaches
//! the instance, written once: the call runs inside `catch_unwind` (a panic
//! becomes Fatal and a log message, never an unwind into the importer), its
//! handle is resolved through the registry of live instances
//! ([`Instance::with_live`]: a NULL, foreign or freed handle gets Error,
//! there is no logger to tell), and its array and out pointers are checked
//! for NULL ([`slice`], [`slice_mut`], [`out`]).

use crate::instance::Instance;
use crate::machine::Function;
use crate::outcome::{Failure, Outcome};
use crate::types::{Handle, Status, ERROR, FATAL};
use libc::c_char;
use std::any::Any;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Runs `body` as `call` on the live instance `c` (see the module doc).
pub fn guard<C, F>(c: Handle, call: C, body: F) -> Status
where
    C: Function,
    F: FnOnce(&mut Instance) -> Outcome,
{
    let run = || Instance::with_live(c, |i| i.run(call, body)).unwrap_or(ERROR);
    match catch_unwind(AssertUnwindSafe(run)) {
        Ok(status) => status,
        Err(panic) => {
            let what = panic_text(&*panic);
            let fatal = || Instance::with_live(c, |i| i.fatal(call, &what));
            let _ = catch_unwind(AssertUnwindSafe(fatal));
            FATAL
        }
    }
}

fn panic_text(panic: &(dyn Any + Send)) -> String {
    if let Some(s) = panic.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = panic.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// The error for a NULL argument named `what`.
pub fn null(what: &str) -> Failure {
    Failure::error(format!("{what} is NULL"))
}

/// `n` elements at `p`; NULL is fine only for `n == 0`.
///
/// # Safety
/// A non-NULL `p` must point to `n` valid elements for the call's duration.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Outcome<&'a [T]> {
    match (p.is_null(), n) {
        (_, 0) => Ok(&[]),
        (true, _) => Err(null(what)),
        (false, _) => Ok(std::slice::from_raw_parts(p, n)),
    }
}

/// As [`slice`], writable.
///
/// # Safety
/// A non-NULL `p` must point to `n` valid, unaliased elements.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Outcome<&'a mut [T]> {
    match (p.is_null(), n) {
        (_, 0) => Ok(&mut []),
        (true, _) => Err(null(what)),
        (false, _) => Ok(std::slice::from_raw_parts_mut(p, n)),
    }
}

/// The out argument at `p`, or the NULL error naming `what`.
///
/// # Safety
/// A non-NULL `p` must point to a valid, unaliased `T`.
pub unsafe fn out<'a, T>(p: *mut T, what: &str) -> Outcome<&'a mut T> {
    p.as_mut().ok_or_else(|| null(what))
}

/// A C string argument (`None` for NULL).
///
/// # Safety
/// A non-NULL `p` must point to a NUL-terminated string.
pub unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a CStr> {
    (!p.is_null()).then(|| CStr::from_ptr(p))
}
