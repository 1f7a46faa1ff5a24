//! The harness: one sequence's world (two instance slots, the states and
//! bytes saved so far, foreign memory), the shadow state machine, and the
//! properties checked after every call. Its children pick the arguments
//! ([`args`]), make the calls ([`lifecycle`], [`dispatch`], [`values`],
//! [`states`], [`exchange`] for Model Exchange).

mod args;
mod dispatch;
mod exchange;
mod lifecycle;
mod states;
mod values;

use crate::figures::Figures;
use crate::generator::{Comp, Op, Rng, What, FOREIGN_WORDS, MAX_BYTES, MAX_STATES, SLOTS};
use crate::logger::*;
use crate::model::{interface_of, Func, Interface, CO_SIMULATION, MODEL_EXCHANGE};
use crate::support::{fmu, GUID, OUTPUTS};
pub(crate) use args::*;
pub(crate) use exchange::{fresh_reference_me, reference_run_me, Memory};
use fmi2_importer::types::*;
use fmi2_importer::{Functions, ModelExchangeFunctions};
use libc::{c_void, size_t};
use sma_actuator::fmi2::fmu_state::FmuState as StateBox;
use sma_actuator::fmi2::instance::Instance as InstanceBox;
use sma_actuator::fmi2::variables::{vr, LOG_CATEGORIES, VARIABLES};
use sma_actuator::fmi2::Mode;
use std::ffi::{CStr, CString};
use std::fmt::Write as _;
use std::ptr;
use std::sync::{Arc, Mutex, OnceLock};

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Shadow {
    pub(crate) mode: Option<Mode>,
    pub(crate) time: f64,
    /// A Model Exchange instance (or a state saved by one).
    pub(crate) me: bool,
}

pub(crate) struct Slot {
    pub(crate) c: fmi2Component,
    pub(crate) sink: Arc<Sink>,
    pub(crate) callbacks: Box<fmi2CallbackFunctions>,
    pub(crate) shadow: Shadow,
    pub(crate) categories: u32,
    /// The interface of the slot's instance (its fmuType).
    pub(crate) interface: &'static Interface,
    /// What an importer's integrator knows of the instance (ME).
    pub(crate) memory: Memory,
}

pub(crate) struct SavedState {
    pub(crate) ptr: fmi2FMUstate,
    pub(crate) owner: usize,
    pub(crate) shadow: Shadow,
}

pub(crate) struct SavedBytes {
    pub(crate) bytes: Vec<u8>,
    pub(crate) shadow: Shadow,
}

/// One sequence's world: two instance slots, the states and bytes saved so
/// far, and foreign memory to pass where the FMU expects its own pointers.
pub(crate) struct Harness<'f> {
    pub(crate) f: &'f Functions,
    pub(crate) me: &'f ModelExchangeFunctions,
    /// The sequence's interface: its functions, natural calls, transitions
    /// (a slot's instance may be of the other one, see [`Slot::interface`]).
    pub(crate) interface: &'static Interface,
    pub(crate) slots: Vec<Slot>,
    pub(crate) states: Vec<SavedState>,
    pub(crate) bytes: Vec<SavedBytes>,
    pub(crate) foreign_zero: Vec<u64>,
    pub(crate) foreign_random: Vec<u64>,
    pub(crate) figures: Figures,
    pub(crate) trace: Vec<String>,
    pub(crate) verbose: bool,
    /// The call being made, for the watchdog.
    pub(crate) now: Arc<Mutex<String>>,
}

/// A failed property, with the trace of the calls up to it.
pub(crate) type Failed = String;

pub(crate) fn real_vrs() -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| v.type_name == "Real")
        .map(|v| v.value_reference)
        .collect()
}

/// The get/set family that reaches a variable of `type_name`: FMI 2.0
/// reads and writes an Enumeration with fmi2GetInteger / fmi2SetInteger.
pub(crate) fn access_type(type_name: &str) -> &str {
    if type_name == "Enumeration" {
        "Integer"
    } else {
        type_name
    }
}

pub(crate) fn spec_of(vr: u32) -> Option<&'static sma_actuator::fmi2::variables::VariableSpec> {
    VARIABLES.iter().find(|v| v.value_reference == vr)
}

