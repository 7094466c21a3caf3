//! `vigil decompose`: the cell decomposition of a problem file, and with a rod
//! configuration the second and third conditions.

use std::path::PathBuf;

use vigil::decomposition::{self, ConditionSettings};
use vigil::geometry::RodConfig;
use vigil::problem::Problem;
use vigil::report::{self, decomposition::Summary, Format};

use super::args::{DecompositionArgs, OutputArgs, RodArgs, SocpArgs};
use super::{to_stdout, Failure};

/// Arguments of `vigil decompose`.
#[derive(Debug, clap::Args)]
#[command(mut_arg("format", |a| a.help("Output format (table or json)")))]
pub struct Args {
    /// Problem file (TOML).
    pub file: PathBuf,
    /// Sampling of the decomposition.
    #[command(flatten)]
    pub decomposition: DecompositionArgs,
    /// The rod configuration to assess.
    #[command(flatten)]
    pub rod: RodArgs,
    /// With --format json and a rod configuration, also export each escape point's
    /// escape-distance locus (exact and SOCP bracket, every 5°).
    #[arg(long)]
    pub loci: bool,
    /// SOCP options for the escape distances.
    #[command(flatten)]
    pub socp: SocpArgs,
    /// Output format.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Runs `vigil decompose`.
///
/// # Errors
/// See [`Failure`].
pub fn run(a: &Args) -> Result<(), Failure> {
    let format = a.output.format();
    if format == Format::Csv {
        return Err(Failure::Usage(
            "decompose has no CSV form: use --format table or --format json".into(),
        ));
    }
    if a.loci && format != Format::Json {
        return Err(Failure::Usage("--loci needs --format json".into()));
    }
    let given = a.rod.given()?;
    let problem = Problem::load(&a.file)?;
    let env = &problem.environment;
    let d = decomposition::decompose_with(env, &a.decomposition.settings())?;
    let points = decomposition::escape_points(env, &d, &problem.escape_points);
    let initial_cell = problem
        .initial
        .and_then(|i| i.rod_angle.map(|phi| d.cell_of(env, i.target, phi)));
    let state = match (given, problem.initial) {
        (Some((p, deg)), _) => Some(RodArgs::free(env, p, deg)?),
        (None, Some(init)) => init.rod_angle.map(|phi| RodConfig::new(init.target, phi)),
        (None, None) => None,
    };
    if a.loci && state.is_none() {
        return Err(Failure::Usage(
            "--loci needs a rod configuration: give --at X,Y --rod-angle-deg A or an [initial] with rod_angle_deg".into(),
        ));
    }
    let conditions = ConditionSettings {
        socp: a.socp.settings(),
        ..ConditionSettings::default()
    };
    let kin = &problem.kinematics;
    let mut assessment = state
        .map(|s| decomposition::assess_with(kin, &points, s, &conditions))
        .transpose()?;
    if let Some(st) = assessment.as_mut() {
        let scene = vigil::obstacle::Scene::new(env, kin)?;
        let settings = vigil::obstacle::ObstacleSettings {
            headings: a.socp.headings,
            ..vigil::obstacle::ObstacleSettings::default()
        };
        vigil::obstacle::assess(&scene, &points, st, &settings)?;
    }
    let loci = match (&assessment, a.loci) {
        (Some(st), true) => Some(decomposition::escape_loci(
            kin,
            &points,
            st.state.phi,
            &conditions,
        )?),
        _ => None,
    };
    let summary = Summary {
        problem: &problem,
        decomposition: &d,
        escape_points: &points,
        initial_cell,
        state: assessment.as_ref(),
        loci: loci.as_deref(),
    };
    to_stdout(|out| report::write(out, &summary, format))
}
