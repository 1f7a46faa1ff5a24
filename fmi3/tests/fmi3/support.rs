//! An FMI 3.0 instance driven through the exported functions, with the
//! messages its logger got.

use sma_actuator_fmi3::ffi::*;
use sma_actuator_fmi3::types::*;
use sma_actuator_fmi3::INSTANTIATION_TOKEN;
use std::collections::BTreeMap;
use std::ffi::{CStr, CString};
use std::ptr;
use std::sync::Mutex;

/// Log lines (status, message) by instance name; the tests run in
/// parallel, so each names its instances.
static LOG: Mutex<BTreeMap<String, Vec<(fmi3Status, String)>>> = Mutex::new(BTreeMap::new());

/// The logger: the environment is the instance's name (a leaked CString).
pub unsafe extern "C" fn record(
    environment: fmi3InstanceEnvironment,
    status: fmi3Status,
    _category: fmi3String,
    message: fmi3String,
) {
    let text = |p: *const libc::c_char| CStr::from_ptr(p).to_string_lossy().into_owned();
    let name = text(environment.cast());
    let line = (status, text(message));
    LOG.lock().unwrap().entry(name).or_default().push(line);
}

/// The messages logged for the instance `name`.
pub fn messages(name: &str) -> Vec<(fmi3Status, String)> {
    LOG.lock().unwrap().get(name).cloned().unwrap_or_default()
}

/// The names handed out as environments (kept, so valgrind sees no leak).
static NAMES: Mutex<Vec<CString>> = Mutex::new(Vec::new());

/// The environment pointer that names `name` in the log.
pub fn environment(name: &str) -> fmi3InstanceEnvironment {
    let name = CString::new(name).unwrap();
    // The CString's heap buffer does not move when the CString does.
    let pointer = name.as_ptr().cast_mut().cast();
    NAMES.lock().unwrap().push(name);
    pointer
}

/// What fmi3DoStep returned.
#[derive(Debug, PartialEq)]
pub struct Step {
    pub status: fmi3Status,
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// A live instance, freed when dropped.
pub struct Fmu {
    pub handle: fmi3Instance,
    pub name: String,
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi3FreeInstance(self.handle) };
    }
}

impl Fmu {
    /// A Co-Simulation instance (no event mode, no early return).
    pub fn co_simulation(name: &str) -> Fmu {
        Self::co_simulation_handling(name, false, false)
    }

    /// A Co-Simulation instance; `early_return`: earlyReturnAllowed.
    pub fn co_simulation_with(name: &str, early_return: bool) -> Fmu {
        Self::co_simulation_handling(name, early_return, false)
    }

    /// A Co-Simulation instance with earlyReturnAllowed = `early_return`
    /// and eventModeUsed = `events`.
    pub fn co_simulation_handling(name: &str, early_return: bool, events: bool) -> Fmu {
        let (n, token) = (
            CString::new(name).unwrap(),
            CString::new(INSTANTIATION_TOKEN).unwrap(),
        );
        let handle = unsafe {
            fmi3InstantiateCoSimulation(
                n.as_ptr(),
                token.as_ptr(),
                ptr::null(),
                fmi3False,
                fmi3True,
                u8::from(events),
                u8::from(early_return),
                ptr::null(),
                0,
                environment(name),
                Some(record),
                None,
            )
        };
        assert!(!handle.is_null(), "{:?}", messages(name));
        Fmu {
            handle,
            name: name.into(),
        }
    }

    /// A Model Exchange instance.
    pub fn model_exchange(name: &str) -> Fmu {
        let (n, token) = (
            CString::new(name).unwrap(),
            CString::new(INSTANTIATION_TOKEN).unwrap(),
        );
        let handle = unsafe {
            fmi3InstantiateModelExchange(
                n.as_ptr(),
                token.as_ptr(),
                ptr::null(),
                fmi3False,
                fmi3True,
                environment(name),
                Some(record),
            )
        };
        assert!(!handle.is_null(), "{:?}", messages(name));
        Fmu {
            handle,
            name: name.into(),
        }
    }

    pub fn enter_initialization(&self) -> fmi3Status {
        unsafe { fmi3EnterInitializationMode(self.handle, fmi3False, 0.0, 0.0, fmi3False, 0.0) }
    }

    pub fn exit_initialization(&self) -> fmi3Status {
        unsafe { fmi3ExitInitializationMode(self.handle) }
    }

    /// Initialized: Step Mode (CS) or Event Mode (ME).
    pub fn initialized(self) -> Fmu {
        assert_eq!(self.enter_initialization(), fmi3OK);
        assert_eq!(self.exit_initialization(), fmi3OK);
        self
    }

    pub fn set(&self, vr: u32, value: f64) -> fmi3Status {
        unsafe { fmi3SetFloat64(self.handle, &vr, 1, &value, 1) }
    }

    pub fn get(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi3Status> {
        let mut out = vec![0.0; vrs.len()];
        let s = unsafe {
            fmi3GetFloat64(
                self.handle,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        if s == fmi3OK {
            Ok(out)
        } else {
            Err(s)
        }
    }

    /// fmi3DoStep; (status, earlyReturn, lastSuccessfulTime).
    pub fn step(&self, t: f64, h: f64) -> (fmi3Status, bool, f64) {
        let s = self.step_full(t, h);
        (s.status, s.early_return, s.last_successful_time)
    }

    /// fmi3DoStep with all its out arguments.
    pub fn step_full(&self, t: f64, h: f64) -> Step {
        let (mut event, mut terminate, mut early, mut last) = (0, 0, 0, f64::NAN);
        let status = unsafe {
            fmi3DoStep(
                self.handle,
                t,
                h,
                fmi3False,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        Step {
            status,
            event_handling_needed: event != 0,
            terminate_simulation: terminate != 0,
            early_return: early != 0,
            last_successful_time: last,
        }
    }

    pub fn set_int(&self, vr: u32, value: i32) -> fmi3Status {
        unsafe { fmi3SetInt32(self.handle, &vr, 1, &value, 1) }
    }

    /// The last message logged, if any.
    pub fn last_message(&self) -> Option<(fmi3Status, String)> {
        messages(&self.name).pop()
    }
}
