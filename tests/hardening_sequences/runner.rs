//! The run: `SMA_FUZZ_CASES` sequences on `SMA_FUZZ_THREADS` workers,
//! with a watchdog for a hanging call, the figures, the failures by kind,
//! and the first failure shrunk.

use crate::figures::Figures;
use crate::generator::{sequence, Op, SLOTS};
use crate::harness::{fresh_reference, run_sequence, Failed, Harness};
use crate::shrinker::shrink;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

pub(crate) fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(default)
}

/// Runs the sequences the environment asks for; panics on a failure.
pub(crate) fn run() {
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
