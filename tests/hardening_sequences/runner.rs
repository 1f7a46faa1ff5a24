//! The run: `SMA_FUZZ_CASES` sequences on `SMA_FUZZ_THREADS` workers,
//! with a watchdog for a hanging call, the figures, the failures by kind,
//! and the first failure shrunk.

use crate::figures::Figures;
use crate::generator::{sequence, Op, Split, SLOTS};
use crate::harness::{fresh_reference, run_sequence, Failed, Harness};
use crate::model::Interface;
use crate::shrinker::shrink;
use crate::support::env_number;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The run's settings, from the environment (see the crate doc).
struct Config {
    cases: u64,
    max_len: usize,
    base: u64,
    verbose: bool,
    threads: u64,
    timeout: u64,
    only: Option<u64>,
    /// SMA_FUZZ_INTERFACE: cs, me, or (default) both, alternating.
    split: Split,
    /// SMA_FUZZ_KEEP_GOING=1: record failing sequences and go on (for long
    /// local runs); the test still fails at the end.
    keep_going: bool,
}

impl Config {
    fn from_env() -> Self {
        Config {
            cases: env_number::<u64>("SMA_FUZZ_CASES", 1000),
            max_len: env_number::<u64>("SMA_FUZZ_LEN", 40).max(1) as usize,
            base: env_number::<u64>("SMA_FUZZ_SEED", 0x5a4d_4655_5a5a_0005),
            verbose: env_number::<u64>("SMA_FUZZ_VERBOSE", 0) != 0,
            threads: env_number::<u64>(
                "SMA_FUZZ_THREADS",
                std::thread::available_parallelism().map_or(1, |n| n.get() as u64),
            )
            .max(1),
            timeout: env_number::<u64>("SMA_FUZZ_TIMEOUT", 60),
            only: std::env::var("SMA_FUZZ_ONLY")
                .ok()
                .and_then(|v| v.parse::<u64>().ok()),
            keep_going: env_number::<u64>("SMA_FUZZ_KEEP_GOING", 0) != 0,
            split: Split::from_env(),
        }
    }
}

