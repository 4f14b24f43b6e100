//! Checkpoints restore bit for bit, and damaged or mismatched streams are refused.

use crate::real::Real;
// No std here (the core's deny-list): arenas and streams are fixed arrays on the
// stack, sized for the small dam break below (192 particles).
use super::super::Solver;
use super::*;
use crate::error::{CheckpointError as Refused, Error};
use crate::params::Params;
use crate::particles::geometry::{self, TankLayers};
use crate::Capacity;
use crate::Kind;

const L0: Real = 0.01;
const F64S: usize = 26_000;
const U32S: usize = 32_000;
const WORDS: usize = 12_000;

fn layers() -> TankLayers {
    TankLayers::filling(2, 4.0 * L0, L0)
}

fn params() -> Params {
    let m = (layers().total() + 1) as Real * L0;
    Params::water(L0, 1e-3, [-m, -m], [0.12 + m, 0.10 + 4.0 * L0])
}

fn build(sink: &mut impl FnMut(Kind, Real, Real) -> Result<(), Error>) {
    geometry::dam_break(0.04, 0.08, 0.12, 0.10, L0, layers(), sink).unwrap();
}

fn capacity(p: &Params) -> Capacity {
    let mut count = 0;
    build(&mut |_, _, _| {
        count += 1;
        Ok(())
    });
    let c = Capacity::for_particles(count, p);
    assert!(
        c.f64_words() <= F64S && c.index_words() <= U32S,
        "{c:?}: {} {}",
        c.f64_words(),
        c.index_words()
    );
    c
}

struct Arenas {
    f: [Real; F64S],
    w: [crate::Index; U32S],
}

fn arenas() -> Arenas {
    Arenas {
        f: [0.0; F64S],
        w: [0; U32S],
    }
}

fn solver<'a>(p: Params, c: Capacity, a: &'a mut Arenas, steps: usize) -> Solver<'a> {
    let mut s = Solver::<2>::new(p, c, &mut a.f, &mut a.w).unwrap();
    build(&mut |k, x, y| s.add(k, x, y));
    s.prepare().unwrap();
    for _ in 0..steps {
        s.step().unwrap();
    }
    s
}

struct Stream {
    w: [u64; WORDS],
    len: usize,
}

impl Stream {
    fn words(&self) -> &[u64] {
        &self.w[..self.len]
    }
}

fn save(s: &Solver) -> Stream {
    let mut out = Stream {
        w: [0; WORDS],
        len: 0,
    };
    s.save_state(&mut |w| {
        out.w[out.len] = w;
        out.len += 1;
    });
    out
}

fn check_continues_identically(s: &mut Solver, r: &mut Solver, words: &[u64]) {
    assert_eq!(r.digest(), s.digest());
    assert_eq!(r.time().to_bits(), s.time().to_bits());
    assert_eq!(r.steps(), s.steps());
    assert_eq!(r.len(), s.len());
    assert_eq!(
        save(r).words(),
        words,
        "save after restore gives the same stream"
    );
    for k in 0..25 {
        let sa = s.step().unwrap();
        let sb = r.step().unwrap();
        assert_eq!(sa, sb, "step stats after {k} resumed steps");
        assert_eq!(r.digest(), s.digest(), "digest after {k} resumed steps");
    }
}

#[test]
fn restored_solver_steps_bit_identically() {
    let p = params();
    let c = capacity(&p);
    let mut a = arenas();
    let mut s = solver(p, c, &mut a, 0);
    let d0 = s.digest();
    let mut builds = 0;
    for _ in 0..25 {
        builds += s.step().unwrap().list_builds;
    }
    assert_ne!(s.digest(), d0, "the state moved");
    // The lists were reused on some steps, so `moved` and the lists matter.
    assert!(builds < 3 * 25, "{builds} list builds in 25 steps");
    let words = save(&s);
    assert_eq!(stream_capacity(words.words()), Some(c));
    let mut b = arenas();
    let mut r = Solver::<2>::new(p, c, &mut b.f, &mut b.w).unwrap();
    r.restore_state(&mut words.words().iter().copied()).unwrap();
    check_continues_identically(&mut s, &mut r, words.words());
}

#[test]
fn restore_into_a_used_solver_overwrites_every_carried_value() {
    // The target has run further than the checkpoint (stale lists, work vectors,
    // flags): the restored state alone must decide the next steps.
    let p = params();
    let c = capacity(&p);
    let mut a = arenas();
    let mut s = solver(p, c, &mut a, 10);
    let words = save(&s);
    let mut b = arenas();
    let mut r = solver(p, c, &mut b, 40);
    r.restore_state(&mut words.words().iter().copied()).unwrap();
    check_continues_identically(&mut s, &mut r, words.words());
}

#[test]
fn mismatched_or_damaged_streams_are_refused() {
    let p = params();
    let c = capacity(&p);
    let mut a = arenas();
    let s = solver(p, c, &mut a, 1);
    let saved = save(&s);
    let words = saved.words();

    let mut q = p;
    q.cg_tolerance *= 1.0 + Real::EPSILON;
    let mut b = arenas();
    {
        let mut other = Solver::<2>::new(q, c, &mut b.f, &mut b.w).unwrap();
        assert_eq!(
            other.restore_state(&mut words.iter().copied()),
            Err(Error::Checkpoint(Refused::Params))
        );
    }

    let mut r = Solver::<2>::new(p, c, &mut b.f, &mut b.w).unwrap();
    let short = &words[..words.len() - 1];
    assert!(matches!(
        r.restore_state(&mut short.iter().copied()),
        Err(Error::Checkpoint(_))
    ));
    assert_eq!(r.len(), 0);
    assert_eq!(
        r.step(),
        Err(Error::State(crate::StateError::StepBeforePrepare))
    );
    let flip = |k: usize, bit: u32| {
        words
            .iter()
            .enumerate()
            .map(move |(i, &w)| if i == k { w ^ 1 << bit } else { w })
    };
    assert!(matches!(
        r.restore_state(&mut flip(words.len() / 2, 40)),
        Err(Error::Checkpoint(_))
    ));
    assert_eq!(
        r.restore_state(&mut flip(0, 0)),
        Err(Error::Checkpoint(Refused::BadMagic))
    );
    let longer = words.iter().copied().chain([0]);
    assert_eq!(
        r.restore_state(&mut { longer }),
        Err(Error::Checkpoint(Refused::TrailingWords))
    );
    // The intact stream still restores into the same solver after the failures.
    r.restore_state(&mut words.iter().copied()).unwrap();
    assert_eq!(r.digest(), s.digest());
    assert_eq!(r.kind(0), Kind::Fluid);
}
