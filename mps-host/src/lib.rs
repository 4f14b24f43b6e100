//! Host side of mps: case files, the run loop and its output, used by the `mps` binary
//! and by the workspace tests.
//!
//! | room | what |
//! |---|---|
//! | [`cli`] | the command line, one module per subcommand group |
//! | [`case`] | the case-file schema, its checks, its translation into the core |
//! | [`run`] | the step loop, its outputs and summary, resume from a checkpoint |
//! | [`measure`] | fronts, census, probes, wall loads and gauges on the particle state |
//! | [`output`] | atomic files, row files, the CSV reader, snapshots, VTK, `.prof`, checkpoints |
//! | [`reference`](mod@reference) | the bundled reference data and the comparisons against it |
//! | [`plot`] | charts and particle pictures |
//! | [`bench`](mod@bench) | the per-phase timing benchmark |
//! | [`provenance`] | the build, command line, start time and input hashes of a run |
//! | [`input`] | one input file of a run and its SHA-256 |
//! | [`shallow_water`] | Stoker's wet-bed dam break, the analytic bore |
//! | [`exit`] | the exit codes, one per kind of trouble |

pub mod bench;
pub mod bounded;
pub mod case;
pub mod cli;
pub mod exit;
pub mod input;
pub mod measure;
pub mod output;
pub mod plot;
pub mod provenance;
pub mod reference;
pub mod run;
pub mod shallow_water;
pub mod sweep;
