//! Call-sequence fuzzing of the C API (issue 5): seeded random sequences of
//! all 34 `fmi2*` functions, driven through the importer's raw function
//! pointers into the built cdylib, with random value references (valid,
//! unknown, huge), random values (NaN, ±inf, denormals, ±1e300, 0), random
//! step sizes and communication points, NULL pointers wherever the API takes
//! one, foreign pointers where an FMU state or a component is expected, and
//! counts shorter than the arrays passed (never longer: that would be the
//! importer's undefined behaviour, not the FMU's).
//!
//! Properties checked on every call:
//! - no crash, no panic across the boundary: a status is one of OK,
//!   Warning, Discard, Error (fmi2Fatal, the panic status, is a failure);
//! - a call on an instance that returns anything but OK has logged at least
//!   one message with that status naming the function (unless the importer
//!   switched that log category off), and an OK call logs no error;
//! - a call the state machine does not allow in the instance's state is an
//!   fmi2Error; NULL and foreign components get fmi2Error;
//! - fmi2GetReal (and every other call returning Reals) gives finite values
//!   whenever it returns OK, and an OK get or set only names variables of
//!   that type; nothing is written past the count passed;
//! - fmi2Instantiate returns an instance exactly for valid arguments;
//! - at the end of each sequence, fmi2Reset then a fixed reference run
//!   (7 V, fmi2DoStep 0.1 s × 50) gives outputs bit-identical to a fresh
//!   instance's.
//!
//! Deterministic: sequence `k` is generated from SplitMix64 seeded with
//! (`SMA_FUZZ_SEED`, k). `SMA_FUZZ_CASES` sequences (default 1000) of up to
//! `SMA_FUZZ_LEN` calls (default 40) run on `SMA_FUZZ_THREADS` threads
//! (default: the cores). A failing sequence is shrunk (calls removed while
//! it still fails) and printed; `SMA_FUZZ_ONLY=k` replays sequence k alone,
//! `SMA_FUZZ_VERBOSE=1` prints every call before it is made (for a crash).
//! `scripts/fuzz.sh N` runs N sequences in release and prints the figures.

// The C names of the FMI headers (fmi2OK, ...) are kept.
#![allow(non_upper_case_globals)]

mod fmi_support;

use fmi2_importer::types::*;
use fmi2_importer::Functions;
use fmi_support::rng::SplitMix64;
use fmi_support::{fmu, GUID, OUTPUTS};
use libc::{c_char, c_void, size_t};
use sma_actuator::fmi2::fmu_state::FmuState as StateBox;
use sma_actuator::fmi2::instance::Instance as InstanceBox;
use sma_actuator::fmi2::machine::Call;
use sma_actuator::fmi2::variables::{vr, LOG_CATEGORIES, VARIABLES};
use sma_actuator::fmi2::Mode;
use std::collections::BTreeMap;
use std::ffi::{CStr, CString};
use std::fmt::Write as _;
use std::ptr;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

// ------------------------------------------------------------ the RNG

/// The crate's SplitMix64 (the same on every machine), with the helpers the
/// fuzzer draws from. `below` is a plain modulo: the recorded sequence
/// numbers depend on this exact stream.
#[derive(Clone)]
struct Rng(SplitMix64);

impl Rng {
    fn new(seed: u64) -> Self {
        Rng(SplitMix64::new(seed))
    }
    fn next(&mut self) -> u64 {
        self.0.next_u64()
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n.max(1)
    }
    fn index(&mut self, n: usize) -> usize {
        self.below(n as u64) as usize
    }
    /// True with probability `p`.
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.index(items.len())]
    }
}

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(default)
}

// ------------------------------------------------------- the functions

/// The 34 functions, in the order of fmi2Functions.h.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Func {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

const FUNCS: [Func; 34] = {
    use Func::*;
    [
        GetTypesPlatform,
        GetVersion,
        SetDebugLogging,
        Instantiate,
        FreeInstance,
        SetupExperiment,
        EnterInitializationMode,
        ExitInitializationMode,
        Terminate,
        Reset,
        GetReal,
        GetInteger,
        GetBoolean,
        GetString,
        SetReal,
        SetInteger,
        SetBoolean,
        SetString,
        GetFMUstate,
        SetFMUstate,
        FreeFMUstate,
        SerializedFMUstateSize,
        SerializeFMUstate,
        DeSerializeFMUstate,
        GetDirectionalDerivative,
        SetRealInputDerivatives,
        GetRealOutputDerivatives,
        DoStep,
        CancelStep,
        GetStatus,
        GetRealStatus,
        GetIntegerStatus,
        GetBooleanStatus,
        GetStringStatus,
    ]
};

impl Func {
    fn name(self) -> String {
        format!("fmi2{self:?}")
    }

    /// The state-machine row of a function that takes an instance.
    fn call(self) -> Option<Call> {
        use Func::*;
        Some(match self {
            GetTypesPlatform | GetVersion | Instantiate | FreeInstance => return None,
            SetDebugLogging => Call::SetDebugLogging,
            SetupExperiment => Call::SetupExperiment,
            EnterInitializationMode => Call::EnterInitializationMode,
            ExitInitializationMode => Call::ExitInitializationMode,
            Terminate => Call::Terminate,
            Reset => Call::Reset,
            GetReal => Call::GetReal,
            GetInteger => Call::GetInteger,
            GetBoolean => Call::GetBoolean,
            GetString => Call::GetString,
            SetReal => Call::SetReal,
            SetInteger => Call::SetInteger,
            SetBoolean => Call::SetBoolean,
            SetString => Call::SetString,
            GetFMUstate => Call::GetFMUstate,
            SetFMUstate => Call::SetFMUstate,
            FreeFMUstate => Call::FreeFMUstate,
            SerializedFMUstateSize => Call::SerializedFMUstateSize,
            SerializeFMUstate => Call::SerializeFMUstate,
            DeSerializeFMUstate => Call::DeSerializeFMUstate,
            GetDirectionalDerivative => Call::GetDirectionalDerivative,
            SetRealInputDerivatives => Call::SetRealInputDerivatives,
            GetRealOutputDerivatives => Call::GetRealOutputDerivatives,
            DoStep => Call::DoStep,
            CancelStep => Call::CancelStep,
            GetStatus => Call::GetStatus,
            GetRealStatus => Call::GetRealStatus,
            GetIntegerStatus => Call::GetIntegerStatus,
            GetBooleanStatus => Call::GetBooleanStatus,
            GetStringStatus => Call::GetStringStatus,
        })
    }
}

// ------------------------------------------------------------ the ops

/// Which component a call gets.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Comp {
    /// The slot's instance (NULL if the slot is empty).
    Slot,
    Null,
    /// A zeroed heap block larger than an instance.
    ForeignZero,
    /// A heap block of random bytes larger than an instance.
    ForeignRandom,
}

/// What an op calls: one function, or the call an ordinary importer would
/// make next in the instance's state (so that sequences get deep).
#[derive(Clone, Copy, Debug, PartialEq)]
enum What {
    /// Any arguments, often wrong.
    Any(Func),
    /// Arguments an ordinary importer would pass.
    Plain(Func),
    Natural,
}

/// One generated call; its arguments are drawn from `seed` when it runs.
#[derive(Clone, Copy, Debug)]
struct Op {
    what: What,
    slot: usize,
    comp: Comp,
    seed: u64,
}

const SLOTS: usize = 2;
const MAX_STATES: usize = 6;
const MAX_BYTES: usize = 4;
const FOREIGN_WORDS: usize = 8192;

fn generate(rng: &mut Rng, max_len: usize) -> Vec<Op> {
    let n = 1 + rng.index(max_len);
    let mut ops = vec![Op {
        what: What::Any(Func::Instantiate),
        slot: 0,
        comp: Comp::Slot,
        seed: rng.next() | 0xf, // valid arguments (see instantiate)
    }];
    // Most sequences start as an importer would, to get deep quickly.
    if rng.chance(0.6) {
        for f in [
            Func::SetupExperiment,
            Func::EnterInitializationMode,
            Func::ExitInitializationMode,
        ] {
            ops.push(Op {
                what: What::Plain(f),
                slot: 0,
                comp: Comp::Slot,
                seed: rng.next(),
            });
        }
    }
    for _ in ops.len()..n.max(ops.len()) {
        let what = if rng.chance(0.7) {
            What::Natural
        } else {
            What::Any(rng.pick(&FUNCS))
        };
        let slot = if rng.chance(0.8) { 0 } else { 1 };
        let comp = match rng.below(100) {
            0..=91 => Comp::Slot,
            92..=95 => Comp::Null,
            96..=97 => Comp::ForeignZero,
            _ => Comp::ForeignRandom,
        };
        ops.push(Op {
            what,
            slot,
            comp,
            seed: rng.next(),
        });
    }
    ops
}

// ---------------------------------------------------------- the logger

struct Message {
    status: fmi2Status,
    category: String,
    text: String,
}

#[derive(Default)]
struct Sink {
    messages: Mutex<Vec<Message>>,
}

impl Sink {
    fn take(&self) -> Vec<Message> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }
}

unsafe fn text_of(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".into()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

/// The logger with the five fixed parameters (see src/importer.rs: sound
/// for a caller that passes no variadic arguments, as this FMU does).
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

fn logger() -> fmi2CallbackLogger {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
    );
    type Variadic = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    );
    // SAFETY: same fixed arguments; the FMU passes no variadic ones.
    Some(unsafe { std::mem::transmute::<Fixed, Variadic>(on_log) })
}

/// The log categories enabled, mirrored from the FMU's rules (status
/// categories on by default, all with loggingOn; fmi2SetDebugLogging
/// switches the named ones, or all for an empty list).
const STATUS_CATEGORIES: u32 = 0b1111;
const ALL_CATEGORIES: u32 = 0b11_1111;
const LOG_ALL: u32 = 1 << 5;

fn category_bit(status: fmi2Status) -> u32 {
    match status {
        fmi2Warning => 1 << 0,
        fmi2Discard => 1 << 1,
        fmi2Error => 1 << 2,
        fmi2Fatal => 1 << 3,
        _ => 1 << 4,
    }
}

