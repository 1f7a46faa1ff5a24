//! The FMU's exports have the signatures the importer calls them with. The
//! importer (`fmi2-importer`) declares the FMI 2.0 C types on its own, as
//! any importer does: its function table, filled with this crate's 34
//! functions, compiles only if every signature agrees. The one type the two
//! declare separately, the callback struct, is compared field by field.

// The C names of the FMI headers (fmi2Instantiate, ...) are kept.
#![allow(non_snake_case)]

use fmi2_importer::types as imported;
use fmi2_importer::Functions;
use sma_actuator::fmi2::{ffi, types as exported};
use std::ffi::CStr;
use std::mem::{align_of, offset_of, size_of};

type ExportedInstantiate = unsafe extern "C" fn(
    exported::fmi2String,
    exported::fmi2Type,
    exported::fmi2String,
    exported::fmi2String,
    *const exported::fmi2CallbackFunctions,
    exported::fmi2Boolean,
    exported::fmi2Boolean,
) -> exported::fmi2Component;

type ImportedInstantiate = unsafe extern "C" fn(
    imported::fmi2String,
    imported::fmi2Type,
    imported::fmi2String,
    imported::fmi2String,
    *const imported::fmi2CallbackFunctions,
    imported::fmi2Boolean,
    imported::fmi2Boolean,
) -> imported::fmi2Component;

macro_rules! same_fields {
    ($($field:ident),*) => {
        $(assert_eq!(
            offset_of!(exported::fmi2CallbackFunctions, $field),
            offset_of!(imported::fmi2CallbackFunctions, $field),
            stringify!($field)
        );)*
    };
}

/// The importer resolves exactly the functions of the FMU's one table: none
/// missing (an untested export), none extra (a name the FMU lacks).
#[test]
fn the_importer_binds_the_functions_of_the_table() {
    let imported: std::collections::BTreeSet<&str> = Functions::NAMES
        .iter()
        .chain(fmi2_importer::ModelExchangeFunctions::NAMES)
        .copied()
        .collect();
    let table: std::collections::BTreeSet<&str> = sma_actuator::fmi2::machine::FUNCTIONS
        .iter()
        .map(|f| f.0)
        .collect();
    assert_eq!(imported, table);
}

#[test]
fn the_callback_structs_have_one_layout() {
    use exported::fmi2CallbackFunctions as E;
    use imported::fmi2CallbackFunctions as I;
    assert_eq!(
        (size_of::<E>(), align_of::<E>()),
        (size_of::<I>(), align_of::<I>())
    );
    same_fields!(
        logger,
        allocateMemory,
        freeMemory,
        stepFinished,
        componentEnvironment
    );
    let (e, i) = (
        exported::fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        },
        imported::fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        },
    );
    // The field types themselves: the same aliases on both sides.
    let _: imported::fmi2CallbackLogger = e.logger;
    let _: exported::fmi2CallbackAllocateMemory = i.allocateMemory;
    let _: exported::fmi2CallbackFreeMemory = i.freeMemory;
    let _: exported::fmi2StepFinished = i.stepFinished;
}

#[test]
fn the_exports_have_the_imported_signatures() {
    let instantiate: ExportedInstantiate = ffi::fmi2Instantiate;
    // SAFETY: the two differ only in the callback struct, whose layouts
    // agree (the test above).
    let instantiate =
        unsafe { std::mem::transmute::<ExportedInstantiate, ImportedInstantiate>(instantiate) };
    let f = Functions {
        fmi2Instantiate: instantiate,
        fmi2GetTypesPlatform: ffi::fmi2GetTypesPlatform,
        fmi2GetVersion: ffi::fmi2GetVersion,
        fmi2SetDebugLogging: ffi::fmi2SetDebugLogging,
        fmi2FreeInstance: ffi::fmi2FreeInstance,
        fmi2SetupExperiment: ffi::fmi2SetupExperiment,
        fmi2EnterInitializationMode: ffi::fmi2EnterInitializationMode,
        fmi2ExitInitializationMode: ffi::fmi2ExitInitializationMode,
        fmi2Terminate: ffi::fmi2Terminate,
        fmi2Reset: ffi::fmi2Reset,
        fmi2GetReal: ffi::fmi2GetReal,
        fmi2GetInteger: ffi::fmi2GetInteger,
        fmi2GetBoolean: ffi::fmi2GetBoolean,
        fmi2GetString: ffi::fmi2GetString,
        fmi2SetReal: ffi::fmi2SetReal,
        fmi2SetInteger: ffi::fmi2SetInteger,
        fmi2SetBoolean: ffi::fmi2SetBoolean,
        fmi2SetString: ffi::fmi2SetString,
        fmi2GetFMUstate: ffi::fmi2GetFMUstate,
        fmi2SetFMUstate: ffi::fmi2SetFMUstate,
        fmi2FreeFMUstate: ffi::fmi2FreeFMUstate,
        fmi2SerializedFMUstateSize: ffi::fmi2SerializedFMUstateSize,
        fmi2SerializeFMUstate: ffi::fmi2SerializeFMUstate,
        fmi2DeSerializeFMUstate: ffi::fmi2DeSerializeFMUstate,
        fmi2GetDirectionalDerivative: ffi::fmi2GetDirectionalDerivative,
        fmi2SetRealInputDerivatives: ffi::fmi2SetRealInputDerivatives,
        fmi2GetRealOutputDerivatives: ffi::fmi2GetRealOutputDerivatives,
        fmi2DoStep: ffi::fmi2DoStep,
        fmi2CancelStep: ffi::fmi2CancelStep,
        fmi2GetStatus: ffi::fmi2GetStatus,
        fmi2GetRealStatus: ffi::fmi2GetRealStatus,
        fmi2GetIntegerStatus: ffi::fmi2GetIntegerStatus,
        fmi2GetBooleanStatus: ffi::fmi2GetBooleanStatus,
        fmi2GetStringStatus: ffi::fmi2GetStringStatus,
    };
    let version = unsafe { CStr::from_ptr((f.fmi2GetVersion)()) };
    assert_eq!(version.to_str(), Ok("2.0"));
}

#[test]
fn the_enumerations_have_one_numbering() {
    use exported as e;
    use imported as i;
    let status = [
        e::fmi2OK,
        e::fmi2Warning,
        e::fmi2Discard,
        e::fmi2Error,
        e::fmi2Fatal,
    ];
    let status_i = [
        i::fmi2OK,
        i::fmi2Warning,
        i::fmi2Discard,
        i::fmi2Error,
        i::fmi2Fatal,
    ];
    assert_eq!((status, e::fmi2Pending), (status_i, i::fmi2Pending));
    assert_eq!(
        [
            e::fmi2ModelExchange,
            e::fmi2CoSimulation,
            e::fmi2True,
            e::fmi2False
        ],
        [
            i::fmi2ModelExchange,
            i::fmi2CoSimulation,
            i::fmi2True,
            i::fmi2False
        ]
    );
    assert_eq!(
        [
            e::fmi2DoStepStatus,
            e::fmi2PendingStatus,
            e::fmi2LastSuccessfulTime,
            e::fmi2Terminated
        ],
        [
            i::fmi2DoStepStatus,
            i::fmi2PendingStatus,
            i::fmi2LastSuccessfulTime,
            i::fmi2Terminated
        ]
    );
}
