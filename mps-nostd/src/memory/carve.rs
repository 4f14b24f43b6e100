//! The buffers of a solver, carved from its two arenas in the order of the memory
//! formula ([`super`]).

use crate::index::Index;

use crate::real::Real;
use super::Capacity;
use crate::index::START_WORDS;
use crate::linalg::deflation::CoarseBuffers;
use crate::neighbours::{Grid, NeighbourLists};

/// The particle fields that carry state from one step to the next.
pub(crate) struct Fields<'a> {
    pub x: &'a mut [Real],
    pub y: &'a mut [Real],
    /// Empty in 2D.
    pub z: &'a mut [Real],
    pub u: &'a mut [Real],
    pub v: &'a mut [Real],
    /// Empty in 2D.
    pub w: &'a mut [Real],
    pub p: &'a mut [Real],
    /// `n*` of the last step (small radius).
    pub nd: &'a mut [Real],
    pub kind: &'a mut [Index],
    pub flags: &'a mut [Index],
}

/// Particle-length vectors: the PPE's right-hand side `b`, the CG vectors and the
/// solution `xs` (dense over the unknowns during the solve), and the inverse diagonal of
/// the Jacobi preconditioner. The other phases borrow them as scratch through the lease
/// methods below, each named for the job it lends them to, so that which phase holds
/// which vector is read in one place.
pub(crate) struct Vectors<'a> {
    pub b: &'a mut [Real],
    pub r: &'a mut [Real],
    pub z: &'a mut [Real],
    pub d: &'a mut [Real],
    pub q: &'a mut [Real],
    pub inv_diag: &'a mut [Real],
    pub xs: &'a mut [Real],
}

impl Vectors<'_> {
    /// A per-particle vector phase's three components (`b`, `r`, `z`): the viscous
    /// `u*`, the collided velocities, the pressure correction `u'`, the stabilisation's
    /// shift, and the list build's positions in cell order; each consumed before the
    /// next phase.
    pub fn components(&mut self) -> [&mut [Real]; 3] {
        [&mut *self.b, &mut *self.r, &mut *self.z]
    }

    /// `n^k` and `(Dn/Dt)^k` at the start of the step (`q`, `inv_diag`), held from
    /// the start of the step to the assembly (the error-compensating source).
    pub fn start_of_step(&mut self) -> [&mut [Real]; 2] {
        [&mut *self.q, &mut *self.inv_diag]
    }

    /// The wall extrapolation's weighted sums (`z`, `d`).
    pub fn extrapolation_sums(&mut self) -> [&mut [Real]; 2] {
        [&mut *self.z, &mut *self.d]
    }

    /// The assembly's right-hand side `b`, the divergence's parts from the real
    /// neighbours and from the mirror ghosts (`r`, `z`: the mixed source computes them
    /// beside the pair loop), and the start of the step's `n^k` and `(Dn/Dt)^k` that
    /// [`Self::start_of_step`] left (`q`, `inv_diag`: the error-compensating source).
    pub fn assembly(&mut self) -> (&mut [Real], [&mut [Real]; 2], [&[Real]; 2]) {
        let rhs = &mut *self.b;
        let parts = [&mut *self.r, &mut *self.z];
        (rhs, parts, [&*self.q, &*self.inv_diag])
    }
}

/// The assembled PPE in unknown numbering and the work lists of the unknowns and of the
/// group search.
pub(crate) struct PpeBuffers<'a> {
    pub diag: &'a mut [Real],
    /// Values of the stored upper-triangle entries.
    pub val: &'a mut [Real],
    pub col: &'a mut [Index],
    pub start: &'a mut [Index],
    /// The particle of each unknown.
    pub unknowns: &'a mut [Index],
    /// Particle -> unknown during assembly, then the union-find parents.
    pub label: &'a mut [Index],
    /// Which unknowns touch a `P = 0` neighbour, from the assembly to its flags, then
    /// the group search's second work list.
    pub queue: &'a mut [Index],
}