// ------------------------------------------------------------- figures

/// What the run tried and saw, summed over all sequences.
#[derive(Default, Clone)]
struct Figures {
    sequences: u64,
    calls: u64,
    /// By function: calls and statuses (OK, Warning, Discard, Error).
    by_func: BTreeMap<String, [u64; 5]>,
    /// Bad calls tried, by kind (one call can be bad in several ways).
    bad: BTreeMap<&'static str, u64>,
    resets_verified: u64,
    mutated_states_accepted: u64,
}

impl Figures {
    fn merge(&mut self, o: &Figures) {
        self.sequences += o.sequences;
        self.calls += o.calls;
        for (k, v) in &o.by_func {
            let e = self.by_func.entry(k.clone()).or_default();
            for i in 0..5 {
                e[i] += v[i];
            }
        }
        for (k, v) in &o.bad {
            *self.bad.entry(k).or_default() += v;
        }
        self.resets_verified += o.resets_verified;
        self.mutated_states_accepted += o.mutated_states_accepted;
    }

    fn report(&self, elapsed: Duration) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "fuzzed {} sequences, {} calls, in {:.1} s; fmi2Reset + reference run bit-identical {} times; mutated states accepted {}",
            self.sequences,
            self.calls,
            elapsed.as_secs_f64(),
            self.resets_verified,
            self.mutated_states_accepted
        );
        let bad_calls: u64 = self.bad.values().sum();
        let _ = writeln!(s, "bad calls tried, by kind ({bad_calls} in all):");
        for (k, v) in &self.bad {
            let _ = writeln!(s, "  {v:>10}  {k}");
        }
        let _ = writeln!(
            s,
            "calls by function:        calls         OK    Warning    Discard      Error"
        );
        for (k, v) in &self.by_func {
            let _ = writeln!(
                s,
                "  {k:<30}{:>9}{:>11}{:>11}{:>11}{:>11}",
                v[0], v[1], v[2], v[3], v[4]
            );
        }
        s
    }
}

// ------------------------------------------------------------- harness

#[derive(Clone, Copy, Debug, PartialEq)]
struct Shadow {
    mode: Option<Mode>,
    time: f64,
}

struct Slot {
    c: fmi2Component,
    sink: Arc<Sink>,
    callbacks: Box<fmi2CallbackFunctions>,
    shadow: Shadow,
    categories: u32,
}

struct SavedState {
    ptr: fmi2FMUstate,
    owner: usize,
    shadow: Shadow,
}

struct SavedBytes {
    bytes: Vec<u8>,
    shadow: Shadow,
}

/// One sequence's world: two instance slots, the states and bytes saved so
/// far, and foreign memory to pass where the FMU expects its own pointers.
struct Harness<'f> {
    f: &'f Functions,
    slots: Vec<Slot>,
    states: Vec<SavedState>,
    bytes: Vec<SavedBytes>,
    foreign_zero: Vec<u64>,
    foreign_random: Vec<u64>,
    figures: Figures,
    trace: Vec<String>,
    verbose: bool,
    /// The call being made, for the watchdog.
    now: Arc<Mutex<String>>,
}

/// A failed property, with the trace of the calls up to it.
type Failed = String;

fn real_vrs() -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| v.type_name == "Real")
        .map(|v| v.value_reference)
        .collect()
}

fn spec_of(vr: u32) -> Option<&'static sma_actuator::fmi2::variables::VariableSpec> {
    VARIABLES.iter().find(|v| v.value_reference == vr)
}

/// The fixed reference run, as bits: setup, init, 7 V, 50 steps of 0.1 s,
/// the paper's outputs after each.
unsafe fn reference_run(f: &Functions, c: fmi2Component) -> Result<Vec<u64>, String> {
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
fn fresh_reference() -> &'static [u64] {
    static REF: OnceLock<Vec<u64>> = OnceLock::new();
    REF.get_or_init(|| {
        let mut h = Harness::new(Arc::new(Mutex::new(String::new())), false);
        let c = h.instantiate_valid(0, false);
        assert!(!c.is_null());
        let r = unsafe { reference_run(h.f, c) }.expect("reference run on a fresh instance");
        h.retire(0).expect("retire");
        r
    })
}