/// The fixed reference run, as bits: setup, init, 7 V, 50 steps of 0.1 s,
/// the paper's outputs after each.
pub(crate) unsafe fn reference_run(f: &Functions, c: fmi2Component) -> Result<Vec<u64>, String> {
    let check = |what: &str, s: fmi2Status| {
        if s == fmi2OK {
            Ok(())
        } else {
            Err(format!("reference run: {what} returned {}", status_name(s)))
        }
    };
    check("setup", (f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0))?;
    check("enter", (f.fmi2EnterInitializationMode)(c))?;
    check("exit", (f.fmi2ExitInitializationMode)(c))?;
    check("set 7 V", (f.fmi2SetReal)(c, &vr::VOLTAGE, 1, &7.0))?;
    let mut out = Vec::with_capacity(50 * OUTPUTS.len());
    let mut y = [0.0; OUTPUTS.len()];
    for k in 0..50 {
        let t = k as f64 * 0.1;
        check("doStep", (f.fmi2DoStep)(c, t, 0.1, 0))?;
        check(
            "getReal",
            (f.fmi2GetReal)(c, OUTPUTS.as_ptr(), OUTPUTS.len(), y.as_mut_ptr()),
        )?;
        out.extend(y.iter().map(|v| v.to_bits()));
    }
    Ok(out)
}

/// The reference run on a fresh instance (computed once).
pub(crate) fn fresh_reference() -> &'static [u64] {
    static REF: OnceLock<Vec<u64>> = OnceLock::new();
    REF.get_or_init(|| {
        let mut h = Harness::new(&CO_SIMULATION, Arc::new(Mutex::new(String::new())), false);
        let c = h.instantiate_valid(0, false);
        assert!(!c.is_null());
        let r = unsafe { reference_run(h.f, c) }.expect("reference run on a fresh instance");
        h.retire(0).expect("retire");
        r
    })
}

impl<'f> Harness<'f> {
    pub(crate) fn new(
        interface: &'static Interface,
        now: Arc<Mutex<String>>,
        verbose: bool,
    ) -> Self {
        let f = fmu().raw();
        let me = fmu().raw_me().expect("the binary has Model Exchange");
        let mut rng = Rng::new(0x5eed);
        let slots = (0..SLOTS)
            .map(|_| {
                let sink = Arc::new(Sink::default());
                let callbacks = Box::new(fmi2CallbackFunctions {
                    logger: logger(),
                    allocateMemory: None,
                    freeMemory: None,
                    stepFinished: None,
                    componentEnvironment: Arc::as_ptr(&sink) as *mut c_void,
                });
                Slot {
                    c: ptr::null_mut(),
                    sink,
                    callbacks,
                    shadow: Shadow {
                        mode: None,
                        time: 0.0,
                        me: false,
                    },
                    categories: STATUS_CATEGORIES,
                    interface,
                    memory: Memory::default(),
                }
            })
            .collect();
        // Foreign blocks must be larger than what the FMU may read of them.
        let biggest = std::mem::size_of::<InstanceBox>().max(std::mem::size_of::<StateBox>());
        assert!(biggest < FOREIGN_WORDS * 8, "foreign blocks too small");
        Harness {
            f,
            me,
            interface,
            slots,
            states: Vec::new(),
            bytes: Vec::new(),
            foreign_zero: vec![0; FOREIGN_WORDS],
            foreign_random: (0..FOREIGN_WORDS).map(|_| rng.next()).collect(),
            figures: Figures::default(),
            trace: Vec::new(),
            verbose,
            now,
        }
    }

    pub(crate) fn bad(&mut self, kind: &'static str) {
        *self.figures.bad.entry(kind).or_default() += 1;
    }

    pub(crate) fn note(&mut self, line: String) {
        if self.verbose {
            eprintln!("  {line}");
        }
        if let Ok(mut now) = self.now.lock() {
            now.clone_from(&line);
        }
        self.trace.push(line);
    }

    pub(crate) fn fail(&self, why: String) -> Failed {
        let mut s = format!("property violated: {why}\ncalls:\n");
        for (k, line) in self.trace.iter().enumerate() {
            let _ = writeln!(s, "  {k:>3}: {line}");
        }
        s
    }

    pub(crate) fn component(&mut self, slot: usize, comp: Comp) -> fmi2Component {
        match comp {
            Comp::Slot => {
                if self.slots[slot].c.is_null() {
                    self.bad("NULL component");
                }
                self.slots[slot].c
            }
            Comp::Null => {
                self.bad("NULL component");
                ptr::null_mut()
            }
            Comp::ForeignZero => {
                self.bad("foreign component (zeroed memory)");
                self.foreign_zero.as_mut_ptr().cast()
            }
            Comp::ForeignRandom => {
                self.bad("foreign component (random memory)");
                self.foreign_random.as_mut_ptr().cast()
            }
        }
    }

