//! Timing helpers shared by the benchmarks.

use std::time::{Duration, Instant};

/// `VIGIL_BENCH_QUICK` is set: a short smoke run.
pub fn quick() -> bool {
    std::env::var_os("VIGIL_BENCH_QUICK").is_some()
}

/// Runs `f` repeatedly for at least `budget`, returning seconds per call (best of 3 runs).
pub fn time_per_call(budget: Duration, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let start = Instant::now();
        let mut calls = 0u64;
        while start.elapsed() < budget || calls == 0 {
            f();
            calls += 1;
        }
        best = best.min(start.elapsed().as_secs_f64() / calls as f64);
    }
    best
}
