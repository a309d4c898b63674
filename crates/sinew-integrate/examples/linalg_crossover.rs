//! Cost of the linear-algebra backends against the system dimension, on a stiff, dense, forced
//! linear system (the data behind `FAER_MIN_DIM`, see the crate doc).
//!
//! `y' = A (y - g(t))`, `g(t) = sin(t) c`, `A = Q diag(λ) Q`, `Q` a dense Householder
//! reflection, `λ` from -1 to -1e4: a dense Jacobian, every mode stiff but the slowest, and a
//! smooth forced solution, so every backend takes the same steps (up to round-off) and the
//! difference in cost is the linear algebra alone. The rhs is a dense matrix-vector product.
//!
//! ```sh
//! cargo run --release -p sinew-integrate --example linalg_crossover -- \
//!     [--dims 8,15,32,64,144] [--backends nalgebra,faer] [--method bdf] [--repeats 5] [--rtol 1e-6]
//! ```
//!
//! Prints, per dimension and backend, the work counters and the best wall time of `--repeats`
//! runs. For instruction counts run it under callgrind, one dimension and backend per process,
//! counting only the integration:
//! `valgrind --tool=callgrind --toggle-collect='sinew_integrate::integrate_with_options*' ...`.

use std::time::Instant;

use sinew_integrate::{
    LinearAlgebra, Method, OdeSystem, RhsError, SolverOptions, Stats, Tolerances,
    integrate_with_options,
};

struct Forced {
    n: usize,
    a: Vec<f64>,
    c: Vec<f64>,
    r: Vec<f64>,
}

impl Forced {
    fn new(n: usize) -> Self {
        let u: Vec<f64> = (0..n).map(|i| 1.0 + ((i * 7) % 5) as f64 * 0.25).collect();
        let uu: f64 = u.iter().map(|v| v * v).sum();
        let q = |i: usize, j: usize| f64::from(u8::from(i == j)) - 2.0 * u[i] * u[j] / uu;
        let lambda: Vec<f64> = (0..n)
            .map(|k| -(10f64.powf(4.0 * k as f64 / (n.max(2) - 1) as f64)))
            .collect();
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = (0..n).map(|k| q(i, k) * lambda[k] * q(k, j)).sum();
            }
        }
        let c = (0..n).map(|i| ((i as f64) * 0.7).cos()).collect();
        Self {
            n,
            a,
            c,
            r: vec![0.0; n],
        }
    }
}

impl OdeSystem for Forced {
    fn dim(&self) -> usize {
        self.n
    }
    fn rhs(&mut self, t: f64, y: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        let s = t.sin();
        for ((r, &yi), &ci) in self.r.iter_mut().zip(y).zip(&self.c) {
            *r = yi - s * ci;
        }
        for (i, di) in d.iter_mut().enumerate() {
            *di = self.a[i * self.n..(i + 1) * self.n]
                .iter()
                .zip(&self.r)
                .map(|(a, r)| a * r)
                .sum();
        }
        Ok(())
    }
}

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: &str) -> Vec<T>
where
    T::Err: std::fmt::Debug,
{
    let v = args
        .iter()
        .position(|a| a == name)
        .map(|i| args[i + 1].clone())
        .unwrap_or_else(|| default.to_string());
    v.split(',').map(|s| s.trim().parse().unwrap()).collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dims: Vec<usize> = arg(&args, "--dims", "4,8,15,24,32,48,64,96,144,200");
    let backends: Vec<LinearAlgebra> = arg(&args, "--backends", "nalgebra,faer");
    let method: Method = arg(&args, "--method", "bdf")[0];
    let repeats: usize = arg(&args, "--repeats", "5")[0];
    let rtol: f64 = arg(&args, "--rtol", "1e-6")[0];
    let t_end: f64 = arg(&args, "--t-end", "10")[0];
    let tol = Tolerances::new(rtol, rtol * 1e-2);
    println!(
        "{:>5} {:>12} {:>7} {:>7} {:>6} {:>6} {:>6} {:>11} {:>13}",
        "n", "backend", "steps", "rhs", "jac", "lu", "newton", "wall [ms]", "wall/step[us]"
    );
    for &n in &dims {
        let y0 = vec![0.0; n];
        for &backend in &backends {
            let options = SolverOptions {
                linear_algebra: backend,
                ..SolverOptions::default()
            };
            let mut best = f64::INFINITY;
            let mut stats = Stats::default();
            let mut last = 0.0;
            for _ in 0..repeats.max(1) {
                let mut sys = Forced::new(n);
                let start = Instant::now();
                stats = integrate_with_options(
                    &mut sys,
                    method,
                    &tol,
                    &options,
                    0.0,
                    &y0,
                    &[t_end],
                    |_, y| {
                        last = y[0];
                        Ok::<(), ()>(())
                    },
                )
                .unwrap();
                best = best.min(start.elapsed().as_secs_f64());
            }
            println!(
                "{:>5} {:>12} {:>7} {:>7} {:>6} {:>6} {:>6} {:>11.3} {:>13.2}   y0(end) = {last:.6e}",
                n,
                backend.name(),
                stats.accepted_steps,
                stats.rhs_evaluations,
                stats.jacobian_evaluations,
                stats.linear_solver_setups,
                stats.nonlinear_solver_iterations,
                best * 1e3,
                best * 1e6 / stats.accepted_steps as f64
            );
        }
    }
}
