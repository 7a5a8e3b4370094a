//! Scene files: a whole run described in TOML (`sph run cases/poiseuille.toml`).
//!
//! A scene names the case and holds the table `[parameters]`, which is the case's parameter
//! struct itself (the flags of `sph CASE`, with `_` for `-`), `[models]` (the model flags) and
//! `[output]`, and may name a checkpoint to start from (`restart`). Every key left out takes
//! the default of the subcommand, which is the same struct's, so `sph run` of a scene and the
//! subcommand with the same values give the same numbers. Unknown keys, wrong types, and values
//! that the case's `validate()` rejects are errors that name the dotted key and its line
//! ([`SceneError`], exit code 2).
//!
//! ```
//! use cli::scene::{CaseSpec, Spec};
//! let text = "case = \"taylor-green\"\n[parameters]\nre = 100.0\ncfl = 5.0\n";
//! let e = Spec::from_text(text, "inline.toml").unwrap_err();
//! assert_eq!(e.to_string().lines().next().unwrap(),
//!     "inline.toml: line 4: key `parameters.cfl`: 5 is above 1.5, the largest accepted with integrator \
//!      ssp-rk3 (the largest CFL number at which it was measured stable, rounded up)");
//! let spec = Spec::from_text("case = \"poiseuille\"\n[parameters]\nre = 50.0\n", "t.toml").unwrap();
//! assert!(matches!(spec.case, CaseSpec::Poiseuille(p) if p.re == 50.0 && p.resolution == 40));
//! ```

use crate::cases::beltrami::Beltrami;
use crate::cases::cavity::{Cavity, CavityReport};
use crate::cases::cylinder::{Cylinder, CylinderReport};
use crate::cases::decay::DecayReport;
use crate::cases::erosion::{HoleErosion, SlotErosion, SlotErosionReport};
use crate::cases::oscillating::{Oscillating, OscillatingReport};
use crate::cases::pipe::{Pipe, PipeReport};
use crate::cases::poiseuille::{Poiseuille, PoiseuilleReport};
use crate::cases::settling::{Settling, SettlingReport};
use crate::cases::sphere::{Sphere, SphereReport};
use crate::cases::taylor_green::{TaylorGreen, TaylorGreenReport};
use crate::cases::towed::Towed;
use crate::cases::{Case, FrameSet, RunOptions};
use crate::models::{dispatch, FrameChoice, ModelChoice};
use crate::CaseError;
use serde::de::DeserializeOwned;
use serde::Deserialize;
use sph_io::input::{key_line, InputError, Overridden};
use sph_solvers::Parallelism;
use std::fmt;
use std::path::{Path, PathBuf};

/// The case a scene runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CaseName {
    /// Plane Poiseuille channel (the paper's section 4).
    Poiseuille,
    /// Flow past a circular or square cylinder (the paper's section 3).
    Cylinder,
    /// A cylinder towed through fluid at rest (the carried frame).
    Towed,
    /// Periodic Taylor-Green vortex.
    TaylorGreen,
    /// Lid-driven square cavity.
    Cavity,
    /// A disc settling in a closed channel (a free body).
    Settling,
    /// A cylinder oscillating in line through fluid at rest (the carried frame).
    Oscillating,
    /// The slot erosion test in a periodic slot.
    SlotErosion,
    /// The hole erosion test in a periodic pipe (3D).
    HoleErosion,
    /// Periodic 3D Arnold-Beltrami-Childress flow.
    Beltrami,
    /// Hagen-Poiseuille flow in a circular pipe (3D).
    Pipe,
    /// Steady flow past a sphere (3D).
    Sphere,
}

/// The first look at a scene: which case it is (the other keys are read with its parameters).
#[derive(Deserialize)]
struct Head {
    case: CaseName,
}

