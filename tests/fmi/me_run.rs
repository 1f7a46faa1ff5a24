//! Model Exchange driven by a small importer-side integrator (the test
//! importer's `integrate_rk4`: classical Runge-Kutta with a fixed step and
//! bisection on the event indicators, as a tool with its own solver does):
//! the paper's first 7 V cycle gives the figures of the Co-Simulation run
//! (the FMU's own Radau solver) within 0.1 %, and the same sequence of
//! branch switches.

use crate::support::*;
use fmi2_importer::{Instance, Rk4, Status};
use sma_actuator::fmi2::variables::{vr, NUMBER_OF_EVENT_INDICATORS, STATES};

const NX: usize = 4;
const NZ: usize = 5;
/// Heating 10 s at 7 V, then cooling to 25 s: one cycle of the protocol.
const ON: f64 = 10.0;
const STOP: f64 = 25.0;
const H: f64 = 1e-3;

/// Sets the voltage in an event at the current time (as an importer does at
/// an input step), back into Continuous-Time Mode.
fn voltage_event(i: &mut Instance, volts: f64) {
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[volts]), Status::Ok);
    let info = i.new_discrete_states().unwrap();
    assert!(!info.new_discrete_states_needed && !info.terminate_simulation);
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
}

/// The ME run, by the test importer's RK4 master (`integrate_rk4`: fixed
/// step H, bisection on the indicators to 1e-10 s): (per-sample outputs on
/// the 0.01 s grid, branch sequence).
fn model_exchange_run() -> (Vec<Vec<f64>>, Vec<i32>) {
    let mut i = me_continuous("me-rk4");
    let mut samples = vec![i.get_real(&ME_OUTPUTS).unwrap()];
    let mut branches = vec![0];
    let cfg = Rk4 {
        nx: NX,
        nz: NZ,
        h: H,
        event_tolerance: 1e-10,
    };
    let mut k = 0;
    let mut record = |i: &mut Instance, _t: f64| {
        k += 1;
        let branch = i.get_integer(&[vr::TRANSFORMATION_BRANCH]).unwrap()[0];
        if branch != *branches.last().unwrap() {
            branches.push(branch);
        }
        if k % 10 == 0 {
            samples.push(i.get_real(&ME_OUTPUTS).unwrap());
        }
    };
    voltage_event(&mut i, 7.0);
    for (from, to, next) in [(0.0, ON, Some(0.0)), (ON, STOP, None)] {
        let run = i.integrate_rk4(from, to, cfg, &mut record).unwrap();
        assert!(!run.terminated && run.events.iter().all(|e| e.status == Status::Ok));
        assert!(run.events.iter().all(|e| !e.asked_by_step));
        if let Some(volts) = next {
            voltage_event(&mut i, volts);
        }
    }
    assert_eq!(i.terminate(), Status::Ok);
    (samples, branches)
}

fn co_simulation_run() -> (Vec<Vec<f64>>, Vec<i32>) {
    let mut i = ready("cs");
    let mut samples = vec![i.get_real(&ME_OUTPUTS).unwrap()];
    let mut branches = vec![0];
    for k in 0..(STOP / 0.01).round() as usize {
        let t = k as f64 * 0.01;
        let v = if t < ON - 1e-9 { 7.0 } else { 0.0 };
        assert_eq!(i.set_real(&[vr::VOLTAGE], &[v]), Status::Ok);
        assert_eq!(i.do_step(t, 0.01, true), Status::Ok);
        samples.push(i.get_real(&ME_OUTPUTS).unwrap());
        let branch = i.get_integer(&[vr::TRANSFORMATION_BRANCH]).unwrap()[0];
        if branch != *branches.last().unwrap() {
            branches.push(branch);
        }
    }
    (samples, branches)
}

#[test]
fn the_interface_declares_what_the_physics_has() {
    assert_eq!(NUMBER_OF_EVENT_INDICATORS, NZ);
    assert_eq!(STATES.len(), NX);
    let mut i = me_instance("nominals");
    let nominals = i.get_nominals(NX).unwrap();
    let declared: Vec<f64> = STATES.iter().map(|s| s.2).collect();
    assert_eq!(nominals, declared);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    // The states are the variables the Derivatives list names.
    let x = i.get_continuous_states(NX).unwrap();
    let vrs: Vec<u32> = STATES.iter().map(|s| s.0.spec().value_reference).collect();
    assert_eq!(i.get_real(&vrs).unwrap(), x);
}

#[test]
fn a_cycle_integrated_by_the_importer_matches_co_simulation() {
    let (me, me_branches) = model_exchange_run();
    let (cs, cs_branches) = co_simulation_run();
    assert_eq!(me.len(), cs.len());
    println!("branches: ME {me_branches:?}, CS {cs_branches:?}");
    assert_eq!(me_branches, cs_branches);
    assert!(me_branches.len() >= 3, "heating and cooling both transform");
    let names = [
        "peak force",
        "peak temperature",
        "peak stress",
        "peak stroke",
        "min xi",
    ];
    for (j, name) in names.iter().enumerate() {
        let pick = |rows: &[Vec<f64>]| {
            let it = rows.iter().map(|r| r[j]);
            if j == 4 {
                it.fold(f64::INFINITY, f64::min)
            } else {
                it.fold(f64::NEG_INFINITY, f64::max)
            }
        };
        let (a, b) = (pick(&me), pick(&cs));
        let dev = (a - b).abs() / b.abs();
        println!("{name}: ME {a:.9} CS {b:.9} rel. deviation {dev:.2e}");
        assert!(dev < 1e-3, "{name}: ME {a} CS {b}");
    }
}
