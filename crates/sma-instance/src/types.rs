//! The C-level values both FMI versions share: the status codes (fmi2Status
//! and fmi3Status have the same numbers for OK to Fatal), value references
//! and the opaque handles handed to the importer.

use libc::{c_int, c_uint, c_void};

/// fmi2Status / fmi3Status, as a plain `c_int` so a foreign value can never be UB.
pub type Status = c_int;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;

/// fmi2ValueReference / fmi3ValueReference.
pub type ValueReference = c_uint;

/// An instance or an FMU state as the importer holds it (fmi2Component,
/// fmi3Instance, fmi2FMUstate, fmi3FMUState): a registry's handle.
pub type Handle = *mut c_void;
