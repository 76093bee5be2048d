//! Adams method in Nordsieck form (Nordsieck 1962; Gear 1971, *Numerical Initial Value Problems
//! in ODEs*, ch. 9), fixed step, on the first-order form `y = [q, v]`, `y' = f = [v, a]`.
//!
//! The history is the Nordsieck vector `z_j = h^j/j! y^(j)`, `j = 0..=k`, for order `k`.
//! Predict with the Pascal matrix (`z* = P z`, the Taylor shift, done in place by repeated
//! summation), evaluate once, and correct with Gear's l-vector: `e = h f(t_{n+1}, z*_0) - z*_1`,
//! `z = z* + l e`. One evaluation per step (the P(EC) mode of one corrector pass). `l` is the
//! Adams-Moulton vector, `l(x) = sum l_j x^j = int_{-1}^x prod_{i=1}^{k-1} (1 + s/i) ds`
//! (Hairer, Norsett, Wanner, *Solving ODEs I*, III.6; the table below is checked against this
//! integral in the tests).
//!
//! Start: RK4 steps collect the k back derivatives `f_n .. f_{n-k+1}`; the interpolating
//! polynomial of the derivative gives `z_j = (h/j) [s^{j-1}] p(s)` (`p` in Newton backward form in
//! `s = (t - t_n)/h`). On a step-size change the Nordsieck vector is rescaled,
//! `z_j *= (h_new/h_old)^j`, the standard trick, exact for the polynomial that `z` represents;
//! the method restarts only at events (the driver's `restart`), never for a shortened step.

use super::multistep::{back_values_ready, deriv, Starter};
use super::{Dense, Dynamics, History, Integrator, State, Stats};
use crate::error::IntegratorError;

/// Gear's l-vectors of the Adams-Moulton methods, orders 1..=5 (Gear 1971, ch. 9), from the
/// integral above.
const L: [&[f64]; 5] = [
    &[1.0, 1.0],
    &[1.0 / 2.0, 1.0, 1.0 / 2.0],
    &[5.0 / 12.0, 1.0, 3.0 / 4.0, 1.0 / 6.0],
    &[3.0 / 8.0, 1.0, 11.0 / 12.0, 1.0 / 3.0, 1.0 / 24.0],
    &[
        251.0 / 720.0,
        1.0,
        25.0 / 24.0,
        35.0 / 72.0,
        5.0 / 48.0,
        1.0 / 120.0,
    ],
];

/// Imaginary-axis stability limits for orders 1..=5: largest `y` with spectral radius <= 1 of the
/// one-step matrix `(I + l (z e_0^T - e_1^T)) P` for `y' = lambda y`, `z = h lambda = iy`
/// (bisection on the eigenvalues). Order 1: `1/sqrt(3)`, order 2: `2/3` exactly; orders 3 and 4
/// have `rho - 1 ~ c y^{p+1}`, `c > 0`, next to the origin (any step amplifies an undamped mode,
/// slowly) hence 0; order 5: 0.1111.
const STABILITY: [f64; 5] = [0.577_35, 0.666_66, 0.0, 0.0, 0.1111];

/// Nordsieck-form Adams method of order `k`.
#[derive(Debug, Clone)]
pub struct Nordsieck {
    k: usize,
    /// Start-up map: `z_j = h sum_i t[j-1][i] f_{n-i}`, `j = 1..=k`.
    t: Vec<Vec<f64>>,
    start: Starter,
    z: Vec<Vec<f64>>,
    f: Vec<f64>,
}

/// `t[r][i]`: the coefficient of `s^r` in the derivative interpolant `p(s)` through
/// `f_n, .., f_{n-k+1}` at `s = 0, -1, ..`, per back value `f_{n-i}`, divided by `r + 1`.
#[allow(clippy::needless_range_loop)] // index formulas read as in the derivation
fn startup_map(k: usize) -> Vec<Vec<f64>> {
    // Newton backward form: p(s) = sum_m nabla^m f_n * s(s+1)..(s+m-1)/m!,
    // nabla^m f_n = sum_{i<=m} (-1)^i C(m, i) f_{n-i}.
    let mut t = vec![vec![0.0; k]; k];
    let mut basis = vec![1.0]; // coefficients of s(s+1)..(s+m-1)/m!, ascending powers
    for m in 0..k {
        let mut binom = 1.0;
        for i in 0..=m {
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            for (r, &c) in basis.iter().enumerate() {
                t[r][i] += sign * binom * c;
            }
            binom = binom * (m - i) as f64 / (i + 1) as f64;
        }
        // basis *= (s + m) / (m + 1)
        let mut next = vec![0.0; basis.len() + 1];
        for (r, &c) in basis.iter().enumerate() {
            next[r] += c * m as f64 / (m + 1) as f64;
            next[r + 1] += c / (m + 1) as f64;
        }
        basis = next;
    }
    for (r, row) in t.iter_mut().enumerate() {
        for x in row.iter_mut() {
            *x /= (r + 1) as f64;
        }
    }
    t
}

