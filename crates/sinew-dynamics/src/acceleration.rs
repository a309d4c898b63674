//! Stage 5 of an evaluation: the generalized accelerations `u̇ = M⁻¹ f` by
//! Cholesky, and the drive forces of prescribed coordinates
//! ([`Dynamics::fwd_acceleration`]).

use crate::kinematics::copy_small;
use crate::{Dynamics, DynamicsError, Prescribed};

impl Dynamics<'_> {
    /// Stage 5, `(M, f) ⇒ u̇ = M⁻¹ f` (Cholesky; `M` is symmetric positive
    /// definite). With prescribed coordinates `d`, the free speeds solve
    /// `M_ff u̇_f = f_f − M_fd u̇_d` and the generalized force the drive must
    /// supply is `M_d· u̇ − f_d` (stored in `drive_force`).
    pub fn fwd_acceleration(&mut self, prescribed: &[Prescribed]) -> Result<(), DynamicsError> {
        self.ws.cache.invalidate();
        self.acceleration(prescribed, false)
    }

    /// Stage 5; `reuse`: `M` is unchanged since the factor in `chol` was made
    /// (it is reused if it was made for the same driven set).
    pub(crate) fn acceleration(&mut self, prescribed: &[Prescribed], reuse: bool) -> Result<(), DynamicsError> {
        let n = self.model.n_coords;
        let ws = &mut self.ws;
        let same_set = ws.cache.driven.len() == prescribed.len() && ws.cache.driven.iter().zip(prescribed).all(|(&c, p)| c == p.coord);
        let reuse = reuse && same_set && ws.chol.is_some();
        if !reuse {
            ws.cache.driven.clear();
            ws.cache.driven.extend(prescribed.iter().map(|p| p.coord));
            // Factor into the storage held in the workspace (no allocation).
            let mut chol = ws.chol.take().unwrap_or_default();
            let ok = if prescribed.is_empty() {
                chol.factor(n, ws.mass.as_slice(), None)
            } else {
                ws.free.clear();
                ws.free.extend((0..n).filter(|&c| !prescribed.iter().any(|p| p.coord == c)));
                chol.factor(n, ws.mass.as_slice(), Some(&ws.free))
            };
            if !ok {
                return Err(DynamicsError::SingularMassMatrix);
            }
            ws.chol = Some(chol);
        }
        let chol = ws.chol.as_ref().expect("factored above");
        if prescribed.is_empty() {
            ws.drive_force.clear();
            copy_small(ws.udot.as_mut_slice(), ws.forcing.as_slice());
            chol.solve_mut(&mut ws.udot);
            return Ok(());
        }
        // M_ff u̇_f = f_f − M_fd u̇_d (only the driven columns of M), then the
        // drive forces M_d· u̇ − f_d (only the driven rows).
        let ms = ws.mass.as_slice();
        ws.bf.resize_vertically_mut(ws.free.len(), 0.0);
        for (b, &r) in ws.bf.iter_mut().zip(&ws.free) {
            *b = ws.forcing[r];
        }
        for p in prescribed {
            let col = &ms[p.coord * n..(p.coord + 1) * n];
            for (b, &r) in ws.bf.iter_mut().zip(&ws.free) {
                *b -= col[r] * p.udot;
            }
        }
        chol.solve_mut(&mut ws.bf);
        ws.ud.fill(0.0);
        for p in prescribed {
            ws.ud[p.coord] = p.udot;
        }
        for (&b, &r) in ws.bf.iter().zip(&ws.free) {
            ws.ud[r] = b;
        }
        ws.drive_force.clear();
        for p in prescribed {
            // M is symmetric: row d is column d.
            let col = &ms[p.coord * n..(p.coord + 1) * n];
            let md_ud: f64 = col.iter().zip(ws.ud.iter()).map(|(m, v)| m * v).sum();
            ws.drive_force.push(md_ud - ws.forcing[p.coord]);
        }
        ws.udot.copy_from(&ws.ud);
        Ok(())
    }
}
