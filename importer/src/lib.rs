//! A small safe FMI 2.0 importer over `libloading`: loads an FMU binary
//! (`.so`), resolves all 34 Co-Simulation functions and the 10 of Model
//! Exchange (if the binary has them), and drives instances as an importer
//! would, collecting the FMU's log messages for inspection. Used by
//! the `sma-actuator` CLI (`simulate --fmu`) and the FMU's integration
//! tests; it knows nothing of the FMU it loads (its C types are its own,
//! [`types`]).
//!
//! The logger callback. FMI's logger is variadic (printf-like), and stable
//! Rust cannot define variadic functions, so the callback is defined with
//! the five fixed parameters and passed as the variadic type. This is sound
//! for a caller that passes no variadic arguments on the x86_64 System V and
//! AArch64 (Linux) calling conventions, where the fixed arguments travel in
//! the same registers either way. The sma-actuator FMU formats its messages
//! itself and never passes any; for other FMUs the `%` directives stay
//! unexpanded.

// The C names of the FMI headers (fmi2OK, ...) are kept.
#![allow(non_upper_case_globals)]

pub mod types;

pub use model_exchange::{EventInfo, MeEvent, MeFailure, MeRun, ModelExchangeFunctions, Rk4};

use libc::{c_char, c_void, size_t};
use libloading::Library;
use std::ffi::{CStr, CString};
use std::path::Path;
use std::ptr;
use std::sync::{Arc, Mutex};
use types::*;

/// A status returned by the FMU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
    /// A value outside the enumeration.
    Other(i32),
}

impl From<fmi2Status> for Status {
    fn from(s: fmi2Status) -> Self {
        match s {
            fmi2OK => Status::Ok,
            fmi2Warning => Status::Warning,
            fmi2Discard => Status::Discard,
            fmi2Error => Status::Error,
            fmi2Fatal => Status::Fatal,
            fmi2Pending => Status::Pending,
            other => Status::Other(other),
        }
    }
}

/// A query's value, or the (non-OK) status that kept it from being read.
pub type Answer<T> = Result<T, Status>;

fn answer<T>(status: fmi2Status, value: impl FnOnce() -> T) -> Answer<T> {
    match Status::from(status) {
        Status::Ok | Status::Warning => Ok(value()),
        other => Err(other),
    }
}