    /// Runs one op; Err on a violated property.
    pub(crate) fn exec(&mut self, op: &Op) -> Result<(), Failed> {
        let mut rng = Rng::new(op.seed);
        let slot = op.slot;
        let (func, plausible) = match op.what {
            What::Any(f) => (f, false),
            What::Plain(f) => (f, true),
            What::Natural => (self.natural(slot, &mut rng), true),
        };
        self.figures.calls += 1;
        let comp = if plausible { Comp::Slot } else { op.comp };
        match func {
            Func::GetTypesPlatform | Func::GetVersion => {
                self.note(format!("{}()", func.name()));
                let p = unsafe {
                    if func == Func::GetVersion {
                        (self.f.fmi2GetVersion)()
                    } else {
                        (self.f.fmi2GetTypesPlatform)()
                    }
                };
                let got = unsafe { text_of(p) };
                let want = if func == Func::GetVersion {
                    "2.0"
                } else {
                    "default"
                };
                self.count(func, fmi2OK);
                if got != want {
                    return Err(self.fail(format!("{} gave `{got}`", func.name())));
                }
                Ok(())
            }
            Func::Instantiate => self.instantiate(slot, op.seed, &mut rng),
            Func::FreeInstance => {
                let c = self.component(slot, comp);
                self.note(format!("fmi2FreeInstance({comp:?})"));
                self.count(func, fmi2OK);
                if comp == Comp::Slot && !c.is_null() {
                    self.retire(slot)
                } else {
                    unsafe { (self.f.fmi2FreeInstance)(c) };
                    Ok(())
                }
            }
            _ => self.call_instance(func, slot, comp, plausible, &mut rng),
        }
    }

    /// The call an ordinary importer makes next in the slot's state.
    pub(crate) fn natural(&self, slot: usize, rng: &mut Rng) -> Func {
        use Func::*;
        let s = &self.slots[slot];
        if s.c.is_null() {
            return Instantiate;
        }
        let have_states = !self.states.is_empty();
        let have_bytes = !self.bytes.is_empty();
        let choices = s.interface.natural_in(s.shadow.mode);
        match rng.pick(choices) {
            SetFMUstate | SerializeFMUstate if !have_states => GetFMUstate,
            DeSerializeFMUstate if !have_bytes => {
                if have_states {
                    SerializeFMUstate
                } else {
                    GetFMUstate
                }
            }
            f => f,
        }
    }

    pub(crate) fn count(&mut self, func: Func, status: fmi2Status) {
        let e = self.figures.by_func.entry(func.name()).or_default();
        e[0] += 1;
        match status {
            fmi2OK => e[1] += 1,
            fmi2Warning => e[2] += 1,
            fmi2Discard => e[3] += 1,
            fmi2Error => e[4] += 1,
            _ => {}
        }
    }
}

