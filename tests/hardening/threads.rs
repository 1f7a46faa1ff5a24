//! Threads (issue 5): N instances with different inputs, stepped
//! concurrently in N threads, give results bit-identical to the same
//! instances run one after another (FMI 2.0 allows instances of one FMU in
//! different threads; nothing global may leak between them).
//!
//! Each instance runs a heating cycle at its own voltage (5, 6, 7, 8 V on
//! for 10 s, then off), so every one goes through its own transformation
//! branches, with a state saved, serialized and restored half way.
//! `SMA_THREADS_STEPS` steps of 10 ms per instance (default 4000 = 40 s).

use crate::support::*;
use fmi2_importer::Status;
use sma_actuator::fmi2::variables::vr;
use std::sync::Barrier;

const VOLTS: [f64; 4] = [5.0, 6.0, 7.0, 8.0];
const H: f64 = 0.01;
/// Heating time (s): at 8 V the stress reaches the 345 MPa yield guard after
/// about 12 s.
const HEAT: f64 = 10.0;

fn steps() -> usize {
    env_number("SMA_THREADS_STEPS", 4000)
}

/// Everything one instance gives: the outputs after every step (as bits),
/// plus the serialized state at the end.
#[derive(PartialEq)]
struct Trace {
    rows: Vec<u64>,
    final_state: Vec<u8>,
    messages: usize,
}

/// Runs instance `k`; `sync` (if any) is waited on before the first step
/// and every 500 steps so that the threads really overlap.
fn trace(k: usize, n: usize, sync: Option<&Barrier>) -> Trace {
    let mut i = ready(&format!("thread-{k}"));
    assert_eq!(i.set_debug_logging(true, &[]), Status::Ok, "messages too");
    let wait = |step: usize| {
        if let Some(b) = sync {
            if step.is_multiple_of(500) {
                b.wait();
            }
        }
    };
    let mut rows = Vec::with_capacity(n * OUTPUTS.len());
    let mut t = 0.0;
    let mut saved = None;
    for step in 0..n {
        wait(step);
        let volts = if t < HEAT { VOLTS[k] } else { 0.0 };
        assert_eq!(i.set_real(&[vr::VOLTAGE], &[volts]), Status::Ok);
        if step == n / 2 {
            // Save, go on for a while, come back through the byte form.
            let s = i.get_fmu_state().unwrap();
            saved = Some((i.serialize_fmu_state(&s).unwrap(), t, rows.len()));
            assert_eq!(i.free_fmu_state(s), Status::Ok);
        }
        assert_eq!(i.do_step(t, H, false), Status::Ok, "{:?}", i.last_message());
        t += H;
        rows.extend(i.get_real(&OUTPUTS).unwrap().iter().map(|v| v.to_bits()));
        if step == n / 2 + 100 {
            let (bytes, t0, len) = saved.take().unwrap();
            let s = i.deserialize_fmu_state(&bytes).unwrap();
            assert_eq!(i.set_fmu_state(&s), Status::Ok);
            assert_eq!(i.free_fmu_state(s), Status::Ok);
            // Rerun the 101 steps since the save: they must be the same.
            let redo_from = len;
            let mut tt = t0;
            for r in 0..=100 {
                let volts = if tt < HEAT { VOLTS[k] } else { 0.0 };
                assert_eq!(i.set_real(&[vr::VOLTAGE], &[volts]), Status::Ok);
                assert_eq!(i.do_step(tt, H, false), Status::Ok);
                tt += H;
                let y: Vec<u64> = i
                    .get_real(&OUTPUTS)
                    .unwrap()
                    .iter()
                    .map(|v| v.to_bits())
                    .collect();
                let at = redo_from + r * OUTPUTS.len();
                assert_eq!(
                    &rows[at..at + OUTPUTS.len()],
                    &y[..],
                    "instance {k}: rerun step {r}"
                );
            }
            assert_eq!(tt.to_bits(), t.to_bits());
        }
    }
    let s = i.get_fmu_state().unwrap();
    let final_state = i.serialize_fmu_state(&s).unwrap();
    assert_eq!(i.free_fmu_state(s), Status::Ok);
    let messages = i.messages().len();
    assert_eq!(i.terminate(), Status::Ok);
    Trace {
        rows,
        final_state,
        messages,
    }
}

#[test]
fn concurrent_instances_are_bit_identical_to_sequential_ones() {
    let n = steps();
    let sequential: Vec<Trace> = (0..VOLTS.len()).map(|k| trace(k, n, None)).collect();
    // The instances differ from each other (else the test proves little).
    for k in 1..VOLTS.len() {
        assert!(
            sequential[k].rows != sequential[0].rows,
            "instance {k} = instance 0"
        );
    }
    for round in 0..3 {
        let barrier = Barrier::new(VOLTS.len());
        let concurrent: Vec<Trace> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..VOLTS.len())
                .map(|k| {
                    let b = &barrier;
                    s.spawn(move || trace(k, n, Some(b)))
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for k in 0..VOLTS.len() {
            let (a, b) = (&sequential[k], &concurrent[k]);
            if let Some(j) = a.rows.iter().zip(&b.rows).position(|(x, y)| x != y) {
                panic!(
                    "round {round}, instance {k} ({} V): step {}, output {} differs: {} vs {}",
                    VOLTS[k],
                    j / OUTPUTS.len(),
                    j % OUTPUTS.len(),
                    f64::from_bits(a.rows[j]),
                    f64::from_bits(b.rows[j])
                );
            }
            assert_eq!(a.rows.len(), b.rows.len());
            assert!(
                a.final_state == b.final_state,
                "round {round}, instance {k}: final state"
            );
            assert_eq!(
                a.messages, b.messages,
                "round {round}, instance {k}: messages"
            );
        }
    }
    eprintln!(
        "threads: {} instances x {n} steps of {H} s, 3 concurrent rounds bit-identical to the sequential run ({} outputs compared per round)",
        VOLTS.len(),
        VOLTS.len() * n * OUTPUTS.len()
    );
}

/// Many instances created and freed concurrently while others step: the
/// life cycle itself is thread-safe.
#[test]
fn concurrent_life_cycles() {
    let expected = {
        let mut i = ready("solo");
        run(&mut i, 0.0, 0.1, 30, 7.0)
    };
    std::thread::scope(|s| {
        for t in 0..4 {
            let expected = &expected;
            s.spawn(move || {
                for k in 0..50 {
                    let mut i = ready(&format!("life-{t}-{k}"));
                    assert_eq!(&run(&mut i, 0.0, 0.1, 30, 7.0), expected);
                    let state = i.get_fmu_state().unwrap();
                    let bytes = i.serialize_fmu_state(&state).unwrap();
                    assert_eq!(i.free_fmu_state(state), Status::Ok);
                    let mut j = ready(&format!("copy-{t}-{k}"));
                    let s2 = j.deserialize_fmu_state(&bytes).unwrap();
                    assert_eq!(j.set_fmu_state(&s2), Status::Ok);
                    assert_eq!(j.free_fmu_state(s2), Status::Ok);
                    assert_eq!(j.get_real(&OUTPUTS).unwrap(), i.get_real(&OUTPUTS).unwrap());
                }
            });
        }
    });
}