impl<'f> Harness<'f> {
    fn new(now: Arc<Mutex<String>>, verbose: bool) -> Self {
        let f = fmu().raw();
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
                    },
                    categories: STATUS_CATEGORIES,
                }
            })
            .collect();
        // Foreign blocks must be larger than what the FMU may read of them.
        let biggest = std::mem::size_of::<InstanceBox>().max(std::mem::size_of::<StateBox>());
        assert!(biggest < FOREIGN_WORDS * 8, "foreign blocks too small");
        Harness {
            f,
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

    fn bad(&mut self, kind: &'static str) {
        *self.figures.bad.entry(kind).or_default() += 1;
    }

    fn note(&mut self, line: String) {
        if self.verbose {
            eprintln!("  {line}");
        }
        if let Ok(mut now) = self.now.lock() {
            now.clone_from(&line);
        }
        self.trace.push(line);
    }

    fn fail(&self, why: String) -> Failed {
        let mut s = format!("property violated: {why}\ncalls:\n");
        for (k, line) in self.trace.iter().enumerate() {
            let _ = writeln!(s, "  {k:>3}: {line}");
        }
        s
    }

    fn component(&mut self, slot: usize, comp: Comp) -> fmi2Component {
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

    /// A valid fmi2Instantiate into `slot` (the old instance retired first).
    fn instantiate_valid(&mut self, slot: usize, logging_on: bool) -> fmi2Component {
        let _ = self.retire(slot);
        let guid = CString::new(GUID).unwrap();
        let s = &mut self.slots[slot];
        let c = unsafe {
            (self.f.fmi2Instantiate)(
                c"fuzz".as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                c"file:///tmp".as_ptr(),
                &*s.callbacks,
                0,
                logging_on.into(),
            )
        };
        s.c = c;
        s.shadow = Shadow {
            mode: Some(Mode::Instantiated),
            time: 0.0,
        };
        s.categories = if logging_on {
            ALL_CATEGORIES
        } else {
            STATUS_CATEGORIES
        };
        s.sink.take();
        c
    }

    /// Frees the slot's states (as a conforming importer does before
    /// fmi2FreeInstance), then the instance.
    fn retire(&mut self, slot: usize) -> Result<(), Failed> {
        let c = self.slots[slot].c;
        if c.is_null() {
            return Ok(());
        }
        let mut k = 0;
        while k < self.states.len() {
            if self.states[k].owner == slot {
                let mut p = self.states[k].ptr;
                let s = unsafe { (self.f.fmi2FreeFMUstate)(c, &mut p) };
                if s != fmi2OK || !p.is_null() {
                    let msg = self.slots[slot].sink.take();
                    let text: Vec<&str> = msg.iter().map(|m| m.text.as_str()).collect();
                    return Err(self.fail(format!(
                        "fmi2FreeFMUstate of an own state returned {} {text:?}",
                        status_name(s)
                    )));
                }
                self.states.swap_remove(k);
            } else {
                k += 1;
            }
        }
        unsafe { (self.f.fmi2FreeInstance)(c) };
        let s = &mut self.slots[slot];
        s.c = ptr::null_mut();
        s.shadow.mode = None;
        s.sink.take();
        Ok(())
    }

    /// Runs one op; Err on a violated property.
    fn exec(&mut self, op: &Op) -> Result<(), Failed> {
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
    fn natural(&self, slot: usize, rng: &mut Rng) -> Func {
        use Func::*;
        let s = &self.slots[slot];
        if s.c.is_null() {
            return Instantiate;
        }
        let have_states = !self.states.is_empty();
        let have_bytes = !self.bytes.is_empty();
        let choices: &[Func] = match s.shadow.mode {
            None | Some(Mode::Instantiated) => &[
                SetupExperiment,
                EnterInitializationMode,
                EnterInitializationMode,
                SetReal,
            ],
            Some(Mode::InitializationMode) => &[
                ExitInitializationMode,
                ExitInitializationMode,
                SetReal,
                SetInteger,
                GetReal,
            ],
            Some(Mode::StepComplete) => &[
                DoStep,
                DoStep,
                DoStep,
                DoStep,
                SetReal,
                GetReal,
                GetReal,
                GetFMUstate,
                SetFMUstate,
                SerializeFMUstate,
                DeSerializeFMUstate,
                SetRealInputDerivatives,
                GetRealOutputDerivatives,
                GetDirectionalDerivative,
                GetRealStatus,
                Terminate,
            ],
            Some(Mode::StepFailed) => &[GetReal, GetRealStatus, SetFMUstate, Terminate, Reset],
            Some(Mode::Terminated) => &[Reset, GetReal, FreeInstance, Instantiate],
            Some(_) => &[Reset, Reset, Reset, SetFMUstate, GetReal, FreeInstance],
        };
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

    fn count(&mut self, func: Func, status: fmi2Status) {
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

    fn instantiate(&mut self, slot: usize, seed: u64, rng: &mut Rng) -> Result<(), Failed> {
        // A seed ending in 0xf (the first op of every sequence) is a valid call.
        let valid_wanted = seed & 0xf == 0xf || rng.chance(0.4);
        let long_name = "n".repeat(2000);
        let names: [Option<&[u8]>; 6] = [
            Some(b"fuzz"),
            Some(b""),
            None,
            Some(b"%s%n%d #r1# 100%"),
            Some(long_name.as_bytes()),
            Some(b"\xff\xfe\xc3"),
        ];
        let guid_cut = &GUID[..GUID.len() - 1];
        let guid_more = format!("{GUID}x");
        let guids: [Option<&str>; 6] = [
            Some(GUID),
            None,
            Some("{00000000-0000-0000-0000-000000000000}"),
            Some(guid_cut),
            Some(&guid_more),
            Some(""),
        ];
        let resources: [Option<&str>; 4] =
            [Some("file:///tmp"), None, Some(""), Some("not a uri %s")];
        let (name, ty, guid, callbacks) = if valid_wanted {
            (names[0], fmi2CoSimulation, guids[0], 0)
        } else {
            (
                rng.pick(&names),
                if rng.chance(0.7) {
                    fmi2CoSimulation
                } else {
                    rng.pick(&[fmi2ModelExchange, 2, -1, i32::MAX])
                },
                if rng.chance(0.6) {
                    guids[0]
                } else {
                    rng.pick(&guids)
                },
                if rng.chance(0.8) { 0 } else { 1 + rng.index(2) },
            )
        };
        let resource = rng.pick(&resources);
        let visible = rng.pick(&[0, 1, 7]);
        let logging = rng.pick(&[0, 0, 1, -3]);
        let name_ok = name.is_some_and(|n| !n.is_empty());
        let valid = name_ok && guid == Some(GUID) && ty == fmi2CoSimulation && callbacks == 0;
        if !valid {
            self.bad("bad fmi2Instantiate argument");
        }
        let _ = self.retire(slot);
        let name_c = name.map(|n| CString::new(n).unwrap());
        let guid_c = guid.map(|g| CString::new(g).unwrap());
        let res_c = resource.map(|r| CString::new(r).unwrap());
        let p = |s: &Option<CString>| s.as_ref().map_or(ptr::null(), |s| s.as_ptr());
        let no_logger = fmi2CallbackFunctions {
            logger: None,
            ..*self.slots[slot].callbacks
        };
        let cb: *const fmi2CallbackFunctions = match callbacks {
            0 => &*self.slots[slot].callbacks,
            1 => ptr::null(),
            _ => &no_logger,
        };
        self.note(format!(
            "fmi2Instantiate(name {:?}, type {ty}, guid {:?}, resources {resource:?}, callbacks {}, visible {visible}, loggingOn {logging})",
            name.map(|n| String::from_utf8_lossy(&n[..n.len().min(20)]).into_owned()),
            guid,
            ["ok", "NULL", "NULL logger"][callbacks]
        ));
        let c = unsafe {
            (self.f.fmi2Instantiate)(p(&name_c), ty, p(&guid_c), p(&res_c), cb, visible, logging)
        };
        let messages = self.slots[slot].sink.take();
        self.count(
            Func::Instantiate,
            if c.is_null() { fmi2Error } else { fmi2OK },
        );
        if c.is_null() == valid {
            if !c.is_null() {
                unsafe { (self.f.fmi2FreeInstance)(c) };
            }
            return Err(self.fail(format!(
                "fmi2Instantiate returned {} for {} arguments",
                if c.is_null() { "NULL" } else { "an instance" },
                if valid { "valid" } else { "invalid" }
            )));
        }
        if c.is_null() && callbacks == 0 && !messages.iter().any(|m| m.status == fmi2Error) {
            return Err(self.fail("fmi2Instantiate returned NULL without an error message".into()));
        }
        let s = &mut self.slots[slot];
        s.c = c;
        s.shadow = Shadow {
            mode: if c.is_null() {
                None
            } else {
                Some(Mode::Instantiated)
            },
            time: 0.0,
        };
        s.categories = if logging != 0 {
            ALL_CATEGORIES
        } else {
            STATUS_CATEGORIES
        };
        Ok(())
    }

    /// A value reference: mostly of the function's type, else any, unknown or huge.
    fn vr(&mut self, rng: &mut Rng, ty: &str, plausible: bool) -> u32 {
        let typed: Vec<u32> = VARIABLES
            .iter()
            .filter(|v| v.type_name == ty)
            .map(|v| v.value_reference)
            .collect();
        if plausible || rng.chance(0.7) {
            if let Some(&v) = typed.get(rng.index(typed.len().max(1))) {
                return v;
            }
        }
        match rng.below(10) {
            0..=4 => VARIABLES[rng.index(VARIABLES.len())].value_reference,
            5..=7 => loop {
                let v = rng.below(1000) as u32;
                if spec_of(v).is_none() {
                    break v;
                }
            },
            _ => rng.pick(&[u32::MAX, u32::MAX - 1, 0x8000_0000, 0x7fff_ffff]),
        }
    }

    fn tag_vrs(&mut self, vrs: &[u32], ty: &str) {
        for &v in vrs {
            match spec_of(v) {
                None if v >= 0x7fff_ffff => self.bad("huge value reference"),
                None => self.bad("unknown value reference"),
                Some(s) if s.type_name != ty => self.bad("value reference of another type"),
                _ => {}
            }
        }
    }

    /// A Real: plausible for the variable, or one of the special values.
    fn real(&mut self, rng: &mut Rng, vr: u32, plausible: bool) -> f64 {
        if plausible || rng.chance(0.5) {
            return match vr {
                vr::VOLTAGE => rng.range(0.0, 10.0),
                vr::AMBIENT_TEMPERATURE => rng.range(273.0, 330.0),
                vr::LOAD_FORCE => rng.range(0.0, 20.0),
                vr::RELATIVE_TOLERANCE => 10f64.powf(rng.range(-10.0, -4.0)),
                vr::MAX_WIRE_TEMPERATURE => rng.range(300.0, 500.0),
                _ => {
                    let start = spec_of(vr)
                        .and_then(|s| s.start)
                        .and_then(|s| s.parse::<f64>().ok())
                        .unwrap_or(1.0);
                    start
                        * if plausible {
                            rng.range(0.97, 1.03)
                        } else {
                            rng.range(0.8, 1.25)
                        }
                }
            };
        }
        let random = rng.range(-1e6, 1e6);
        let v = rng.pick(&[
            f64::NAN,
            -f64::NAN,
            f64::from_bits(0x7ff0_0000_0000_0001), // signalling NaN
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            5e-324,
            -5e-324,
            f64::from_bits(0x000f_ffff_ffff_ffff), // the largest denormal
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN,
            1e-300,
            random,
        ]);
        self.tag_value(v);
        v
    }

    fn tag_value(&mut self, v: f64) {
        if !v.is_finite() {
            self.bad("non-finite Real (NaN, ±inf)");
        } else if v != 0.0 && !v.is_normal() {
            self.bad("denormal Real");
        } else if v.abs() >= 1e300 {
            self.bad("huge Real (|x| ≥ 1e300)");
        }
    }

    fn integer(&mut self, rng: &mut Rng, plausible: bool) -> i32 {
        if plausible || rng.chance(0.5) {
            return 1 + rng.below(24) as i32;
        }
        let v = rng.pick(&[0, -1, i32::MIN, i32::MAX, 1_000_000, 65_536]);
        self.bad("Integer out of range");
        v
    }

    /// A list length and how the count relates to it.
    fn lengths(&mut self, rng: &mut Rng, plausible: bool) -> (usize, Count) {
        let len = if plausible {
            1 + rng.index(6)
        } else {
            rng.index(9)
        };
        if plausible {
            return (len, Count::Exact);
        }
        let count = match rng.below(20) {
            0..=12 => Count::Exact,
            13..=14 if len > 0 => Count::Shorter(rng.index(len)),
            15 => Count::NullFirst,
            16 => Count::NullSecond,
            17 => Count::AllNullHuge,
            18 => Count::ZeroNull,
            _ => Count::Exact,
        };
        // An array beside a NULL one is never empty: the FMU may read it
        // before it sees the NULL.
        let len = match count {
            Count::Exact | Count::ZeroNull => len,
            _ => len.max(1),
        };
        (len, count)
    }

    fn tag_count(&mut self, count: Count) {
        match count {
            Count::Shorter(_) => self.bad("count shorter than the arrays"),
            Count::NullFirst | Count::NullSecond => self.bad("NULL array, count > 0"),
            Count::AllNullHuge => self.bad("NULL arrays, huge count"),
            _ => {}
        }
    }

    /// Calls a function that takes an instance, then checks the properties.
    fn call_instance(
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
        let call = func.call().expect("an instance function");
        let disallowed = on_slot && before.mode.is_some_and(|m| !call.allowed_in(m));
        if disallowed {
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
        if disallowed && status != fmi2Error {
            return Err(self.fail(format!(
                "{name} is not allowed in {:?} but returned {}",
                before.mode,
                status_name(status)
            )));
        }
        if on_slot {
            let enabled = self.slots[slot].categories;
            let shown = enabled & (category_bit(status) | LOG_ALL) != 0;
            if status != fmi2OK
                && shown
                && !messages
                    .iter()
                    .any(|m| m.status == status && m.text.contains(&name))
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
        }
        if let Effect::Check(why) = &effect {
            if status == fmi2OK || status == fmi2Warning {
                return Err(self.fail(format!("{name}: {why}")));
            }
        }
        if let Effect::Always(why) = &effect {
            return Err(self.fail(format!("{name}: {why}")));
        }
        // --- the shadow state machine
        if on_slot {
            self.advance_shadow(func, slot, status, &effect);
        }
        Ok(())
    }

    fn advance_shadow(&mut self, func: Func, slot: usize, status: fmi2Status, effect: &Effect) {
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
        match (func, effect) {
            (Func::SetupExperiment, Effect::Time(t)) => s.time = *t,
            (Func::EnterInitializationMode, _) => s.mode = Some(Mode::InitializationMode),
            (Func::ExitInitializationMode, _) => s.mode = Some(Mode::StepComplete),
            (Func::Terminate, _) => s.mode = Some(Mode::Terminated),
            (Func::Reset, _) => {
                *s = Shadow {
                    mode: Some(Mode::Instantiated),
                    time: 0.0,
                }
            }
            (Func::DoStep, Effect::Time(t)) => s.time = *t,
            (Func::SetFMUstate, Effect::Restore(shadow)) => *s = *shadow,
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

    /// Picks the arguments of `func` and calls it on `c`.
    unsafe fn dispatch(
        &mut self,
        func: Func,
        c: fmi2Component,
        slot: usize,
        plausible: bool,
        rng: &mut Rng,
        effect: &mut Effect,
    ) -> Result<fmi2Status, Failed> {
        let f = self.f;
        let shadow = self.slots[slot].shadow;
        Ok(match func {
            Func::SetDebugLogging => {
                let pool: [Option<&CStr>; 8] = [
                    Some(c"logStatusWarning"),
                    Some(c"logStatusError"),
                    Some(c"logEvents"),
                    Some(c"logAll"),
                    Some(c"logStatusDiscard"),
                    Some(c"logNope"),
                    Some(c""),
                    None,
                ];
                let on = rng.pick(&[0, 1, 1, 5]);
                let n = rng.index(4);
                let names: Vec<Option<&CStr>> = (0..n)
                    .map(|_| {
                        if rng.chance(0.8) {
                            pool[rng.index(5)]
                        } else {
                            pool[5 + rng.index(3)]
                        }
                    })
                    .collect();
                let ptrs: Vec<fmi2String> = names
                    .iter()
                    .map(|s| s.map_or(ptr::null(), |s| s.as_ptr()))
                    .collect();
                let (count, arr) = match rng.below(10) {
                    0 if n > 0 => {
                        self.bad("count shorter than the arrays");
                        (rng.index(n), ptrs.as_ptr())
                    }
                    1 => {
                        self.bad("NULL array, count > 0");
                        (1 + rng.index(3), ptr::null())
                    }
                    2 => {
                        self.bad("NULL arrays, huge count");
                        (usize::MAX, ptr::null())
                    }
                    _ => (n, ptrs.as_ptr()),
                };
                let used = &names[..count.min(n)];
                let all_known = !arr.is_null() || count == 0;
                let mut mask = if used.is_empty() { ALL_CATEGORIES } else { 0 };
                let mut known = all_known;
                for name in used {
                    match name.and_then(|s| {
                        LOG_CATEGORIES
                            .iter()
                            .position(|c| c.as_bytes() == s.to_bytes())
                    }) {
                        Some(k) => mask |= 1 << k,
                        None => known = false,
                    }
                }
                if !known && !arr.is_null() {
                    self.bad("unknown or NULL log category");
                }
                self.note(format!(
                    "fmi2SetDebugLogging(on {on}, n {count}, {:?}{})",
                    used.iter()
                        .map(|s| s.map(|s| s.to_string_lossy().into_owned()))
                        .collect::<Vec<_>>(),
                    if arr.is_null() { ", NULL array" } else { "" }
                ));
                if known {
                    *effect = Effect::Categories(on != 0, mask);
                }
                (f.fmi2SetDebugLogging)(c, on, count, arr)
            }
            Func::SetupExperiment => {
                let specials = [
                    0.0,
                    -1.0,
                    1.0,
                    f64::NAN,
                    f64::INFINITY,
                    1e300,
                    5e-324,
                    1e-12,
                ];
                let (tol_on, tol, start, stop_on, stop) = if plausible || rng.chance(0.4) {
                    let tol_on = rng.chance(0.5);
                    (tol_on as i32, 1e-8, 0.0, 0, 0.0)
                } else {
                    let start = if rng.chance(0.5) {
                        0.0
                    } else {
                        rng.pick(&specials)
                    };
                    let stop = if rng.chance(0.5) {
                        start + rng.range(0.0, 100.0)
                    } else {
                        rng.pick(&specials)
                    };
                    let tol = if rng.chance(0.5) {
                        1e-6
                    } else {
                        rng.pick(&specials)
                    };
                    let (to, so) = (rng.pick(&[0, 1, 3]), rng.pick(&[0, 1, -1]));
                    for v in [
                        start,
                        if so != 0 { stop } else { 0.0 },
                        if to != 0 { tol } else { 0.0 },
                    ] {
                        self.tag_value(v);
                    }
                    (to, tol, start, so, stop)
                };
                self.note(format!(
                    "fmi2SetupExperiment(tolDefined {tol_on}, tol {tol:e}, start {start:e}, stopDefined {stop_on}, stop {stop:e})"
                ));
                *effect = Effect::Time(start);
                (f.fmi2SetupExperiment)(c, tol_on, tol, start, stop_on, stop)
            }
            Func::EnterInitializationMode => {
                self.note("fmi2EnterInitializationMode()".into());
                (f.fmi2EnterInitializationMode)(c)
            }
            Func::ExitInitializationMode => {
                self.note("fmi2ExitInitializationMode()".into());
                (f.fmi2ExitInitializationMode)(c)
            }
            Func::Terminate => {
                self.note("fmi2Terminate()".into());
                (f.fmi2Terminate)(c)
            }
            Func::Reset => {
                self.note("fmi2Reset()".into());
                (f.fmi2Reset)(c)
            }
            Func::CancelStep => {
                self.note("fmi2CancelStep()".into());
                (f.fmi2CancelStep)(c)
            }
            Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => {
                self.get_values(func, c, plausible, rng, effect)
            }
            Func::SetReal | Func::SetInteger | Func::SetBoolean | Func::SetString => {
                self.set_values(func, c, shadow, plausible, rng, effect)
            }
            Func::GetFMUstate => {
                let (mut cell, kind, reuse) = self.state_cell(rng, c, slot, plausible);
                self.note(format!("fmi2GetFMUstate({kind})"));
                let arg: *mut fmi2FMUstate = if kind == "NULL FMUstate*" {
                    ptr::null_mut()
                } else {
                    &mut cell
                };
                let s = (f.fmi2GetFMUstate)(c, arg);
                if s == fmi2OK {
                    match reuse {
                        StateUse::New => {
                            if cell.is_null() {
                                *effect = Effect::Always("fmi2OK but no state".into());
                            } else {
                                self.states.push(SavedState {
                                    ptr: cell,
                                    owner: slot,
                                    shadow,
                                });
                            }
                        }
                        StateUse::Existing(k) => {
                            self.states[k].ptr = cell;
                            self.states[k].shadow = shadow;
                        }
                        StateUse::Foreign => {
                            *effect =
                                Effect::Always("fmi2OK with a foreign pointer to reuse".into())
                        }
                    }
                } else if reuse == StateUse::Foreign
                    && kind != "NULL FMUstate*"
                    && cell != self.foreign_of(kind, c)
                {
                    *effect =
                        Effect::Always("a rejected call changed the FMUstate argument".into());
                }
                s
            }
            Func::SetFMUstate => {
                let (p, kind, which) = self.state_arg(rng, c, plausible);
                self.note(format!("fmi2SetFMUstate({kind})"));
                let s = (f.fmi2SetFMUstate)(c, p);
                match which {
                    StateUse::Existing(k) => {
                        let saved = self.states[k].shadow;
                        *effect = Effect::Restore(Shadow {
                            mode: saved.mode,
                            time: saved.time,
                        });
                    }
                    _ => *effect = Effect::Check("accepted a NULL or foreign FMU state".into()),
                }
                s
            }
            Func::FreeFMUstate => {
                let (mut cell, kind, which) = self.state_cell(rng, c, slot, false);
                let kind = if kind == "new (NULL)" {
                    "NULL state (no-op)"
                } else {
                    kind
                };
                self.note(format!("fmi2FreeFMUstate({kind})"));
                let arg: *mut fmi2FMUstate = if kind == "NULL FMUstate*" {
                    ptr::null_mut()
                } else {
                    &mut cell
                };
                let s = (f.fmi2FreeFMUstate)(c, arg);
                match which {
                    StateUse::Existing(k) if s == fmi2OK => {
                        if !cell.is_null() {
                            *effect = Effect::Always("fmi2OK but *FMUstate not set to NULL".into());
                        }
                        self.states.swap_remove(k);
                    }
                    StateUse::Foreign if kind != "NULL FMUstate*" => {
                        *effect = Effect::Check("freed a foreign pointer".into());
                    }
                    _ => {}
                }
                s
            }
            Func::SerializedFMUstateSize => {
                let (p, kind, _) = self.state_arg(rng, c, false);
                let null_out = rng.chance(0.1);
                if null_out {
                    self.bad("NULL pointer argument");
                }
                self.note(format!(
                    "fmi2SerializedFMUstateSize({kind}, size {})",
                    if null_out { "NULL" } else { "ok" }
                ));
                let mut size: size_t = 0;
                let s = (f.fmi2SerializedFMUstateSize)(
                    c,
                    p,
                    if null_out { ptr::null_mut() } else { &mut size },
                );
                if s == fmi2OK && !null_out && !(32..10_000_000).contains(&size) {
                    *effect = Effect::Always(format!("implausible size {size}"));
                }
                s
            }
            Func::SerializeFMUstate => self.serialize(c, slot, plausible, rng, effect)?,
            Func::DeSerializeFMUstate => self.deserialize(c, slot, plausible, rng, effect),
            Func::GetDirectionalDerivative => {
                let (nu, cu) = self.lengths(rng, plausible);
                let (nk, ck) = self.lengths(rng, plausible);
                let unknowns: Vec<u32> = (0..nu).map(|_| self.vr(rng, "Real", plausible)).collect();
                let knowns: Vec<u32> = (0..nk)
                    .map(|_| {
                        if plausible || rng.chance(0.5) {
                            rng.pick(&[vr::VOLTAGE, vr::LOAD_FORCE, vr::AMBIENT_TEMPERATURE])
                        } else {
                            self.vr(rng, "Real", false)
                        }
                    })
                    .collect();
                let dv: Vec<f64> = (0..nk)
                    .map(|_| self.real(rng, vr::VOLTAGE, plausible))
                    .collect();
                self.tag_vrs(&unknowns, "Real");
                self.tag_vrs(&knowns, "Real");
                self.tag_count(cu);
                self.tag_count(ck);
                let mut out = vec![f64::from_bits(CANARY_F64); nu + 4];
                let (u_n, u0, o0) = cu.apply(nu);
                let (k_n, k0, d0) = ck.apply(nk);
                // A huge count is only ever passed with every array NULL.
                let huge = u_n == usize::MAX || k_n == usize::MAX;
                let u_p = cp(u0 || huge, unknowns.as_ptr());
                let o_p = mp(o0 || huge, out.as_mut_ptr());
                let k_p = cp(k0 || huge, knowns.as_ptr());
                let d_p = cp(d0 || huge, dv.as_ptr());
                self.note(format!(
                    "fmi2GetDirectionalDerivative(unknowns {:?} n {u_n}, knowns {:?} n {k_n}, dv {dv:?})",
                    &unknowns, &knowns
                ));
                let s = (f.fmi2GetDirectionalDerivative)(c, u_p, u_n, k_p, k_n, d_p, o_p);
                if (s == fmi2OK || s == fmi2Warning) && !o_p.is_null() {
                    check_reals(&out, u_n, effect, "dvUnknown");
                }
                s
            }
            Func::SetRealInputDerivatives | Func::GetRealOutputDerivatives => {
                let get = func == Func::GetRealOutputDerivatives;
                let (n, count) = self.lengths(rng, plausible);
                let vrs: Vec<u32> = (0..n)
                    .map(|_| {
                        if get && (plausible || rng.chance(0.5)) {
                            rng.pick(&OUTPUTS)
                        } else if !get && (plausible || rng.chance(0.5)) {
                            rng.pick(&[vr::VOLTAGE, vr::LOAD_FORCE, vr::AMBIENT_TEMPERATURE])
                        } else {
                            self.vr(rng, "Real", false)
                        }
                    })
                    .collect();
                let orders: Vec<i32> = (0..n)
                    .map(|_| {
                        if plausible || rng.chance(0.7) {
                            1
                        } else {
                            self.bad("unsupported derivative order");
                            rng.pick(&[0, 2, -1, i32::MAX, i32::MIN])
                        }
                    })
                    .collect();
                self.tag_vrs(&vrs, "Real");
                self.tag_count(count);
                if get {
                    let mut out = vec![f64::from_bits(CANARY_F64); n + 4];
                    let (k, v0, o0) = count.apply(n);
                    let (vp, op) = (cp(v0, vrs.as_ptr()), mp(o0, out.as_mut_ptr()));
                    let orders_p = cp(k == usize::MAX || (v0 && rng.chance(0.5)), orders.as_ptr());
                    self.note(format!(
                        "fmi2GetRealOutputDerivatives({vrs:?}, n {k}, orders {orders:?})"
                    ));
                    let s = (f.fmi2GetRealOutputDerivatives)(c, vp, k, orders_p, op);
                    if (s == fmi2OK || s == fmi2Warning) && !op.is_null() {
                        check_reals(&out, k, effect, "derivatives");
                    }
                    s
                } else {
                    let values: Vec<f64> = (0..n)
                        .map(|_| {
                            if plausible {
                                rng.range(-1.0, 1.0)
                            } else {
                                self.real(rng, 0, false)
                            }
                        })
                        .collect();
                    let (k, v0, x0) = count.apply(n);
                    let (vp, valp) = (cp(v0, vrs.as_ptr()), cp(x0, values.as_ptr()));
                    let orders_p = cp(k == usize::MAX, orders.as_ptr());
                    self.note(format!(
                        "fmi2SetRealInputDerivatives({vrs:?}, n {k}, orders {orders:?}, values {values:?})"
                    ));
                    (f.fmi2SetRealInputDerivatives)(c, vp, k, orders_p, valp)
                }
            }
            Func::DoStep => {
                let t = if plausible || rng.chance(0.75) {
                    shadow.time
                } else {
                    self.bad("communication point ≠ instance time");
                    rng.pick(&[
                        shadow.time + 1.0,
                        shadow.time - 0.5,
                        f64::NAN,
                        f64::INFINITY,
                        -1e300,
                        shadow.time * (1.0 + 1e-3) + 1e-3,
                    ])
                };
                let h = if plausible || rng.chance(0.6) {
                    rng.pick(&[0.001, 0.01, 0.05, 0.1, 0.25, 0.5, 1.0])
                } else {
                    let h = rng.pick(&[
                        0.0,
                        -0.0,
                        -0.1,
                        -1e300,
                        f64::NEG_INFINITY,
                        f64::NAN,
                        f64::INFINITY,
                        5e-324,
                        1e-300,
                        1e-12,
                        1e-9,
                        1e3,
                        1e6,
                        1e300,
                        f64::MAX,
                    ]);
                    if h.is_nan() || h.is_infinite() {
                        self.bad("non-finite step size");
                    } else if h <= 0.0 {
                        self.bad("zero or negative step size");
                    } else if h < 1e-6 {
                        self.bad("tiny step size (< 1e-6 s)");
                    } else {
                        self.bad("huge step size (≥ 1e3 s)");
                    }
                    h
                };
                let nsp = rng.pick(&[0, 1, 2]);
                self.note(format!("fmi2DoStep(t {t:e}, h {h:e}, noSetPrior {nsp})"));
                *effect = Effect::Time(shadow.time + h);
                (f.fmi2DoStep)(c, t, h, nsp)
            }
            Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => {
                let kind = if plausible || rng.chance(0.8) {
                    rng.below(4) as i32
                } else {
                    self.bad("unknown fmi2StatusKind");
                    rng.pick(&[4, -1, i32::MAX, i32::MIN])
                };
                let null_out = !plausible && rng.chance(0.1);
                if null_out {
                    self.bad("NULL pointer argument");
                }
                self.note(format!(
                    "{}(kind {kind}{})",
                    func.name(),
                    if null_out { ", NULL value" } else { "" }
                ));
                let mut word = [CANARY_F64; 2];
                let out = if null_out {
                    ptr::null_mut()
                } else {
                    word.as_mut_ptr().cast::<c_void>()
                };
                let s = match func {
                    Func::GetStatus => (f.fmi2GetStatus)(c, kind, out.cast()),
                    Func::GetRealStatus => (f.fmi2GetRealStatus)(c, kind, out.cast()),
                    Func::GetIntegerStatus => (f.fmi2GetIntegerStatus)(c, kind, out.cast()),
                    Func::GetBooleanStatus => (f.fmi2GetBooleanStatus)(c, kind, out.cast()),
                    _ => (f.fmi2GetStringStatus)(c, kind, out.cast()),
                };
                if word[1] != CANARY_F64 {
                    *effect = Effect::Always("wrote past the status value".into());
                }
                if s == fmi2OK
                    && func == Func::GetRealStatus
                    && !f64::from_bits(word[0]).is_finite()
                {
                    *effect = Effect::Always(format!(
                        "non-finite Real status {}",
                        f64::from_bits(word[0])
                    ));
                }
                if s == fmi2OK && func == Func::GetStringStatus && !null_out {
                    let p = word[0] as usize as fmi2String;
                    if p.is_null() || word[0] == CANARY_F64 {
                        *effect = Effect::Always("fmi2OK but no string".into());
                    }
                }
                s
            }
            Func::GetTypesPlatform | Func::GetVersion | Func::Instantiate | Func::FreeInstance => {
                unreachable!("handled in exec")
            }
        })
    }

    /// The foreign pointer a `state_cell` of this kind holds.
    fn foreign_of(&mut self, kind: &str, c: fmi2Component) -> fmi2FMUstate {
        match kind {
            "zeroed memory" => self.foreign_zero.as_mut_ptr().cast(),
            "random memory" => self.foreign_random.as_mut_ptr().cast(),
            _ => c,
        }
    }

    /// An FMUstate cell for fmi2GetFMUstate / fmi2FreeFMUstate /
    /// fmi2DeSerializeFMUstate: NULL (new), an existing state, a foreign
    /// pointer, or (kind "NULL FMUstate*") no cell at all.
    fn state_cell(
        &mut self,
        rng: &mut Rng,
        c: fmi2Component,
        _slot: usize,
        plausible: bool,
    ) -> (fmi2FMUstate, &'static str, StateUse) {
        let r = if plausible {
            rng.below(10)
        } else {
            rng.below(20)
        };
        if r < 5 && self.states.len() < MAX_STATES {
            return (ptr::null_mut(), "new (NULL)", StateUse::New);
        }
        if r < 10 && !self.states.is_empty() {
            let k = rng.index(self.states.len());
            return (self.states[k].ptr, "existing state", StateUse::Existing(k));
        }
        if r < 10 {
            return (ptr::null_mut(), "new (NULL)", StateUse::New);
        }
        match r {
            10..=12 => {
                self.bad("NULL pointer argument");
                (ptr::null_mut(), "NULL FMUstate*", StateUse::Foreign)
            }
            13..=14 => {
                self.bad("foreign FMU state (zeroed memory)");
                (
                    self.foreign_zero.as_mut_ptr().cast(),
                    "zeroed memory",
                    StateUse::Foreign,
                )
            }
            15..=16 => {
                self.bad("foreign FMU state (random memory)");
                (
                    self.foreign_random.as_mut_ptr().cast(),
                    "random memory",
                    StateUse::Foreign,
                )
            }
            17..=18 if !c.is_null() => {
                self.bad("component passed as FMU state");
                (c, "the component", StateUse::Foreign)
            }
            _ => {
                if self.states.len() < MAX_STATES {
                    (ptr::null_mut(), "new (NULL)", StateUse::New)
                } else {
                    let k = rng.index(self.states.len());
                    (self.states[k].ptr, "existing state", StateUse::Existing(k))
                }
            }
        }
    }

    /// An FMUstate argument (by value): an existing state, NULL or foreign.
    fn state_arg(
        &mut self,
        rng: &mut Rng,
        c: fmi2Component,
        plausible: bool,
    ) -> (fmi2FMUstate, &'static str, StateUse) {
        let r = rng.below(if plausible { 10 } else { 14 });
        if r < 10 && !self.states.is_empty() {
            let k = rng.index(self.states.len());
            return (self.states[k].ptr, "existing state", StateUse::Existing(k));
        }
        match r {
            11 => {
                self.bad("foreign FMU state (zeroed memory)");
                (
                    self.foreign_zero.as_mut_ptr().cast(),
                    "zeroed memory",
                    StateUse::Foreign,
                )
            }
            12 => {
                self.bad("foreign FMU state (random memory)");
                (
                    self.foreign_random.as_mut_ptr().cast(),
                    "random memory",
                    StateUse::Foreign,
                )
            }
            13 if !c.is_null() => {
                self.bad("component passed as FMU state");
                (c, "the component", StateUse::Foreign)
            }
            _ => {
                self.bad("NULL pointer argument");
                (ptr::null_mut(), "NULL state", StateUse::Foreign)
            }
        }
    }

    unsafe fn get_values(
        &mut self,
        func: Func,
        c: fmi2Component,
        plausible: bool,
        rng: &mut Rng,
        effect: &mut Effect,
    ) -> fmi2Status {
        let ty = match func {
            Func::GetReal => "Real",
            Func::GetInteger => "Integer",
            Func::GetBoolean => "Boolean",
            _ => "String",
        };
        let (n, count) = self.lengths(rng, plausible);
        let vrs: Vec<u32> = (0..n)
            .map(|_| {
                if plausible && func == Func::GetReal {
                    rng.pick(&real_vrs())
                } else {
                    self.vr(rng, ty, plausible)
                }
            })
            .collect();
        self.tag_vrs(&vrs, ty);
        self.tag_count(count);
        let mut out = vec![CANARY_F64; n + 4];
        let (k, v0, o0) = count.apply(n);
        let (vp, op) = (cp(v0, vrs.as_ptr()), mp(o0, out.as_mut_ptr()));
        self.note(format!(
            "{}({vrs:?}, n {k}{})",
            func.name(),
            count.describe()
        ));
        let f = self.f;
        let s = match func {
            Func::GetReal => (f.fmi2GetReal)(c, vp, k, op.cast()),
            Func::GetInteger => {
                let mut ints = vec![CANARY_I32; n + 4];
                let s = (f.fmi2GetInteger)(c, vp, k, mp(o0, ints.as_mut_ptr()));
                if ints[k.min(n)..].iter().any(|&v| v != CANARY_I32) {
                    *effect = Effect::Always("wrote past nvr".into());
                }
                return self.typed_ok(s, &vrs[..k.min(n)], ty, effect);
            }
            Func::GetBoolean => {
                let mut bools = vec![CANARY_I32; n + 4];
                let s = (f.fmi2GetBoolean)(c, vp, k, mp(o0, bools.as_mut_ptr()));
                if bools[k.min(n)..].iter().any(|&v| v != CANARY_I32) {
                    *effect = Effect::Always("wrote past nvr".into());
                }
                return self.typed_ok(s, &vrs[..k.min(n)], ty, effect);
            }
            _ => (f.fmi2GetString)(c, vp, k, op.cast()),
        };
        let written = k.min(n);
        if out[written..].iter().any(|&v| v != CANARY_F64) {
            *effect = Effect::Always("wrote past nvr".into());
        }
        if (s == fmi2OK || s == fmi2Warning) && func == Func::GetReal && !op.is_null() {
            let values: Vec<f64> = out.iter().map(|&b| f64::from_bits(b)).collect();
            check_reals(&values, written, effect, "value");
            if s == fmi2OK {
                if let Effect::Always(why) = effect {
                    let named: Vec<&str> = vrs[..written]
                        .iter()
                        .map(|&v| spec_of(v).map_or("?", |s| s.name))
                        .collect();
                    *why = format!("{why} (variables {named:?})");
                }
            }
        }
        self.typed_ok(s, &vrs[..written], ty, effect)
    }

    /// An OK get or set must only name variables of its type.
    fn typed_ok(
        &mut self,
        s: fmi2Status,
        vrs: &[u32],
        ty: &str,
        effect: &mut Effect,
    ) -> fmi2Status {
        if (s == fmi2OK || s == fmi2Warning)
            && vrs
                .iter()
                .any(|&v| spec_of(v).is_none_or(|sp| sp.type_name != ty))
            && !matches!(effect, Effect::Always(_))
        {
            *effect = Effect::Always(format!(
                "returned {} for a list with unknown or wrongly typed references",
                status_name(s)
            ));
        }
        s
    }

    unsafe fn set_values(
        &mut self,
        func: Func,
        c: fmi2Component,
        shadow: Shadow,
        plausible: bool,
        rng: &mut Rng,
        effect: &mut Effect,
    ) -> fmi2Status {
        let ty = match func {
            Func::SetReal => "Real",
            Func::SetInteger => "Integer",
            Func::SetBoolean => "Boolean",
            _ => "String",
        };
        let (n, count) = self.lengths(rng, plausible);
        let settable: Vec<u32> = VARIABLES
            .iter()
            .filter(|v| {
                v.type_name == "Real"
                    && (v.causality == "input"
                        || (v.causality == "parameter"
                            && matches!(
                                shadow.mode,
                                Some(Mode::Instantiated | Mode::InitializationMode)
                            )))
            })
            .map(|v| v.value_reference)
            .collect();
        let vrs: Vec<u32> = (0..n)
            .map(|_| {
                if plausible && func == Func::SetReal {
                    // Mostly the inputs; a parameter now and then.
                    if rng.chance(0.8) {
                        rng.pick(&[
                            vr::VOLTAGE,
                            vr::VOLTAGE,
                            vr::LOAD_FORCE,
                            vr::AMBIENT_TEMPERATURE,
                        ])
                    } else {
                        rng.pick(&settable)
                    }
                } else {
                    self.vr(rng, ty, plausible)
                }
            })
            .collect();
        self.tag_vrs(&vrs, ty);
        self.tag_count(count);
        for &v in &vrs {
            if let Some(s) = spec_of(v) {
                if !matches!(s.causality, "input" | "parameter") {
                    self.bad("set of an output, local or the time");
                }
            }
        }
        let f = self.f;
        let s = match func {
            Func::SetReal => {
                let values: Vec<f64> = vrs.iter().map(|&v| self.real(rng, v, plausible)).collect();
                let (k, v0, x0) = count.apply(n);
                let (vp, valp) = (cp(v0, vrs.as_ptr()), cp(x0, values.as_ptr()));
                self.note(format!(
                    "fmi2SetReal({vrs:?}, n {k}{}, {values:?})",
                    count.describe()
                ));
                (f.fmi2SetReal)(c, vp, k, valp)
            }
            Func::SetInteger => {
                let values: Vec<i32> = (0..n).map(|_| self.integer(rng, plausible)).collect();
                let (k, v0, x0) = count.apply(n);
                let (vp, valp) = (cp(v0, vrs.as_ptr()), cp(x0, values.as_ptr()));
                self.note(format!(
                    "fmi2SetInteger({vrs:?}, n {k}{}, {values:?})",
                    count.describe()
                ));
                (f.fmi2SetInteger)(c, vp, k, valp)
            }
            Func::SetBoolean => {
                let values: Vec<i32> = (0..n).map(|_| rng.pick(&[0, 1, 2, -1])).collect();
                let (k, v0, x0) = count.apply(n);
                let (vp, valp) = (cp(v0, vrs.as_ptr()), cp(x0, values.as_ptr()));
                self.note(format!(
                    "fmi2SetBoolean({vrs:?}, n {k}{}, {values:?})",
                    count.describe()
                ));
                (f.fmi2SetBoolean)(c, vp, k, valp)
            }
            _ => {
                let long = CString::new("s".repeat(4096)).unwrap();
                let pool = [c"", c"x", c"%s%n%d", c"#r1#"];
                let values: Vec<fmi2String> = (0..n)
                    .map(|_| match rng.below(6) {
                        0..=3 => pool[rng.index(4)].as_ptr(),
                        4 => long.as_ptr(),
                        _ => ptr::null(),
                    })
                    .collect();
                let (k, v0, x0) = count.apply(n);
                let (vp, valp) = (cp(v0, vrs.as_ptr()), cp(x0, values.as_ptr()));
                self.note(format!("fmi2SetString({vrs:?}, n {k}{})", count.describe()));
                (f.fmi2SetString)(c, vp, k, valp)
            }
        };
        let (k, _, _) = count.apply(n);
        self.typed_ok(s, &vrs[..k.min(n)], ty, effect)
    }

    unsafe fn serialize(
        &mut self,
        c: fmi2Component,
        _slot: usize,
        plausible: bool,
        rng: &mut Rng,
        effect: &mut Effect,
    ) -> Result<fmi2Status, Failed> {
        let f = self.f;
        let (p, kind, which) = self.state_arg(rng, c, plausible);
        let mut size: size_t = 0;
        let s0 = (f.fmi2SerializedFMUstateSize)(c, p, &mut size);
        let (len, pass, how, buffer_null) = if s0 != fmi2OK {
            (64, 64, "size unknown", false)
        } else if plausible {
            (size, size, "exact", false)
        } else {
            match rng.below(10) {
                0..=5 => (size, size, "exact", false),
                6 => {
                    self.bad("serialize size ≠ state size");
                    let less = rng.index(size);
                    (size, less, "smaller", false)
                }
                7 => {
                    self.bad("serialize size ≠ state size");
                    (size + 100, size + 1 + rng.index(100), "larger", false)
                }
                8 => {
                    self.bad("NULL pointer argument");
                    (0, size, "NULL buffer", true)
                }
                _ => (0, 0, "NULL buffer, size 0", true),
            }
        };
        self.note(format!(
            "fmi2SerializeFMUstate({kind}, {how}: buffer {len}, size {pass}) [size query: {}]",
            status_name(s0)
        ));
        if s0 == fmi2Fatal {
            return Ok(s0);
        }
        let mut buffer = vec![0xA5u8; len.max(1)];
        let bp: *mut fmi2Byte = if buffer_null {
            ptr::null_mut()
        } else {
            buffer.as_mut_ptr().cast()
        };
        let s = (f.fmi2SerializeFMUstate)(c, p, bp, pass);
        if s == fmi2OK {
            if let StateUse::Existing(k) = which {
                buffer.truncate(pass);
                let shadow = self.states[k].shadow;
                if self.bytes.len() >= MAX_BYTES {
                    let j = rng.index(self.bytes.len());
                    self.bytes.swap_remove(j);
                }
                self.bytes.push(SavedBytes {
                    bytes: buffer,
                    shadow,
                });
            } else {
                *effect = Effect::Always("serialized a NULL or foreign state".into());
            }
        }
        if s0 == fmi2OK && s == fmi2OK && pass != size {
            *effect = Effect::Always(format!(
                "fmi2OK with size {pass} for a state of {size} bytes"
            ));
        }
        Ok(s)
    }

    unsafe fn deserialize(
        &mut self,
        c: fmi2Component,
        slot: usize,
        plausible: bool,
        rng: &mut Rng,
        effect: &mut Effect,
    ) -> fmi2Status {
        let f = self.f;
        let pick = if plausible { 0 } else { rng.below(10) };
        let mut shadow = None;
        let mut mutated = false;
        let (bytes, how): (Option<Vec<u8>>, String) = match pick {
            0..=4 if !self.bytes.is_empty() => {
                let k = rng.index(self.bytes.len());
                shadow = Some(self.bytes[k].shadow);
                (Some(self.bytes[k].bytes.clone()), "saved bytes".into())
            }
            5..=6 if !self.bytes.is_empty() => {
                let k = rng.index(self.bytes.len());
                let mut b = self.bytes[k].bytes.clone();
                mutated = true;
                self.bad("corrupted serialized state");
                let how = match rng.below(5) {
                    0 => {
                        let i = rng.index(b.len() * 8);
                        b[i / 8] ^= 1 << (i % 8);
                        format!("bit {i} flipped")
                    }
                    1 => {
                        let n = rng.index(b.len());
                        b.truncate(n);
                        format!("truncated to {n}")
                    }
                    2 => {
                        b.extend((0..1 + rng.index(64)).map(|_| rng.next() as u8));
                        "garbage appended".into()
                    }
                    3 => {
                        b[8] = b[8].wrapping_add(1 + rng.index(255) as u8);
                        "version changed".into()
                    }
                    _ => {
                        let i = rng.index(b.len());
                        b[i] ^= 1 + rng.below(255) as u8; // never the same byte
                        format!("byte {i} replaced")
                    }
                };
                (Some(b), how)
            }
            7 => {
                self.bad("NULL pointer argument");
                (None, "NULL bytes, size > 0".into())
            }
            8 => {
                self.bad("random serialized bytes");
                let n = rng.index(300);
                let mut b: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
                if rng.chance(0.5) && n >= 8 {
                    b[..8].copy_from_slice(b"SMAFMUS\0");
                }
                (Some(b), format!("{n} random bytes"))
            }
            _ => {
                self.bad("random serialized bytes");
                (Some(Vec::new()), "empty".into())
            }
        };
        let (mut cell, kind, reuse) = self.state_cell(rng, c, slot, plausible);
        self.note(format!("fmi2DeSerializeFMUstate({how}, into {kind})"));
        let (bp, n): (*const fmi2Byte, usize) = match &bytes {
            Some(b) => (b.as_ptr().cast(), b.len()),
            None => (ptr::null(), rng.pick(&[1, 100, usize::MAX])),
        };
        let arg: *mut fmi2FMUstate = if kind == "NULL FMUstate*" {
            ptr::null_mut()
        } else {
            &mut cell
        };
        let s = (f.fmi2DeSerializeFMUstate)(c, bp, n, arg);
        if s == fmi2OK {
            if mutated {
                self.figures.mutated_states_accepted += 1;
            }
            let shadow = if mutated {
                Shadow {
                    mode: None,
                    time: f64::NAN,
                }
            } else {
                shadow.unwrap_or(Shadow {
                    mode: None,
                    time: f64::NAN,
                })
            };
            match reuse {
                StateUse::New => self.states.push(SavedState {
                    ptr: cell,
                    owner: slot,
                    shadow,
                }),
                StateUse::Existing(k) => {
                    self.states[k].ptr = cell;
                    self.states[k].shadow = shadow;
                }
                StateUse::Foreign => {
                    *effect = Effect::Always("fmi2OK with a foreign FMUstate to reuse".into())
                }
            }
            if bytes.is_none() {
                *effect = Effect::Always("fmi2OK for NULL bytes".into());
            }
        }
        s
    }
}

fn cp<T>(null: bool, p: *const T) -> *const T {
    if null {
        ptr::null()
    } else {
        p
    }
}

fn mp<T>(null: bool, p: *mut T) -> *mut T {
    if null {
        ptr::null_mut()
    } else {
        p
    }
}

const CANARY_F64: u64 = 0x7ff4_dead_beef_0001;
const CANARY_I32: i32 = 0x5a5a_5a5a;

/// How a call's count relates to its arrays.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Count {
    Exact,
    /// A count below the arrays' length (legal: the rest is ignored).
    Shorter(usize),
    /// The first array NULL, count > 0.
    NullFirst,
    /// The second array NULL, count > 0.
    NullSecond,
    /// Every array NULL and a huge count.
    AllNullHuge,
    /// Count 0 and NULL arrays (legal).
    ZeroNull,
}

impl Count {
    /// The count to pass and whether the first / second array is NULL.
    fn apply(self, n: usize) -> (usize, bool, bool) {
        match self {
            Count::Exact => (n, false, false),
            Count::Shorter(k) => (k, false, false),
            Count::NullFirst => (n, true, false),
            Count::NullSecond => (n, false, true),
            Count::AllNullHuge => (usize::MAX, true, true),
            Count::ZeroNull => (0, true, true),
        }
    }

    fn describe(self) -> &'static str {
        match self {
            Count::Exact => "",
            Count::Shorter(_) => " (shorter than the arrays)",
            Count::NullFirst => " (vr NULL)",
            Count::NullSecond => " (values NULL)",
            Count::AllNullHuge => " (all NULL, huge n)",
            Count::ZeroNull => " (all NULL, n 0)",
        }
    }
}

/// Which state an FMUstate argument refers to.
#[derive(Clone, Copy, Debug, PartialEq)]
enum StateUse {
    New,
    Existing(usize),
    Foreign,
}

/// What a call did, for the shadow and the checks that need its result.
enum Effect {
    None,
    Time(f64),
    Restore(Shadow),
    Categories(bool, u32),
    /// A violation if the call succeeded.
    Check(String),
    /// A violation whatever the call returned.
    Always(String),
}

fn check_reals(out: &[f64], n: usize, effect: &mut Effect, what: &str) {
    if let Some(k) = out[..n].iter().position(|v| !v.is_finite()) {
        *effect = Effect::Always(format!("{what}[{k}] = {} returned as fmi2OK", out[k]));
    }
    if out[n..].iter().any(|v| v.to_bits() != CANARY_F64) {
        *effect = Effect::Always("wrote past nvr".into());
    }
}

// ----------------------------------------------------------- a sequence

/// Runs one sequence; at the end, fmi2Reset and the reference run on every
/// live instance, then everything freed.
fn run_sequence(h: &mut Harness, ops: &[Op]) -> Result<(), Failed> {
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
        let got = unsafe { reference_run(h.f, c) }.map_err(|e| {
            let m: Vec<String> = h.slots[slot]
                .sink
                .take()
                .into_iter()
                .map(|m| m.text)
                .collect();
            h.fail(format!("{e} {m:?}"))
        })?;
        if got != fresh_reference() {
            let k = got
                .iter()
                .zip(fresh_reference())
                .position(|(a, b)| a != b)
                .unwrap_or(0);
            return Err(h.fail(format!(
                "after fmi2Reset the reference run differs from a fresh instance's at step {}, output {} ({} vs {})",
                k / OUTPUTS.len(),
                k % OUTPUTS.len(),
                f64::from_bits(got[k]),
                f64::from_bits(fresh_reference()[k])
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

fn sequence(base: u64, k: u64, max_len: usize) -> Vec<Op> {
    let mut seed = Rng::new(base ^ k.wrapping_mul(0xd1b5_4a32_d192_ed03));
    let mut rng = Rng::new(seed.next());
    generate(&mut rng, max_len)
}

/// Replays `ops` in a fresh harness.
fn replay(ops: &[Op], verbose: bool) -> (Result<(), Failed>, Figures) {
    let mut h = Harness::new(Arc::new(Mutex::new(String::new())), verbose);
    let r = run_sequence(&mut h, ops);
    if r.is_err() {
        // Free what is left without checks.
        for slot in 0..SLOTS {
            let _ = h.retire(slot);
        }
    }
    (r, h.figures)
}

/// Removes calls while the sequence still fails; returns the shortest.
fn shrink(mut ops: Vec<Op>) -> (Vec<Op>, Failed) {
    let mut last = replay(&ops, false).0.expect_err("fails");
    // Passes until nothing more can go (a Natural call depends on the
    // state, so a removal can make an earlier one removable).
    loop {
        let before = ops.len();
        let mut k = ops.len();
        while k > 0 && ops.len() > 1 {
            k -= 1;
            let mut fewer = ops.clone();
            fewer.remove(k);
            if let Err(why) = replay(&fewer, false).0 {
                ops = fewer;
                last = why;
            }
        }
        if ops.len() == before {
            break;
        }
    }
    (ops, last)
}

#[test]
fn random_call_sequences_never_crash_and_always_answer() {
    let cases = env_u64("SMA_FUZZ_CASES", 1000);
    let max_len = env_u64("SMA_FUZZ_LEN", 40).max(1) as usize;
    let base = env_u64("SMA_FUZZ_SEED", 0x5a4d_4655_5a5a_0005);
    let verbose = env_u64("SMA_FUZZ_VERBOSE", 0) != 0;
    let threads = env_u64(
        "SMA_FUZZ_THREADS",
        std::thread::available_parallelism().map_or(1, |n| n.get() as u64),
    )
    .max(1);
    let timeout = env_u64("SMA_FUZZ_TIMEOUT", 60);
    let only = std::env::var("SMA_FUZZ_ONLY")
        .ok()
        .and_then(|v| v.parse::<u64>().ok());
    let _ = fresh_reference();

    let started = Instant::now();
    let next = AtomicU64::new(0);
    let stop = AtomicBool::new(false);
    let failure: Mutex<Option<(u64, Vec<Op>, Failed)>> = Mutex::new(None);
    // SMA_FUZZ_KEEP_GOING=1: record failing sequences and go on (for long
    // local runs); the test still fails at the end.
    let keep_going = env_u64("SMA_FUZZ_KEEP_GOING", 0) != 0;
    let failed: Mutex<Vec<(u64, String)>> = Mutex::new(Vec::new());
    let totals = Mutex::new(Figures::default());
    let done = AtomicU64::new(0);
    let workers_left = AtomicU64::new(threads);
    let (list, count): (Vec<u64>, u64) = match only {
        Some(k) => (vec![k], 1),
        None => (Vec::new(), cases),
    };
    // Per worker: (sequence index, start time in ms since `started`, call).
    let watch: Vec<(AtomicU64, AtomicU64, Arc<Mutex<String>>)> = (0..threads)
        .map(|_| {
            (
                AtomicU64::new(u64::MAX),
                AtomicU64::new(0),
                Arc::new(Mutex::new(String::new())),
            )
        })
        .collect();
    std::thread::scope(|scope| {
        for w in 0..threads as usize {
            let failed = &failed;
            let (next, stop, failure, totals, list, watch, done, left) = (
                &next,
                &stop,
                &failure,
                &totals,
                &list,
                &watch,
                &done,
                &workers_left,
            );
            scope.spawn(move || {
                struct Leave<'a>(&'a AtomicU64);
                impl Drop for Leave<'_> {
                    fn drop(&mut self) {
                        self.0.fetch_sub(1, Ordering::Relaxed);
                    }
                }
                let _leave = Leave(left);
                let mut figures = Figures::default();
                loop {
                    if stop.load(Ordering::Relaxed) {
                        break;
                    }
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= count {
                        break;
                    }
                    let k = if list.is_empty() { i } else { list[i as usize] };
                    let ops = sequence(base, k, max_len);
                    watch[w]
                        .1
                        .store(started.elapsed().as_millis() as u64, Ordering::Relaxed);
                    watch[w].0.store(k, Ordering::Relaxed);
                    if verbose {
                        eprintln!("sequence {k}:");
                    }
                    let mut h = Harness::new(watch[w].2.clone(), verbose);
                    let r = run_sequence(&mut h, &ops);
                    watch[w].0.store(u64::MAX, Ordering::Relaxed);
                    h.figures.sequences = 1;
                    figures.merge(&h.figures);
                    done.fetch_add(1, Ordering::Relaxed);
                    if let Err(why) = r {
                        for slot in 0..SLOTS {
                            let _ = h.retire(slot);
                        }
                        let first = why.lines().next().unwrap_or("").to_string();
                        failed.lock().unwrap().push((k, first));
                        {
                            let mut f = failure.lock().unwrap();
                            if f.is_none() {
                                *f = Some((k, ops, why));
                            }
                        }
                        if !keep_going {
                            stop.store(true, Ordering::Relaxed);
                            break;
                        }
                    }
                }
                totals.lock().unwrap().merge(&figures);
            });
        }
        // The watchdog: a sequence that hangs is a failure too.
        scope.spawn(|| {
            let mut last_report = Instant::now();
            while workers_left.load(Ordering::Relaxed) > 0 {
                std::thread::sleep(Duration::from_millis(200));
                let now = started.elapsed().as_millis() as u64;
                for (k, since, call) in &watch {
                    let k = k.load(Ordering::Relaxed);
                    if k != u64::MAX && now.saturating_sub(since.load(Ordering::Relaxed)) > timeout * 1000 {
                        eprintln!(
                            "sequence {k} (SMA_FUZZ_SEED={base}) has run for more than {timeout} s; in: {}",
                            call.lock().map(|c| c.clone()).unwrap_or_default()
                        );
                        std::process::abort();
                    }
                }
                if count >= 10_000 && last_report.elapsed() > Duration::from_secs(30) {
                    last_report = Instant::now();
                    eprintln!(
                        "  ... {} of {count} sequences in {:.0} s",
                        done.load(Ordering::Relaxed),
                        started.elapsed().as_secs_f64()
                    );
                }
            }
        });
    });
    let elapsed = started.elapsed();
    let totals = totals.into_inner().unwrap();
    eprintln!("{}", totals.report(elapsed));
    let failed = failed.into_inner().unwrap();
    if !failed.is_empty() {
        // Distinct failures: the message with its numbers taken out.
        let mut kinds: BTreeMap<String, (u64, u64)> = BTreeMap::new();
        for (k, why) in &failed {
            let key: String = why
                .chars()
                .map(|c| if c.is_ascii_digit() { '#' } else { c })
                .collect();
            let e = kinds.entry(key).or_insert((0, *k));
            e.0 += 1;
        }
        eprintln!("{} failing sequences, {} kinds:", failed.len(), kinds.len());
        for (why, (n, k)) in &kinds {
            eprintln!("  {n:>6} x (first: SMA_FUZZ_ONLY={k}) {why}");
        }
    }
    if let Some((k, ops, why)) = failure.into_inner().unwrap() {
        let (small, small_why) = shrink(ops.clone());
        panic!(
            "sequence {k} (SMA_FUZZ_SEED={base}, SMA_FUZZ_LEN={max_len}; replay with SMA_FUZZ_ONLY={k}) failed:\n{why}\n\
             shrunk to {} of {} calls:\n{small_why}",
            small.len(),
            ops.len()
        );
    }
    assert_eq!(totals.sequences, count);
    assert_eq!(
        totals.mutated_states_accepted, 0,
        "a corrupted state was accepted"
    );
}

#[test]
fn reset_after_a_run_is_bit_identical_to_a_fresh_instance() {
    // The last property on its own: a long heated run, then fmi2Reset.
    let mut h = Harness::new(Arc::new(Mutex::new(String::new())), false);
    let c = h.instantiate_valid(0, true);
    let first = unsafe { reference_run(h.f, c) }.expect("first run");
    assert_eq!(first, fresh_reference());
    unsafe {
        assert_eq!((h.f.fmi2SetReal)(c, &vr::LOAD_FORCE, 1, &3.0), fmi2OK);
        for k in 50..80 {
            assert_eq!((h.f.fmi2DoStep)(c, k as f64 * 0.1, 0.1, 0), fmi2OK);
        }
        assert_eq!((h.f.fmi2Terminate)(c), fmi2OK);
        assert_eq!((h.f.fmi2Reset)(c), fmi2OK);
    }
    let again = unsafe { reference_run(h.f, c) }.expect("run after reset");
    assert_eq!(again, fresh_reference());
    h.retire(0).unwrap();
}

/// Found by the fuzzer (sequence 47225 of the default seed: `wire_length`
/// = 1.8e308 in Initialization Mode, then fmi2GetReal(current) = NaN with
/// fmi2OK). Every Real parameter in turn set to extreme finite values:
/// an fmi2OK fmi2GetReal of the outputs and locals, in Initialization Mode
/// and after fmi2ExitInitializationMode, must be finite (else the set,
/// the get or the exit must fail with a message).
#[test]
fn extreme_finite_parameters_never_give_non_finite_outputs_with_ok() {
    use fmi2_importer::Status;
    use fmi_support::initializing;
    let observed: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.type_name == "Real" && matches!(v.causality, "output" | "local"))
        .map(|v| v.value_reference)
        .collect();
    let name = |vr: u32| spec_of(vr).map_or("?", |s| s.name);
    let mut bad = Vec::new();
    for p in VARIABLES
        .iter()
        .filter(|v| v.type_name == "Real" && v.causality == "parameter")
    {
        for value in [f64::MAX, -f64::MAX, 1e300, -1e300, 5e-324, 1e-300] {
            let mut i = initializing("extreme");
            if i.set_real(&[p.value_reference], &[value]) != Status::Ok {
                continue;
            }
            for (when, ok) in [("in Initialization Mode", true), ("after exit", false)] {
                if !ok && i.exit_initialization_mode() != Status::Ok {
                    break;
                }
                if let Ok(v) = i.get_real(&observed) {
                    let nonfinite: Vec<String> = v
                        .iter()
                        .zip(&observed)
                        .filter(|(x, _)| !x.is_finite())
                        .map(|(x, &vr)| format!("{} = {x}", name(vr)))
                        .collect();
                    if !nonfinite.is_empty() {
                        bad.push(format!(
                            "{} = {value:e} {when}: {}",
                            p.name,
                            nonfinite.join(", ")
                        ));
                    }
                }
            }
        }
    }
    assert!(bad.is_empty(), "{} cases:\n{}", bad.len(), bad.join("\n"));
}

/// Found by the fuzzer (sequence 94348 of the default seed): a finite but
/// huge seed in fmi2GetDirectionalDerivative overflows to -inf, returned
/// with fmi2OK.
#[test]
fn huge_directional_seed_never_gives_non_finite_with_ok() {
    use fmi2_importer::Status;
    let i = fmi_support::initializing("seed");
    match i.directional_derivative(&[vr::STRESS], &[vr::LOAD_FORCE], &[-f64::MAX]) {
        Ok(v) => assert!(v[0].is_finite(), "fmi2OK with dvUnknown = {}", v[0]),
        Err(s) => assert_ne!(s, Status::Fatal),
    }
}

/// Found by the fuzzer (sequence 72416 of the default seed): a finite but
/// huge input derivative is accepted, then fmi2GetRealOutputDerivatives
/// gives NaN with fmi2OK.
#[test]
fn huge_input_derivative_never_gives_non_finite_output_rates_with_ok() {
    use fmi2_importer::Status;
    let mut i = fmi_support::ready("rate");
    if i.set_real_input_derivatives(&[vr::LOAD_FORCE], &[1], &[f64::MAX]) != Status::Ok {
        return; // rejected: fine
    }
    match i.get_real_output_derivatives(&OUTPUTS, &[1; OUTPUTS.len()]) {
        Ok(v) => {
            let bad: Vec<String> = v
                .iter()
                .zip(OUTPUTS)
                .filter(|(x, _)| !x.is_finite())
                .map(|(x, vr)| format!("{} = {x}", spec_of(vr).map_or("?", |s| s.name)))
                .collect();
            assert!(bad.is_empty(), "fmi2OK with {}", bad.join(", "));
        }
        Err(s) => assert_ne!(s, Status::Fatal),
    }
}
