//! Messages to the importer's logger, filtered by log category.
//!
//! The FMI logger is printf-like and treats `#<type><vr>#` as a variable
//! reference, so every message is formatted here and sent with `%` and `#`
//! escaped (`%%`, `##`) and no variadic arguments.

use super::types::*;
use super::variables::LOG_CATEGORIES;
use libc::{c_char, c_void};
use std::borrow::Cow;
use std::ffi::{CStr, CString};

/// The log categories of modelDescription.xml (their order there).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    Events,
    All,
}

impl Category {
    /// Every category, in modelDescription order.
    pub const ALL: [Category; 6] = [
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::Events,
        Category::All,
    ];

    /// The name in modelDescription.xml, e.g. `logEvents`.
    pub fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize]
    }

    /// The category of a message that comes with `status`.
    pub fn of_status(status: Status) -> Category {
        match status {
            WARNING => Category::StatusWarning,
            DISCARD => Category::StatusDiscard,
            ERROR => Category::StatusError,
            FATAL => Category::StatusFatal,
            _ => Category::Events,
        }
    }

    fn bit(self) -> u32 {
        1 << self as u32
    }
}

/// Categories on when debug logging is off: the status messages. They say
/// why a call failed, which an importer needs; only the debug categories
/// (logEvents, logAll) wait for `loggingOn`.
const STATUS_CATEGORIES: u32 = 0b1111;
const ALL_CATEGORIES: u32 = (1 << Category::ALL.len()) - 1;

/// fmi2CallbackLogger, printf-like: (environment, instance name, status,
/// category, message, ...). This FMU passes no variadic arguments.
pub type Fmi2Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);

/// fmi3LogMessageCallback: (instance environment, status, category, message).
pub type Fmi3Logger = unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char);

/// The importer's logger function, of either version.
#[derive(Clone, Copy)]
pub enum Sink {
    Fmi2(Fmi2Logger),
    Fmi3(Fmi3Logger),
    /// FMI 3.0 lets an importer pass no logger (`logMessage` = NULL).
    Silent,
}

/// The importer's logger, the instance name it is called with, and the
/// enabled categories.
pub struct Logger {
    sink: Sink,
    environment: *mut c_void,
    instance_name: CString,
    enabled: u32,
    wording: fn(&str) -> Cow<'_, str>,
}

// SAFETY: the environment pointer is the importer's, only passed back to
// its own logger; FMI lets an importer call an instance (and so its
// logger) from any thread, one call at a time, which the instance registry
// enforces (an instance is locked while a call runs).
unsafe impl Send for Logger {}

impl Logger {
    /// A logger sending to `sink` with the importer's `environment`;
    /// `wording` rewrites each message in the version's words.
    pub fn new(
        sink: Sink,
        environment: *mut c_void,
        instance_name: &str,
        on: bool,
        wording: fn(&str) -> Cow<'_, str>,
    ) -> Self {
        Self {
            sink,
            environment,
            instance_name: c_string(instance_name),
            enabled: if on {
                ALL_CATEGORIES
            } else {
                STATUS_CATEGORIES
            },
            wording,
        }
    }

    /// The instance name as given at instantiation.
    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("")
    }

    /// Sends `message` if its category (or logAll) is enabled.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if self.enabled & (category.bit() | Category::All.bit()) == 0 {
            return;
        }
        let message = (self.wording)(message);
        let category = c_string(category.name());
        // SAFETY: the importer promised a valid logger for the instance's
        // lifetime; all strings are NUL-terminated and outlive the call.
        unsafe {
            match self.sink {
                Sink::Fmi2(callback) => {
                    let text = c_string(&escape(&message));
                    callback(
                        self.environment,
                        self.instance_name.as_ptr(),
                        status,
                        category.as_ptr(),
                        text.as_ptr(),
                    );
                }
                // Not printf-like: the message as it is.
                Sink::Fmi3(callback) => {
                    let text = c_string(&message);
                    callback(self.environment, status, category.as_ptr(), text.as_ptr());
                }
                Sink::Silent => {}
            }
        }
    }

    /// SetDebugLogging: `on` for the named categories, or for all if
    /// none is named. An unknown name changes nothing and is reported.
    pub fn set_categories(&mut self, on: bool, names: &[&CStr]) -> Result<(), String> {
        let mut mask = if names.is_empty() { ALL_CATEGORIES } else { 0 };
        for name in names {
            let found = Category::ALL
                .iter()
                .find(|c| c.name().as_bytes() == name.to_bytes());
            match found {
                Some(c) => mask |= c.bit(),
                None => {
                    let known = LOG_CATEGORIES.join(", ");
                    let name = name.to_string_lossy();
                    return Err(format!("unknown log category `{name}` (known: {known})"));
                }
            }
        }
        if on {
            self.enabled |= mask;
        } else {
            self.enabled &= !mask;
        }
        Ok(())
    }
}

/// The message as the printf-like logger must receive it.
pub fn escape(message: &str) -> String {
    message.replace('%', "%%").replace('#', "##")
}

/// A C string; interior NULs (never in our messages) become spaces.
fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).expect("no interior NUL left")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn categories_are_those_of_the_model_description() {
        let names: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
        assert_eq!(names, LOG_CATEGORIES);
        assert_eq!(Category::All.name(), "logAll");
        assert_eq!(Category::Events.name(), "logEvents");
        assert_eq!(Category::StatusError.name(), "logStatusError");
    }

    #[test]
    fn escapes_printf_and_variable_references() {
        assert_eq!(escape("100 % of #r1# done"), "100 %% of ##r1## done");
    }
}
