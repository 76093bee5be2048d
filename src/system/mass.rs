//! The reduced mass matrix `Mr = C^T M C`, factored block by block.
//!
//! Yc splits into blocks that the mass couples (a rigid body's components joined by lever-arm
//! constraints, a beam's consistent mass, a moving mass with the modes of the span it is on).
//! Most blocks are 1x1. Blocks whose rows do not change with time are inverted once per
//! configuration (which span each contact point is on); blocks that do (a mass riding on a span)
//! are refactored at every evaluation. No dense global matrix appears in the time loop.

use crate::dofs::ReducedDof;
use crate::error::IntegratorError;
use nalgebra::{DMatrix, DVector};

/// One coupled block of independent DOFs.
#[derive(Debug, Clone)]
pub struct Block {
    pub dofs: Vec<usize>,
    /// Mass terms (indices into the system's mass-term list) that fall in this block.
    pub terms: Vec<usize>,
    pub varying: bool,
    /// Inverse of the block, for constant blocks.
    pub inv: Option<DMatrix<f64>>,
}

/// Sparse row of C: (Yc index, coefficient).
pub type Row = Vec<(ReducedDof, f64)>;

/// Block partition and factors for one configuration.
#[derive(Debug, Clone, Default)]
pub struct MassSolver {
    pub blocks: Vec<Block>,
    /// Yc -> (block, local index).
    pub place: Vec<(usize, usize)>,
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

impl MassSolver {
    /// Partition and factor. `terms[k] = (i, j, m)` over full DOFs; `rows[k] = (row_i, row_j,
    /// varying)` the current C rows of its two DOFs.
    pub fn build(
        nfree: usize,
        terms: &[(usize, usize, f64)],
        rows: &[(Row, Row, bool)],
        name: impl Fn(usize) -> String,
    ) -> Result<MassSolver, IntegratorError> {
        let mut parent: Vec<usize> = (0..nfree).collect();
        let mut touched = vec![false; nfree];
        for (ri, rj, _) in rows {
            let mut first = None;
            for &(a, _) in ri.iter().chain(rj.iter()) {
                let a = a.index();
                touched[a] = true;
                match first {
                    None => first = Some(a),
                    Some(f) => {
                        let (x, y) = (find(&mut parent, f), find(&mut parent, a));
                        parent[x] = y;
                    }
                }
            }
        }
        if let Some(i) = touched.iter().position(|t| !t) {
            let missing: Vec<String> = (0..nfree).filter(|&k| !touched[k]).map(&name).collect();
            let _ = i;
            return Err(IntegratorError::SingularMass {
                dofs: missing.join(", "),
            });
        }
        let mut root_block = vec![usize::MAX; nfree];
        let mut blocks: Vec<Block> = Vec::new();
        let mut place = vec![(0, 0); nfree];
        #[allow(clippy::needless_range_loop)] // `a` is also the union-find key
        for a in 0..nfree {
            let r = find(&mut parent, a);
            if root_block[r] == usize::MAX {
                root_block[r] = blocks.len();
                blocks.push(Block {
                    dofs: vec![],
                    terms: vec![],
                    varying: false,
                    inv: None,
                });
            }
            let b = root_block[r];
            place[a] = (b, blocks[b].dofs.len());
            blocks[b].dofs.push(a);
        }
        for (k, (ri, rj, varying)) in rows.iter().enumerate() {
            let Some(&(a, _)) = ri.first().or(rj.first()) else {
                continue;
            };
            let b = place[a.index()].0;
            blocks[b].terms.push(k);
            blocks[b].varying |= *varying;
        }
        // A coupled block is factored dense: refuse one past the limit before allocating it.
        if let Some(big) = blocks.iter().max_by_key(|b| b.dofs.len()) {
            crate::limits::check_dense(
                big.dofs.len(),
                &format!(
                    "the block of the reduced mass matrix coupling {} and {} other DOFs",
                    name(big.dofs[0]),
                    big.dofs.len() - 1
                ),
                "lump the masses (a beam's mass_per_length couples its nodes) or split the structure",
            )
            .map_err(IntegratorError::TooLarge)?;
        }
        let mut solver = MassSolver { blocks, place };
        for b in 0..solver.blocks.len() {
            if !solver.blocks[b].varying {
                let m = solver.assemble(b, terms, rows);
                let inv = m
                    .try_inverse()
                    .ok_or_else(|| IntegratorError::SingularMass {
                        dofs: solver.blocks[b]
                            .dofs
                            .iter()
                            .map(|&d| name(d))
                            .collect::<Vec<_>>()
                            .join(", "),
                    })?;
                solver.blocks[b].inv = Some(inv);
            }
        }
        Ok(solver)
    }

    /// Dense matrix of block `b` from the current rows.
    pub fn assemble(
        &self,
        b: usize,
        terms: &[(usize, usize, f64)],
        rows: &[(Row, Row, bool)],
    ) -> DMatrix<f64> {
        let blk = &self.blocks[b];
        let n = blk.dofs.len();
        let mut m = DMatrix::zeros(n, n);
        for &k in &blk.terms {
            let (_, _, mij) = terms[k];
            let (ri, rj, _) = &rows[k];
            for &(a, ca) in ri {
                for &(c, cc) in rj {
                    m[(self.place[a.index()].1, self.place[c.index()].1)] += mij * ca * cc;
                }
            }
        }
        m
    }

    /// Solve `Mr a = rhs` in place (`rhs` becomes `a`). `rows` is only read for varying blocks.
    pub fn solve(
        &self,
        terms: &[(usize, usize, f64)],
        rows: &[(Row, Row, bool)],
        rhs: &mut [f64],
        t: f64,
    ) -> Result<(), IntegratorError> {
        for (b, blk) in self.blocks.iter().enumerate() {
            if blk.dofs.len() == 1 && !blk.varying {
                if let Some(inv) = &blk.inv {
                    rhs[blk.dofs[0]] *= inv[(0, 0)];
                }
                continue;
            }
            let local = DVector::from_iterator(blk.dofs.len(), blk.dofs.iter().map(|&d| rhs[d]));
            let x = match &blk.inv {
                Some(inv) => inv * local,
                None => {
                    let m = self.assemble(b, terms, rows);
                    m.lu()
                        .solve(&local)
                        .ok_or_else(|| IntegratorError::Singular {
                            what: "reduced mass matrix".into(),
                            t,
                        })?
                }
            };
            for (k, &d) in blk.dofs.iter().enumerate() {
                rhs[d] = x[k];
            }
        }
        Ok(())
    }
}
