//! The two programmes on a straight run, solved exactly as chains over the nodes.
//!
//! Times are *time left* σ until the target arrives (unit scale: Lss = Vo = 1). The rod
//! turns through nodes 0…N (node 0 the start heading, node N the goal's near end); σᵢ is the
//! time left when it reaches node i, so σ₀ ≥ σ₁ ≥ … ≥ σ_N ≥ 0 and the start distance is
//! Vt·σ₀.
//!
//! **Lower (necessary).** On a straight run the lower programme's cone for step i is
//! ‖a·x + cᵢ‖ ≤ x in the one variable x = σᵢ − σᵢ₊₁, i.e. x ≥ xᵢ (its root, closed form);
//! with the windows σᵢ ∈ Hᵢ (the exact free set of the rod at φᵢ, a union of intervals) the
//! programme is: minimise σ₀ subject to σ_N ≥ 0, σᵢ ≥ σᵢ₊₁ + xᵢ, σᵢ ∈ Hᵢ. Going backwards,
//! gᵢ = min{σ ∈ Hᵢ : σ ≥ gᵢ₊₁ + xᵢ} is its exact optimum: by induction every feasible
//! sequence has σᵢ ≥ gᵢ, and the gᵢ are feasible. No choice among the intervals is lost.
//!
//! **Upper (sufficient).** Node j has the minimal slowness sⱼ of the upper cone with the
//! chord-to-arc margin (docs/design.md §3.3), so step j lasts yⱼ = Δφ·(sⱼ + sⱼ₊₁)/2; the
//! observer may dwell at a node. Step j must run inside Gⱼ (the set where every heading of
//! the step is free, conservative), a dwell at node j inside Kⱼ = Gⱼ₋₁ ∪ Gⱼ. Slower steps are
//! never needed: dwelling at the step's start for the extra time stays inside Gⱼ ⊂ Kⱼ. With
//! αⱼ the arrival and δⱼ ≤ αⱼ the departure at node j, the sets of feasible arrivals
//! Bⱼ are computed backwards exactly as unions of intervals:
//!
//! ```text
//! B_N = [0, ∞);  Dⱼ = (Bⱼ₊₁ + yⱼ) ∩ ⋃_{[g, h] ⊂ Gⱼ} [g + yⱼ, h];
//! Bⱼ = ⋃_{[k, l] ⊂ Kⱼ, Dⱼ ∩ [k, l] ≠ ∅} [min(Dⱼ ∩ [k, l]), l],
//! ```
//!
//! and min B₀ is the optimum over every choice of intervals; a schedule attaining it is read
//! forwards (the latest departure in Dⱼ at or before each arrival).

use crate::geometry::RunInterval;

/// Sorted, disjoint closed intervals.
pub(super) type Set = Vec<RunInterval>;

/// The lower chain's optimum σ₀, or `None` when no sequence meets the windows.
pub(super) fn lower(windows: &[Set], steps: &[f64]) -> Option<f64> {
    let n = steps.len();
    let mut g = first_at_or_after(&windows[n], 0.0)?;
    for i in (0..n).rev() {
        g = first_at_or_after(&windows[i], g + steps[i])?;
    }
    Some(g)
}

/// The smallest point of `set` at or after `t`.
fn first_at_or_after(set: &Set, t: f64) -> Option<f64> {
    set.iter().find(|iv| iv.1 >= t).map(|iv| iv.0.max(t))
}