impl Nordsieck {
    /// Order `order`, clamped to 1..=5.
    pub fn new(order: u32) -> Self {
        let k = order.clamp(1, 5) as usize;
        Nordsieck {
            k,
            t: startup_map(k),
            start: Starter::new(),
            z: vec![],
            f: vec![],
        }
    }

    /// Load the scratch Nordsieck vector from the history, rescaled to step `h`; `false` if the
    /// history cannot provide one (the caller runs the starter).
    fn load(&mut self, state: &State, h: f64) -> bool {
        let n = state.q.len();
        let k = self.k;
        if self.z.len() != k + 1 || self.z[0].len() != 2 * n {
            self.z = vec![vec![0.0; 2 * n]; k + 1];
            self.f = vec![0.0; 2 * n];
        }
        match &state.history {
            History::Nordsieck { h: hh, z }
                if z.len() == k + 1 && z.iter().all(|zj| zj.len() == 2 * n) =>
            {
                let ratio = h / hh;
                let mut scale = 1.0;
                for (dst, src) in self.z.iter_mut().zip(z) {
                    if scale == 1.0 {
                        dst.copy_from_slice(src);
                    } else {
                        for (d, s) in dst.iter_mut().zip(src) {
                            *d = s * scale;
                        }
                    }
                    scale *= ratio;
                }
                true
            }
            History::Multistep { back, .. } if back_values_ready(&state.history, h, n, k) => {
                self.z[0][..n].copy_from_slice(&state.q);
                self.z[0][n..].copy_from_slice(&state.v);
                for j in 1..=k {
                    let row = &self.t[j - 1];
                    let zj = &mut self.z[j];
                    for (x, zx) in zj.iter_mut().enumerate() {
                        let mut s = 0.0;
                        for (c, f) in row.iter().zip(back.iter()) {
                            s += c * f[x];
                        }
                        *zx = h * s;
                    }
                }
                true
            }
            _ => false,
        }
    }
}

