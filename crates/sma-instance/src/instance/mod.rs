//! One FMU instance: the state machine around the model part, the logger,
//! and the operations behind the FMI functions (one method per function;
//! the C glue in `ffi` checks pointers and calls them through [`Instance::run`]).
//!
//! Rules that hold for every call:
//! - a call the state machine does not allow in the current state returns
//!   fmi2Error with a log line naming the function and the state;
//! - a call returning fmi2Error puts the instance in the Error state, as the
//!   standard says ("the simulation cannot be continued"): from there
//!   fmi2Reset, fmi2SetFMUstate (to a state saved earlier) or
//!   fmi2FreeInstance; operations check all their arguments before changing
//!   anything, so a rejected call has had no effect;
//! - fmi2Discard from fmi2DoStep puts it in StepFailed; fmi2Fatal (a panic) in Fatal;
//! - an operation that succeeded but saw something outside the model's
//!   validity (see [`Instance::warn`]) returns fmi2Warning with a message in
//!   logStatusWarning; its effect stands and the state does not change.

mod cosim;
mod model_exchange;

use super::fmu_state;
use super::logger::Sink;
use super::logger::{Category, Logger};
use super::machine::{mode_names, Flavour, Function, Interface, Mode};
use super::outcome::{Failure, Outcome};
use super::registry::{try_lock, Registry};
use super::simulation::{Handles, Simulation};
use super::small::Small;
use super::types::*;
use super::variables::Var;
use std::ffi::CStr;
use std::sync::atomic::{AtomicU64, Ordering};

/// The live instances: an `fmi2Component` (`fmi3Instance`) is a handle of this registry
/// (see [`super::registry`]), never an address the FMU dereferences.
static INSTANCES: Registry<Instance> = Registry::new(0x5AC7);

/// The next instance id (the owner of the FMU states an instance allocates).
static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// An FMU instance (what an `fmi2Component` or `fmi3Instance` stands for).
pub struct Instance {
    /// The version's token, FMU state magic and wording.
    flavour: &'static Flavour,
    /// False once fmi2FreeInstance has run (a call that found the instance
    /// before it was unregistered then does nothing).
    live: bool,
    /// Owner id of the FMU states this instance allocated.
    id: u64,
    logger: Logger,
    resource_location: String,
    sim: Simulation,
    /// What the importer handles (FMI 3.0 Co-Simulation: early returns,
    /// events); nothing for 2.0.
    handles: Handles,
    /// Warnings of the running call, turned into fmi2Warning by [`Instance::run`].
    warnings: Vec<String>,
}

/// The arguments of an instantiation (fmi2Instantiate,
/// fmi3InstantiateCoSimulation, fmi3InstantiateModelExchange), pointers
/// already checked.
pub struct Request<'a> {
    pub flavour: &'static Flavour,
    pub name: Option<&'a CStr>,
    /// The interface asked for, or why the request names none this FMU has.
    pub interface: Result<Interface, String>,
    /// The GUID (2.0) or instantiationToken (3.0) the importer passed.
    pub token: Option<&'a CStr>,
    pub resource_location: Option<&'a CStr>,
    /// The importer's logger (`None`: it passed none) and its environment.
    pub sink: Option<Sink>,
    pub environment: *mut libc::c_void,
    pub logging_on: bool,
    /// FMI 3.0 `earlyReturnAllowed` and `eventModeUsed` (neither for 2.0).
    pub handles: Handles,
}

impl Instance {
    /// fmi2Instantiate (fmi3Instantiate...): `None` (after logging why,
    /// where there is a logger) for a missing logger, an empty name, a
    /// token that is not ours, or an interface this FMU does not have.
    pub fn instantiate(r: &Request) -> Option<Instance> {
        let name = r
            .name
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let wording = r.flavour.wording;
        let logger = Logger::new(r.sink?, r.environment, &name, r.logging_on, wording);
        let interface = match check_request(r, &name) {
            Ok(interface) => interface,
            Err(why) => {
                let message = format!("fmi2Instantiate: {why}");
                logger.log(ERROR, Category::StatusError, &message);
                return None;
            }
        };
        let resource_location = r
            .resource_location
            .map(|s| s.to_string_lossy().into_owned());
        let instance = Instance {
            flavour: r.flavour,
            live: true,
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            logger,
            resource_location: resource_location.unwrap_or_default(),
            sim: Simulation::start_as(interface),
            handles: r.handles,
            warnings: Vec::new(),
        };
        instance.event(&format!("fmi2Instantiate: instance `{name}` created"));
        Some(instance)
    }

