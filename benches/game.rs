//! Benchmark of the discriminating-kernel solver at equal accuracy (`cargo bench --bench
//! game`): the free-space game of `vigil game --vt 0.5 --vo 1 --lss 1 --theta0-deg 0
//! --theta1-deg 90`, whose L* is bracketed to 1.2e-4 by the antagonistic lower bound and the
//! exact fixed-sense value. vigil's kernel runs on several grids (N×N×128, N in
//! `VIGIL_GRIDS`, default 21,31,41,51,101, the last the fine-grid reference) and each L* is compared with that bracket; with
//! `VIGIL_PEER_PYTHON` pointing at a Python that has hj_reachability installed, the peer
//! (`benches/peer/hj_game.py`: the same game and Hamiltonian, the goal arc frozen, run to
//! convergence, L* read the same way) runs on the grids of `VIGIL_PEER_GRIDS` (default
//! 21,31,41,51). Prints one line per run and, per solver, the least time that reached each
//! error. Set `VIGIL_BENCH_QUICK=1` for a 25- and 41-node smoke run of both.

use std::process::Command;
use std::time::Instant;

use vigil::bounds::Kinematics;
use vigil::game::{
    self, BracketSettings, BracketTable, EscapeRequirement, FreeSpace, GridWindow, KernelProblem,
    KernelSettings,
};
use vigil::plane::Vec2;

/// Peak resident memory of this process so far (MB).
fn peak_rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// A comma-separated list of grid sizes from `var`, or `default`.
fn grids(var: &str, default: &[usize]) -> Vec<usize> {
    std::env::var(var)
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| default.to_vec())
}

/// One solver's run: grid nodes, L*, seconds, peak memory (MB).
struct Run {
    solver: &'static str,
    nodes: usize,
    distance: Option<f64>,
    seconds: f64,
    rss_mb: f64,
}

/// Relative distance of L* from the bracket [lo, hi] (0 inside it).
fn error(distance: Option<f64>, (lo, hi): (f64, f64)) -> f64 {
    distance.map_or(f64::INFINITY, |l| {
        (lo - l).max(l - hi).max(0.0) / (0.5 * (lo + hi))
    })
}

/// The fixed game: kinematics, θ₀, the goal angle, the window's half width.
struct Case {
    k: Kinematics,
    theta0: f64,
    goal: f64,
    half: f64,
}

fn vigil_run(case: &Case, nodes: usize) -> Run {
    let problem = KernelProblem {
        kinematics: case.k,
        arena: &FreeSpace,
        requirement: Some(EscapeRequirement::at_angle(Vec2::zeros(), case.goal).expect("arc")),
        window: GridWindow {
            center: [0.0, 0.0],
            half_width: case.half,
        },
    };
    let settings = KernelSettings {
        nodes,
        angles: 128,
        ..KernelSettings::default()
    };
    let start = Instant::now();
    let kern = game::kernel(&problem, &settings).expect("kernel");
    let seconds = start.elapsed().as_secs_f64();
    Run {
        solver: "vigil kernel",
        nodes,
        distance: kern.escape_distance(Vec2::new(0.0, 1.0), case.theta0),
        seconds,
        rss_mb: peak_rss_mb(),
    }
}

fn peer_run(python: &std::ffi::OsStr, case: &Case, nodes: usize) -> Option<Run> {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/peer/hj_game.py");
    let args = [
        case.k.vt(),
        case.k.vo(),
        case.k.lss(),
        case.half,
        nodes as f64,
        128.0,
        64.0,
        case.theta0,
        case.goal,
    ];
    let out = match Command::new(python)
        .arg(script)
        .args(args.map(|v| v.to_string()))
        .output()
    {
        Ok(o) if o.status.success() => o,
        Ok(o) => {
            let err = String::from_utf8_lossy(&o.stderr);
            println!("peer failed: {}", err.lines().last().unwrap_or(""));
            return None;
        }
        Err(e) => {
            println!("peer could not start: {e}");
            return None;
        }
    };
    let text = String::from_utf8_lossy(&out.stdout);
    let Some(Ok(v)) = text
        .lines()
        .last()
        .map(serde_json::from_str::<serde_json::Value>)
    else {
        println!("peer: unreadable output {text}");
        return None;
    };
    Some(Run {
        solver: "hj_reachability",
        nodes,
        distance: v["escape_distance"].as_f64(),
        seconds: v["seconds"].as_f64().unwrap_or(f64::NAN),
        rss_mb: v["peak_rss_mb"].as_f64().unwrap_or(f64::NAN),
    })
}

fn main() {
    let quick = std::env::var_os("VIGIL_BENCH_QUICK").is_some();
    let k = Kinematics::new(0.5, 1.0, 1.0).expect("valid kinematics");
    let (theta0, delta) = (0.0, 90f64.to_radians());
    let fs = game::fixed_sense(&k, theta0, delta).expect("fixed sense");
    // The antagonistic lower bound as `vigil game` computes it (the bracket table's search,
    // 1.32590; the plain polyline search of `game::antagonistic` stops at 1.32512).
    let anta = BracketTable::new(&k, &BracketSettings::default())
        .and_then(|t| t.antagonistic(theta0, delta))
        .expect("antagonistic");
    let bracket = (anta.lower, fs.distance);
    println!(
        "L* in [{:.5}, {:.5}] (antagonistic lower bound, exact fixed sense)",
        bracket.0, bracket.1
    );
    let case = Case {
        k,
        theta0,
        goal: theta0 + delta,
        half: 1.3 * fs.distance,
    };
    let quick_grids = [25, 41];
    let mut runs: Vec<Run> = Vec::new();
    let report = |r: &Run| {
        println!(
            "{:>15} {n}×{n}×128: L* = {:>8} error {:>9.2e}, {:.2} s, peak RSS {:.0} MB",
            r.solver,
            r.distance.map_or("none".into(), |l| format!("{l:.5}")),
            error(r.distance, bracket),
            r.seconds,
            r.rss_mb,
            n = r.nodes,
        )
    };
    let mine = if quick {
        quick_grids.to_vec()
    } else {
        grids("VIGIL_GRIDS", &[21, 31, 41, 51, 101])
    };
    for n in mine {
        runs.push(vigil_run(&case, n));
        report(runs.last().expect("a run"));
    }
    if let Some(python) = std::env::var_os("VIGIL_PEER_PYTHON") {
        let theirs = if quick {
            quick_grids.to_vec()
        } else {
            grids("VIGIL_PEER_GRIDS", &[21, 31, 41, 51])
        };
        for n in theirs {
            if let Some(r) = peer_run(&python, &case, n) {
                report(&r);
                runs.push(r);
            }
        }
    } else {
        println!("peer: set VIGIL_PEER_PYTHON to a Python with hj_reachability to compare");
    }
    for target in [1e-1, 5e-2, 2e-2, 1e-2, 5e-3, 2e-3] {
        let best = |solver: &str| {
            runs.iter()
                .filter(|r| r.solver == solver && error(r.distance, bracket) <= target)
                .map(|r| r.seconds)
                .fold(f64::INFINITY, f64::min)
        };
        println!(
            "time to an error ≤ {target:.0e}: vigil {:.2} s, hj_reachability {:.2} s",
            best("vigil kernel"),
            best("hj_reachability")
        );
    }
}
