//! Banded Jacobians for models too large for a dense one: the structural pattern of
//! `da/dq` (which reduced DOFs each element and mass term couples, widened by the mass blocks),
//! a reverse Cuthill-McKee ordering that makes it banded (a chain of spans and vehicles is),
//! finite differences with `2b + 1` groups of structurally independent columns (Curtis, Powell
//! and Reid 1974), and an LU with partial pivoting inside the band (LAPACK's `gbtrf` scheme:
//! `n (3b + 1)` numbers, `O(n b^2)` work). No dependency: the band is all the structure needs.

/// Reverse Cuthill-McKee ordering of a symmetric pattern (`adj[i]`: neighbours of i, i itself
/// left out or not). Returns `perm` with `perm[new] = old`. Deterministic: ties go to the
/// lower index.
pub fn rcm(adj: &[Vec<usize>]) -> Vec<usize> {
    let n = adj.len();
    let deg: Vec<usize> = adj.iter().map(Vec::len).collect();
    let mut seen = vec![false; n];
    let mut order = Vec::with_capacity(n);
    // Start each connected component at a vertex of least degree.
    let mut starts: Vec<usize> = (0..n).collect();
    starts.sort_by_key(|&i| (deg[i], i));
    for &s in &starts {
        if seen[s] {
            continue;
        }
        seen[s] = true;
        let mut head = order.len();
        order.push(s);
        while head < order.len() {
            let v = order[head];
            head += 1;
            let mut next: Vec<usize> = adj[v].iter().copied().filter(|&u| !seen[u]).collect();
            next.sort_by_key(|&u| (deg[u], u));
            next.dedup();
            for u in next {
                if !seen[u] {
                    seen[u] = true;
                    order.push(u);
                }
            }
        }
    }
    order.reverse();
    order
}

/// Half bandwidth of `adj` under `perm` (`perm[new] = old`).
pub fn bandwidth(adj: &[Vec<usize>], perm: &[usize]) -> usize {
    let mut pos = vec![0; perm.len()];
    for (new, &old) in perm.iter().enumerate() {
        pos[old] = new;
    }
    let mut b = 0;
    for (i, row) in adj.iter().enumerate() {
        for &j in row {
            b = b.max(pos[i].abs_diff(pos[j]));
        }
    }
    b
}

/// A square matrix with half bandwidth `b`, factored in place as `P1 L1 P2 L2 ... U`.
/// Row `i` keeps columns `i - b ..= i + 2b` (the upper `b` for the fill of row interchanges).
#[derive(Debug, Clone)]
pub struct BandLu {
    n: usize,
    b: usize,
    a: Vec<f64>,
    piv: Vec<usize>,
}

impl BandLu {
    /// Numbers a band matrix of `n` rows and half bandwidth `b` stores, or `None` on overflow.
    pub fn storage(n: usize, b: usize) -> Option<usize> {
        n.checked_mul(b.checked_mul(3)?.checked_add(1)?)
    }

    /// A zero matrix (the caller checked `storage` against the limits).
    pub fn zeros(n: usize, b: usize) -> BandLu {
        BandLu {
            n,
            b,
            a: vec![0.0; n * (3 * b + 1)],
            piv: Vec::new(),
        }
    }

    fn at(&self, i: usize, j: usize) -> usize {
        i * (3 * self.b + 1) + (j + self.b - i)
    }

    /// Set entry (i, j), `|i - j| <= b`.
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        let k = self.at(i, j);
        self.a[k] = v;
    }

    /// Factor with partial pivoting; `false` if a pivot is zero (singular).
    pub fn factor(&mut self) -> bool {
        let (n, b) = (self.n, self.b);
        self.piv = vec![0; n];
        for k in 0..n {
            let last = (k + b).min(n - 1);
            let mut p = k;
            let mut big = self.a[self.at(k, k)].abs();
            for i in k + 1..=last {
                let v = self.a[self.at(i, k)].abs();
                if v > big {
                    big = v;
                    p = i;
                }
            }
            self.piv[k] = p;
            if big == 0.0 || !big.is_finite() {
                return false;
            }
            let right = (k + 2 * b).min(n - 1);
            if p != k {
                for j in k..=right {
                    let (x, y) = (self.at(k, j), self.at(p, j));
                    self.a.swap(x, y);
                }
            }
            let d = self.a[self.at(k, k)];
            for i in k + 1..=last {
                let ik = self.at(i, k);
                let l = self.a[ik] / d;
                self.a[ik] = l;
                if l != 0.0 {
                    for j in k + 1..=right {
                        let (ij, kj) = (self.at(i, j), self.at(k, j));
                        self.a[ij] -= l * self.a[kj];
                    }
                }
            }
        }
        true
    }

    /// Solve `A x = rhs` in place after [`BandLu::factor`].
    #[allow(clippy::needless_range_loop)] // i, j index the band and x alike
    pub fn solve(&self, x: &mut [f64]) {
        let (n, b) = (self.n, self.b);
        for k in 0..n {
            x.swap(k, self.piv[k]);
            let xk = x[k];
            for i in k + 1..=(k + b).min(n - 1) {
                x[i] -= self.a[self.at(i, k)] * xk;
            }
        }
        for k in (0..n).rev() {
            let mut s = x[k];
            for j in k + 1..=(k + 2 * b).min(n - 1) {
                s -= self.a[self.at(k, j)] * x[j];
            }
            x[k] = s / self.a[self.at(k, k)];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// A banded matrix that needs pivoting (small diagonal), solved by the band LU and by
    /// nalgebra's dense LU: the same answer.
    #[test]
    fn band_lu_matches_dense_lu() {
        let (n, b) = (40, 3);
        let mut dense = DMatrix::<f64>::zeros(n, n);
        let mut band = BandLu::zeros(n, b);
        for i in 0..n {
            for j in i.saturating_sub(b)..=(i + b).min(n - 1) {
                let v = if i == j {
                    1e-3 * (i as f64 + 1.0)
                } else {
                    ((i * 7 + j * 13) % 11) as f64 - 5.0
                };
                dense[(i, j)] = v;
                band.set(i, j, v);
            }
        }
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let want = dense.lu().solve(&DVector::from_vec(rhs.clone())).unwrap();
        assert!(band.factor());
        let mut x = rhs;
        band.solve(&mut x);
        for i in 0..n {
            assert!(
                (x[i] - want[i]).abs() <= 1e-9 * want.amax(),
                "{i}: {} {}",
                x[i],
                want[i]
            );
        }
    }

    #[test]
    fn rcm_makes_a_shuffled_chain_tridiagonal() {
        // A chain 0-1-2-...-9 numbered in a scrambled order: bandwidth 1 after RCM.
        let label: Vec<usize> = (0..10).map(|i| (i * 7) % 10).collect();
        let mut adj = vec![Vec::new(); 10];
        for w in label.windows(2) {
            adj[w[0]].push(w[1]);
            adj[w[1]].push(w[0]);
        }
        let ident: Vec<usize> = (0..10).collect();
        assert!(bandwidth(&adj, &ident) > 1);
        assert_eq!(bandwidth(&adj, &rcm(&adj)), 1);
    }
}
