//! A model's fixed internal time grid, anchored to absolute time.
//!
//! A Co-Simulation FMU that declares `canHandleVariableCommunicationStepSize` accepts any
//! positive communication step, and importers compute their communication points
//! differently: fmpy multiplies (`t_k = t_start + k·h`), OMSimulator sums (`t += h`) and ends a
//! run with a sliver step (e.g. 1.69e-13 s from t = 9.999999999999831 s). A model with a fixed
//! internal step (a physics step, a sample period) keeps its own grid `t_k = origin + k·period`
//! and maps every communication step onto it, so that its result never depends on how the
//! importer splits time:
//!
//! * an *integrator* (a physics step k covers `[t_k, t_{k+1}]`) takes the steps whose end a
//!   communication step reaches ([`Grid::reached`]); a step that ends between grid points
//!   advances to the last grid point it passed and carries the rest to the next call;
//! * a *sampler* (a sample at `t_k` reads the inputs of the step that contains `t_k`) takes
//!   the samples at the grid points in `[t, t + h)` ([`Grid::due`]).
//!
//! A grid point within [`SNAP`]·period of a communication point counts as that point, so the
//! rounding of summed time neither loses nor adds a step.

use std::ops::Range;

use crate::error::{ModelError, ModelResult};

/// Relative tolerance (in periods) within which a communication point is a grid point.
pub const SNAP: f64 = 1e-9;

/// The most grid steps one `fmi2DoStep` may take; a longer step is refused with an error
/// instead of running for hours (e.g. a step of 1e300 s).
pub const MAX_STEPS_PER_CALL: u64 = 10_000_000;

/// The grid `t_k = origin + k·period` and how far along it the model is.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Grid {
    origin: f64,
    period: f64,
    /// Grid points done: for an integrator the index of the current point, for a sampler
    /// the number of samples taken.
    done: u64,
}

/// Which grid points a communication step ending at `end` covers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Anchor {
    /// Points `t_k <= end` (within the snap tolerance).
    UpTo,
    /// Points `t_k < end` (within the snap tolerance).
    Before,
}

impl Grid {
    /// A grid from `origin` (s; the start time) with step `period` (s, finite, positive).
    pub fn new(origin: f64, period: f64) -> ModelResult<Self> {
        if !(period.is_finite() && period > 0.0) {
            return Err(ModelError::error(format!("the internal step {period:?} s must be finite and positive")));
        }
        if !origin.is_finite() {
            return Err(ModelError::error(format!("the start time {origin:?} s is not finite")));
        }
        let grid = Self { origin, period, done: 0 };
        grid.resolves(origin)?;
        Ok(grid)
    }

    /// The time of grid point `k`, s.
    pub fn point(&self, k: u64) -> f64 {
        self.origin + k as f64 * self.period
    }

    /// Grid points done so far (see [`Grid`]).
    pub fn done(&self) -> u64 {
        self.done
    }

    /// The time of the current grid point of an integrator, s.
    pub fn now(&self) -> f64 {
        self.point(self.done)
    }

    /// Integrator: the steps to take so that the model is at the last grid point at or before
    /// `end` (s). Returns the range of step indices (step k goes from `t_k` to `t_{k+1}`),
    /// empty when `end` is still before the next grid point.
    pub fn reached(&mut self, end: f64) -> ModelResult<Range<u64>> {
        self.advance(end, Anchor::UpTo)
    }

    /// Sampler: the grid points in `[.., end)` not yet sampled (their indices), for a
    /// communication step ending at `end` (s).
    pub fn due(&mut self, end: f64) -> ModelResult<Range<u64>> {
        self.advance(end, Anchor::Before)
    }

    fn advance(&mut self, end: f64, anchor: Anchor) -> ModelResult<Range<u64>> {
        if !end.is_finite() {
            return Err(ModelError::error(format!("the communication point {end:?} s is not finite")));
        }
        self.resolves(end)?;
        let x = (end - self.origin) / self.period;
        let target = match anchor {
            Anchor::UpTo => (x + SNAP).floor(),
            Anchor::Before => (x - SNAP).ceil(),
        }
        .max(0.0);
        let from = self.done;
        if target <= from as f64 {
            return Ok(from..from);
        }
        let count = target - from as f64;
        if count > MAX_STEPS_PER_CALL as f64 {
            return Err(ModelError::error(format!(
                "the communication step to {end:?} s needs {count:.3e} internal steps of {} s; one fmi2DoStep takes at most {MAX_STEPS_PER_CALL} \
                 (split the step)",
                self.period
            )));
        }
        let to = from + count as u64;
        self.done = to;
        Ok(from..to)
    }

    /// Refuses times at which consecutive grid points cannot be told apart in `f64`.
    fn resolves(&self, t: f64) -> ModelResult {
        let ulp = f64::EPSILON * t.abs().max(self.origin.abs());
        if self.period <= 4.0 * ulp {
            return Err(ModelError::error(format!(
                "at t = {t:?} s the time resolution of f64 ({ulp:.3e} s) is too coarse for the internal step of {} s",
                self.period
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summed_time_reaches_the_same_grid_points_as_multiplied_time() {
        let mut summed = Grid::new(0.0, 5e-4).unwrap();
        let mut t = 0.0_f64;
        let mut taken = 0;
        while t < 10.0 - 1e-12 {
            let h = (10.0 - t).min(0.01);
            taken += summed.reached(t + h).unwrap().count();
            t += h;
        }
        assert_eq!(taken, 20_000);
        assert_eq!(summed.now(), 10.0);
        // OMSimulator's sliver: the sum falls short of 10 s by 1.69e-13 s, then a step of that size.
        let mut g = Grid::new(0.0, 5e-4).unwrap();
        assert_eq!(g.reached(9.999999999999831).unwrap(), 0..20_000);
        assert_eq!(g.reached(9.999999999999831 + 1.69e-13).unwrap(), 20_000..20_000);
    }

    #[test]
    fn steps_between_grid_points_carry_the_rest() {
        let mut g = Grid::new(1.0, 0.1).unwrap();
        assert_eq!(g.reached(1.05).unwrap(), 0..0);
        assert_eq!(g.reached(1.25).unwrap(), 0..2);
        assert_eq!(g.reached(1.3).unwrap(), 2..3);
        assert!((g.now() - 1.3).abs() < 1e-15);
    }

    #[test]
    fn samples_are_taken_at_the_step_that_contains_them() {
        let mut g = Grid::new(0.0, 0.01).unwrap();
        assert_eq!(g.due(0.001).unwrap(), 0..1, "the sample at 0 s in [0, 1 ms)");
        assert_eq!(g.due(0.002).unwrap(), 1..1);
        assert_eq!(g.due(0.01).unwrap(), 1..1, "t = 10 ms is the next step's");
        assert_eq!(g.due(0.035).unwrap(), 1..4);
        assert_eq!(g.point(3), 0.03);
    }

    #[test]
    fn absurd_steps_are_refused() {
        let mut g = Grid::new(0.0, 1e-3).unwrap();
        assert!(g.reached(1e5).unwrap_err().message.contains("at most"), "1e8 steps in one call");
        assert!(g.reached(1e300).unwrap_err().message.contains("too coarse"));
        assert!(g.reached(f64::INFINITY).is_err());
        assert_eq!(g.done(), 0, "nothing advanced");
        assert!(Grid::new(1e300, 1e-3).unwrap_err().message.contains("too coarse"));
        assert!(Grid::new(0.0, 0.0).is_err());
        assert!(Grid::new(0.0, f64::NAN).is_err());
    }
}
