//! The Rerun flags of a case subcommand (`--rerun`, `--rrd FILE`, `--rerun-field`,
//! `--rerun-every`, `--rerun-range`: [`VisualArgs`]); the recording itself, the scene a case
//! shows and the observer glue are [`sph_io::visual`], re-exported here.

use crate::CaseError;
pub use sph_io::visual::*;
use std::path::PathBuf;

/// The field that colours the particles, as the command line names it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum FieldArg {
    /// Pressure from the equation of state.
    #[default]
    Pressure,
    /// Velocity magnitude.
    Speed,
    /// Vorticity `dv/dx - du/dy`, an SPH curl over the kernel neighbours.
    Vorticity,
}

impl From<FieldArg> for Field {
    fn from(f: FieldArg) -> Field {
        match f {
            FieldArg::Pressure => Field::Pressure,
            FieldArg::Speed => Field::Speed,
            FieldArg::Vorticity => Field::Vorticity,
        }
    }
}

/// The Rerun flags of a case subcommand.
#[derive(Clone, Debug, Default, PartialEq, clap::Args)]
pub struct VisualArgs {
    /// Stream particles, walls and monitors to a Rerun viewer (one already running, or a
    /// spawned `rerun`, which needs a display). Needs a build with `--features rerun`.
    #[arg(long)]
    pub rerun: bool,
    /// Save a Rerun recording (`.rrd`) to FILE; view it later with `rerun FILE`. Needs a build
    /// with `--features rerun`.
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
    /// Field that colours the particles in Rerun.
    #[arg(long, value_enum, default_value_t = FieldArg::Pressure)]
    pub rerun_field: FieldArg,
    /// Steps between the particle frames logged to Rerun (monitors are logged whenever the case
    /// computes them).
    #[arg(long, value_name = "N", default_value_t = 50)]
    pub rerun_every: u64,
    /// Colour range of the field as LO,HI (default: from the case's velocity and pressure
    /// scales, printed in the recording's `info`).
    #[arg(long, value_name = "LO,HI", value_parser = sph_io::visual::parse_range, allow_hyphen_values = true)]
    pub rerun_range: Option<Range>,
}

impl VisualArgs {
    /// The recording asked for, if any; an error when the flags are bad or this build cannot
    /// record.
    pub fn spec(&self) -> Result<Option<Visual>, CaseError> {
        if !self.rerun && self.rrd.is_none() {
            return Ok(None);
        }
        let v = Visual {
            viewer: self.rerun,
            rrd: self.rrd.clone(),
            field: self.rerun_field.into(),
            every: self.rerun_every,
            range: self.rerun_range,
        };
        v.validate()?;
        Ok(Some(v))
    }
}
