//! The core's documented starting point is the CLI's physics: `Params::bundled` on
//! `Params::tank_domain` is the bundled dry case's parameters, field for field, and the
//! dry dam break built and stepped through the library alone ends with the digest
//! `mps run dam_break_dry` prints (the README's).

use mps_host::case::Case;
use mps_nostd::{geometry, Capacity, Params, Solver};

/// The README's digest of `mps run dam_break_dry`.
const README_DIGEST: u64 = 0x00cf_fa49_5d12_f0c1;

fn dry_params() -> (Params, geometry::TankLayers) {
    let (l0, tank) = (0.005, [0.6, 0.45]);
    let layers = geometry::TankLayers::filling(2, 4.0 * l0, l0);
    let (lo, hi) = Params::tank_domain(l0, tank, layers);
    (Params::bundled(l0, 2.5e-4, lo, hi), layers)
}

#[test]
fn the_bundled_constructor_is_the_dry_cases_parameters() {
    let case = Case::load("dam_break_dry").unwrap();
    let (p, layers) = dry_params();
    assert_eq!(layers, case.layers());
    assert_eq!(p, case.params());
    assert_ne!(Params::water(p.l0, p.dt, p.domain_min, p.domain_max), p);
}

#[test]
fn the_dry_dam_break_through_the_library_gives_the_readmes_digest() {
    let (params, layers) = dry_params();
    let build =
        |sink: &mut dyn FnMut(mps_nostd::Kind, f64, f64) -> Result<(), mps_nostd::Error>| {
            geometry::dam_break(0.15, 0.30, 0.6, 0.45, 0.005, layers, &mut |k, x, y| {
                sink(k, x, y)
            })
        };
    let mut n = 0;
    build(&mut |_, _, _| {
        n += 1;
        Ok(())
    })
    .unwrap();
    let capacity = Capacity::for_particles(n, &params);
    let (mut f64s, mut u32s) = (
        vec![0.0; capacity.f64_words()],
        vec![0; capacity.index_words()],
    );
    let mut s = Solver::<2>::new(params, capacity, &mut f64s, &mut u32s).unwrap();
    build(&mut |k, x, y| s.add(k, x, y)).unwrap();
    s.prepare().unwrap();
    let end = 0.28 - 1e-6 * params.dt;
    while s.time() < end {
        s.step().unwrap();
    }
    assert_eq!((n, s.steps()), (3032, 1134));
    assert_eq!(s.digest(), README_DIGEST, "{:016x}", s.digest());
}
