//! The numerical studies the `sph` binary runs over the cases: run time against error
//! (`sph bench`), the linear stability analysis (`sph stability`) and the stress tests
//! (`sph stress`): parameters, dispatch of the models by name, tables and files over the
//! numerical work of `sph_solvers::stability` and `sph_solvers::studies`.

pub mod bench;
pub mod stability;
pub mod stress;
