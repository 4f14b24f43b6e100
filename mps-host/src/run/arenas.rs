//! The arenas of a solver: sized once, checked against the case's memory limit before
//! anything is allocated, and allocated fallibly, so a case too large for the machine
//! is an error line naming the bytes, never an abort.

use crate::case::Case;
use anyhow::{bail, Result};
use mps_nostd::{Capacity, Solver};

/// The arenas of a solver, sized once.
pub struct Arenas {
    /// Capacity they were sized for.
    pub capacity: Capacity,
    /// `f64` words.
    pub f64s: Vec<f64>,
    /// `u32` words.
    pub u32s: Vec<u32>,
}

/// Checks that arenas of `capacity` fit within `limit` bytes and returns their size; the
/// error names the bytes, the limit and the largest term.
pub fn check_memory(capacity: &Capacity, limit: u64) -> Result<u64> {
    let describe = format!(
        "{} particle slots, {} neighbour slots each, {} grid cells",
        capacity.particles, capacity.neighbours, capacity.cells
    );
    let Some(terms) = capacity.terms() else {
        bail!("the arenas for {describe} do not fit in this machine's address space");
    };
    let bytes = terms.total() as u64;
    if bytes > limit {
        let (name, largest) = terms.largest();
        bail!(
            "the run needs {} of memory ({describe}; the largest term is the {name}, {}), \
             above the limit of {} (`solver.max_memory_gb`): coarsen l0, shrink the tank \
             or raise the limit, e.g. --set solver.max_memory_gb={:.0}",
            gigabytes(bytes),
            gigabytes(largest as u64),
            gigabytes(limit),
            (bytes as f64 / 1e9).ceil()
        );
    }
    Ok(bytes)
}

/// `bytes` as `12.3 GB` (1e9 bytes) or `45.6 MB`.
pub fn gigabytes(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.1} MB", b / 1e6)
    }
}

/// A zeroed vector of `n` elements, or an error naming the bytes when the allocation
/// fails.
fn zeroed<T: Copy>(n: usize, zero: T) -> Result<Vec<T>> {
    let mut v = Vec::new();
    if v.try_reserve_exact(n).is_err() {
        bail!(
            "allocating {} for the solver's arenas failed",
            gigabytes((n * std::mem::size_of::<T>()) as u64)
        );
    }
    v.resize(n, zero);
    Ok(v)
}

impl Arenas {
    /// Arenas of `capacity`, refused above `limit` bytes ([`check_memory`]).
    pub fn allocate(capacity: Capacity, limit: u64) -> Result<Self> {
        check_memory(&capacity, limit)?;
        Ok(Arenas {
            capacity,
            f64s: zeroed(capacity.f64_words(), 0.0)?,
            u32s: zeroed(capacity.index_words(), 0)?,
        })
    }

    /// Arenas for `case` (its generated particles).
    pub fn for_case(case: &Case) -> Result<Self> {
        let capacity = Capacity::for_particles(case.counts().total, &case.params());
        Arenas::allocate(capacity, case.memory_limit())
    }

    /// A prepared solver with the case's generated particles, in the case's dimension
    /// `D` (the core refuses another).
    pub fn solver<const D: usize>(&mut self, case: &Case) -> Result<Solver<'_, D>> {
        let mut s = Solver::<D>::new(case.params(), self.capacity, &mut self.f64s, &mut self.u32s)?;
        case.fill(&mut s)?;
        s.prepare()?;
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_case_above_the_limit_is_refused_naming_bytes_limit_and_largest_term() {
        let capacity = Capacity {
            particles: 1000,
            neighbours: 96,
            cells: 50_000_000,
            dimension: 2,
            coarse: true,
        };
        let e = check_memory(&capacity, 8_000_000_000)
            .unwrap_err()
            .to_string();
        assert!(e.contains("coarse band"), "{e}");
        assert!(
            e.contains("8.0 GB") && e.contains("solver.max_memory_gb"),
            "{e}"
        );
        let forged = Capacity {
            particles: usize::MAX / 2,
            neighbours: 96,
            cells: 10,
            dimension: 2,
            coarse: true,
        };
        assert!(check_memory(&forged, u64::MAX).is_err());
        assert!(Arenas::allocate(forged, u64::MAX).is_err());
    }
}