    /// Registers the instance: its handle is the importer's `fmi2Component`.
    pub fn register(self) -> Handle {
        INSTANCES.insert(self, 0)
    }

    /// Runs `f` on the live instance behind the component `c`; `None` for
    /// NULL, a foreign or freed component, or an instance a call is still
    /// running on (re-entered from the logger, or another thread: the
    /// standard forbids both). The one place a component is resolved.
    pub fn with_live<R>(c: Handle, f: impl FnOnce(&mut Instance) -> R) -> Option<R> {
        let shared = INSTANCES.get(c)?;
        let mut instance = try_lock(&shared)?;
        instance.live.then(|| f(&mut instance))
    }

    /// fmi2FreeInstance: unregisters and frees a live instance (in any
    /// state); anything else is left alone.
    pub fn free(c: Handle) {
        let retired = Self::with_live(c, Instance::retire);
        if retired.is_some() {
            INSTANCES.remove(c);
        }
    }

    /// Marks the instance dead before it is freed and frees the FMU states
    /// it allocated that are still held (FMI 2.0: fmi2FreeInstance "frees
    /// all the allocated memory ... allocated by the functions of the FMU
    /// interface").
    fn retire(&mut self) {
        let freed = fmu_state::free_all(self.id);
        if freed > 0 {
            self.event(&format!(
                "fmi2FreeInstance: freed {freed} FMU state(s) not freed by fmi2FreeFMUstate"
            ));
        }
        self.event("fmi2FreeInstance: instance freed");
        self.live = false;
    }

    /// The instance name given to fmi2Instantiate.
    pub fn name(&self) -> &str {
        self.logger.instance_name()
    }

    /// The resource location given to fmi2Instantiate (unused by the model).
    pub fn resource_location(&self) -> &str {
        &self.resource_location
    }

    /// The current state of the state machine.
    pub fn mode(&self) -> Mode {
        self.sim.mode
    }

    /// The interface the instance was instantiated for.
    pub fn interface(&self) -> Interface {
        if self.sim.is_model_exchange() {
            Interface::ModelExchange
        } else {
            Interface::CoSimulation
        }
    }

    /// Runs `op` as `call`: checks the state, logs a failure and moves the
    /// state machine as the failure requires. Returns the call's status.
    pub fn run<C: Function, F>(&mut self, call: C, op: F) -> Status
    where
        F: FnOnce(&mut Instance) -> Outcome,
    {
        let mode = self.sim.mode;
        self.warnings.clear();
        let interface = self.interface();
        let result = if call.interface().is_some_and(|k| k != interface) {
            Err(Failure::error(format!(
                "not a function of {interface:?}: this instance was instantiated for {interface:?}"
            )))
        } else if call.allowed_in(mode) {
            op(self)
        } else {
            Err(Failure::error(format!(
                "not allowed in state {} (allowed in: {})",
                C::state_name(mode),
                mode_names::<C>(call.allowed())
            )))
        };
        let warnings = std::mem::take(&mut self.warnings);
        match result {
            Ok(()) if warnings.is_empty() => OK,
            Ok(()) => {
                let message = format!("{}: {}", call.name(), warnings.join("; "));
                self.logger.log(WARNING, Category::StatusWarning, &message);
                WARNING
            }
            Err(f) => {
                self.fail(call, &f);
                f.status
            }
        }
    }

    /// Makes the running call return fmi2Warning with `message` (if it
    /// succeeds otherwise).
    fn warn(&mut self, message: Option<String>) {
        self.warnings.extend(message);
    }

    fn fail<C: Function>(&mut self, call: C, f: &Failure) {
        let category = Category::of_status(f.status);
        self.logger.log(
            f.status,
            category,
            &format!("{}: {}", call.name(), f.message),
        );
        let mode = &mut self.sim.mode;
        match (f.status, call.after_discard()) {
            (FATAL, _) => *mode = Mode::Fatal,
            (ERROR, _) if *mode != Mode::Fatal => *mode = Mode::Error,
            (DISCARD, Some(next)) => *mode = next,
            _ => {}
        }
    }