/// A failing sequence: its number, interface, ops and failure.
type Failure = (u64, &'static Interface, Vec<Op>, Failed);

/// What the workers and the watchdog share.
struct Shared {
    started: Instant,
    next: AtomicU64,
    stop: AtomicBool,
    /// The first failure, to shrink at the end (with its interface).
    failure: Mutex<Option<Failure>>,
    /// Every failing sequence with the first line of its failure.
    failed: Mutex<Vec<(u64, String)>>,
    totals: Mutex<Figures>,
    done: AtomicU64,
    workers_left: AtomicU64,
    /// The sequences to run (SMA_FUZZ_ONLY), or empty for 0..count.
    list: Vec<u64>,
    count: u64,
    /// Per worker: (sequence index, start time in ms since `started`, call).
    watch: Vec<(AtomicU64, AtomicU64, Arc<Mutex<String>>)>,
}

impl Shared {
    fn new(cfg: &Config) -> Self {
        let (list, count) = match cfg.only {
            Some(k) => (vec![k], 1),
            None => (Vec::new(), cfg.cases),
        };
        let watch = (0..cfg.threads)
            .map(|_| {
                (
                    AtomicU64::new(u64::MAX),
                    AtomicU64::new(0),
                    Arc::new(Mutex::new(String::new())),
                )
            })
            .collect();
        Shared {
            started: Instant::now(),
            next: AtomicU64::new(0),
            stop: AtomicBool::new(false),
            failure: Mutex::new(None),
            failed: Mutex::new(Vec::new()),
            totals: Mutex::new(Figures::default()),
            done: AtomicU64::new(0),
            workers_left: AtomicU64::new(cfg.threads),
            list,
            count,
            watch,
        }
    }
}

/// Runs the sequences the environment asks for; panics on a failure.
pub(crate) fn run() {
    let cfg = Config::from_env();
    let _ = fresh_reference();
    let shared = Shared::new(&cfg);
    std::thread::scope(|scope| {
        for w in 0..cfg.threads as usize {
            let (cfg, shared) = (&cfg, &shared);
            scope.spawn(move || worker(cfg, shared, w));
        }
        scope.spawn(|| watchdog(&cfg, &shared));
    });
    let elapsed = shared.started.elapsed();
    let totals = shared.totals.into_inner().unwrap();
    eprintln!("{}", totals.report(elapsed));
    report_kinds(&shared.failed.into_inner().unwrap());
    if let Some((k, interface, ops, why)) = shared.failure.into_inner().unwrap() {
        let (small, small_why) = shrink(interface, ops.clone());
        panic!(
            "{} sequence {k} (SMA_FUZZ_SEED={}, SMA_FUZZ_LEN={}; replay with SMA_FUZZ_ONLY={k}) failed:\n{why}\n\
             shrunk to {} of {} calls:\n{small_why}",
            interface.name,
            cfg.base,
            cfg.max_len,
            small.len(),
            ops.len()
        );
    }
    assert_eq!(totals.sequences, shared.count);
    assert_eq!(
        totals.mutated_states_accepted, 0,
        "a corrupted state was accepted"
    );
}

/// One worker: takes the next sequence until there are none or a failure
/// stops the run; adds its figures to the totals.
fn worker(cfg: &Config, shared: &Shared, w: usize) {
    struct Leave<'a>(&'a AtomicU64);
    impl Drop for Leave<'_> {
        fn drop(&mut self) {
            self.0.fetch_sub(1, Ordering::Relaxed);
        }
    }
    let _leave = Leave(&shared.workers_left);
    let mut figures = Figures::default();
    let watch = &shared.watch[w];
    loop {
        if shared.stop.load(Ordering::Relaxed) {
            break;
        }
        let i = shared.next.fetch_add(1, Ordering::Relaxed);
        if i >= shared.count {
            break;
        }
        let k = if shared.list.is_empty() {
            i
        } else {
            shared.list[i as usize]
        };
        let interface = cfg.split.of(k);
        let ops = sequence(interface, cfg.base, k, cfg.max_len);
        let now = shared.started.elapsed().as_millis() as u64;
        watch.1.store(now, Ordering::Relaxed);
        watch.0.store(k, Ordering::Relaxed);
        if cfg.verbose {
            eprintln!("{} sequence {k}:", interface.name);
        }
        let mut h = Harness::new(interface, watch.2.clone(), cfg.verbose);
        let r = run_sequence(&mut h, &ops);
        watch.0.store(u64::MAX, Ordering::Relaxed);
        h.figures.sequences = 1;
        h.figures
            .by_interface
            .insert(interface.name, [1, h.figures.calls]);
        figures.merge(&h.figures);
        shared.done.fetch_add(1, Ordering::Relaxed);
        if let Err(why) = r {
            for slot in 0..SLOTS {
                let _ = h.retire(slot);
            }
            let first = format!("[{}] {}", interface.name, why.lines().next().unwrap_or(""));
            shared.failed.lock().unwrap().push((k, first));
            {
                let mut f = shared.failure.lock().unwrap();
                if f.is_none() {
                    *f = Some((k, interface, ops, why));
                }
            }
            if !cfg.keep_going {
                shared.stop.store(true, Ordering::Relaxed);
                break;
            }
        }
    }
    shared.totals.lock().unwrap().merge(&figures);
}

/// The watchdog: a sequence that hangs is a failure too (the process
/// aborts, naming the call); prints progress on long runs.
fn watchdog(cfg: &Config, shared: &Shared) {
    let (base, timeout, count) = (cfg.base, cfg.timeout, shared.count);
    let mut last_report = Instant::now();
    while shared.workers_left.load(Ordering::Relaxed) > 0 {
        std::thread::sleep(Duration::from_millis(200));
        let now = shared.started.elapsed().as_millis() as u64;
        for (k, since, call) in &shared.watch {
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
                shared.done.load(Ordering::Relaxed),
                shared.started.elapsed().as_secs_f64()
            );
        }
    }
}

/// The distinct failures: the message with its numbers taken out.
fn report_kinds(failed: &[(u64, String)]) {
    if failed.is_empty() {
        return;
    }
    let mut kinds: BTreeMap<String, (u64, u64)> = BTreeMap::new();
    for (k, why) in failed {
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
