//! A small builder for Clarabel's standard form and the one place that calls Clarabel.
//!
//! Standard form: minimise qᵀx subject to A x + s = b, s ∈ K, with K a product of zero,
//! non-negative and three-dimensional second-order cones. Rows are collected per cone family
//! and stacked as [zero | non-negative | second-order] when the programme is solved.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use super::{LinearSolver, SocpSettings};
use crate::error::{Error, Result};

/// One linear row: Σ coeffs·x + s = rhs.
#[derive(Debug, Clone, Default)]
struct Row {
    terms: Vec<(usize, f64)>,
    rhs: f64,
}

/// A conic programme under construction.
#[derive(Debug, Clone)]
pub(crate) struct Program {
    n: usize,
    q: Vec<f64>,
    zero: Vec<Row>,
    nonneg: Vec<Row>,
    /// Each entry is three rows of one second-order cone.
    soc: Vec<[Row; 3]>,
}

/// What came back from one solve.
#[derive(Debug)]
pub(crate) enum Solved {
    /// Solved (full or reduced accuracy): primal x and dual z in stacked row order.
    Optimal { x: Vec<f64>, z: Vec<f64> },
    /// Clarabel returned a certificate of primal infeasibility.
    Infeasible,
}

impl Program {
    pub(crate) fn new(n: usize) -> Self {
        Program {
            n,
            q: vec![0.0; n],
            zero: Vec::new(),
            nonneg: Vec::new(),
            soc: Vec::new(),
        }
    }

    pub(crate) fn set_objective(&mut self, j: usize, c: f64) {
        self.q[j] = c;
    }

    /// Σ terms·x = rhs.
    pub(crate) fn equal(&mut self, terms: &[(usize, f64)], rhs: f64) {
        self.zero.push(Row {
            terms: terms.to_vec(),
            rhs,
        });
    }

    /// Σ terms·x ≥ rhs, i.e. s = Σ terms·x − rhs ≥ 0.
    pub(crate) fn at_least(&mut self, terms: &[(usize, f64)], rhs: f64) {
        self.nonneg.push(Row {
            terms: terms.iter().map(|&(j, c)| (j, -c)).collect(),
            rhs: -rhs,
        });
    }

    /// ‖(a₁·x + c₁, a₂·x + c₂)‖ ≤ a₀·x + c₀, each aᵢ·x + cᵢ given as (terms, constant).
    pub(crate) fn cone(&mut self, parts: [(&[(usize, f64)], f64); 3]) {
        self.soc.push(parts.map(|(terms, c)| Row {
            terms: terms.iter().map(|&(j, a)| (j, -a)).collect(),
            rhs: c,
        }));
    }

    fn rows(&self) -> impl Iterator<Item = &Row> {
        self.zero
            .iter()
            .chain(self.nonneg.iter())
            .chain(self.soc.iter().flatten())
    }

    fn matrix(&self) -> (CscMatrix<f64>, Vec<f64>) {
        let (mut ii, mut jj, mut vv) = (Vec::new(), Vec::new(), Vec::new());
        let mut b = Vec::new();
        for (i, row) in self.rows().enumerate() {
            for &(j, a) in &row.terms {
                ii.push(i);
                jj.push(j);
                vv.push(a);
            }
            b.push(row.rhs);
        }
        (CscMatrix::new_from_triplets(b.len(), self.n, ii, jj, vv), b)
    }

    fn cones(&self) -> Vec<SupportedConeT<f64>> {
        let mut cones = Vec::with_capacity(2 + self.soc.len());
        if !self.zero.is_empty() {
            cones.push(SupportedConeT::ZeroConeT(self.zero.len()));
        }
        if !self.nonneg.is_empty() {
            cones.push(SupportedConeT::NonnegativeConeT(self.nonneg.len()));
        }
        cones.extend(self.soc.iter().map(|_| SupportedConeT::SecondOrderConeT(3)));
        cones
    }

