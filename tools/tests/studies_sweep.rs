//! The sensitivity sweep: reproducible for a seed whatever the thread
//! count, failures counted and not dropped, V_in's correlation positive,
//! and `--constitutive-law` reaching every sample.

use sma_actuator_tools::studies::sweep::{correlations, run_sweep, setup, SweepConfig, FACTORS};
use sma_actuator_tools::studies::{
    evaluate, run_sweep_command, LawOption, Status, SweepArgs, OVERHEAT_LIMIT,
};
use sma_model::params::ConstitutiveLaw;
use sma_model::protocol::Protocol;
use sma_model::Parameters;

const LAWS: [ConstitutiveLaw; 2] = [ConstitutiveLaw::Integrated, ConstitutiveLaw::PaperRate];

fn small(samples: usize, seed: u64) -> SweepConfig {
    SweepConfig {
        samples,
        seed,
        ..SweepConfig::default()
    }
}

fn on_threads(
    threads: usize,
    config: &SweepConfig,
) -> Vec<sma_actuator_tools::studies::SweepSample> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| run_sweep(config, || {}))
}

#[test]
fn a_sweep_is_reproducible_for_a_seed_on_any_thread_count() {
    let config = small(24, 7);
    let one = on_threads(1, &config);
    assert_eq!(one, on_threads(3, &config));
    assert_ne!(one, on_threads(2, &small(24, 8)));
}

#[test]
fn the_voltage_correlates_positively_with_the_peak_force() {
    let samples = run_sweep(&small(64, SweepConfig::default().seed), || {});
    let ok = samples
        .iter()
        .filter(|s| s.evaluation.status.is_ok())
        .count();
    assert!(ok >= 32, "only {ok} of 64 samples ran ok");
    let rho = correlations(&samples);
    let v = FACTORS.iter().position(|f| f.key == "voltage").unwrap();
    assert!(rho[v].unwrap() > 0.2, "{:?}", rho[v]);
}

#[test]
fn an_overheating_run_is_reported_with_its_peaks() {
    let protocol = Protocol {
        voltage: 30.0,
        output_step: 0.1,
        ..Protocol::default()
    };
    let e = evaluate(&Parameters::table1(), &protocol, 1e-6);
    assert_eq!(e.status, Status::Overheated);
    assert!(e.peaks.temperature > OVERHEAT_LIMIT && e.peaks.force.is_finite());
}

#[test]
fn a_model_error_is_a_failed_status_not_a_panic() {
    let mut p = Parameters::table1();
    p.wire_diameter = -1.0;
    let e = evaluate(&p, &Protocol::default(), 1e-6);
    assert_eq!(e.status.kind(), "invalid parameters");
    assert!(e.status.to_string().starts_with("failed: "));
}