/// A whole scene for a case with parameters `P`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, bound(deserialize = "P: DeserializeOwned + Default"))]
pub struct Scene<P> {
    /// Which case.
    pub case: CaseName,
    /// Start from this checkpoint (written by a run of the same scene).
    #[serde(default)]
    pub restart: Option<PathBuf>,
    /// The case's parameters (defaults: those of the subcommand).
    #[serde(default)]
    pub parameters: P,
    /// Model choices (defaults: those of the subcommand).
    #[serde(default)]
    pub models: ModelChoice,
    /// Where the results go.
    #[serde(default)]
    pub output: Output,
}

/// `[output]`.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Results directory (default: the subcommand's).
    pub dir: Option<PathBuf>,
    /// Particle snapshots every so many steps into `DIR/snapshots` (Poiseuille, cylinder, cavity).
    pub snapshots: Option<u64>,
    /// Write `DIR/checkpoint.bin` at the end (Poiseuille, cylinder, cavity).
    pub checkpoint: Option<bool>,
    /// A checkpoint into `DIR/checkpoints` every so much simulated time, in the case's time
    /// unit (Poiseuille, cylinder; `sph run --resume` goes on from the last one).
    pub checkpoint_every: Option<f64>,
    /// A checkpoint every so many seconds of wall time.
    pub checkpoint_wall: Option<f64>,
}

/// A bad scene (exit code 2) or a run that failed (exit code 1).
#[derive(Debug)]
pub enum SceneError {
    /// A bad key or value, with the file's name.
    Input {
        /// The scene file.
        file: String,
        /// Key, line and message.
        error: InputError,
    },
    /// The file could not be read.
    Read {
        /// The scene file.
        file: String,
        /// Why.
        message: String,
    },
    /// The run became unstable.
    Unstable(sph_solvers::BlowUp),
}

impl SceneError {
    /// The process exit code: 2 for bad input, 1 for an unstable run.
    pub fn exit_code(&self) -> i32 {
        match self {
            SceneError::Input { .. } | SceneError::Read { .. } => 2,
            SceneError::Unstable(_) => 1,
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneError::Input { file, error } => write!(f, "{file}: {error}"),
            SceneError::Read { file, message } => write!(f, "cannot read the scene file {file}: {message}"),
            SceneError::Unstable(b) => write!(f, "{b}"),
        }
    }
}

impl std::error::Error for SceneError {}

/// A case built from a scene.
#[derive(Clone, Debug, PartialEq)]
pub enum CaseSpec {
    /// Poiseuille channel.
    Poiseuille(Poiseuille),
    /// Cylinder.
    Cylinder(Cylinder),
    /// Towed cylinder.
    Towed(Towed),
    /// Taylor-Green vortex.
    TaylorGreen(TaylorGreen),
    /// Lid-driven cavity.
    Cavity(Cavity),
    /// Settling disc.
    Settling(Settling),
    /// Oscillating cylinder.
    Oscillating(Oscillating),
    /// Slot erosion.
    SlotErosion(SlotErosion),
    /// Hole erosion.
    HoleErosion(HoleErosion),
    /// Beltrami flow.
    Beltrami(Beltrami),
    /// Pipe flow.
    Pipe(Pipe),
    /// Sphere.
    Sphere(Sphere),
}

/// What a scene run returns.
#[derive(Clone, Debug)]
pub enum SceneReport {
    /// Poiseuille channel.
    Poiseuille(Box<PoiseuilleReport>),
    /// Cylinder.
    Cylinder(Box<CylinderReport>),
    /// Taylor-Green vortex.
    TaylorGreen(Box<TaylorGreenReport>),
    /// Lid-driven cavity.
    Cavity(Box<CavityReport>),
    /// Settling disc.
    Settling(Box<SettlingReport>),
    /// Oscillating cylinder.
    Oscillating(Box<OscillatingReport>),
    /// Slot erosion.
    SlotErosion(Box<SlotErosionReport>),
    /// Beltrami flow.
    Beltrami(Box<DecayReport>),
    /// Pipe flow.
    Pipe(Box<PipeReport>),
    /// Sphere.
    Sphere(Box<SphereReport>),
}

