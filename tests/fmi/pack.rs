//! A pack through the FMU: `modules` and `modules_in_series` set, the
//! supply voltage across the pack, `max_voltage` per module, the pack's and
//! the module's current and power as outputs.

use crate::support::{initializing, run, OUTPUTS};
use fmi2_importer::{Instance, Status};
use sma_actuator::fmi2::variables::vr;

fn pack(name: &str, modules: i32, in_series: i32) -> Instance<'static> {
    let mut i = initializing(name);
    let set = i.set_integer(&[vr::MODULES, vr::MODULES_IN_SERIES], &[modules, in_series]);
    assert_eq!(set, Status::Ok);
    assert_eq!(
        i.exit_initialization_mode(),
        Status::Ok,
        "{:?}",
        i.messages()
    );
    i
}

fn column(rows: &[Vec<u64>], step: usize, vr: u32) -> f64 {
    let k = OUTPUTS.iter().position(|&o| o == vr).unwrap();
    f64::from_bits(rows[step][k])
}

#[test]
fn four_modules_two_in_series_at_16_v_are_four_muscles_at_8_v() {
    let mut one = pack("one", 1, 1);
    let mut four = pack("four", 4, 2);
    let a = run(&mut one, 0.0, 0.1, 60, 8.0);
    let b = run(&mut four, 0.0, 0.1, 60, 16.0);
    assert_eq!(
        four.messages().len(),
        0,
        "16 V is 8 V per module: no warning"
    );
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-7 * x.abs().max(1.0);
    for step in [9, 29, 59] {
        let pair = |vr| (column(&a, step, vr), column(&b, step, vr));
        let (t1, t4) = pair(vr::WIRE_TEMPERATURE);
        assert!(close(t1, t4), "step {step}: T {t4} vs {t1}");
        let (f1, f4) = pair(vr::MUSCLE_FORCE);
        assert!(close(4.0 * f1, f4), "step {step}: force {f4} vs 4 x {f1}");
        let (p1, p4) = pair(vr::POWER);
        assert!(close(4.0 * p1, p4), "power {p4} vs 4 x {p1}");
        let (i1, i4) = pair(vr::CURRENT);
        assert!(
            close(2.0 * i1, i4),
            "supply current {i4}: two strings of {i1}"
        );
        let (m1, m4) = pair(vr::MODULE_CURRENT);
        assert!(
            close(m1, m4) && close(i1, m1),
            "module current {m4} vs {m1}"
        );
        let (q1, q4) = pair(vr::MODULE_POWER);
        assert!(close(q1, q4) && close(p1, q1), "module power {q4} vs {q1}");
    }
}

#[test]
fn max_voltage_is_per_module_and_the_warning_says_so() {
    let mut i = pack("series", 2, 2);
    assert_eq!(i.set_real(&[vr::VOLTAGE], &[32.0]), Status::Warning);
    let text = i.last_message().unwrap_or_default();
    assert!(
        text.contains("|voltage| = 32 V across 2 modules in series, 16 V per module, is above max_voltage = 15 V"),
        "{text}"
    );
}

#[test]
fn modules_in_series_must_divide_modules() {
    let mut i = initializing("uneven");
    let set = i.set_integer(&[vr::MODULES, vr::MODULES_IN_SERIES], &[4, 3]);
    assert_eq!(set, Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    let text = i.last_message().unwrap_or_default();
    assert!(
        text.contains("parameter `modules_in_series`: must divide modules = 4"),
        "{text}"
    );
}