#[test]
fn the_command_writes_every_sample_and_the_figures() {
    let dir = std::env::temp_dir().join(format!("studies-sweep-{}", std::process::id()));
    let args = SweepArgs {
        samples: 12,
        seed: 3,
        design: sma_actuator_tools::studies::sampling::Design::Uniform,
        relative_tolerance: 1e-6,
        output_step: 0.1,
        threads: 2,
        hold_preload: false,
        constitutive_law: LawOption::Integrated,
        out_dir: dir.clone(),
    };
    run_sweep_command(&args).unwrap();
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        1 + 12,
        "header and one line per sample"
    );
    assert!(csv.starts_with("sample,voltage_V,"));
    // Numbers only, as fmpy's read_csv needs (it parses every cell as float).
    for line in csv.lines().skip(1) {
        for cell in line.split(',') {
            assert!(
                cell.parse::<f64>().is_ok(),
                "not a number: {cell:?} in {line}"
            );
        }
    }
    for png in [
        "tornado",
        "map_vin_l0",
        "map_alpha_l0",
        "map_n_kx",
        "map_vin_kx",
    ] {
        let bytes = std::fs::read(dir.join(format!("sweep_{png}.png"))).unwrap();
        assert!(bytes.starts_with(b"\x89PNG"), "{png}");
    }
    // The list of samples that are not ok says what they are: failed, or
    // finished outside the validity limits (not "failed").
    let failures = std::fs::read_to_string(dir.join("sweep_failures.txt")).unwrap();
    assert!(failures.starts_with("# samples that are not ok: failed (the run stopped) or finished outside the validity limits"));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let status = header.iter().position(|c| *c == "status_code").unwrap();
    let not_ok = csv
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(status) != Some("0"))
        .count();
    assert!(not_ok > 0, "the small sweep has samples outside the limits");
    assert_eq!(
        failures.lines().skip(1).count(),
        not_ok,
        "one line per sample not ok"
    );
    for line in failures.lines().skip(1) {
        let honest = line.contains(": finished outside the validity limits: ")
            || line.contains(": failed: ");
        assert!(honest, "{line}");
        assert!(!line.contains("failed: overheating"), "{line}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_rho_within_its_95_percent_interval_of_zero_has_no_sign() {
    use sma_actuator_tools::studies::sweep_command::sign_agrees;
    // 2500 samples: |rho| < 1.96 / sqrt(2499) = 0.0392 is zero within noise.
    assert_eq!(sign_agrees(Some(-0.004), 2500, -1.0), "≈ 0");
    assert_eq!(sign_agrees(Some(0.039), 2500, 1.0), "≈ 0");
    assert_eq!(sign_agrees(Some(0.52), 2500, 1.0), "yes");
    assert_eq!(sign_agrees(Some(-0.2), 2500, 1.0), "no");
    assert_eq!(sign_agrees(None, 2500, 1.0), "-");
}

#[test]
fn a_run_beyond_yield_is_its_own_status() {
    // The paper's run peaks at 146.6 MPa and 98.7 degC (integrated law;
    // 145.1 MPa and 98.6 degC under eq (2) as printed): a 100 MPa yield
    // strength is crossed, the temperature limit is not.
    for law in LAWS {
        let mut t1 = Parameters::table1();
        t1.constitutive_law = law.code();
        let p = Parameters {
            yield_stress: 100e6,
            ..t1
        };
        let protocol = Protocol {
            output_step: 0.1,
            ..Protocol::default()
        };
        let e = evaluate(&p, &protocol, 1e-6);
        assert_eq!(e.status, Status::BeyondYield, "{law:?}");
        assert_eq!((e.status.code(), e.status.kind()), (3, "beyond yield"));
        assert!(e.peaks.stress > 100e6 && e.peaks.temperature < OVERHEAT_LIMIT);
        assert_eq!(evaluate(&t1, &protocol, 1e-6).status, Status::Ok, "{law:?}");
    }
}

#[test]
fn the_chosen_law_reaches_every_sample() {
    let args = |law| SweepArgs {
        samples: 16,
        seed: 11,
        design: sma_actuator_tools::studies::sampling::Design::Lhs,
        relative_tolerance: 1e-6,
        output_step: 0.1,
        threads: 0,
        hold_preload: false,
        constitutive_law: law,
        out_dir: "unused".into(),
    };
    assert_eq!(
        args(LawOption::Integrated).config().unwrap(),
        SweepConfig {
            samples: 16,
            seed: 11,
            ..SweepConfig::default()
        },
        "integrated is the default"
    );
    let paper = args(LawOption::PaperRate).config().unwrap();
    assert_eq!(paper.law, ConstitutiveLaw::PaperRate);
    let integrated = args(LawOption::Integrated).config().unwrap();
    let (a, b) = (run_sweep(&paper, || {}), run_sweep(&integrated, || {}));
    let mut differ = 0;
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.values, y.values, "the same samples");
        // Each sample is Table 1 with the factors replaced, under the law.
        let (mut p, protocol) = setup(&x.values, paper.output_step);
        p.constitutive_law = 2;
        assert_eq!(paper.sample(&x.values), (p, protocol));
        assert_eq!(x.evaluation, evaluate(&p, &protocol, paper.rtol));
        if x.evaluation.peaks.force != y.evaluation.peaks.force {
            differ += 1;
        }
    }
    // The laws coincide where the wire never transforms (ξ̇ = 0 throughout:
    // the term eq (2) drops is (E_M − E_A) ξ̇ ε_e); here 7 of 16 transform.
    assert!(differ > 0, "the law changed none of the 16 samples");
}