/// A checked scene: the case, the models, the run options and the results directory.
#[derive(Clone, Debug)]
pub struct Spec {
    /// The case's parameters.
    pub case: CaseSpec,
    /// The models.
    pub models: ModelChoice,
    /// The run's outputs besides the results directory: snapshots, checkpoint, restart.
    pub options: RunOptions,
    /// Results directory (`None`: the case writes none, as the subcommand).
    pub out: Option<PathBuf>,
    /// Keys of the scene that the run will not use, each with its line and why.
    pub warnings: Vec<String>,
    file: String,
    text: String,
    /// The command line's overrides (`sph run --set`), to tell their keys and the file's lines
    /// apart in messages.
    overridden: Option<Overridden>,
}

/// The scene key of a case parameter named as on the command line.
fn scene_key(param: &str) -> String {
    match param {
        "riemann" | "limiter" | "viscosity" | "frame" | "integrator" => format!("models.{param}"),
        "kernel-correction" | "wall-consistency" => format!("models.{}", param.replace('-', "_")),
        "snapshots" => "output.snapshots".into(),
        "checkpoint-every" => "output.checkpoint_every".into(),
        "checkpoint-wall" => "output.checkpoint_wall".into(),
        "restart" => "restart".into(),
        "geometry" => "parameters".into(),
        _ => format!("parameters.{}", param.replace('-', "_")),
    }
}

impl Spec {
    /// Reads and checks a scene file.
    pub fn load(path: &Path) -> Result<Spec, SceneError> {
        Spec::load_with(path, &[])
    }

