//! The logger the harness installs, and the log categories it expects to
//! be enabled.

use fmi2_importer::types::*;
use libc::c_char;
use std::ffi::CStr;
use std::sync::Mutex;

pub(crate) struct Message {
    pub(crate) status: fmi2Status,
    pub(crate) category: String,
    pub(crate) text: String,
}

#[derive(Default)]
pub(crate) struct Sink {
    pub(crate) messages: Mutex<Vec<Message>>,
}

impl Sink {
    pub(crate) fn take(&self) -> Vec<Message> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }
}

pub(crate) unsafe fn text_of(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".into()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

/// The logger with the five fixed parameters (cast by
/// `fmi2_importer::variadic_logger`: sound for a caller that passes no
/// variadic arguments, as this FMU does).
unsafe extern "C" fn on_log(
    env: fmi2ComponentEnvironment,
    _instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    let Some(sink) = env.cast::<Sink>().cast_const().as_ref() else {
        return;
    };
    let m = Message {
        status,
        category: text_of(category),
        text: text_of(message),
    };
    if let Ok(mut all) = sink.messages.lock() {
        all.push(m);
    }
}

pub(crate) fn logger() -> fmi2CallbackLogger {
    fmi2_importer::variadic_logger(on_log)
}

/// The log categories enabled, mirrored from the FMU's rules (status
/// categories on by default, all with loggingOn; fmi2SetDebugLogging
/// switches the named ones, or all for an empty list).
pub(crate) const STATUS_CATEGORIES: u32 = 0b1111;
pub(crate) const ALL_CATEGORIES: u32 = 0b11_1111;
pub(crate) const LOG_ALL: u32 = 1 << 5;

pub(crate) fn category_bit(status: fmi2Status) -> u32 {
    match status {
        fmi2Warning => 1 << 0,
        fmi2Discard => 1 << 1,
        fmi2Error => 1 << 2,
        fmi2Fatal => 1 << 3,
        _ => 1 << 4,
    }
}