/// The upper chain's schedule: the arrival and departure time left at every node
/// (αⱼ, δⱼ), or `None` when no schedule meets the windows. `steps[j]` sets G, `dwell[j]` sets K.
pub(super) fn upper(steps: &[Set], dwell: &[Set], y: &[f64]) -> Option<Vec<(f64, f64)>> {
    let n = y.len();
    let mut b: Vec<Set> = vec![Vec::new(); n + 1];
    let mut d: Vec<Set> = vec![Vec::new(); n];
    b[n] = vec![(0.0, f64::INFINITY)];
    for j in (0..n).rev() {
        let shifted: Set = b[j + 1]
            .iter()
            .map(|&(lo, hi)| (lo + y[j], hi + y[j]))
            .collect();
        let fits: Set = steps[j]
            .iter()
            .filter(|&&(lo, hi)| lo + y[j] <= hi)
            .map(|&(lo, hi)| (lo + y[j], hi))
            .collect();
        d[j] = crate::geometry::intersect_intervals(&shifted, &fits);
        b[j] = dwell[j]
            .iter()
            .filter_map(|&(k, l)| {
                d[j].iter()
                    .find(|iv| iv.1 >= k && iv.0 <= l)
                    .map(|iv| (iv.0.max(k), l))
            })
            .collect();
        if b[j].is_empty() {
            return None;
        }
    }
    let mut out = Vec::with_capacity(n + 1);
    let mut alpha = b[0][0].0;
    for j in 0..n {
        let k = dwell[j]
            .iter()
            .find(|iv| iv.0 <= alpha && alpha <= iv.1)
            .map_or(alpha, |iv| iv.0);
        // The latest departure in Dⱼ within [k, α].
        let delta = d[j]
            .iter()
            .rev()
            .find(|iv| iv.0 <= alpha && iv.1 >= k)
            .map_or(alpha, |iv| iv.1.min(alpha));
        out.push((alpha, delta));
        alpha = delta - y[j];
    }
    out.push((alpha, alpha));
    Some(out)
}

/// The union of two sorted sets of closed intervals.
pub(super) fn union(a: &Set, b: &Set) -> Set {
    let mut all: Set = a.iter().chain(b).copied().collect();
    all.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut out: Set = Vec::with_capacity(all.len());
    for iv in all {
        match out.last_mut() {
            Some(last) if last.1 >= iv.0 => last.1 = last.1.max(iv.1),
            _ => out.push(iv),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force over a fine time grid: the chain's lower optimum is the smallest start
    /// from which a grid sequence meets every window.
    #[test]
    fn lower_chain_matches_brute_force() {
        // Three nodes, windows with gaps.
        let w: Vec<Set> = vec![
            vec![(0.0, 0.5), (1.7, 9.0)],
            vec![(0.0, 0.2), (0.9, 1.1), (1.5, 9.0)],
            vec![(0.3, 9.0)],
        ];
        let steps = [1.0, 0.5];
        let got = lower(&w, &steps).unwrap();
        let h = 1e-3;
        let inside = |s: &Set, t: f64| s.iter().any(|iv| t >= iv.0 - 1e-12 && t <= iv.1 + 1e-12);
        let mut best = f64::INFINITY;
        for a in 0..3000 {
            let s2 = a as f64 * h;
            if !inside(&w[2], s2) {
                continue;
            }
            for b in 0..3000 {
                let s1 = b as f64 * h;
                if s1 < s2 + steps[1] - 1e-12 || !inside(&w[1], s1) {
                    continue;
                }
                let s0 = (s1 + steps[0]).max(0.0);
                let s0 = w[0].iter().find(|iv| iv.1 >= s0).map(|iv| iv.0.max(s0));
                if let Some(s0) = s0 {
                    best = best.min(s0);
                }
            }
        }
        // Greedy: g2 = 0.3, g1 = 0.9 (≥ 0.8), g0 = 1.9 (≥ 1.9; 1.7 without the step).
        assert!((got - best).abs() < 2e-3, "{got} vs {best}");
        assert!((got - 1.9).abs() < 1e-12);
    }

    /// The upper chain dwells to wait out a blocked stretch and picks the later interval when
    /// the earlier one is too short for the step.
    #[test]
    fn upper_chain_waits_and_skips_short_intervals() {
        // One step of length 1: G₀ has a short interval [0, 0.5] and a long one [2, 5].
        let g: Vec<Set> = vec![vec![(0.0, 0.5), (2.0, 5.0)]];
        let k: Vec<Set> = vec![g[0].clone()];
        let s = upper(&g, &k, &[1.0]).unwrap();
        // Arrive at the goal at σ = 2 at the earliest (the step must lie inside [2, 5]).
        assert!((s[0].0 - 3.0).abs() < 1e-12, "{s:?}");
        assert!((s[1].0 - 2.0).abs() < 1e-12, "{s:?}");
        // Nothing fits: None.
        assert!(upper(&[vec![(0.0, 0.5)]], &[vec![(0.0, 0.5)]], &[1.0]).is_none());
    }
}