    /// Reads a scene file with the command line's overrides `key=value` applied (`sph run
    /// --set parameters.resolution=10`), and checks it. A bad value in an overridden key is
    /// named with its override; any other error keeps its line in the file.
    pub fn load_with(path: &Path, overrides: &[String]) -> Result<Spec, SceneError> {
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| SceneError::Read {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let text = String::from_utf8(bytes).map_err(|e| SceneError::Read {
            file: file.clone(),
            message: format!("not UTF-8 text ({e})"),
        })?;
        if overrides.is_empty() {
            return Spec::from_text(&text, &file);
        }
        // A document that does not parse is reported as it stands in the file.
        sph_io::input::from_toml::<serde::de::IgnoredAny>(&text).map_err(|error| SceneError::Input {
            file: file.clone(),
            error,
        })?;
        let overridden = sph_io::input::apply_overrides(&text, overrides).map_err(|error| SceneError::Input {
            file: file.clone(),
            error,
        })?;
        Spec::parse(overridden.text.clone(), &file, Some(overridden))
    }

    /// Parses and checks scene `text` (`file` names it in messages).
    pub fn from_text(text: &str, file: &str) -> Result<Spec, SceneError> {
        Spec::parse(text.to_string(), file, None)
    }

    fn parse(text: String, file: &str, overridden: Option<Overridden>) -> Result<Spec, SceneError> {
        let mut spec = Spec {
            case: CaseSpec::TaylorGreen(TaylorGreen::default()),
            models: ModelChoice::default(),
            options: RunOptions::quiet(),
            out: None,
            warnings: Vec::new(),
            file: file.to_string(),
            text,
            overridden,
        };
        let head: Head = sph_io::input::from_toml(&spec.text).map_err(|e| spec.input(e))?;
        spec.case = match head.case {
            CaseName::Poiseuille => CaseSpec::Poiseuille(spec.read::<Poiseuille, 2>()?),
            CaseName::Cylinder => CaseSpec::Cylinder(spec.read::<Cylinder, 2>()?),
            CaseName::Towed => CaseSpec::Towed(spec.read::<Towed, 2>()?),
            CaseName::TaylorGreen => CaseSpec::TaylorGreen(spec.read::<TaylorGreen, 2>()?),
            CaseName::Cavity => CaseSpec::Cavity(spec.read::<Cavity, 2>()?),
            CaseName::Settling => CaseSpec::Settling(spec.read::<Settling, 2>()?),
            CaseName::Oscillating => CaseSpec::Oscillating(spec.read::<Oscillating, 2>()?),
            CaseName::SlotErosion => CaseSpec::SlotErosion(spec.read::<SlotErosion, 2>()?),
            CaseName::HoleErosion => CaseSpec::HoleErosion(spec.read::<HoleErosion, 3>()?),
            CaseName::Beltrami => CaseSpec::Beltrami(spec.read::<Beltrami, 3>()?),
            CaseName::Pipe => CaseSpec::Pipe(spec.read::<Pipe, 3>()?),
            CaseName::Sphere => CaseSpec::Sphere(spec.read::<Sphere, 3>()?),
        };
        spec.validate()?;
        Ok(spec)
    }

    /// An input error found in the scene text, told as the file and the overrides give it.
    fn input(&self, error: InputError) -> SceneError {
        SceneError::Input {
            file: self.file.clone(),
            error: match &self.overridden {
                Some(o) => o.map_error(error),
                None => error,
            },
        }
    }

    /// Reads the whole scene with the parameters of case `C`, and the models and options.
    fn read<C: Case<f64, D, Params = C> + DeserializeOwned + Default, const D: usize>(
        &mut self,
    ) -> Result<C, SceneError> {
        let scene: Scene<C> = sph_io::input::from_toml(&self.text).map_err(|e| self.input(e))?;
        let frame = scene.models.frame.unwrap_or(C::DEFAULT_FRAME);
        if frame != FrameChoice::Eulerian {
            // Only the frames the case accepts: the same refusal as the subcommand's.
            struct Refused;
            impl crate::cases::FrameJob for Refused {
                type Output = ();
                fn with<F: sph_kernel::Frame>(self) -> Result<(), CaseError> {
                    Ok(())
                }
            }
            <C::Frames as FrameSet>::pick(frame, C::FIXED_REASON, Refused).map_err(|e| self.case_error(e))?;
        }
        self.models = scene.models;
        self.out = scene.output.dir.clone();
        self.options = RunOptions {
            snapshots: scene.output.snapshots.map(|k| (k, PathBuf::new())),
            checkpoint: (scene.output.checkpoint == Some(true)).then(PathBuf::new),
            restart: scene.restart.clone(),
            checkpoints: Some(super::cases::resume::Checkpoints {
                dir: PathBuf::new(),
                every: scene.output.checkpoint_every,
                wall: scene.output.checkpoint_wall,
            }),
            ..RunOptions::quiet()
        };
        Ok(scene.parameters)
    }

    /// An input error at dotted `key`, with its line in the scene text.
    fn error(&self, key: &str, message: String) -> SceneError {
        self.input(InputError {
            key: Some(key.to_string()),
            line: key_line(&self.text, key),
            message,
        })
    }

    /// Maps a case error to the scene key it concerns.
    fn case_error(&self, e: CaseError) -> SceneError {
        match e {
            CaseError::Input { name, message } => self.error(&scene_key(name), message),
            CaseError::Unstable(b) => SceneError::Unstable(b),
        }
    }

    /// The checks of the case and of the run options, and the results directory.
    fn validate(&mut self) -> Result<(), SceneError> {
        let (cfl, damping_without_steady) = match &self.case {
            CaseSpec::Poiseuille(c) => (c.cfl, false),
            CaseSpec::Cylinder(c) => (c.cfl, !c.steady),
            CaseSpec::Towed(c) => (c.cylinder.cfl, !c.cylinder.steady),
            CaseSpec::TaylorGreen(c) => (c.cfl, false),
            CaseSpec::Cavity(c) => (c.cfl, false),
            CaseSpec::Settling(c) => (c.cfl, false),
            CaseSpec::Oscillating(c) => (c.cfl, false),
            CaseSpec::SlotErosion(c) => (c.cfl, false),
            CaseSpec::HoleErosion(c) => (c.cfl, false),
            CaseSpec::Beltrami(c) => (c.cfl, false),
            CaseSpec::Pipe(c) => (c.cfl, false),
            CaseSpec::Sphere(c) => (c.cfl, false),
        };
        if let Some(cfl) = cfl {
            let scheme = self.models.integrator.scheme();
            let hi = scheme.max_cfl();
            if cfl > hi {
                return Err(self.error(
                    "parameters.cfl",
                    format!(
                        "{cfl} is above {hi}, the largest accepted with integrator {} (the largest CFL \
                         number at which it was measured stable, rounded up)",
                        scheme.name()
                    ),
                ));
            }
        }
        // The subcommand's `requires = "steady"`, for keys that are there.
        for key in ["parameters.damping_gain", "parameters.damping_width"] {
            if damping_without_steady && sph_io::input::key_span(&self.text, key).is_some() {
                return Err(self.error(key, "applies only with steady = true".into()));
            }
        }
        let r = match &self.case {
            CaseSpec::Poiseuille(c) => c.validate(),
            CaseSpec::Cylinder(c) => c.validate(),
            CaseSpec::Towed(c) => c.cylinder.validate(),
            CaseSpec::TaylorGreen(c) => c.validate(),
            CaseSpec::Cavity(c) => c.validate(),
            CaseSpec::Settling(c) => c.validate(),
            CaseSpec::Oscillating(c) => c.validate(),
            CaseSpec::SlotErosion(c) => c.validate(),
            CaseSpec::HoleErosion(c) => c.validate(),
            CaseSpec::Beltrami(c) => c.validate(),
            CaseSpec::Pipe(c) => c.validate(),
            CaseSpec::Sphere(c) => c.validate(),
        };
        r.and_then(|()| self.options.validate())
            .map_err(|e| self.case_error(e))?;
        if let Some(p) = &self.options.restart {
            if !p.is_file() {
                return Err(self.error("restart", format!("no checkpoint file {}", p.display())));
            }
        }
        // Keys that are there but that these parameters leave unused: a warning each.
        let unused = match &self.case {
            CaseSpec::Cylinder(c) => c.unused(),
            CaseSpec::Towed(c) => c.cylinder.unused(),
            CaseSpec::TaylorGreen(c) => c.unused(),
            CaseSpec::Beltrami(c) => c.unused(),
            _ => Vec::new(),
        };
        for (param, why) in unused {
            let key = scene_key(param);
            if sph_io::input::key_span(&self.text, &key).is_some() {
                if let SceneError::Input { file, error } = self.error(&key, format!("is not used here: {why}")) {
                    self.warnings.push(format!("{file}: {error}"));
                }
            }
        }
        self.out = self.out.take().or_else(|| self.default_out());
        if let Some(dir) = &self.out {
            self.options.snapshots = self.options.snapshots.take().map(|(k, _)| (k, dir.join("snapshots")));
            self.options.checkpoint = self.options.checkpoint.take().map(|_| dir.join("checkpoint.bin"));
            self.options.last_good = Some(dir.join("last-good.ckpt"));
            if let Some(c) = &mut self.options.checkpoints {
                c.dir = dir.join("checkpoints");
            }
        } else {
            self.options.checkpoints = None;
        }
        Ok(())
    }

    /// Goes on from the last complete checkpoint in the results directory (`sph run
    /// --resume`) instead of starting afresh; refused for a case that writes no results.
    pub fn resume(&mut self) -> Result<(), SceneError> {
        match &self.out {
            Some(dir) => {
                self.options.resume = Some(dir.join("checkpoints"));
                self.options.validate().map_err(|e| self.case_error(e))
            }
            None => Err(self.error(
                "case",
                "this case writes no results directory, so it has no checkpoints to resume from".into(),
            )),
        }
    }

    /// The results directory of the case when the scene names none.
    fn default_out(&self) -> Option<PathBuf> {
        match &self.case {
            CaseSpec::Poiseuille(_) => Some("out/poiseuille".into()),
            CaseSpec::Cylinder(c) => Some(format!("out/cylinder-{}-re{}", c.shape.name(), c.re).into()),
            CaseSpec::Towed(c) => Some(format!("out/towed-{}-re{}", c.cylinder.shape.name(), c.cylinder.re).into()),
            CaseSpec::TaylorGreen(c) => Some(format!("out/taylor-green-n{}", c.resolution).into()),
            CaseSpec::Cavity(c) => Some(format!("out/cavity-re{}-n{}", c.re, c.resolution).into()),
            CaseSpec::Settling(c) => Some(format!("out/settling-re{}-n{}", c.re, c.resolution).into()),
            CaseSpec::Oscillating(c) => Some(format!("out/oscillating-re{}-kc{}", c.re, c.kc).into()),
            CaseSpec::SlotErosion(c) => Some(format!("out/slot-erosion-re{}-n{}", c.re, c.resolution).into()),
            CaseSpec::HoleErosion(c) => Some(format!("out/hole-erosion-re{}-n{}", c.re, c.resolution).into()),
            CaseSpec::Beltrami(c) => Some(format!("out/beltrami-n{}", c.resolution).into()),
            CaseSpec::Pipe(c) => Some(format!("out/pipe-re{}-n{}", c.re, c.resolution).into()),
            CaseSpec::Sphere(c) => Some(format!("out/sphere-re{}-n{}", c.re, c.resolution).into()),
        }
    }

    /// Runs the case (`exec` for the pair loops, `progress` for a progress bar).
    pub fn run(&self, exec: Parallelism, progress: bool) -> Result<SceneReport, SceneError> {
        let models = &self.models;
        let options = RunOptions {
            exec,
            progress,
            ..self.options.clone()
        };
        let r = match &self.case {
            CaseSpec::Poiseuille(c) => {
                dispatch::<Poiseuille, 2>(c, models, &options).map(|r| SceneReport::Poiseuille(Box::new(r)))
            }
            CaseSpec::Cylinder(c) => {
                dispatch::<Cylinder, 2>(c, models, &options).map(|r| SceneReport::Cylinder(Box::new(r)))
            }
            CaseSpec::Towed(c) => dispatch::<Towed, 2>(c, models, &options).map(|r| SceneReport::Cylinder(Box::new(r))),
            CaseSpec::TaylorGreen(c) => {
                dispatch::<TaylorGreen, 2>(c, models, &options).map(|r| SceneReport::TaylorGreen(Box::new(r)))
            }
            CaseSpec::Cavity(c) => dispatch::<Cavity, 2>(c, models, &options).map(|r| SceneReport::Cavity(Box::new(r))),
            CaseSpec::Settling(c) => {
                dispatch::<Settling, 2>(c, models, &options).map(|r| SceneReport::Settling(Box::new(r)))
            }
            CaseSpec::Oscillating(c) => {
                dispatch::<Oscillating, 2>(c, models, &options).map(|r| SceneReport::Oscillating(Box::new(r)))
            }
            CaseSpec::SlotErosion(c) => {
                dispatch::<SlotErosion, 2>(c, models, &options).map(|r| SceneReport::SlotErosion(Box::new(r)))
            }
            CaseSpec::HoleErosion(c) => {
                dispatch::<HoleErosion, 3>(c, models, &options).map(|r| SceneReport::SlotErosion(Box::new(r)))
            }
            CaseSpec::Beltrami(c) => {
                dispatch::<Beltrami, 3>(c, models, &options).map(|r| SceneReport::Beltrami(Box::new(r)))
            }
            CaseSpec::Pipe(c) => dispatch::<Pipe, 3>(c, models, &options).map(|r| SceneReport::Pipe(Box::new(r))),
            CaseSpec::Sphere(c) => dispatch::<Sphere, 3>(c, models, &options).map(|r| SceneReport::Sphere(Box::new(r))),
        };
        r.map_err(|e| self.case_error(e))
    }
}
