//! Memory (issue 5): the life cycle an importer runs, many times over, for
//! valgrind memcheck (scripts/memcheck.sh runs `memcheck_cycles` under
//! `valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect
//! --error-exitcode=1`): instantiate → setup → init (parameters set) →
//! steps → get/set of values → get/set/serialize/deserialize state → free
//! states → terminate → free, with a few rejected calls per cycle so the
//! error paths (message formatting, the logger) run too; and the same for
//! Model Exchange (issue 12): instantiate ME → init → Event Mode →
//! Continuous-Time steps with derivatives and event indicators → an event
//! → FMU states → terminate → free.
//!
//! `SMA_MEMCHECK_CYCLES` cycles (default 100; the script passes its own).
//!
//! A test binary of its own on purpose, not a module of `tests/hardening/`:
//! `free_instance_frees_the_states_it_allocated` compares the C heap in use
//! (`mallinfo2`, every thread's arena) before and after, which the
//! allocations of any other suite running beside it would move.

#![cfg(unix)]

#[path = "support/mod.rs"]
mod support;

use fmi2_importer::{Options, Status};
use sma_actuator::fmi2::types::*;
use sma_actuator::fmi2::variables::{vr, NUMBER_OF_EVENT_INDICATORS, STATES};
use support::*;

fn cycles() -> u64 {
    env_number("SMA_MEMCHECK_CYCLES", 100)
}

/// One importer's session with one instance. Returns a checksum of the
/// outputs so that nothing is optimised away.
fn cycle(k: u64) -> f64 {
    let mut options = Options::co_simulation("memcheck", GUID);
    options.logging_on = k.is_multiple_of(4); // every message formatted, now and then
    let mut i = fmu().instantiate_with(&options).expect("instantiate");
    assert_eq!(i.setup_experiment(Some(1e-8), 0.0, Some(100.0)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(
        i.set_real(
            &[vr::SPRING_STIFFNESS, vr::AMBIENT_TEMPERATURE],
            &[590.0, 299.0]
        ),
        Status::Ok
    );
    assert_eq!(i.set_integer(&[vr::BRANCHES], &[12]), Status::Ok);
    assert!(
        i.get_real(&OUTPUTS).is_ok(),
        "outputs in Initialization Mode"
    );
    assert_eq!(
        i.exit_initialization_mode(),
        Status::Ok,
        "{:?}",
        i.messages()
    );
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(i.do_step(t, 0.1, false), Status::Ok);
        t += 0.1;
    }
    let mut sum: f64 = i.get_real(&OUTPUTS).unwrap().iter().sum();
    sum += f64::from(
        i.get_integer(&[vr::TRANSFORMATION_BRANCH, vr::BRANCHES])
            .unwrap()[1],
    );
    sum += i
        .directional_derivative(&[vr::CURRENT, vr::STRESS], &[vr::VOLTAGE], &[1.0])
        .unwrap()[0];
    sum += i.get_real_output_derivatives(&[vr::STROKE], &[1]).unwrap()[0];
    assert_eq!(
        i.set_real_input_derivatives(&[vr::VOLTAGE], &[1], &[-0.5]),
        Status::Ok
    );
    sum += i.get_real_status(fmi2LastSuccessfulTime).unwrap();
    // States: get, update in place, serialize, deserialize (new and into an
    // existing one), set, free.
    let mut saved = i.get_fmu_state().unwrap();
    assert_eq!(i.do_step(t, 0.1, false), Status::Ok);
    assert_eq!(i.update_fmu_state(&mut saved), Status::Ok);
    let bytes = i.serialize_fmu_state(&saved).unwrap();
    let restored = i.deserialize_fmu_state(&bytes).unwrap();
    let raw = fmu().raw();
    let mut reuse = saved.as_ptr();
    let s = unsafe {
        (raw.fmi2DeSerializeFMUstate)(
            i.component(),
            bytes.as_ptr().cast(),
            bytes.len(),
            &mut reuse,
        )
    };
    assert_eq!(s, fmi2OK);
    for _ in 0..5 {
        assert_eq!(i.do_step(t + 0.1, 0.1, false), Status::Ok);
        assert_eq!(i.set_fmu_state(&restored), Status::Ok);
    }
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    sum += i.get_real(&[vr::WIRE_TEMPERATURE]).unwrap()[0];
    assert_eq!(i.free_fmu_state(restored), Status::Ok);
    assert_eq!(i.free_fmu_state(saved), Status::Ok);
    // Rejected calls: messages formatted and logged, nothing kept.
    assert_eq!(i.get_real(&[4242]), Err(Status::Error));
    let mut bad = bytes.clone();
    bad.truncate(bytes.len() / 2);
    assert!(i.deserialize_fmu_state(&bad).is_err());
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(
        i.get_status(fmi2DoStepStatus),
        Err(Status::Error),
        "Instantiated"
    );
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.05, false), Status::Ok);
    assert_eq!(i.terminate(), Status::Ok);
    sum += i.messages().len() as f64;
    drop(i); // fmi2FreeInstance
             // A rejected instantiation (wrong GUID) allocates nothing that stays.
    let wrong = Options::co_simulation("memcheck", "{00000000-0000-0000-0000-000000000000}");
    assert!(fmu().instantiate_with(&wrong).is_err());
    sum + k as f64 * 0.0
}