    /// Solves the programme with Clarabel: first with the fast settings of `settings`, and,
    /// if Clarabel stalls (numerical error, insufficient progress, iteration limit), once more
    /// with equilibration and iterative refinement switched on.
    ///
    /// # Errors
    /// [`Error::Solver`] for any status other than (almost) solved or (almost) primal
    /// infeasible, naming `context`; [`Error::Unsupported`] when the faer back end is asked
    /// for in a build without it.
    pub(crate) fn solve(&self, settings: &SocpSettings, context: &str) -> Result<Solved> {
        let mut solver = self.attempt(settings, false, context)?;
        if stalled(solver.solution.status)
            && !(settings.equilibrate && settings.iterative_refinement)
        {
            // The fast settings stalled: try once more with equilibration and iterative
            // refinement of the KKT solves switched on.
            solver = self.attempt(settings, true, context)?;
        }
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(Solved::Optimal {
                x: sol.x.clone(),
                z: sol.z.clone(),
            }),
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                Ok(Solved::Infeasible)
            }
            status => Err(Error::Solver {
                status: status.into(),
                context: context.to_string(),
            }),
        }
    }

    /// One Clarabel solve with `settings`, with equilibration and iterative refinement
    /// forced on when `robust`.
    ///
    /// # Errors
    /// [`Error::Solver`] when Clarabel rejects the data, [`Error::Unsupported`] when the faer
    /// back end is asked for in a build without it.
    fn attempt(
        &self,
        settings: &SocpSettings,
        robust: bool,
        context: &str,
    ) -> Result<DefaultSolver<f64>> {
        let method = match settings.linear_solver {
            LinearSolver::Qdldl => "qdldl",
            LinearSolver::Faer if cfg!(feature = "faer-backend") => "faer",
            LinearSolver::Faer => {
                return Err(Error::Unsupported(
                    "the faer linear solver needs vigil built with `--features faer-backend`"
                        .into(),
                ))
            }
        };
        let (a, b) = self.matrix();
        let p = CscMatrix::zeros((self.n, self.n));
        let clarabel_settings = DefaultSettings {
            verbose: false,
            max_iter: settings.max_iter,
            tol_gap_abs: settings.tol_gap_abs,
            tol_gap_rel: settings.tol_gap_rel,
            tol_feas: settings.tol_feas,
            direct_solve_method: method.to_string(),
            max_threads: 1,
            equilibrate_enable: settings.equilibrate || robust,
            iterative_refinement_enable: settings.iterative_refinement || robust,
            // vigil never passes infinite bounds, so there is nothing to presolve away.
            presolve_enable: false,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, &self.q, &a, &b, &self.cones(), clarabel_settings)
            .map_err(|e| Error::Solver {
                status: super::SolverStatus::SetupError(e.to_string()),
                context: context.to_string(),
            })?;
        solver.solve();
        Ok(solver)
    }

    /// A lower bound on the optimal value that holds despite solver tolerances, for a
    /// programme whose optimal x* satisfies 0 ≤ x*ⱼ ≤ qᵀx* for every j (node times of a
    /// monotone schedule with objective "final time").
    ///
    /// With z projected onto the dual cone K* and r = Aᵀz + q, every feasible x gives
    /// qᵀx = −bᵀz + zᵀs + rᵀx ≥ −bᵀz + rᵀx, and rᵀx* ≥ −R·qᵀx* with R = Σ max(−rⱼ, 0).
    /// Hence qᵀx* ≥ −bᵀz / (1 + R) whenever −bᵀz > 0 (and qᵀx* ≥ 0 always).
    pub(crate) fn certified_lower_bound(&self, z: &[f64]) -> f64 {
        let mut z = z.to_vec();
        let nz = self.zero.len();
        let nn = self.nonneg.len();
        for zi in &mut z[nz..nz + nn] {
            *zi = zi.max(0.0);
        }
        for c in z[nz + nn..].chunks_exact_mut(3) {
            project_soc(c);
        }
        let mut r = self.q.clone();
        let mut dual = Neumaier::default();
        for (row, &zi) in self.rows().zip(&z) {
            for &(j, a) in &row.terms {
                r[j] += a * zi;
            }
            dual.add(-row.rhs * zi);
        }
        let d = dual.sum();
        let big_r: f64 = r.iter().map(|&ri| (-ri).max(0.0)).sum();
        if d > 0.0 {
            d / (1.0 + big_r)
        } else {
            0.0
        }
    }
}

/// Whether Clarabel stopped without an answer it might find with more robust settings.
fn stalled(status: SolverStatus) -> bool {
    matches!(
        status,
        SolverStatus::NumericalError
            | SolverStatus::InsufficientProgress
            | SolverStatus::MaxIterations
    )
}

/// Projects (t, x) onto the second-order cone {‖x‖ ≤ t} in place.
fn project_soc(c: &mut [f64]) {
    let t = c[0];
    let nx = (c[1] * c[1] + c[2] * c[2]).sqrt();
    if nx <= t {
        return;
    }
    if nx <= -t {
        c.fill(0.0);
        return;
    }
    let a = 0.5 * (t + nx);
    c[0] = a;
    c[1] *= a / nx;
    c[2] *= a / nx;
}