macro_rules! functions {
    ($(#[$doc:meta])* $table:ident { $($name:ident: fn($($arg:ty),*) $(-> $ret:ty)?;)* }) => {
        $(#[$doc])*
        #[allow(non_snake_case)]
        pub struct $table {
            $(pub $name: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        impl $table {
            /// The C names of the functions, in the table's order.
            pub const NAMES: &'static [&'static str] = &[$(stringify!($name)),*];

            /// Resolves every function; a missing one is an error naming it.
            pub(crate) unsafe fn resolve(lib: &Library) -> Result<Self, libloading::Error> {
                Ok(Self {
                    $($name: *lib.get(concat!(stringify!($name), "\0").as_bytes())?,)*
                })
            }
        }
    };
}

type Vr = fmi2ValueReference;

// After `functions!`, which it uses.
mod model_exchange;

functions! {
    /// The FMI 2.0 functions of a loaded binary (the common and the
    /// Co-Simulation ones), as raw pointers (for calls the safe wrappers do
    /// not cover, e.g. with NULL arguments).
    Functions {
    fmi2GetTypesPlatform: fn() -> *const c_char;
    fmi2GetVersion: fn() -> *const c_char;
    fmi2SetDebugLogging: fn(fmi2Component, fmi2Boolean, size_t, *const fmi2String) -> fmi2Status;
    fmi2Instantiate: fn(fmi2String, fmi2Type, fmi2String, fmi2String,
        *const fmi2CallbackFunctions, fmi2Boolean, fmi2Boolean) -> fmi2Component;
    fmi2FreeInstance: fn(fmi2Component);
    fmi2SetupExperiment: fn(fmi2Component, fmi2Boolean, f64, f64, fmi2Boolean, f64) -> fmi2Status;
    fmi2EnterInitializationMode: fn(fmi2Component) -> fmi2Status;
    fmi2ExitInitializationMode: fn(fmi2Component) -> fmi2Status;
    fmi2Terminate: fn(fmi2Component) -> fmi2Status;
    fmi2Reset: fn(fmi2Component) -> fmi2Status;
    fmi2GetReal: fn(fmi2Component, *const Vr, size_t, *mut f64) -> fmi2Status;
    fmi2GetInteger: fn(fmi2Component, *const Vr, size_t, *mut fmi2Integer) -> fmi2Status;
    fmi2GetBoolean: fn(fmi2Component, *const Vr, size_t, *mut fmi2Boolean) -> fmi2Status;
    fmi2GetString: fn(fmi2Component, *const Vr, size_t, *mut fmi2String) -> fmi2Status;
    fmi2SetReal: fn(fmi2Component, *const Vr, size_t, *const f64) -> fmi2Status;
    fmi2SetInteger: fn(fmi2Component, *const Vr, size_t, *const fmi2Integer) -> fmi2Status;
    fmi2SetBoolean: fn(fmi2Component, *const Vr, size_t, *const fmi2Boolean) -> fmi2Status;
    fmi2SetString: fn(fmi2Component, *const Vr, size_t, *const fmi2String) -> fmi2Status;
    fmi2GetFMUstate: fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    fmi2SetFMUstate: fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
    fmi2FreeFMUstate: fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    fmi2SerializedFMUstateSize: fn(fmi2Component, fmi2FMUstate, *mut size_t) -> fmi2Status;
    fmi2SerializeFMUstate: fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, size_t) -> fmi2Status;
    fmi2DeSerializeFMUstate: fn(fmi2Component, *const fmi2Byte, size_t, *mut fmi2FMUstate) -> fmi2Status;
    fmi2GetDirectionalDerivative: fn(fmi2Component, *const Vr, size_t, *const Vr, size_t,
        *const f64, *mut f64) -> fmi2Status;
    fmi2SetRealInputDerivatives: fn(fmi2Component, *const Vr, size_t, *const fmi2Integer,
        *const f64) -> fmi2Status;
    fmi2GetRealOutputDerivatives: fn(fmi2Component, *const Vr, size_t, *const fmi2Integer,
        *mut f64) -> fmi2Status;
    fmi2DoStep: fn(fmi2Component, f64, f64, fmi2Boolean) -> fmi2Status;
    fmi2CancelStep: fn(fmi2Component) -> fmi2Status;
    fmi2GetStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status;
    fmi2GetRealStatus: fn(fmi2Component, fmi2StatusKind, *mut f64) -> fmi2Status;
    fmi2GetIntegerStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status;
    fmi2GetBooleanStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status;
    fmi2GetStringStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status;
    }
}

/// One message the FMU sent to the logger.
#[derive(Clone, Debug, PartialEq)]
pub struct LogMessage {
    pub instance_name: String,
    pub status: Status,
    pub category: String,
    /// As received: `%` and `#` escaped as `%%` and `##`.
    pub raw: String,
}

impl LogMessage {
    /// The message as a printf-like logger would print it.
    pub fn text(&self) -> String {
        self.raw.replace("%%", "%").replace("##", "#")
    }
}

/// Where the logger callback puts messages (the componentEnvironment).
#[derive(Default)]
struct LogSink {
    messages: Mutex<Vec<LogMessage>>,
}

unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

/// The logger callback: five fixed parameters (see the module doc).
unsafe extern "C" fn collect(
    env: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    let Some(sink) = env.cast::<LogSink>().as_ref() else {
        return;
    };
    let m = LogMessage {
        instance_name: text(instance_name),
        status: status.into(),
        category: text(category),
        raw: text(message),
    };
    if let Ok(mut all) = sink.messages.lock() {
        all.push(m);
    }
}

/// A logger callback with FMI's five fixed parameters, none variadic.
pub type FixedLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);

/// `logger` as FMI's variadic `fmi2CallbackLogger`, sound for an FMU that
/// passes no variadic arguments (see the crate doc). The one such cast of
/// the workspace: the FMU's own tests and benches, whose callback structs
/// are of the FMU's declaration of the C types, use it too (a function
/// pointer type is structural: their `fmi2CallbackLogger` is this one; were
/// the two declarations to part, those uses would stop compiling).
pub fn variadic_logger(logger: FixedLogger) -> fmi2CallbackLogger {
    type Variadic = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    );
    // SAFETY: see the module doc: same fixed arguments, none variadic.
    Some(unsafe { std::mem::transmute::<FixedLogger, Variadic>(logger) })
}

