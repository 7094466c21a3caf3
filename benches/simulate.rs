//! Benchmark of the simulation (`cargo bench --bench simulate`): simulated steps per second
//! against each adversary on `convex-corner.toml`, dt = 1 ms over 60 s (target: the greedy
//! run in under 2 s), and the greedy run on the other problem files for comparison, all on
//! one thread. `VIGIL_BENCH_QUICK=1` simulates 6 s instead of 60.

use std::time::Instant;

use vigil::problem::Problem;
use vigil::simulation::{resolve_start, simulate, SimulationSettings, TargetModel};
use vigil::strategy::Policy;

fn run(name: &str, model: &TargetModel, settings: &SimulationSettings) {
    let path = format!("{}/problems/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let problem = Problem::load(&path).expect("valid problem file");
    let policy = Policy::new(&problem).expect("policy");
    let begin = Instant::now();
    let r = simulate(
        &policy,
        model,
        resolve_start(&problem, None, None, None).expect("a start"),
        settings,
    )
    .expect("simulates");
    let secs = begin.elapsed().as_secs_f64();
    let steps = r.steps.max(1);
    println!(
        "{name:<18} {:<9} {:>6} steps {:>8.3} s  {:>10.0} steps/s  ({})",
        model.name(),
        steps,
        secs,
        steps as f64 / secs,
        if r.escaped() { "escaped" } else { "maintained" }
    );
}

fn main() {
    let quick = std::env::var_os("VIGIL_BENCH_QUICK").is_some();
    let settings = SimulationSettings {
        duration: if quick { 6.0 } else { 60.0 },
        ..SimulationSettings::default()
    };
    println!(
        "dt = {} s, duration = {} s, one thread",
        settings.dt, settings.duration
    );
    for model in [
        TargetModel::Straight,
        TargetModel::Greedy,
        TargetModel::Random { seed: 0 },
    ] {
        run("convex-corner", &model, &settings);
    }
    for name in ["nonconvex-corner", "open-room", "pillar", "corridor"] {
        run(name, &TargetModel::Greedy, &settings);
    }
}
