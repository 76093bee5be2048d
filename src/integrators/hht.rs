//! HHT-alpha (H. M. Hilber, T. J. R. Hughes and R. L. Taylor, "Improved numerical dissipation
//! for time integration algorithms in structural dynamics", Earthquake Eng. Struct. Dyn. 5
//! (1977) 283-292): `M a_{n+1} + (1 + alpha) (C v_{n+1} + K q_{n+1}) - alpha (C v_n + K q_n) =
//! F(t_{n+1+alpha})` with the Newmark updates, `alpha` in [-1/3, 0], `gamma = (1 - 2 alpha)/2`,
//! `beta = (1 - alpha)^2 / 4`.
//!
//! That is the generalized-alpha residual of [`super::implicit`] with `alpha_m = 0` and
//! `alpha_f = -alpha` (there `q_w = (1 - alpha_f) q_{n+1} + alpha_f q_n`, so `1 - alpha_f` is
//! HHT's `1 + alpha`); the forces are taken at the weighted point, for nonlinear ones too.
//! Second order, unconditionally stable, spectral radius at infinite frequency
//! `(1 + alpha)/(1 - alpha)` (1 at alpha = 0, where it is the trapezoidal rule; 1/2 at -1/3).

use super::implicit::{Params, Structural};

/// The parameters for `alpha` (clamped to [-1/3, 0]).
pub fn params(alpha: f64) -> Params {
    let alpha = alpha.clamp(-1.0 / 3.0, 0.0);
    Params {
        gamma: 0.5 - alpha,
        beta: 0.25 * (1.0 - alpha).powi(2),
        alpha_m: 0.0,
        alpha_f: -alpha,
    }
}

/// HHT-alpha with `alpha`.
pub fn hht(alpha: f64) -> Structural {
    Structural::new("hht", 2, params(alpha), None)
}
