//! The C types of the FMI 3.0 headers (fmi3PlatformTypes.h,
//! fmi3FunctionTypes.h) of the exported functions.

#![allow(non_camel_case_types, non_snake_case)]

use libc::{c_char, c_void};

/// An FMU instance, opaque to the importer.
pub type fmi3Instance = *mut c_void;
/// The importer's pointer handed back to its callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// A saved FMU state, opaque to the importer.
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
/// C `bool`, taken as a byte so a foreign value (not 0 or 1) is never UB.
pub type fmi3Boolean = u8;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
/// C `bool`, as [`fmi3Boolean`].
pub type fmi3Clock = u8;

pub const fmi3True: fmi3Boolean = 1;
pub const fmi3False: fmi3Boolean = 0;

/// fmi3Status, as a plain `c_int` so a foreign value can never be UB.
pub type fmi3Status = libc::c_int;
pub const fmi3OK: fmi3Status = 0;
pub const fmi3Warning: fmi3Status = 1;
pub const fmi3Discard: fmi3Status = 2;
pub const fmi3Error: fmi3Status = 3;
pub const fmi3Fatal: fmi3Status = 4;

/// fmi3DependencyKind and fmi3IntervalQualifier (C enums).
pub type fmi3DependencyKind = libc::c_int;
pub type fmi3IntervalQualifier = libc::c_int;

/// fmi3LogMessageCallback: (instanceEnvironment, status, category, message).
pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;

/// fmi3IntermediateUpdateCallback: never called (no variable has
/// intermediateUpdate = "true", providesIntermediateUpdate = "false").
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;

/// fmi3ClockUpdateCallback, fmi3LockPreemptionCallback,
/// fmi3UnlockPreemptionCallback (Scheduled Execution, which this FMU has not).
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;