/// A loaded FMU binary.
pub struct Fmu {
    functions: Functions,
    /// The Model Exchange functions, if the binary has them all.
    me: Option<ModelExchangeFunctions>,
    _library: Library,
}

/// How to call fmi2Instantiate; `None` strings are passed as NULL.
#[derive(Clone, Debug)]
pub struct Options<'a> {
    pub name: Option<&'a str>,
    pub fmu_type: fmi2Type,
    pub guid: Option<&'a str>,
    pub resource_location: Option<&'a str>,
    /// Pass a callback struct at all (else NULL).
    pub callbacks: bool,
    /// Put the logger into it (else a NULL logger).
    pub logger: bool,
    pub visible: bool,
    pub logging_on: bool,
}

impl<'a> Options<'a> {
    /// A Model Exchange instance with a logger, debug logging off.
    pub fn model_exchange(name: &'a str, guid: &'a str) -> Self {
        Self {
            fmu_type: fmi2ModelExchange,
            ..Self::co_simulation(name, guid)
        }
    }

    /// A Co-Simulation instance with a logger, debug logging off.
    pub fn co_simulation(name: &'a str, guid: &'a str) -> Self {
        Self {
            name: Some(name),
            fmu_type: fmi2CoSimulation,
            guid: Some(guid),
            resource_location: Some("file:///tmp"),
            callbacks: true,
            logger: true,
            visible: false,
            logging_on: false,
        }
    }
}

fn c_string(s: Option<&str>) -> Option<CString> {
    s.map(|s| CString::new(s).expect("no NUL inside FMI strings"))
}

fn c_ptr(s: &Option<CString>) -> *const c_char {
    s.as_ref().map_or(ptr::null(), |s| s.as_ptr())
}

impl Fmu {
    /// Loads the binary at `path` and resolves all 34 functions of
    /// Co-Simulation and, if present, the 10 of Model Exchange.
    ///
    /// Loading runs the library's initialisers: `path` must be an FMI 2.0
    /// binary that is trusted like any other code.
    pub fn load(path: &Path) -> Result<Self, libloading::Error> {
        // SAFETY: the caller vouches for the library (see above).
        unsafe {
            let library = Library::new(path)?;
            let functions = Functions::resolve(&library)?;
            let me = ModelExchangeFunctions::resolve(&library).ok();
            Ok(Self {
                functions,
                me,
                _library: library,
            })
        }
    }

    /// Unloads the binary (dlclose, FreeLibrary), as an importer that
    /// loads it again for the next instance does; the loader's error if it
    /// refused. Whether the library really leaves the process is the
    /// loader's (and the binary's) choice.
    pub fn close(self) -> Result<(), libloading::Error> {
        self._library.close()
    }

    /// The raw functions.
    pub fn raw(&self) -> &Functions {
        &self.functions
    }

    /// fmi2GetVersion.
    pub fn version(&self) -> String {
        unsafe { text((self.functions.fmi2GetVersion)()) }
    }

    /// fmi2GetTypesPlatform.
    pub fn types_platform(&self) -> String {
        unsafe { text((self.functions.fmi2GetTypesPlatform)()) }
    }