    /// A panic inside `call`: fmi2Fatal, logged.
    pub fn fatal<C: Function>(&mut self, call: C, what: &str) {
        let f = Failure {
            status: FATAL,
            message: format!("internal error (panic): {what}"),
        };
        self.fail(call, &f);
    }

    /// Logs an fmi2OK message in logEvents.
    fn event(&self, message: &str) {
        self.logger.log(OK, Category::Events, message);
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&CStr]) -> Outcome {
        self.logger
            .set_categories(on, categories)
            .map_err(Failure::error)
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Outcome {
        let warning = self.sim.setup(tol, start, stop)?;
        self.warn(warning);
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.sim.mode = Mode::InitializationMode;
        self.event("fmi2EnterInitializationMode: initialization mode");
        Ok(())
    }

    /// fmi2ExitInitializationMode: parameters are validated here; an
    /// invalid one is an error naming it.
    pub fn exit_initialization_mode(&mut self) -> Outcome {
        self.sim.exit_initialization()?;
        let warning = self.sim.voltage_warning();
        self.warn(warning);
        self.sim.mode = match self.interface() {
            Interface::CoSimulation if !self.handles.events => Mode::StepComplete,
            _ => Mode::EventMode,
        };
        self.event(&format!(
            "fmi2ExitInitializationMode: ready at t = {} s",
            self.sim.time
        ));
        Ok(())
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Outcome {
        self.sim.mode = Mode::Terminated;
        self.event("fmi2Terminate: terminated");
        Ok(())
    }

    /// fmi2Reset: every variable back to its start value; the logging
    /// settings and the instance name are kept.
    pub fn reset(&mut self) -> Outcome {
        self.sim = Simulation::start_as(self.interface());
        self.event("fmi2Reset: back to the start values");
        Ok(())
    }

    /// fmi2GetReal.
    pub fn get_real(&self, vrs: &[ValueReference], out: &mut [f64]) -> Outcome {
        let vars = resolve(vrs)?;
        let values = self.sim.get_reals(&vars)?;
        finite(&vars, &values, "")?;
        out.copy_from_slice(&values);
        Ok(())
    }

    /// fmi2GetInteger.
    pub fn get_integer(&self, vrs: &[ValueReference], out: &mut [i32]) -> Outcome {
        let values = self.sim.get_integers(&resolve(vrs)?)?;
        out.copy_from_slice(&values);
        Ok(())
    }

    /// fmi2SetReal, all or nothing: inputs reach the model once, at the end.
    /// fmi2Warning (the values are set) when |voltage| crosses max_voltage
    /// or a load step takes the stress beyond yield_stress.
    pub fn set_real(&mut self, vrs: &[ValueReference], values: &[f64]) -> Outcome {
        let vars = resolve(vrs)?;
        let load_before = self.sim.inputs.load_force;
        self.sim.set_reals(&vars, values)?;
        let voltage = self.sim.voltage_warning();
        self.warn(voltage);
        if self.sim.inputs.load_force != load_before {
            let stress = self.sim.stress_warning();
            self.warn(stress);
        }
        Ok(())
    }

    /// fmi2SetInteger, all or nothing.
    pub fn set_integer(&mut self, vrs: &[ValueReference], values: &[i32]) -> Outcome {
        let vars = resolve(vrs)?;
        let mut next = self.sim.clone();
        for (&var, &value) in vars.iter().zip(values) {
            next.set_integer(var, value)?;
        }
        self.sim = next;
        Ok(())
    }

    /// fmi2Get/SetBoolean and fmi2Get/SetString: this FMU has no such
    /// variables, so only an empty list succeeds.
    pub fn no_variables_of(&self, type_name: &str, vrs: &[ValueReference]) -> Outcome {
        let Some(&vr) = vrs.first() else {
            return Ok(());
        };
        let var = resolve(&[vr])?[0];
        let spec = var.spec();
        Err(Failure::error(format!(
            "`{}` (vr {vr}) is a {}, not a {type_name}: this FMU has no {type_name} variables",
            spec.name, spec.type_name
        )))
    }

    /// fmi2GetFMUstate (`reuse`: NULL or a state to overwrite).
    pub fn get_fmu_state(&self, reuse: Handle) -> Outcome<Handle> {
        fmu_state::store(&self.sim, reuse, self.id)
    }

    /// fmi2SetFMUstate: also restores the state machine's state at saving.
    /// A state of the other interface is refused.
    pub fn set_fmu_state(&mut self, state: Handle) -> Outcome {
        let saved = fmu_state::with(state, |saved| saved.clone())?;
        if saved.is_model_exchange() != self.sim.is_model_exchange() {
            return Err(Failure::error(format!(
                "the FMU state was saved by an instance of the other interface (this one is {:?})",
                self.interface()
            )));
        }
        self.sim = saved;
        Ok(())
    }

    /// fmi2FreeFMUstate: frees `*slot` (any instance's state) and clears it.
    pub fn free_fmu_state(&mut self, slot: &mut Handle) -> Outcome {
        fmu_state::free(*slot)?;
        *slot = std::ptr::null_mut();
        Ok(())
    }

    /// fmi2SerializedFMUstateSize.
    pub fn serialized_size(&self, state: Handle) -> Outcome<usize> {
        fmu_state::with(state, |saved| {
            fmu_state::serialize(saved, self.flavour).len()
        })
    }

    /// fmi2SerializeFMUstate: `out` must have the size
    /// fmi2SerializedFMUstateSize gave.
    pub fn serialize(&self, state: Handle, out: &mut [u8]) -> Outcome {
        let bytes = fmu_state::with(state, |saved| fmu_state::serialize(saved, self.flavour))?;
        if bytes.len() != out.len() {
            return Err(Failure::error(format!(
                "the buffer has {} bytes, the state needs {} (fmi2SerializedFMUstateSize)",
                out.len(),
                bytes.len()
            )));
        }
        out.copy_from_slice(&bytes);
        Ok(())
    }

    /// fmi2DeSerializeFMUstate: the restored model is checked as a whole
    /// (see [`Simulation::check_restored`]): well-formed bytes can still hold
    /// an inconsistent state. `reuse`: NULL or a state to overwrite.
    pub fn deserialize(&self, bytes: &[u8], reuse: Handle) -> Outcome<Handle> {
        let sim = fmu_state::deserialize(bytes, self.flavour)?;
        fmu_state::store(&sim, reuse, self.id)
    }
}

/// The interface asked for, if the request is one this FMU takes.
fn check_request(r: &Request, name: &str) -> Result<Interface, String> {
    if name.is_empty() {
        return Err("the instance name is NULL or empty".into());
    }
    let (token_name, ours) = (r.flavour.token_name, r.flavour.token);
    match r.token.map(CStr::to_bytes) {
        None => return Err(format!("{token_name} is NULL")),
        Some(g) if g != ours.as_bytes() => {
            let g = String::from_utf8_lossy(g);
            return Err(format!(
                "{token_name} {g} is not this FMU's {token_name} {ours}"
            ));
        }
        _ => {}
    }
    r.interface.clone()
}

/// The guard on every value returned with fmi2OK (fmi2GetReal,
/// fmi2GetRealOutputDerivatives, fmi2GetDirectionalDerivative): a NaN or
/// infinite value is an error naming the variable, never a result. `what`
/// says which quantity of the variable it is (e.g. "the derivative of ").
fn finite(vars: &[Var], values: &[f64], what: &str) -> Outcome {
    match vars.iter().zip(values).find(|(_, v)| !v.is_finite()) {
        None => Ok(()),
        Some((var, v)) => Err(Failure::error(format!(
            "{what}`{}` would be {v}: the model gives no finite value here \
             (extreme parameters, inputs or seeds); nothing is returned",
            var.spec().name
        ))),
    }
}

/// The variables of a list of value references; an unknown one is an error.
/// No heap allocation for a few references (see `fmi2::small`).
fn resolve(vrs: &[ValueReference]) -> Outcome<Small<Var>> {
    let one = |&vr: &ValueReference| {
        Var::from_vr(vr).ok_or_else(|| Failure::error(format!("unknown value reference {vr}")))
    };
    Small::try_collect(vrs.iter().map(one), Var::Time)
}
