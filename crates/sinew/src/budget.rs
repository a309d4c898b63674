//! A run's budget (`limits` in the scenario, `docs/scenario-format.md`): the
//! integration stops with a clear diagnosis once it has taken longer than
//! `max_wall_time` or asked for more than `max_rhs_evaluations` evaluations of
//! the equations of motion, through the ordinary failure path (every row
//! written so far is kept, `summary.json` says `failed` and why).

use std::time::Instant;

use sinew_integrate::{OdeSystem, RhsError};
use sinew_scenario::RunLimits;

/// `system` with the budget charged on every evaluation of its right-hand side.
pub struct Budgeted<S> {
    system: S,
    limits: RunLimits,
    start: Instant,
    evaluations: u64,
    /// `FILE:LINE` of each limit, for the message.
    wall_at: String,
    evaluations_at: String,
}

impl<S> Budgeted<S> {
    /// `system` under `limits`, the clock starting now; `wall_at`, `evaluations_at`
    /// say where each limit is set (`FILE:LINE`).
    pub fn new(system: S, limits: RunLimits, wall_at: String, evaluations_at: String) -> Self {
        Budgeted { system, limits, start: Instant::now(), evaluations: 0, wall_at, evaluations_at }
    }

    /// Evaluations charged so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Charge one evaluation; the diagnosis once the budget is spent.
    fn charge(&mut self) -> Result<(), RhsError> {
        self.evaluations += 1;
        if let Some(n) = self.limits.max_rhs_evaluations
            && self.evaluations > n
        {
            return Err(RhsError::new(format!(
                "run budget exhausted: the integrator asked for more than {n} evaluations of the equations of motion ({}: limits.max_rhs_evaluations = {n}): raise the limit if the run needs more, or look for what keeps the steps tiny (tolerances, a stiff stop or contact, the model)",
                self.evaluations_at
            )));
        }
        if let Some(limit) = self.limits.max_wall_time {
            let wall = self.start.elapsed().as_secs_f64();
            if wall > limit {
                return Err(RhsError::new(format!(
                    "run budget exhausted: {wall:.3} s of wall-clock time, more than {limit} s ({}: limits.max_wall_time = {limit}) after {} evaluations of the equations of motion: raise the limit if the run needs more, or look for what keeps the steps tiny (tolerances, a stiff stop or contact, the model)",
                    self.wall_at, self.evaluations
                )));
            }
        }
        Ok(())
    }
}

impl<S: OdeSystem> OdeSystem for Budgeted<S> {
    fn dim(&self) -> usize {
        self.system.dim()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
        self.charge()?;
        self.system.rhs(t, y, dydt)
    }
    fn jacobian(&mut self, t: f64, y: &[f64], jac: &mut [f64]) -> Result<bool, RhsError> {
        self.system.jacobian(t, y, jac)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// dy/dt = −y.
    struct Decay;
    impl OdeSystem for Decay {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
            dydt[0] = -y[0];
            Ok(())
        }
    }

    #[test]
    fn evaluation_budget_stops_at_the_limit_exactly() {
        let limits = RunLimits { max_wall_time: None, max_rhs_evaluations: Some(3) };
        let mut s = Budgeted::new(Decay, limits, "s.yaml:4".into(), "s.yaml:5".into());
        let mut d = [0.0];
        for _ in 0..3 {
            s.rhs(0.0, &[2.0], &mut d).expect("within the budget");
            assert_eq!(d[0], -2.0);
        }
        let e = s.rhs(0.0, &[2.0], &mut d).expect_err("the 4th evaluation is over");
        assert!(e.to_string().contains("s.yaml:5: limits.max_rhs_evaluations = 3"), "{e}");
    }

    #[test]
    fn wall_time_budget_stops_once_spent() {
        let limits = RunLimits { max_wall_time: Some(1e-6), max_rhs_evaluations: None };
        let mut s = Budgeted::new(Decay, limits, "s.yaml:4".into(), "s.yaml:5".into());
        std::thread::sleep(std::time::Duration::from_millis(2));
        let e = s.rhs(0.0, &[1.0], &mut [0.0]).expect_err("1 µs is spent after 2 ms");
        assert!(e.to_string().contains("s.yaml:4: limits.max_wall_time"), "{e}");
        let mut free = Budgeted::new(Decay, RunLimits::default(), String::new(), String::new());
        for _ in 0..1000 {
            free.rhs(0.0, &[1.0], &mut [0.0]).expect("no limits");
        }
        assert_eq!(free.evaluations(), 1000);
    }
}
