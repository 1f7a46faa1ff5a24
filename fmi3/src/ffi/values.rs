//! fmi3Get{Type} and fmi3Set{Type}: Float64 and Int32 are the 2.0 table's
//! Real and Integer variables (and the event indicators of their own);
//! this FMU has no variable of the other types, so for them only an empty
//! list succeeds. Every variable is a scalar: nValues = nValueReferences.

use crate::machine::Call;
use crate::types::*;
use crate::values::{get_float64, scalars};
use libc::size_t;
use sma_instance::glue::{guard, slice, slice_mut};

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Float64,
    nValues: size_t,
) -> fmi3Status {
    guard(instance, Call::GetFloat64, |i| {
        scalars(nValueReferences, nValues)?;
        let vrs = slice(valueReferences, nValueReferences, "valueReferences[]")?;
        get_float64(i, vrs, slice_mut(values, nValues, "values[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Float64,
    nValues: size_t,
) -> fmi3Status {
    guard(instance, Call::SetFloat64, |i| {
        scalars(nValueReferences, nValues)?;
        let vrs = slice(valueReferences, nValueReferences, "valueReferences[]")?;
        i.set_real(vrs, slice(values, nValues, "values[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Int32,
    nValues: size_t,
) -> fmi3Status {
    guard(instance, Call::GetInt32, |i| {
        scalars(nValueReferences, nValues)?;
        let vrs = slice(valueReferences, nValueReferences, "valueReferences[]")?;
        i.get_integer(vrs, slice_mut(values, nValues, "values[]")?)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Int32,
    nValues: size_t,
) -> fmi3Status {
    guard(instance, Call::SetInt32, |i| {
        scalars(nValueReferences, nValues)?;
        let vrs = slice(valueReferences, nValueReferences, "valueReferences[]")?;
        i.set_integer(vrs, slice(values, nValues, "values[]")?)
    })
}

/// fmi3Get{Type} and fmi3Set{Type} of a type this FMU has no variable of.
macro_rules! no_variables {
    ($($get:ident, $set:ident, $call_get:ident, $call_set:ident, $t:ty, $name:literal;)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: size_t,
            values: *mut $t,
            nValues: size_t,
        ) -> fmi3Status {
            guard(instance, Call::$call_get, |i| {
                scalars(nValueReferences, nValues)?;
                slice_mut(values, nValues, "values[]")?;
                i.no_variables_of($name, slice(valueReferences, nValueReferences, "valueReferences[]")?)
            })
        }

        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: size_t,
            values: *const $t,
            nValues: size_t,
        ) -> fmi3Status {
            guard(instance, Call::$call_set, |i| {
                scalars(nValueReferences, nValues)?;
                slice(values, nValues, "values[]")?;
                i.no_variables_of($name, slice(valueReferences, nValueReferences, "valueReferences[]")?)
            })
        }
    )*};
}

no_variables! {
    fmi3GetFloat32, fmi3SetFloat32, GetFloat32, SetFloat32, fmi3Float32, "Float32";
    fmi3GetInt8, fmi3SetInt8, GetInt8, SetInt8, fmi3Int8, "Int8";
    fmi3GetUInt8, fmi3SetUInt8, GetUInt8, SetUInt8, fmi3UInt8, "UInt8";
    fmi3GetInt16, fmi3SetInt16, GetInt16, SetInt16, fmi3Int16, "Int16";
    fmi3GetUInt16, fmi3SetUInt16, GetUInt16, SetUInt16, fmi3UInt16, "UInt16";
    fmi3GetUInt32, fmi3SetUInt32, GetUInt32, SetUInt32, fmi3UInt32, "UInt32";
    fmi3GetInt64, fmi3SetInt64, GetInt64, SetInt64, fmi3Int64, "Int64";
    fmi3GetUInt64, fmi3SetUInt64, GetUInt64, SetUInt64, fmi3UInt64, "UInt64";
    fmi3GetBoolean, fmi3SetBoolean, GetBoolean, SetBoolean, fmi3Boolean, "Boolean";
    fmi3GetString, fmi3SetString, GetString, SetString, fmi3String, "String";
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    valueSizes: *mut size_t,
    values: *mut fmi3Binary,
    nValues: size_t,
) -> fmi3Status {
    guard(instance, Call::GetBinary, |i| {
        scalars(nValueReferences, nValues)?;
        slice_mut(valueSizes, nValues, "valueSizes[]")?;
        slice_mut(values, nValues, "values[]")?;
        i.no_variables_of(
            "Binary",
            slice(valueReferences, nValueReferences, "valueReferences[]")?,
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    valueSizes: *const size_t,
    values: *const fmi3Binary,
    nValues: size_t,
) -> fmi3Status {
    guard(instance, Call::SetBinary, |i| {
        scalars(nValueReferences, nValues)?;
        slice(valueSizes, nValues, "valueSizes[]")?;
        slice(values, nValues, "values[]")?;
        i.no_variables_of(
            "Binary",
            slice(valueReferences, nValueReferences, "valueReferences[]")?,
        )
    })
}
