//! `vigil simulate`: the observer's policy against a scripted or antagonistic target; the
//! run is set up here for `vigil plot trajectory` too.

use vigil::game::Surveillance;
use vigil::geometry::Environment;
use vigil::plot;
use vigil::problem::Problem;
use vigil::report::{self, simulation::Simulation};
use vigil::simulation::{self, Driver, Kernels, SimulationSettings, TargetModel};
use vigil::strategy::{KernelPolicy, KernelPolicySettings, Policy};
use vigil::Error;

use super::args::{other_kernel, Adversary, OutputArgs, PolicyName, RunArgs, SvgArgs, TriggerName};
use super::{to_stdout, write_file, Failure};

/// Arguments of `vigil simulate`.
#[derive(Debug, clap::Args)]
#[command(
    mut_arg("format", |a| a.help("Output format (`csv` writes the trajectory)")),
    mut_arg("svg", |a| a.help(
        "Draw the environment, both trajectories, rod snapshots and the escape points to this SVG file"
    ))
)]
pub struct Args {
    /// The run.
    #[command(flatten)]
    pub run: RunArgs,
    /// Output format.
    #[command(flatten)]
    pub output: OutputArgs,
    /// The figure.
    #[command(flatten)]
    pub svg: SvgArgs,
}

/// Runs `vigil simulate`.
///
/// # Errors
/// See [`Failure`].
pub fn run(a: &Args) -> Result<(), Failure> {
    let problem = Problem::load(&a.run.file)?;
    let s = Simulated::new(&a.run, &problem)?;
    if let Some(svg) = &a.svg.svg {
        write_file(svg, s.chart()?.as_bytes())?;
    }
    let simulation = Simulation {
        problem: s.problem,
        target: &s.label,
        settings: &s.settings,
        run: &s.run,
        policy: a.run.policy.name(),
        start_kept: s.start_kept,
        trigger: s.policy.obstacle_trigger().map(|t| t.work()),
    };
    to_stdout(|out| report::write(out, &simulation, a.output.format()))
}

/// The kernel policy in `env` climbing `kernel`, at its default settings.
fn climb<'a>(env: &'a Environment, kernel: &'a Surveillance) -> Result<KernelPolicy<'a>, Error> {
    KernelPolicy::new(env, kernel, KernelPolicySettings::default())
}

/// The kernels of the run: the policy's (`--kernel`, or computed when the kernel policy
/// or the kernel adversary needs it and no `--adversary-kernel` is given) and the kernel
/// adversary's own (`--adversary-kernel`).
///
/// # Errors
/// As [`super::args::KernelArgs::kernel`] and [`other_kernel`]; a usage error for
/// `--adversary-kernel` without `--adversary kernel`.
fn kernels(
    a: &RunArgs,
    problem: &Problem,
    model: &TargetModel,
) -> Result<(Option<Surveillance>, Option<Surveillance>), Failure> {
    let adversary = *model == TargetModel::Kernel;
    if a.adversary_kernel.is_some() && !adversary {
        return Err(Failure::Usage(
            "--adversary-kernel is the kernel adversary's: give it with --adversary kernel".into(),
        ));
    }
    let other = match &a.adversary_kernel {
        Some(path) => Some(other_kernel(problem, path, "adversary-kernel")?),
        None => None,
    };
    let needs =
        a.policy == PolicyName::Kernel || a.kernel.is_some() || (adversary && other.is_none());
    let kernel = match needs {
        true => Some(a.grid.kernel(problem, a.kernel.as_deref())?),
        false => None,
    };
    Ok((kernel, other))
}

/// A finished run with what produced it.
pub struct Simulated<'p> {
    /// The problem.
    pub problem: &'p Problem,
    /// The observer's policy on it.
    pub policy: Policy<'p>,
    /// The settings of the run.
    pub settings: SimulationSettings,
    /// The run.
    pub run: simulation::PolicyRun,
    /// The target path's name or the model's.
    pub label: String,
    /// Whether the start lies in the surveillance kernel, when one was at hand.
    pub start_kept: Option<bool>,
}

impl<'p> Simulated<'p> {
    /// Resolves the target model and the start on `problem` (loaded from `a.file`), and
    /// runs the simulation.
    ///
    /// # Errors
    /// The library's errors: an unknown target path, a bad start, bad settings, a kernel
    /// file for another problem or resolution; a usage error for `--adversary-kernel`
    /// without `--adversary kernel`, and one naming it when its file is for another problem.
    pub fn new(a: &RunArgs, problem: &'p Problem) -> Result<Self, Failure> {
        let policy = match a.trigger {
            TriggerName::Obstacle => problem.policy()?.with_obstacle_trigger()?,
            TriggerName::Free => problem.policy()?,
        };
        let (model, path_start) = match (&a.target_path, a.adversary) {
            (Some(name), _) => {
                let p = problem.target_path(name)?;
                (
                    TargetModel::Path(p.path.clone()),
                    p.vertices.first().copied(),
                )
            }
            (None, Some(Adversary::Greedy)) => (TargetModel::Greedy, None),
            (None, Some(Adversary::Kernel)) => (TargetModel::Kernel, None),
            (None, Some(Adversary::Random)) => (TargetModel::RandomWalk { seed: a.seed }, None),
            (None, Some(Adversary::Straight) | None) => (TargetModel::Straight, None),
        };
        let start = simulation::resolve_start(
            &problem.environment,
            problem.initial,
            path_start,
            a.start,
            a.rod_angle_deg.map(vigil::plane::radians),
        )?;
        let settings = a.settings();
        let (kernel, other) = kernels(a, problem, &model)?;
        let start_kept = kernel.as_ref().map(|k| k.keeps(start));
        let env = &problem.environment;
        let kernel_policy = kernel.as_ref().map(|k| climb(env, k)).transpose()?;
        let adversary_policy = other.as_ref().map(|k| climb(env, k)).transpose()?;
        let driver = match a.policy {
            PolicyName::Seed => Driver::Seed,
            PolicyName::Kernel => Driver::Kernel,
        };
        let kernels = Kernels {
            policy: kernel_policy.as_ref(),
            adversary: adversary_policy.as_ref().or(kernel_policy.as_ref()),
        };
        let run = simulation::simulate_against(&policy, kernels, driver, &model, start, &settings)?;
        let label = a
            .target_path
            .clone()
            .unwrap_or_else(|| model.name().to_string());
        Ok(Simulated {
            problem,
            policy,
            settings,
            run,
            label,
            start_kept,
        })
    }

    /// The figure's title: problem, target, speeds and outcome.
    pub fn title(&self) -> String {
        let k = &self.problem.kinematics;
        format!(
            "{} — {} target, Vt = {}, Vo = {}, Lss = {}: {}",
            self.problem.name,
            self.label,
            plot::fmt_short(k.vt()),
            plot::fmt_short(k.vo()),
            plot::fmt_short(k.lss()),
            match self.run.outcome {
                simulation::Outcome::Maintained => "maintained".to_string(),
                simulation::Outcome::Escaped { time, reason } => format!(
                    "escaped at t = {} ({})",
                    plot::fmt_short(time),
                    reason.name()
                ),
            }
        )
    }

    /// The trajectory figure.
    ///
    /// # Errors
    /// [`Error::Render`] if drawing fails.
    pub fn chart(&self) -> Result<String, Error> {
        plot::trajectory_chart(
            &self.problem.environment,
            self.policy.escape_points(),
            &self.run,
            &self.title(),
        )
    }
}
