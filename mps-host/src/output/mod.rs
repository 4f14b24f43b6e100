//! Everything the host writes and reads back: the durable replace ([`durable`]), the
//! atomic file write and the append-only row file ([`files`]), the one CSV reader
//! ([`csv`]), the rows of `front.csv` and `digests.csv` ([`rows`]), particle snapshots
//! ([`snapshot`]), ParaView files ([`vtk`], read back by [`vtu_read`]), textbook `.prof`
//! files ([`prof`]) and checkpoints ([`checkpoint`]); the lock and manifest of an output
//! folder ([`folder`]).

pub mod checkpoint;
pub mod csv;
pub mod durable;
pub mod files;
pub mod folder;
pub mod prof;
pub mod rows;
pub mod snapshot;
pub mod vtk;
pub mod vtu_read;

/// Reads a snapshot file: `particles_NNNNNN.csv` or its `.vtu`.
pub fn read_snapshot(path: &std::path::Path) -> anyhow::Result<snapshot::Snapshot> {
    if path.extension().is_some_and(|e| e == "vtu") {
        vtu_read::read_vtu(path)
    } else {
        snapshot::Snapshot::read_csv(path)
    }
}