impl Harness<'_> {
    /// Calls a function that takes an instance, then checks the properties.
    pub(crate) fn call_instance(
        &mut self,
        func: Func,
        slot: usize,
        comp: Comp,
        plausible: bool,
        rng: &mut Rng,
    ) -> Result<(), Failed> {
        let c = self.component(slot, comp);
        let on_slot = comp == Comp::Slot && !c.is_null();
        let before = self.slots[slot].shadow;
        let interface = self.slots[slot].interface;
        let disallowed = on_slot && before.mode.is_some_and(|m| !interface.allows(func, m));
        if on_slot {
            *self.figures.on_instances.entry(interface.name).or_default() += 1;
        }
        if on_slot && interface.foreign(func) {
            self.bad("function of the other interface");
        } else if disallowed {
            self.bad("call not allowed in the instance's state");
        }
        self.slots[slot].sink.take();
        let mut effect = Effect::None;
        let status = unsafe { self.dispatch(func, c, slot, plausible, rng, &mut effect)? };
        let messages = if on_slot {
            self.slots[slot].sink.take()
        } else {
            Vec::new()
        };
        self.count(func, status);
        let name = func.name();
        // --- properties
        if !matches!(status, fmi2OK | fmi2Warning | fmi2Discard | fmi2Error) {
            let texts: Vec<&str> = messages.iter().map(|m| m.text.as_str()).collect();
            return Err(self.fail(format!(
                "{name} returned {} ({status}) {texts:?}",
                status_name(status)
            )));
        }
        if !on_slot && status != fmi2Error {
            return Err(self.fail(format!(
                "{name} on a NULL or foreign component returned {}",
                status_name(status)
            )));
        }
        if on_slot {
            self.check_messages(slot, &name, status, &messages)?;
            self.check_table(func, slot, before.mode, status, &messages)?;
        }
        self.check_effect(&name, status, &effect)?;
        // --- the shadow state machine
        if on_slot {
            self.advance_shadow(func, slot, status, &effect);
        }
        Ok(())
    }

    /// The properties of the interface's table on the slot's instance: a
    /// call it does not allow is an fmi2Error, one it allows is never
    /// refused as not allowed, fmi2Discard only where the standard defines
    /// it.
    fn check_table(
        &self,
        func: Func,
        slot: usize,
        mode: Option<Mode>,
        status: fmi2Status,
        messages: &[Message],
    ) -> Result<(), Failed> {
        let name = func.name();
        let interface = self.slots[slot].interface;
        let Some(m) = mode else { return Ok(()) };
        let disallowed = !interface.allows(func, m);
        if disallowed && status != fmi2Error {
            return Err(self.fail(format!(
                "{name} is not allowed on a {} instance in {m:?} but returned {}",
                interface.name,
                status_name(status)
            )));
        }
        if !disallowed && status == fmi2Error {
            if let Some(refusal) = messages.iter().find(|r| {
                r.text.contains("not allowed in state") || r.text.contains("not a function of")
            }) {
                return Err(self.fail(format!(
                    "{name} is allowed on a {} instance in {m:?} by the standard, but the FMU refused it: {}",
                    interface.name, refusal.text
                )));
            }
        }
        if status == fmi2Discard && !interface.may_discard(func) {
            let texts: Vec<&str> = messages.iter().map(|m| m.text.as_str()).collect();
            return Err(self.fail(format!(
                "{name} returned fmi2Discard on a {} instance, which FMI 2.0 (section 2.1.3) does not define for it {texts:?}",
                interface.name
            )));
        }
        Ok(())
    }

    /// What the call's arguments require of its status (see [`Effect`]).
    fn check_effect(&self, name: &str, status: fmi2Status, effect: &Effect) -> Result<(), Failed> {
        if let Effect::Expect(want, why) = effect {
            if status != *want {
                return Err(self.fail(format!(
                    "{name}: {why}: returned {} instead of {}",
                    status_name(status),
                    status_name(*want)
                )));
            }
        }
        if let Effect::Check(why) = effect {
            if status == fmi2OK || status == fmi2Warning {
                return Err(self.fail(format!("{name}: {why}")));
            }
        }
        if let Effect::Always(why) = effect {
            return Err(self.fail(format!("{name}: {why}")));
        }
        Ok(())
    }

    /// The logging properties of a call on the slot's instance: a status
    /// other than OK logged with that status naming the function (if its
    /// category is on), an OK call without an error, known categories only.
    fn check_messages(
        &self,
        slot: usize,
        name: &str,
        status: fmi2Status,
        messages: &[Message],
    ) -> Result<(), Failed> {
        let enabled = self.slots[slot].categories;
        let shown = enabled & (category_bit(status) | LOG_ALL) != 0;
        if status != fmi2OK
            && shown
            && !messages
                .iter()
                .any(|m| m.status == status && m.text.contains(name))
        {
            let texts: Vec<String> = messages
                .iter()
                .map(|m| format!("{} [{}] {}", status_name(m.status), m.category, m.text))
                .collect();
            return Err(self.fail(format!(
                "{name} returned {} without a message with that status naming it; logged {texts:?}",
                status_name(status)
            )));
        }
        if status == fmi2OK {
            if let Some(m) = messages
                .iter()
                .find(|m| matches!(m.status, fmi2Error | fmi2Fatal))
            {
                return Err(self.fail(format!(
                    "{name} returned fmi2OK but logged {}: {}",
                    status_name(m.status),
                    m.text
                )));
            }
        }
        if let Some(m) = messages
            .iter()
            .find(|m| !LOG_CATEGORIES.contains(&m.category.as_str()))
        {
            return Err(self.fail(format!("{name} logged in unknown category {}", m.category)));
        }
        Ok(())
    }

    pub(crate) fn advance_shadow(
        &mut self,
        func: Func,
        slot: usize,
        status: fmi2Status,
        effect: &Effect,
    ) {
        let interface = self.slots[slot].interface;
        let s = &mut self.slots[slot].shadow;
        match status {
            fmi2Error => {
                s.mode = Some(Mode::Error);
                return;
            }
            fmi2Discard if func == Func::DoStep => {
                s.mode = Some(Mode::StepFailed);
                return;
            }
            fmi2OK | fmi2Warning => {}
            _ => return,
        }
        if let Some(mode) = interface.leads_to(func) {
            s.mode = Some(mode);
        }
        match (func, effect) {
            (Func::SetupExperiment, Effect::Time(t)) => s.time = *t,
            (Func::Reset, _) => {
                s.time = 0.0;
                self.slots[slot].memory = Memory::default();
            }
            (Func::DoStep | Func::SetTime, Effect::Time(t)) => s.time = *t,
            (Func::SetFMUstate, Effect::Restore(shadow)) => {
                *s = *shadow;
                self.slots[slot].memory = Memory::default();
            }
            (Func::SetDebugLogging, Effect::Categories(on, mask)) => {
                let e = &mut self.slots[slot].categories;
                if *on {
                    *e |= mask;
                } else {
                    *e &= !mask;
                }
            }
            _ => {}
        }
    }
}