/// The event iteration of an importer (ME): Event Mode, new discrete
/// states, back to Continuous-Time Mode.
fn me_event(i: &mut fmi2_importer::Instance) {
    let info = i.new_discrete_states().expect("new discrete states");
    assert!(!info.new_discrete_states_needed);
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
}

/// Continuous-Time steps of an importer's explicit Euler from `t`, with
/// the event iteration where an indicator changes sign; the time reached.
fn me_steps(i: &mut fmi2_importer::Instance, mut t: f64, n: usize) -> f64 {
    let (nx, nz) = (STATES.len(), NUMBER_OF_EVENT_INDICATORS);
    let h = 5e-3;
    let mut x = i.get_continuous_states(nx).unwrap();
    let mut z = i.get_event_indicators(nz).unwrap();
    for _ in 0..n {
        let dx = i.get_derivatives(nx).unwrap();
        t += h;
        assert_eq!(i.set_time(t), Status::Ok);
        for (xi, di) in x.iter_mut().zip(&dx) {
            *xi += h * di;
        }
        assert_eq!(i.set_continuous_states(&x), Status::Ok);
        let (enter, stop) = i.completed_integrator_step(true).unwrap();
        assert!(!stop);
        let z_new = i.get_event_indicators(nz).unwrap();
        if enter || z.iter().zip(&z_new).any(|(a, b)| (*a > 0.0) != (*b > 0.0)) {
            assert_eq!(i.enter_event_mode(), Status::Ok);
            me_event(i);
            x = i.get_continuous_states(nx).unwrap();
        }
        z = i.get_event_indicators(nz).unwrap();
    }
    t
}