impl Integrator for Nordsieck {
    fn name(&self) -> &'static str {
        "nordsieck"
    }
    fn order(&self) -> u32 {
        self.k as u32
    }
    fn is_explicit(&self) -> bool {
        true
    }
    fn stability_limit(&self) -> Option<f64> {
        Some(STABILITY[self.k - 1])
    }
    fn step(
        &mut self,
        sys: &mut dyn Dynamics,
        state: &mut State,
        h: f64,
        stats: &mut Stats,
    ) -> Result<f64, IntegratorError> {
        if !self.load(state, h) {
            return self.start.step(sys, state, h, stats);
        }
        let n = state.q.len();
        let k = self.k;
        // Predict: z* = P z by repeated summation (Gear 1971, sec. 9.2).
        for i in 0..k {
            for j in (i..k).rev() {
                let (lo, hi) = self.z.split_at_mut(j + 1);
                for (a, b) in lo[j].iter_mut().zip(&hi[0]) {
                    *a += b;
                }
            }
        }
        let t1 = state.t + h;
        let (qp, vp) = self.z[0].split_at(n);
        deriv(sys, t1, qp, vp, &mut self.f, stats)?;
        // Correct: e = h f - z*_1, z = z* + l e.
        let l = L[k - 1];
        for x in 0..2 * n {
            let e = h * self.f[x] - self.z[1][x];
            for (zj, &lj) in self.z.iter_mut().zip(l) {
                zj[x] += lj * e;
            }
        }
        // Commit.
        state.q.copy_from_slice(&self.z[0][..n]);
        state.v.copy_from_slice(&self.z[0][n..]);
        match &mut state.history {
            History::Nordsieck { h: hh, z } if z.len() == k + 1 && z[0].len() == 2 * n => {
                *hh = h;
                for (dst, src) in z.iter_mut().zip(&self.z) {
                    dst.copy_from_slice(src);
                }
            }
            other => {
                *other = History::Nordsieck {
                    h,
                    z: self.z.clone(),
                }
            }
        }
        state.t = t1;
        stats.steps += 1;
        Ok(h)
    }

    /// The method's own interpolant: the Nordsieck vector is the polynomial
    /// `y(t1 + s h) = sum_j z_j s^j` of order k; with `s = θ - 1`,
    /// `c_m = sum_{j >= m} C(j, m) (-1)^(j - m) z_j`. After a starting step (RK4) there is none.
    fn has_dense_output(&self) -> bool {
        true
    }

    fn dense_output(
        &mut self,
        _: &mut dyn Dynamics,
        t0: f64,
        state: &State,
        dense: &mut Dense,
        _: &mut Stats,
    ) -> Result<bool, IntegratorError> {
        let History::Nordsieck { z, .. } = &state.history else {
            return Ok(false);
        };
        let n = state.q.len();
        let k = z.len() - 1;
        dense.t0 = t0;
        dense.t1 = state.t;
        dense.form = super::dense::Form::Power;
        dense.reshape(k, n);
        for (m, cm) in dense.c.iter_mut().enumerate() {
            cm.iter_mut().for_each(|x| *x = 0.0);
            let mut binom = 1.0; // C(j, m) for j = m, m + 1, ...
            for (j, zj) in z.iter().enumerate().skip(m) {
                let w = if (j - m) % 2 == 0 { binom } else { -binom };
                for (c, x) in cm.iter_mut().zip(zj) {
                    *c += w * x;
                }
                binom = binom * (j + 1) as f64 / (j + 1 - m) as f64;
            }
        }
        dense.y1[..n].copy_from_slice(&state.q);
        dense.y1[n..].copy_from_slice(&state.v);
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::{startup_map, L};

    /// The l-vectors against the integral definition, computed here with exact polynomial
    /// arithmetic in f64 (small integers and their reciprocals: 1e-14).
    #[test]
    fn l_vectors_match_integral() {
        for (k, l) in (1..=5).zip(L) {
            // prod_{i=1}^{k-1} (1 + s/i), ascending coefficients
            let mut p = vec![1.0];
            for i in 1..k {
                let mut n = vec![0.0; p.len() + 1];
                for (r, &c) in p.iter().enumerate() {
                    n[r] += c;
                    n[r + 1] += c / i as f64;
                }
                p = n;
            }
            let mut integ: Vec<f64> = std::iter::once(0.0)
                .chain(p.iter().enumerate().map(|(r, c)| c / (r + 1) as f64))
                .collect();
            let at_minus_one: f64 = integ
                .iter()
                .enumerate()
                .map(|(r, c)| c * (-1f64).powi(r as i32))
                .sum();
            integ[0] = -at_minus_one;
            assert_eq!(integ.len(), l.len());
            for (a, b) in integ.iter().zip(l.iter()) {
                assert!((a - b).abs() < 1e-14, "order {k}: {integ:?} vs {l:?}");
            }
        }
    }

    /// The start-up map reproduces the Nordsieck vector of a polynomial derivative
    /// `f(t) = t^3 - 2 t^2 + t` exactly (degree 3 < k = 4 back values): `z_j = h^j/j! y^(j)` with
    /// `y' = f`. Tolerance 1e-12: rounding only.
    #[test]
    fn startup_map_is_exact_for_polynomials() {
        let k = 4;
        let t = startup_map(k);
        let (tn, h) = (0.7, 0.1);
        let f = |t: f64| t * t * t - 2.0 * t * t + t;
        let derivs = |t: f64| [f(t), 3.0 * t * t - 4.0 * t + 1.0, 6.0 * t - 4.0, 6.0];
        let back: Vec<f64> = (0..k).map(|i| f(tn - i as f64 * h)).collect();
        let d = derivs(tn);
        let mut fact = 1.0;
        for j in 1..=k {
            fact *= j as f64;
            let z: f64 = h * t[j - 1].iter().zip(&back).map(|(c, f)| c * f).sum::<f64>();
            let exact = h.powi(j as i32) / fact * d[j - 1];
            assert!((z - exact).abs() < 1e-12, "z_{j} = {z}, want {exact}");
        }
    }
}