    /// A Co-Simulation instance with debug logging off.
    pub fn instantiate(&self, name: &str, guid: &str) -> Result<Instance<'_>, Vec<LogMessage>> {
        self.instantiate_with(&Options::co_simulation(name, guid))
    }

    /// fmi2Instantiate as `options` say; on NULL, the messages logged.
    pub fn instantiate_with(&self, options: &Options) -> Result<Instance<'_>, Vec<LogMessage>> {
        let sink = Arc::new(LogSink::default());
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: if options.logger {
                variadic_logger(collect)
            } else {
                None
            },
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: Arc::as_ptr(&sink) as *mut c_void,
        });
        let (name, guid) = (c_string(options.name), c_string(options.guid));
        let resources = c_string(options.resource_location);
        let functions: *const fmi2CallbackFunctions = if options.callbacks {
            &*callbacks
        } else {
            ptr::null()
        };
        let component = unsafe {
            (self.functions.fmi2Instantiate)(
                c_ptr(&name),
                options.fmu_type,
                c_ptr(&guid),
                c_ptr(&resources),
                functions,
                options.visible.into(),
                options.logging_on.into(),
            )
        };
        if component.is_null() {
            return Err(sink.messages.lock().map(|m| m.clone()).unwrap_or_default());
        }
        Ok(Instance {
            fmu: self,
            component,
            sink,
            _callbacks: callbacks,
        })
    }
}

/// A saved FMU state; give it back to [`Instance::free_fmu_state`] (it is
/// not freed on drop: only the instance can free it).
#[derive(Debug)]
pub struct FmuState {
    ptr: fmi2FMUstate,
}

impl FmuState {
    /// The raw pointer, for raw calls.
    pub fn as_ptr(&self) -> fmi2FMUstate {
        self.ptr
    }
}

/// One FMU instance; fmi2FreeInstance on drop.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    component: fmi2Component,
    sink: Arc<LogSink>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

/// Value-list calls: `$f(component, vr, n, values)`.
macro_rules! call {
    ($self:ident, $f:ident, $($arg:expr),*) => {
        unsafe { ($self.fmu.functions.$f)($self.component, $($arg),*) }
    };
}