/// The counting sort of the particles into grid cells.
pub(crate) struct Sort<'a> {
    pub sorted: &'a mut [Index],
    pub cell_start: &'a mut [Index],
}

/// Every buffer of a solver, carved from its two arenas.
pub(crate) struct Buffers<'a> {
    pub fields: Fields<'a>,
    pub vectors: Vectors<'a>,
    pub ppe: PpeBuffers<'a>,
    pub coarse: CoarseBuffers<'a>,
    pub sort: Sort<'a>,
    pub lists: NeighbourLists<'a>,
    /// The grid cell of each particle at the last list build.
    pub cell_of: &'a mut [Index],
}

/// Splits the arenas into the buffers of `capacity` on the grid `grid` (whose cells are
/// at most `capacity.cells`; the caller has checked the arenas' sizes), with neighbour
/// lists whose near part reaches `near_radius`.
pub(crate) fn carve<'a>(
    capacity: &Capacity,
    grid: &Grid,
    near_radius: Real,
    f64s: &'a mut [Real],
    u32s: &'a mut [Index],
) -> Buffers<'a> {
    let np = capacity.particles;
    let nk = np * capacity.neighbours;
    // The 3D fields and the coarse space: what a 2D or Jacobi solver leaves empty.
    let n3 = if capacity.three_d() { np } else { 0 };
    let slots = np * capacity.coarse_slots();
    let c2 = if capacity.coarse { capacity.cells } else { 0 };
    let (mut f, mut w) = (f64s, u32s);
    let (x, y, u, v, p, nd) = (
        take(&mut f, np),
        take(&mut f, np),
        take(&mut f, np),
        take(&mut f, np),
        take(&mut f, np),
        take(&mut f, np),
    );
    let (b, r, z, d, q) = (
        take(&mut f, np),
        take(&mut f, np),
        take(&mut f, np),
        take(&mut f, np),
        take(&mut f, np),
    );
    let inv_diag = take(&mut f, np);
    let (diag, xs) = (take(&mut f, np), take(&mut f, np));
    let val = take(&mut f, capacity.ppe_columns());
    let vectors = Vectors {
        b,
        r,
        z,
        d,
        q,
        inv_diag,
        xs,
    };
    let (az, band) = (
        take(&mut f, slots),
        take(&mut f, capacity.coarse_f64_words()),
    );
    let (band, g) = band.split_at_mut(band.len() - band.len().min(c2 + 1));
    let (z, w3) = (take(&mut f, n3), take(&mut f, n3));
    let fields = Fields {
        x,
        y,
        z,
        u,
        v,
        w: w3,
        p,
        nd,
        kind: take(&mut w, np),
        flags: take(&mut w, np),
    };
    let (cell_of, sorted) = (take(&mut w, np), take(&mut w, np));
    let (unknowns, label, queue) = (take(&mut w, np), take(&mut w, np), take(&mut w, np));
    let sort = Sort {
        sorted,
        cell_start: take(&mut w, grid.cells() + 1),
    };
    let nb = take(&mut w, slots);
    let ppe = PpeBuffers {
        diag,
        val,
        col: take(&mut w, capacity.ppe_columns()),
        start: take(&mut w, (np + 1) * START_WORDS),
        unknowns,
        label,
        queue,
    };
    let coarse = CoarseBuffers {
        active: take(&mut w, c2),
        nb,
        az,
        band,
        g,
    };
    let lists = NeighbourLists {
        width: capacity.neighbours,
        count: take(&mut w, np),
        near: take(&mut w, np),
        near_radius,
        index: take(&mut w, nk),
    };
    Buffers {
        fields,
        vectors,
        ppe,
        coarse,
        sort,
        lists,
        cell_of,
    }
}

/// Takes the first `n` items off an arena (safe splitting, no `unsafe`).
pub(crate) fn take<'a, T>(arena: &mut &'a mut [T], n: usize) -> &'a mut [T] {
    let whole = core::mem::take(arena);
    let (head, tail) = whole.split_at_mut(n);
    *arena = tail;
    head
}