/// Which state an FMUstate argument refers to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum StateUse {
    New,
    Existing(usize),
    Foreign,
}

/// What a call did, for the shadow and the checks that need its result.
pub(crate) enum Effect {
    None,
    Time(f64),
    Restore(Shadow),
    Categories(bool, u32),
    /// A violation if the call succeeded.
    Check(String),
    /// A violation whatever the call returned.
    Always(String),
    /// A violation unless the call returned this status (what the
    /// standard or the FMU's contract requires, e.g. fmi2Error for nx
    /// other than the number of states).
    Expect(fmi2Status, String),
}

/// Runs one sequence; at the end, fmi2Reset and the reference run on every
/// live instance, then everything freed.
pub(crate) fn run_sequence(h: &mut Harness, ops: &[Op]) -> Result<(), Failed> {
    for op in ops {
        h.exec(op)?;
    }
    for slot in 0..SLOTS {
        let c = h.slots[slot].c;
        if c.is_null() {
            continue;
        }
        h.note(format!("[end] slot {slot}: fmi2Reset + reference run"));
        let s = unsafe { (h.f.fmi2Reset)(c) };
        if s != fmi2OK {
            let m: Vec<String> = h.slots[slot]
                .sink
                .take()
                .into_iter()
                .map(|m| m.text)
                .collect();
            return Err(h.fail(format!("fmi2Reset returned {} {m:?}", status_name(s))));
        }
        let me = h.slots[slot].interface.kind == MODEL_EXCHANGE.kind;
        let (got, fresh) = if me {
            (
                unsafe { reference_run_me(h.f, h.me, c) },
                fresh_reference_me(),
            )
        } else {
            (unsafe { reference_run(h.f, c) }, fresh_reference())
        };
        let got = got.map_err(|e| {
            let m: Vec<String> = h.slots[slot]
                .sink
                .take()
                .into_iter()
                .map(|m| m.text)
                .collect();
            h.fail(format!("{e} {m:?}"))
        })?;
        if got != fresh {
            let k = got.iter().zip(fresh).position(|(a, b)| a != b).unwrap_or(0);
            let row = if me { exchange::ROW } else { OUTPUTS.len() };
            return Err(h.fail(format!(
                "after fmi2Reset the {} reference run differs from a fresh instance's at step {}, value {} ({} vs {})",
                h.slots[slot].interface.name,
                k / row,
                k % row,
                f64::from_bits(got[k]),
                f64::from_bits(fresh[k])
            )));
        }
        h.figures.resets_verified += 1;
    }
    for slot in 0..SLOTS {
        h.retire(slot)?;
    }
    // States whose owner was replaced are freed by their owner's retire;
    // any left (none expected) through a fresh instance.
    if !h.states.is_empty() {
        h.instantiate_valid(0, false);
        for st in &mut h.states {
            st.owner = 0;
        }
        h.retire(0)?;
    }
    Ok(())
}