impl Instance<'_> {
    /// The raw component, for raw calls.
    pub fn component(&self) -> fmi2Component {
        self.component
    }

    /// The raw functions of the FMU.
    pub fn raw(&self) -> &Functions {
        &self.fmu.functions
    }

    /// Every message logged so far.
    pub fn messages(&self) -> Vec<LogMessage> {
        self.sink
            .messages
            .lock()
            .map(|m| m.clone())
            .unwrap_or_default()
    }

    /// Every message logged so far, emptying the list.
    pub fn take_messages(&self) -> Vec<LogMessage> {
        self.sink
            .messages
            .lock()
            .map(|mut m| std::mem::take(&mut *m))
            .unwrap_or_default()
    }

    /// The text of the last message, if any.
    pub fn last_message(&self) -> Option<String> {
        self.messages().last().map(LogMessage::text)
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).expect("no NUL"))
            .collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        call!(
            self,
            fmi2SetDebugLogging,
            on.into(),
            ptrs.len(),
            ptrs.as_ptr()
        )
        .into()
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        let (tol_on, tol) = (tolerance.is_some().into(), tolerance.unwrap_or(0.0));
        let (stop_on, stop) = (stop.is_some().into(), stop.unwrap_or(0.0));
        call!(self, fmi2SetupExperiment, tol_on, tol, start, stop_on, stop).into()
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Status {
        unsafe { (self.fmu.functions.fmi2EnterInitializationMode)(self.component) }.into()
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> Status {
        unsafe { (self.fmu.functions.fmi2ExitInitializationMode)(self.component) }.into()
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Status {
        unsafe { (self.fmu.functions.fmi2Terminate)(self.component) }.into()
    }

    /// fmi2Reset.
    pub fn reset(&mut self) -> Status {
        unsafe { (self.fmu.functions.fmi2Reset)(self.component) }.into()
    }

    /// fmi2GetReal.
    pub fn get_real(&self, vrs: &[Vr]) -> Answer<Vec<f64>> {
        let mut v = vec![0.0; vrs.len()];
        answer(
            call!(self, fmi2GetReal, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()),
            || v,
        )
    }

    /// fmi2GetInteger.
    pub fn get_integer(&self, vrs: &[Vr]) -> Answer<Vec<i32>> {
        let mut v = vec![0; vrs.len()];
        answer(
            call!(
                self,
                fmi2GetInteger,
                vrs.as_ptr(),
                vrs.len(),
                v.as_mut_ptr()
            ),
            || v,
        )
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&self, vrs: &[Vr]) -> Answer<Vec<bool>> {
        let mut v = vec![0; vrs.len()];
        let s = call!(
            self,
            fmi2GetBoolean,
            vrs.as_ptr(),
            vrs.len(),
            v.as_mut_ptr()
        );
        answer(s, || v.iter().map(|&b| b != fmi2False).collect())
    }

    /// fmi2GetString.
    pub fn get_string(&self, vrs: &[Vr]) -> Answer<Vec<String>> {
        let mut v: Vec<fmi2String> = vec![ptr::null(); vrs.len()];
        let s = call!(self, fmi2GetString, vrs.as_ptr(), vrs.len(), v.as_mut_ptr());
        answer(s, || v.iter().map(|&p| unsafe { text(p) }).collect())
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[Vr], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per reference");
        call!(self, fmi2SetReal, vrs.as_ptr(), vrs.len(), values.as_ptr()).into()
    }

    /// fmi2SetInteger.
    pub fn set_integer(&mut self, vrs: &[Vr], values: &[i32]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per reference");
        call!(
            self,
            fmi2SetInteger,
            vrs.as_ptr(),
            vrs.len(),
            values.as_ptr()
        )
        .into()
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[Vr], values: &[bool]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per reference");
        let v: Vec<fmi2Boolean> = values.iter().map(|&b| b.into()).collect();
        call!(self, fmi2SetBoolean, vrs.as_ptr(), vrs.len(), v.as_ptr()).into()
    }

    /// fmi2SetString.
    pub fn set_string(&mut self, vrs: &[Vr], values: &[&str]) -> Status {
        assert_eq!(vrs.len(), values.len(), "one value per reference");
        let owned: Vec<CString> = values
            .iter()
            .map(|s| CString::new(*s).expect("no NUL"))
            .collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        call!(self, fmi2SetString, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()).into()
    }

    /// fmi2GetFMUstate (a new state).
    pub fn get_fmu_state(&mut self) -> Answer<FmuState> {
        let mut state: fmi2FMUstate = ptr::null_mut();
        answer(call!(self, fmi2GetFMUstate, &mut state), || FmuState {
            ptr: state,
        })
    }

    /// fmi2GetFMUstate into an existing state (overwritten in place).
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> Status {
        call!(self, fmi2GetFMUstate, &mut state.ptr).into()
    }

    /// fmi2SetFMUstate.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Status {
        call!(self, fmi2SetFMUstate, state.ptr).into()
    }

    /// fmi2FreeFMUstate.
    pub fn free_fmu_state(&mut self, mut state: FmuState) -> Status {
        call!(self, fmi2FreeFMUstate, &mut state.ptr).into()
    }

    /// fmi2SerializedFMUstateSize then fmi2SerializeFMUstate.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Answer<Vec<u8>> {
        let mut size: size_t = 0;
        answer(
            call!(self, fmi2SerializedFMUstateSize, state.ptr, &mut size),
            || (),
        )?;
        let mut bytes = vec![0u8; size];
        let s = call!(
            self,
            fmi2SerializeFMUstate,
            state.ptr,
            bytes.as_mut_ptr().cast(),
            size
        );
        answer(s, || bytes)
    }

    /// fmi2DeSerializeFMUstate (a new state).
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Answer<FmuState> {
        let mut state: fmi2FMUstate = ptr::null_mut();
        let s = call!(
            self,
            fmi2DeSerializeFMUstate,
            bytes.as_ptr().cast(),
            bytes.len(),
            &mut state
        );
        answer(s, || FmuState { ptr: state })
    }

    /// fmi2GetDirectionalDerivative.
    pub fn directional_derivative(
        &self,
        unknowns: &[Vr],
        knowns: &[Vr],
        dv: &[f64],
    ) -> Answer<Vec<f64>> {
        assert_eq!(knowns.len(), dv.len(), "one seed per known");
        let mut out = vec![0.0; unknowns.len()];
        let (u, k) = (unknowns.as_ptr(), knowns.as_ptr());
        let s = call!(
            self,
            fmi2GetDirectionalDerivative,
            u,
            unknowns.len(),
            k,
            knowns.len(),
            dv.as_ptr(),
            out.as_mut_ptr()
        );
        answer(s, || out)
    }

    /// fmi2SetRealInputDerivatives.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[Vr],
        orders: &[i32],
        values: &[f64],
    ) -> Status {
        assert!(
            vrs.len() == orders.len() && vrs.len() == values.len(),
            "one order and value per reference"
        );
        call!(
            self,
            fmi2SetRealInputDerivatives,
            vrs.as_ptr(),
            vrs.len(),
            orders.as_ptr(),
            values.as_ptr()
        )
        .into()
    }

    /// fmi2GetRealOutputDerivatives.
    pub fn get_real_output_derivatives(&self, vrs: &[Vr], orders: &[i32]) -> Answer<Vec<f64>> {
        assert_eq!(vrs.len(), orders.len(), "one order per reference");
        let mut v = vec![0.0; vrs.len()];
        let s = call!(
            self,
            fmi2GetRealOutputDerivatives,
            vrs.as_ptr(),
            vrs.len(),
            orders.as_ptr(),
            v.as_mut_ptr()
        );
        answer(s, || v)
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> Status {
        call!(self, fmi2DoStep, t, h, no_set_prior.into()).into()
    }

    /// fmi2CancelStep.
    pub fn cancel_step(&mut self) -> Status {
        unsafe { (self.fmu.functions.fmi2CancelStep)(self.component) }.into()
    }

    /// fmi2GetStatus.
    pub fn get_status(&self, kind: fmi2StatusKind) -> Answer<Status> {
        let mut v = fmi2OK;
        answer(call!(self, fmi2GetStatus, kind, &mut v), || v.into())
    }

    /// fmi2GetRealStatus.
    pub fn get_real_status(&self, kind: fmi2StatusKind) -> Answer<f64> {
        let mut v = 0.0;
        answer(call!(self, fmi2GetRealStatus, kind, &mut v), || v)
    }

    /// fmi2GetIntegerStatus.
    pub fn get_integer_status(&self, kind: fmi2StatusKind) -> Answer<i32> {
        let mut v = 0;
        answer(call!(self, fmi2GetIntegerStatus, kind, &mut v), || v)
    }

    /// fmi2GetBooleanStatus.
    pub fn get_boolean_status(&self, kind: fmi2StatusKind) -> Answer<bool> {
        let mut v = fmi2False;
        answer(call!(self, fmi2GetBooleanStatus, kind, &mut v), || {
            v != fmi2False
        })
    }

    /// fmi2GetStringStatus.
    pub fn get_string_status(&self, kind: fmi2StatusKind) -> Answer<String> {
        let mut v: fmi2String = ptr::null();
        answer(call!(self, fmi2GetStringStatus, kind, &mut v), || unsafe {
            text(v)
        })
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        unsafe { (self.fmu.functions.fmi2FreeInstance)(self.component) }
    }
}