/// One Model Exchange session (the numbers of states and indicators from
/// the FMU's generated table). Returns a checksum.
fn me_cycle(k: u64) -> f64 {
    let (nx, nz) = (STATES.len(), NUMBER_OF_EVENT_INDICATORS);
    let mut options = Options::model_exchange("memcheck-me", GUID);
    options.logging_on = k.is_multiple_of(4);
    let mut i = fmu().instantiate_with(&options).expect("instantiate ME");
    let mut sum: f64 = i.get_nominals(nx).unwrap().iter().sum();
    assert_eq!(i.setup_experiment(Some(1e-8), 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::AMBIENT_TEMPERATURE], &[299.0]), Status::Ok);
    sum += i.get_continuous_states(nx).unwrap()[0];
    sum += i.get_event_indicators(nz).unwrap()[0];
    assert_eq!(
        i.exit_initialization_mode(),
        Status::Ok,
        "{:?}",
        i.messages()
    );
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[7.0]), Status::Ok);
    me_event(&mut i);
    let t = me_steps(&mut i, 0.0, 20);
    // An event the importer makes: a load step in Event Mode.
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::LOAD_FORCE], &[3.0]), Status::Ok);
    me_event(&mut i);
    let t = me_steps(&mut i, t, 10);
    sum += i.get_real(&OUTPUTS).unwrap().iter().sum::<f64>();
    let der = STATES[0].1.spec().value_reference;
    let state = STATES[0].0.spec().value_reference;
    sum += i.directional_derivative(&[der], &[state], &[1.0]).unwrap()[0];
    // States: get, serialize, deserialize, set, free.
    let saved = i.get_fmu_state().unwrap();
    let bytes = i.serialize_fmu_state(&saved).unwrap();
    let restored = i.deserialize_fmu_state(&bytes).unwrap();
    me_steps(&mut i, t, 5);
    assert_eq!(i.set_fmu_state(&restored), Status::Ok);
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    assert_eq!(i.free_fmu_state(restored), Status::Ok);
    assert_eq!(i.free_fmu_state(saved), Status::Ok);
    // Rejected calls: wrong nx, a NaN state, a CS function.
    assert_eq!(i.get_derivatives(nx + 1), Err(Status::Error));
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    me_event(&mut i);
    let mut x = i.get_continuous_states(nx).unwrap();
    x[0] = f64::NAN;
    assert_eq!(i.set_continuous_states(&x), Status::Error);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.1, false), Status::Error);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.terminate(), Status::Ok);
    sum += i.messages().len() as f64;
    drop(i); // fmi2FreeInstance
    sum
}

/// The valgrind driver (scripts/memcheck.sh): `SMA_MEMCHECK_CYCLES` cycles,
/// each a Co-Simulation and a Model Exchange session.
#[test]
#[ignore = "run under valgrind by scripts/memcheck.sh"]
fn memcheck_cycles() {
    let n = cycles();
    let mut sum = 0.0;
    for k in 0..n {
        sum += cycle(k) + me_cycle(k);
    }
    assert!(sum.is_finite());
    eprintln!("memcheck: {n} cycles done");
}

/// The same cycle without valgrind, a few times (so a broken cycle shows
/// up in the ordinary test run, not only in the script).
#[test]
fn the_memcheck_cycle_runs() {
    for k in 0..4 {
        assert!(cycle(k).is_finite());
        assert!(me_cycle(k).is_finite());
    }
}

/// Bytes in use on the C heap (glibc), which the FMU's allocations share.
fn heap_in_use() -> usize {
    // SAFETY: mallinfo2 only reads the allocator's counters.
    unsafe { libc::mallinfo2().uordblks }
}

/// FMI 2.0 says fmi2FreeInstance "frees all the allocated memory and other
/// resources that have been allocated by the functions of the FMU
/// interface", FMU states included; an importer that frees the instance
/// with states still held must not leak them.
#[test]
fn free_instance_frees_the_states_it_allocated() {
    let round = || {
        for _ in 0..200 {
            let mut i = ready("leak");
            // Neither state is given to fmi2FreeFMUstate (an FmuState has
            // no Drop: only the instance can free it).
            let state = i.get_fmu_state().unwrap();
            let bytes = i.serialize_fmu_state(&state).unwrap();
            let _ = i.deserialize_fmu_state(&bytes).unwrap();
            drop(i); // fmi2FreeInstance with two states held
        }
    };
    round(); // warm-up: the allocator's own caches
    let before = heap_in_use();
    round();
    let grown = heap_in_use().saturating_sub(before);
    assert!(
        grown < 64 * 1024,
        "the C heap grew by {grown} bytes over 200 instances freed with 2 states each \
         ({} bytes per state)",
        grown / 400
    );
}