/// Neumaier's compensated summation.
#[derive(Default)]
struct Neumaier {
    sum: f64,
    comp: f64,
}

impl Neumaier {
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if self.sum.abs() >= x.abs() {
            self.comp += (self.sum - t) + x;
        } else {
            self.comp += (x - t) + self.sum;
        }
        self.sum = t;
    }

    fn sum(&self) -> f64 {
        self.sum + self.comp
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiny_socp_and_certificate() {
        // minimise x s.t. ‖(1, 1)‖ ≤ x  →  x = √2.
        let mut p = Program::new(1);
        p.set_objective(0, 1.0);
        p.cone([(&[(0, 1.0)], 0.0), (&[], 1.0), (&[], 1.0)]);
        let s = SocpSettings::default();
        match p.solve(&s, "test").unwrap() {
            Solved::Optimal { x, z } => {
                assert!((x[0] - 2f64.sqrt()).abs() < 1e-7);
                let lb = p.certified_lower_bound(&z);
                assert!(lb <= 2f64.sqrt() && lb > 2f64.sqrt() - 1e-7, "{lb}");
            }
            Solved::Infeasible => panic!("feasible"),
        }
        // x ≥ 2 and x ≤ 1: infeasible.
        let mut p = Program::new(1);
        p.set_objective(0, 1.0);
        p.at_least(&[(0, 1.0)], 2.0);
        p.at_least(&[(0, -1.0)], -1.0);
        assert!(matches!(p.solve(&s, "test").unwrap(), Solved::Infeasible));
    }

    /// minimise x₀ s.t. ‖(s·x₁, 1)‖ ≤ x₀, s·x₁ ≥ 1 and x₁/s ≤ 1.5/s²: the optimum is
    /// x₀ = √2 at x₁ = 1/s whatever s, but rows scaled by s and 1/s stall Clarabel without
    /// equilibration.
    fn badly_scaled(s: f64) -> Program {
        let mut p = Program::new(2);
        p.set_objective(0, 1.0);
        p.cone([(&[(0, 1.0)], 0.0), (&[(1, s)], 0.0), (&[], 1.0)]);
        p.at_least(&[(1, s)], 1.0);
        p.at_least(&[(1, -1.0 / s)], -1.5 / (s * s));
        p
    }

    /// The retry with robust settings: at s = 1e10 the fast settings stall (checked, so the
    /// test exercises the retry) and `solve` still returns √2 with a certificate below it;
    /// at s = 1e-10 both attempts fail and `solve` reports the solver's status as an error,
    /// never a number.
    #[test]
    fn stalled_solve_is_retried_with_robust_settings() {
        let s = SocpSettings::default();
        let p = badly_scaled(1e10);
        let fast = p.attempt(&s, false, "test").unwrap().solution.status;
        assert!(stalled(fast), "the fast settings no longer stall: {fast:?}");
        match p.solve(&s, "test").unwrap() {
            Solved::Optimal { x, z } => {
                assert!((x[0] - 2f64.sqrt()).abs() < 1e-6, "{x:?}");
                let lb = p.certified_lower_bound(&z);
                // The certificate pays for the bad scaling (measured √2 − 1.4e-6).
                assert!(lb <= 2f64.sqrt() && lb > 2f64.sqrt() - 1e-5, "{lb}");
            }
            Solved::Infeasible => panic!("feasible"),
        }
        let p = badly_scaled(1e-10);
        for robust in [false, true] {
            let status = p.attempt(&s, robust, "test").unwrap().solution.status;
            assert!(stalled(status), "robust {robust}: {status:?}");
        }
        match p.solve(&s, "hard") {
            Err(Error::Solver { status, context }) => {
                assert!(matches!(status, super::super::SolverStatus::NumericalError));
                assert_eq!(context, "hard");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn soc_projection() {
        let mut c = [1.0, 3.0, 4.0];
        project_soc(&mut c);
        assert!(
            (c[0] - 3.0).abs() < 1e-15 && ((c[1] * c[1] + c[2] * c[2]).sqrt() - 3.0).abs() < 1e-14
        );
        let mut c = [-6.0, 3.0, 4.0];
        project_soc(&mut c);
        assert_eq!(c, [0.0; 3]);
    }
}
