//! The configuration file (`--config FILE`, TOML): every setting of the paper's pipelines.
//!
//! Every field defaults to the paper's value (Table I, specs (a)–(e) of section 4.1, Table II,
//! Table III, the Table VI noise and disturbance, and the choices of PAPER-NOTES), so an empty file
//! is the paper. The robot and the specs deserialize straight into the libraries' validated types
//! ([`DeltaGeometry`], [`DeltaParameters`], [`LoopSpec`], [`GainBounds`]: serde with `try_from`),
//! so a value they refuse is refused while the file is read, at its line and column (the `toml`
//! crate's span). `delta-pid config --print-default` writes the default file.

use std::path::{Path, PathBuf};

use delta_pid::control::FeedForward;
use delta_pid::dynamics::{DeltaDynamics, DeltaParameters};
use delta_pid::freqspec::LoopSpec;
use delta_pid::kinematics::DeltaGeometry;
use delta_pid::nalgebra::Vector3;
use delta_pid::reproduction::ReproductionPlan;
use delta_pid::simulation::{
    DEFAULT_NOISE_SEED, Scenario, ScenarioKind, SinusoidalDisturbance, TABLE_VI_NOISE_AMPLITUDE,
    Timing,
};
use delta_pid::swarm_opt::{
    AnyAlgorithm, CmaEs, ConstraintHandling, De, Jde, Lshade, NelderMead, Pso, PsoDe,
};
use delta_pid::tuning::{GainBounds, SearchScale, TuningConfig};
use serde::{Deserialize, Serialize};

use crate::limits::{self, Estimate, LimitError, Name};

/// A configuration file that cannot be read or used.
#[derive(Debug, thiserror::Error)]
pub(crate) enum ConfigError {
    /// The file cannot be read.
    #[error("configuration {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What the system reported.
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid TOML, has an unknown field or a wrong type, or a library type refused
    /// a value while it was deserialized.
    #[error("configuration{}: {message}", location(field.as_deref(), *line))]
    Parse {
        /// The field at the error, as `section.key`, where known.
        field: Option<String>,
        /// 1-based line, where known.
        line: Option<usize>,
        /// What `toml` (or the library) reported, on one line.
        message: String,
        /// The `toml` error.
        #[source]
        source: Box<toml::de::Error>,
    },
    /// A value is out of range for the pipelines.
    #[error("configuration{}: {source}", location(Some(field), *line))]
    Value {
        /// The field as `section.key`.
        field: &'static str,
        /// 1-based line, where the field is written.
        line: Option<usize>,
        /// What the library reported.
        #[source]
        source: delta_pid::Error,
    },
    /// A value breaks a rule of the file itself (e.g. a window that ends before it starts).
    #[error("configuration{}: {reason}", location(Some(field), *line))]
    Rule {
        /// The field as `section.key`.
        field: &'static str,
        /// 1-based line, where the field is written.
        line: Option<usize>,
        /// The rule.
        reason: &'static str,
    },
    /// A size in the file, or the work, memory or output it asks for, is past a limit of
    /// [`crate::limits`].
    #[error(
        "configuration{} = {}: {}",
        location(Some(source.name.as_str()), *line),
        source.value,
        source.rule
    )]
    Limit {
        /// 1-based line of the (first) field named, where it is written.
        line: Option<usize>,
        /// The limit.
        #[source]
        source: LimitError,
    },
    /// An array in the file has another length than its field takes (extra elements would be
    /// dropped silently by the TOML reader).
    #[error(
        "configuration{}: has {found} elements, the field takes exactly {expected}",
        location(Some(field), *line)
    )]
    Length {
        /// The field as `section.key`.
        field: String,
        /// 1-based line of the array.
        line: Option<usize>,
        /// Elements the field takes.
        expected: usize,
        /// Elements written.
        found: usize,
    },
    /// The file's robot is physically invalid: its mass matrix M(θ) (eq. 14) is not positive
    /// definite, or not finite, at a pose of Table III (e.g. zero masses and zero motor
    /// inertia). Found from the model alone, before any simulation ([`Config::validate`]).
    #[error(
        "configuration{}: the mass matrix M(theta) of eq. 14 is not positive definite at \
         theta = [{:.4}, {:.4}, {:.4}] rad (t = {time} s of Table III); every link mass and the \
         motor inertia must give the robot inertia",
        location(Some(fields), *line),
        theta[0],
        theta[1],
        theta[2]
    )]
    Model {
        /// The fields the file writes in `[robot.masses]` (else in `[robot.geometry]`), with
        /// their values (or, without the file's text, `robot.masses`).
        fields: String,
        /// 1-based line of the first of them.
        line: Option<usize>,
        /// The pose (rad).
        theta: [f64; 3],
        /// Its time on the trajectory (s).
        time: f64,
    },
    /// The paper's robust PID fails in one of the file's scenarios ([`Config::trial_runs`]):
    /// the robot, simulation or robustness settings make the tracking run fail.
    #[error(
        "configuration{}: the paper's robust PID (eq. 32) fails in the {scenario} scenario with \
         these settings: {source}",
        location(Some(fields), *line)
    )]
    Run {
        /// The fields written in `[robot]`, `[simulation]` and `[robustness]` (or, without the
        /// file's text, the sections that differ from the paper's).
        fields: String,
        /// 1-based line of the first of them.
        line: Option<usize>,
        /// The scenario, `nominal` or `robustness`.
        scenario: &'static str,
        /// What the run reported.
        #[source]
        source: Box<delta_pid::Error>,
    },
}

impl From<LimitError> for ConfigError {
    fn from(source: LimitError) -> Self {
        Self::Limit { line: None, source }
    }
}

pub(crate) fn location(field: Option<&str>, line: Option<usize>) -> String {
    match (field, line) {
        (None, None) => String::new(),
        (None, Some(l)) => format!(" (line {l})"),
        (Some(f), None) => format!(" field {f}"),
        (Some(f), Some(l)) => format!(" field {f} (line {l})"),
    }
}

/// The whole configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub(crate) struct Config {
    /// Geometry and masses (Table I).
    pub(crate) robot: RobotConfig,
    /// Frequency-domain specifications (a)–(e) (section 4.1, PAPER-NOTES points 11–12).
    pub(crate) spec: LoopSpec,
    /// Search bounds of the tuning problem (PAPER-NOTES point 13).
    pub(crate) bounds: GainBounds,
    /// Optimizer settings (Table II).
    pub(crate) optimizer: OptimizerConfig,
    /// Tracking simulation settings (PAPER-NOTES point 17).
    pub(crate) simulation: SimulationConfig,
    /// The robustness scenario of Table VI (PAPER-NOTES point 18).
    pub(crate) robustness: RobustnessConfig,
}

/// Robot geometry and masses; defaults are Table I.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub(crate) struct RobotConfig {
    /// R, r, L1, L2 (m) and the arm angles (rad).
    pub(crate) geometry: DeltaGeometry,
    /// m1, m1j, m2, m3, m4 (kg), Im (kg·m²), g (m/s²) and the lower-leg shares (PAPER-NOTES 7).
    pub(crate) masses: DeltaParameters,
}

impl RobotConfig {
    /// The dynamics model of this robot.
    pub(crate) fn dynamics(&self) -> DeltaDynamics {
        DeltaDynamics::new(self.geometry, self.masses)
    }
}

/// Optimizer settings (Table II) and the size of the seed study.
///
/// Each algorithm's section is swarm-opt's own settings type, deserialized (and validated by
/// swarm-opt's rules) directly: `[optimizer.pso_de]` (population, boundary, constraints, order),
/// `[optimizer.pso_de.swarm]` (chi, c1, c2, velocity_clamp), `[optimizer.pso_de.variation]` (f,
/// cr, strategy), likewise `[optimizer.pso]`, `[optimizer.de]`, and `[optimizer.nelder_mead]`;
/// beyond the paper `[optimizer.jde]` (population, tau1, tau2, f_lower, f_upper, f_initial,
/// cr_initial, boundary, constraints), `[optimizer.lshade]` (population, memory_size, p,
/// archive_rate, max_evaluations, constraints, variant: `"lshade"`, the default, or `"jso"`,
/// which changes the rules only: give jSO's `memory_size = 5`, `archive_rate = 1.0` and `p`
/// too, see swarm-opt's README on eq. 29) and `[optimizer.cmaes]` (population, sigma,
/// restarts, active, eigen_schedule: `"lazy"`, the default, or `"tutorial"`).
/// Boundary handling: `"clamp"`, `"reflect"` or `"resample"`; constraint handling: `"deb"` or
/// `{ resample = { max_retries = 20 } }` (the paper's steps 2, 6, 13); DE strategy:
/// `"rand1-bin"`, `"best1-bin"` or `"current-to-best1-bin"`; PSO-DE order: `"asynchronous"`
/// (the paper's) or `"synchronous"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(crate) struct OptimizerConfig {
    /// The algorithm `tune` uses: `"pso-de"` (default), `"pso"`, `"de"`, `"nelder-mead"`,
    /// `"jde"`, `"lshade"` or `"cmaes"`, with its section below. The study of Fig. 5 runs PSO-DE, PSO and DE.
    pub(crate) algorithm: String,
    /// g_max, generations.
    pub(crate) generations: usize,
    /// Seeds of the success-rate study (Fig. 5): seeds 0..seeds.
    pub(crate) seeds: u64,
    /// Search coordinates: the paper's Kp, Ti, Td (default) or their logarithms over the same box.
    pub(crate) scale: ScaleChoice,
    /// PSO-DE (Table II).
    pub(crate) pso_de: PsoDe,
    /// PSO (Table II).
    pub(crate) pso: Pso,
    /// DE (Table II).
    pub(crate) de: De,
    /// Nelder–Mead.
    pub(crate) nelder_mead: NelderMead,
    /// jDE (Brest et al. 2006).
    pub(crate) jde: Jde,
    /// L-SHADE (Tanabe & Fukunaga 2014).
    pub(crate) lshade: Lshade,
    /// CMA-ES with IPOP restarts.
    pub(crate) cmaes: CmaEs,
}

impl Default for OptimizerConfig {
    fn default() -> Self {
        let t = TuningConfig::paper();
        Self {
            algorithm: t.optimizer().key().into(),
            generations: t.generation_budget(),
            seeds: ReproductionPlan::paper().seeds(),
            scale: ScaleChoice::Linear,
            pso_de: PsoDe::TABLE_II,
            pso: Pso::TABLE_II,
            de: De::TABLE_II,
            nelder_mead: NelderMead::DEFAULT,
            jde: Jde::default(),
            lshade: Lshade::default(),
            cmaes: CmaEs::default(),
        }
    }
}

impl OptimizerConfig {
    /// The algorithm named by [`OptimizerConfig::algorithm`], with its section's settings.
    pub(crate) fn chosen(&self) -> Result<AnyAlgorithm, ConfigError> {
        let named: AnyAlgorithm =
            self.algorithm
                .parse()
                .map_err(value::<delta_pid::swarm_opt::Error>("optimizer.algorithm"))?;
        Ok(self.settings_of(named))
    }

    /// This file's settings for the kind of algorithm `named` is; an algorithm without a section
    /// of its own (jDE, L-SHADE, CMA-ES) runs with its own defaults, never as another algorithm.
    pub(crate) fn settings_of(&self, named: AnyAlgorithm) -> AnyAlgorithm {
        match named {
            AnyAlgorithm::Pso(_) => self.pso.into(),
            AnyAlgorithm::De(_) => self.de.into(),
            AnyAlgorithm::PsoDe(_) => self.pso_de.into(),
            AnyAlgorithm::NelderMead(_) => self.nelder_mead.into(),
            AnyAlgorithm::Jde(_) => self.jde.into(),
            AnyAlgorithm::Lshade(_) => self.lshade.into(),
            AnyAlgorithm::CmaEs(_) => self.cmaes.into(),
            other => other,
        }
    }

    /// The algorithms of the Fig. 5 study with this file's settings: PSO-DE, PSO and DE (the
    /// order of [`AnyAlgorithm::PAPER`]).
    pub(crate) fn study_algorithms(&self) -> [AnyAlgorithm; 3] {
        [self.pso_de.into(), self.pso.into(), self.de.into()]
    }
}

/// `optimizer.constraints` / `tune --constraints`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub(crate) enum ConstraintChoice {
    /// Deb's feasibility rules.
    #[default]
    Deb,
    /// The paper's resample-until-feasible (steps 2, 6, 13).
    Resample,
}

impl ConstraintChoice {
    /// The optimizer's rule.
    pub(crate) fn handling(self) -> ConstraintHandling {
        match self {
            Self::Deb => ConstraintHandling::Deb,
            Self::Resample => ConstraintHandling::resample(),
        }
    }
}

/// `optimizer.scale` / `tune --scale`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub(crate) enum ScaleChoice {
    /// The paper's Kp, Ti, Td.
    #[default]
    Linear,
    /// ln Kp, ln Ti, ln Td over the same box (not the paper's method).
    Log,
}

impl ScaleChoice {
    /// The tuning problem's scale.
    pub(crate) fn scale(self) -> SearchScale {
        match self {
            Self::Linear => SearchScale::Linear,
            Self::Log => SearchScale::Logarithmic,
        }
    }

    /// The name in the file and on the command line.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::Log => "log",
        }
    }
}

/// Tracking simulation settings (PAPER-NOTES points 10 and 17).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(crate) struct SimulationConfig {
    /// Controller rate (Hz).
    pub(crate) control_rate_hz: f64,
    /// RK4 integration step of the plant (s).
    pub(crate) integration_step_s: f64,
    /// Add the feed-forward θ̈d of eq. 21 (off for the paper's tables, PAPER-NOTES point 10).
    pub(crate) feedforward: bool,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        Self {
            control_rate_hz: 1000.0,
            integration_step_s: 1e-3,
            feedforward: false,
        }
    }
}

/// The robustness scenario of Table VI (PAPER-NOTES point 18).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(crate) struct RobustnessConfig {
    /// Half-width of the uniform measurement noise on each angle (degrees).
    pub(crate) noise_deg: f64,
    /// Seed of the measurement noise.
    pub(crate) seed: u64,
    /// Amplitude of the disturbance torques (N·m).
    pub(crate) disturbance_amplitude_nm: f64,
    /// Angular frequencies of the disturbance on joints 1, 2, 3 (rad/s).
    pub(crate) disturbance_frequencies_rad_s: [f64; 3],
    /// Start of the disturbance window (s).
    pub(crate) disturbance_start_s: f64,
    /// End of the disturbance window (s).
    pub(crate) disturbance_end_s: f64,
    /// Multiplier of every plant mass (1 = nominal; the controller keeps the nominal model).
    pub(crate) plant_mass_scale: f64,
    /// Runs per controller of `reproduce`'s Monte-Carlo section "Robustness beyond the paper"
    /// (not in the paper; 1000 by default, `reproduce --mc-runs N` overrides).
    pub(crate) monte_carlo_runs: u64,
}

impl Default for RobustnessConfig {
    fn default() -> Self {
        Self {
            noise_deg: TABLE_VI_NOISE_AMPLITUDE.to_degrees(),
            seed: DEFAULT_NOISE_SEED,
            disturbance_amplitude_nm: 0.5,
            disturbance_frequencies_rad_s: [10.0, 15.0, 20.0],
            disturbance_start_s: 4.0,
            disturbance_end_s: 8.0,
            plant_mass_scale: 1.0,
            monte_carlo_runs: delta_pid::reproduction::DEFAULT_MONTE_CARLO_RUNS,
        }
    }
}

impl Config {
    /// Parses a TOML document; absent fields take the paper's values; then validates.
    pub(crate) fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let config: Self = toml::from_str(text).map_err(|source| {
            let span = source.span();
            let doc = toml_edit::ImDocument::parse(text).ok();
            let mut field = match (&doc, &span) {
                (Some(doc), Some(s)) => field_at(doc.as_table(), s.start, ""),
                _ => None,
            };
            let mut offset = span.map(|s| s.start);
            // A whole table refused by its type's validation (`try_from`): the library's message
            // names the parameter; point at its key when the table has one of that name.
            if let (Some(doc), Some(path)) = (&doc, &field)
                && let Some((key, at)) = key_named_in(doc.as_table(), path, source.message())
            {
                field = Some(format!("{path}.{key}"));
                offset = Some(at);
            }
            ConfigError::Parse {
                field,
                line: offset.map(|o| line_of_offset(text, o)),
                // One line: toml's messages may span several.
                message: source
                    .message()
                    .split_whitespace()
                    .collect::<Vec<_>>()
                    .join(" "),
                source: Box::new(source),
            }
        })?;
        let doc = toml_edit::ImDocument::parse(text).ok();
        let line_of = |field: &str| {
            let doc = doc.as_ref()?;
            let offset = offset_of_field(doc.as_table(), field)?;
            Some(line_of_offset(text, offset))
        };
        // Arrays of exact length: the reader drops extra elements (even of another type).
        if let (Some(doc), Ok(toml::Value::Table(typed))) = (&doc, toml::Value::try_from(&config))
            && let Some((field, offset, expected, found)) =
                array_length_mismatch(doc.as_table(), &typed, "")
        {
            return Err(ConfigError::Length {
                field,
                line: Some(line_of_offset(text, offset)),
                expected,
                found,
            });
        }
        config.validate().map_err(|e| match e {
            ConfigError::Value { field, source, .. } => ConfigError::Value {
                field,
                line: line_of(field),
                source,
            },
            ConfigError::Rule { field, reason, .. } => ConfigError::Rule {
                field,
                // A rule between two fields: the line of the other one if only it is written.
                line: line_of(field).or_else(|| related_field(field).and_then(line_of)),
                reason,
            },
            ConfigError::Model {
                fields,
                line,
                theta,
                time,
            } => {
                // The masses written; a robot refused for its geometry alone: its fields.
                let mut written = written_values(text, "robot.masses");
                if written.is_empty() {
                    written = written_values(text, "robot.geometry");
                }
                let (fields, line) = as_written(text, &written, fields, line);
                ConfigError::Model {
                    fields,
                    line,
                    theta,
                    time,
                }
            }
            ConfigError::Limit { source, .. } => ConfigError::Limit {
                // A total names its drivers `a x b`: the line of the first written in the file.
                line: source.name.as_str().split(" x ").find_map(line_of),
                source,
            },
            other => other,
        })?;
        Ok(config)
    }

    /// `--config FILE` of every command (and `config --check FILE`), or the paper's defaults
    /// without one: the file read (a regular file of at most [`limits::MAX_CONFIG_BYTES`],
    /// never a FIFO, device or folder, which could block or never end), parsed and validated
    /// ([`Config::from_toml_str`]), then [`Config::trial_runs`]. So every command refuses,
    /// before any work and with exit 2, everything `config --check` refuses (issue #14); a
    /// failed trial run names the fields the file writes in `[robot]`, `[simulation]` and
    /// `[robustness]`, with the line of the first.
    pub(crate) fn load(path: Option<&Path>) -> Result<Self, ConfigError> {
        let Some(path) = path else {
            return Ok(Self::default());
        };
        let text = read_capped(path).map_err(|source| ConfigError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let config = Self::from_toml_str(&text)?;
        config.trial_runs().map_err(|e| match e {
            ConfigError::Run {
                fields,
                line,
                scenario,
                source,
            } => {
                let written = written_fields(&text, &["robot", "simulation", "robustness"]);
                let (fields, line) = as_written(&text, &written, fields, line);
                ConfigError::Run {
                    fields,
                    line,
                    scenario,
                    source,
                }
            }
            other => other,
        })?;
        Ok(config)
    }

    /// The default configuration as a commented TOML document.
    pub(crate) fn default_toml() -> String {
        let body = toml::to_string_pretty(&Self::default())
            .unwrap_or_else(|e| format!("# could not serialise the default configuration: {e}\n"));
        format!(
            "# delta-pid configuration. Every field defaults to the paper's value (Pak, Kong & Ri,\n\
             # Robotica 41, 2023): Table I, specs (a)-(e), Table II, Table VI, and PAPER-NOTES.\n\
             # SI units; angles in degrees only where the field name says so.\n\n{body}"
        )
    }

    /// Checks the values the file's own types do not check.
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        let o = &self.optimizer;
        if o.seeds == 0 {
            return Err(rule("optimizer.seeds", "must be at least 1"));
        }
        limits::count(
            Name::field("optimizer.seeds"),
            o.seeds,
            1,
            limits::MAX_SEEDS,
        )?;
        limits::count(
            Name::field("robustness.monte_carlo_runs"),
            self.robustness.monte_carlo_runs,
            0,
            limits::MAX_MC_RUNS,
        )?;
        let tuning = self.tuning()?;
        for (field, np) in [
            ("optimizer.pso_de.population", o.pso_de.population()),
            ("optimizer.pso.population", o.pso.population()),
            ("optimizer.de.population", o.de.population()),
        ] {
            limits::count(Name::field(field), np as u64, 1, limits::MAX_POPULATION)?;
        }
        // Every cost evaluation sweeps the spec's frequency grid.
        let grid = self.spec.grid();
        limits::grid_points(
            Name::field("spec.grid"),
            grid.omega_min(),
            grid.omega_max(),
            grid.points_per_decade(),
        )?;
        // The paper's controllers are analysed under the file's spec by every reproduction.
        let spec_field = if grid == LoopSpec::paper().grid() {
            "spec"
        } else {
            "spec.grid"
        };
        for gains in [
            delta_pid::controllers::ROBUST_PID_EQ32,
            delta_pid::tuning::BEST_KNOWN,
        ] {
            delta_pid::tuning::analyse(&gains, &self.spec).map_err(value(spec_field))?;
        }
        let sim = &self.simulation;
        positive("simulation.control_rate_hz", sim.control_rate_hz)?;
        positive("simulation.integration_step_s", sim.integration_step_s)?;
        if sim.integration_step_s > 1.0 / sim.control_rate_hz * (1.0 + 1e-12) {
            return Err(rule(
                "simulation.integration_step_s",
                "must not exceed the control period 1/simulation.control_rate_hz",
            ));
        }
        let r = &self.robustness;
        non_negative("robustness.noise_deg", r.noise_deg)?;
        non_negative(
            "robustness.disturbance_amplitude_nm",
            r.disturbance_amplitude_nm,
        )?;
        for w in r.disturbance_frequencies_rad_s {
            if !w.is_finite() {
                return Err(rule(
                    "robustness.disturbance_frequencies_rad_s",
                    "must be finite",
                ));
            }
        }
        non_negative("robustness.disturbance_start_s", r.disturbance_start_s)?;
        if r.disturbance_end_s < r.disturbance_start_s || r.disturbance_end_s.is_nan() {
            return Err(rule(
                "robustness.disturbance_end_s",
                "must not precede robustness.disturbance_start_s",
            ));
        }
        if !r.disturbance_end_s.is_finite() {
            return Err(rule("robustness.disturbance_end_s", "must be finite"));
        }
        positive("robustness.plant_mass_scale", r.plant_mass_scale)?;
        // Streamed: validating never samples the reference at the file's rate.
        self.streamed_scenario(ScenarioKind::Robustness)?;
        self.check_model()?;
        // The work of `tune` and of `reproduce` with this file.
        self.tune_estimate(tuning.optimizer(), None, None)?
            .check()?;
        self.reproduce_estimate(None)?.check()?;
        Ok(())
    }

    /// The robot's model, checked without simulating: the mass matrix M(θ) of eq. 14 (with zero
    /// velocity) is finite and positive definite (a Cholesky factor exists) at 13 poses evenly
    /// spread over the Table III trajectory. Zero link masses with zero motor inertia make it
    /// singular: every run would fail at its first step.
    ///
    /// # Errors
    /// [`ConfigError::Model`] at the first pose that fails.
    fn check_model(&self) -> Result<(), ConfigError> {
        if self.robot == RobotConfig::default() {
            return Ok(());
        }
        let scenario = Scenario::nominal()
            .with_geometry(self.robot.geometry)
            .map_err(value("robot.geometry"))?;
        let trajectory = scenario.trajectory();
        let (path, _) = trajectory.clone().into_parts();
        let duration = path.duration();
        let dynamics = self.robot.dynamics();
        for k in 0..=12 {
            let time = duration * f64::from(k) / 12.0;
            let Ok(sample) = trajectory.sample(time) else {
                continue;
            };
            let theta = sample.theta;
            let positive_definite = dynamics
                .mass_and_bias(&theta, &Vector3::zeros())
                .is_ok_and(|m| m.mass.iter().all(|x| x.is_finite()) && m.mass.cholesky().is_some());
            if !positive_definite {
                return Err(ConfigError::Model {
                    fields: "robot.masses".into(),
                    line: None,
                    theta: theta.into(),
                    time,
                });
            }
        }
        Ok(())
    }

    /// The runs a reproduction makes first, tried before any other work: the paper's robust PID
    /// (eq. 32) on this file's nominal and robustness scenarios (Tables IV and VI). A run that
    /// fails (a mass matrix that is not positive definite at the start, e.g. zero masses;
    /// divergence under the file's disturbance or gravity; a singular pose) fails because of the
    /// file: [`Config::load`] calls this for `config --check` and every command that takes
    /// `--config`, so the check refuses what any command would. The runs are streamed (no
    /// memory per tick) and cost two tracking runs at the file's rate (about 0.17 s of CPU in a
    /// debug build at 1 kHz, see the crate README).
    ///
    /// With the paper's robot, simulation and robustness sections these are the paper's runs
    /// (Tables IV and VI, tested in `delta-pid`), which are not repeated.
    ///
    /// # Errors
    /// [`ConfigError::Run`] naming the scenario and what the run reported.
    pub(crate) fn trial_runs(&self) -> Result<(), ConfigError> {
        if self.is_paper_robot() {
            return Ok(());
        }
        let gains = delta_pid::simulation::Controller::RobustPid.gains();
        for kind in [ScenarioKind::Nominal, ScenarioKind::Robustness] {
            // Streamed: no memory per tick, whatever the file's rate.
            let scenario = self.streamed_scenario(kind)?;
            delta_pid::control::DiscretePid::new(gains, scenario.timing().control_period())
                .map_err(delta_pid::Error::from)
                .and_then(|pid| {
                    scenario
                        .run_with_streaming(delta_pid::control::JointPids::uniform(pid), &mut ())
                })
                .map_err(|source| ConfigError::Run {
                    fields: self.changed_sections(),
                    line: None,
                    scenario: kind.name(),
                    source: Box::new(source),
                })?;
        }
        Ok(())
    }

    /// The sections of the tracking runs that differ from the paper's (for a message).
    fn changed_sections(&self) -> String {
        let paper = Self::default();
        let mut names = Vec::new();
        if self.robot.geometry != paper.robot.geometry {
            names.push("robot.geometry");
        }
        if self.robot.masses != paper.robot.masses {
            names.push("robot.masses");
        }
        if self.simulation != paper.simulation {
            names.push("simulation");
        }
        if self.robustness != paper.robustness {
            names.push("robustness");
        }
        names.join(", ")
    }

    /// The section of the file that holds the settings of `algorithm`'s kind.
    fn section_of(algorithm: &AnyAlgorithm) -> &'static str {
        match algorithm {
            AnyAlgorithm::Pso(_) => "optimizer.pso.population",
            AnyAlgorithm::De(_) => "optimizer.de.population",
            AnyAlgorithm::PsoDe(_) => "optimizer.pso_de.population",
            _ => "optimizer.algorithm",
        }
    }

    /// The work of one `tune` run of `algorithm` with this file's generations; `population` and
    /// `generations` are the flags' overrides (named as flags).
    ///
    /// # Errors
    /// [`LimitError`] if a size is past its cap (the total is for the caller to check).
    pub(crate) fn tune_estimate(
        &self,
        algorithm: AnyAlgorithm,
        population: Option<usize>,
        generations: Option<usize>,
    ) -> Result<Estimate, LimitError> {
        let np_name = Name::either(
            population.is_some(),
            "--population",
            Self::section_of(&algorithm),
        );
        let g_name = Name::either(
            generations.is_some(),
            "--generations",
            "optimizer.generations",
        );
        let np = match population {
            Some(p) => Some(p as u64),
            None => algorithm.population().map(|p| p as u64),
        };
        if let Some(np) = np {
            limits::count(np_name.clone(), np, 1, limits::MAX_POPULATION)?;
        }
        let g = generations.unwrap_or(self.optimizer.generations) as u64;
        limits::count(g_name.clone(), g, 1, limits::MAX_GENERATIONS)?;
        let grid = self.spec.grid();
        let points = limits::grid_points(
            Name::field("spec.grid"),
            grid.omega_min(),
            grid.omega_max(),
            grid.points_per_decade(),
        )?;
        // An evaluation's cost grows with the grid (the paper's: 400 points).
        let mut e = Estimate::tuning(np, g);
        e.evaluations *= (points as f64 / limits::PAPER_GRID_POINTS).max(1.0);
        Ok(e.driven_by([np_name, g_name]))
    }

    /// The tracking runs of a tuning for tracking (`tune --objective tracking`, the
    /// tracking-tuned PID of `pareto` and `reproduce`): `population × (generations + 1)`
    /// evaluations of [`Config::tune_estimate`], each `runs_per_evaluation` runs (restarts ×
    /// scenarios) of this file's `[simulation]`; `extra` names the flags that multiply them.
    ///
    /// # Errors
    /// [`LimitError`] if a size is past its cap (the total is for the caller to check).
    pub(crate) fn tracking_tune_estimate(
        &self,
        algorithm: AnyAlgorithm,
        (population, generations): (Option<usize>, Option<usize>),
        runs_per_evaluation: f64,
        extra: impl IntoIterator<Item = Name> + Clone,
    ) -> Result<Estimate, LimitError> {
        let flat = self.tune_estimate(algorithm, population, generations)?;
        let np = population
            .or(algorithm.population())
            .map_or(4.0, |p| p as f64);
        let g = generations.unwrap_or(self.optimizer.generations) as f64;
        let (ticks, substeps) = self.tracking_size()?;
        let mut runs = Estimate::study_runs(np * (g + 1.0) * runs_per_evaluation, ticks, substeps);
        runs.tuning_by = flat.tuning_by;
        Ok(runs.driven_by(extra))
    }

    /// The work, memory and output of `reproduce`'s paper sections with this file, `seeds`
    /// overriding `optimizer.seeds` (`--seeds`): the study (three algorithms × seeds runs), six
    /// tracking runs with their series, their CSV and SVG files. `config --check` checks it; the
    /// sections beyond the paper depend on `reproduce`'s flags too and are
    /// [`Config::reproduce_sections_estimate`].
    ///
    /// # Errors
    /// [`LimitError`] if a size is past its cap (the total is for the caller to check).
    pub(crate) fn reproduce_estimate(&self, seeds: Option<u64>) -> Result<Estimate, LimitError> {
        let o = &self.optimizer;
        let seeds_name = Name::either(seeds.is_some(), "--seeds", "optimizer.seeds");
        let n = limits::count(
            seeds_name.clone(),
            seeds.unwrap_or(o.seeds),
            1,
            limits::MAX_SEEDS,
        )?;
        let mut total = Estimate::default();
        for algorithm in o.study_algorithms() {
            total = total.plus(self.tune_estimate(algorithm, None, None)?.times(n as f64));
        }
        let total = total.driven_by([seeds_name]);
        let (ticks, substeps) = self.tracking_size()?;
        let runs = 6.0;
        let figures = 6.0;
        let tracking = Estimate::tracking(ticks, substeps, true)
            .times(runs)
            .writes(ticks as f64 * (runs * limits::CSV_BYTES_PER_TICK))
            .writes(ticks as f64 * figures * limits::SVG_BYTES_PER_TICK)
            .driven_by([
                Name::field("simulation.control_rate_hz"),
                Name::field("simulation.integration_step_s"),
            ]);
        let mut total = total.plus(tracking);
        // One figure's SVG text is held while it is written.
        total.memory_bytes += ticks as f64 * limits::SVG_BYTES_PER_TICK;
        Ok(total)
    }

    /// The work of `reproduce`'s sections beyond the paper with this file, `mc_runs`
    /// overriding `robustness.monte_carlo_runs` (`--mc-runs`): the section "tuning for
    /// tracking" (the tracking-tuned PID, best of 4 runs, and NSGA-II's 100 × 101 runs); with
    /// `beyond_pid` the FOPID and the ADRC tuned for tracking the same way; the Monte-Carlo
    /// section (3 controllers, 7 with `beyond_pid`). `reproduce` checks it with
    /// [`Config::reproduce_estimate`] before any work.
    ///
    /// # Errors
    /// [`LimitError`] if a size is past its cap (the total is for the caller to check).
    pub(crate) fn reproduce_sections_estimate(
        &self,
        mc_runs: Option<u64>,
        beyond_pid: bool,
    ) -> Result<Estimate, LimitError> {
        let o = &self.optimizer;
        let (ticks, substeps) = self.tracking_size()?;
        let mut total = Estimate::default();
        // Tuning for tracking: the PID (and with --beyond-pid the FOPID and the ADRC), each the
        // best of 4 runs; the Pareto front of NSGA-II (100 individuals, 100 generations).
        let tuned = if beyond_pid { 3.0 } else { 1.0 };
        let restarts = crate::commands::tune::DEFAULT_RESTARTS as f64;
        let driven = [
            Name::field("simulation.control_rate_hz"),
            Name::field("simulation.integration_step_s"),
        ];
        total = total.plus(
            self.tracking_tune_estimate(
                o.chosen().map_err(|_| LimitError {
                    name: Name::field("optimizer.algorithm"),
                    value: o.algorithm.clone(),
                    rule: "is not an algorithm".into(),
                })?,
                (None, None),
                restarts,
                driven.clone(),
            )?
            .times(tuned),
        );
        total = total.plus(Estimate::study_runs(100.0 * 101.0, ticks, substeps).driven_by(driven));
        // The Monte-Carlo section, on the paper's timing.
        let mc_name = Name::either(
            mc_runs.is_some(),
            "--mc-runs",
            "robustness.monte_carlo_runs",
        );
        let mc = limits::count(
            mc_name.clone(),
            mc_runs.unwrap_or(self.robustness.monte_carlo_runs),
            0,
            limits::MAX_MC_RUNS,
        )?;
        let controllers = if beyond_pid { 7.0 } else { 3.0 };
        total = total
            .plus(Estimate::study_runs(mc as f64 * controllers, 12_001, 1).driven_by([mc_name]));
        Ok(total)
    }

    /// Controller ticks over the trajectory and RK4 substeps of this file's `[simulation]`,
    /// checked against their caps.
    ///
    /// # Errors
    /// [`LimitError`] naming `simulation.control_rate_hz` or `simulation.integration_step_s`.
    pub(crate) fn tracking_size(&self) -> Result<(u64, u32), LimitError> {
        let sim = &self.simulation;
        let scenario = Scenario::nominal();
        let ticks = limits::ticks(
            Name::field("simulation.control_rate_hz"),
            sim.control_rate_hz,
            scenario.trajectory(),
        )?;
        let substeps = limits::substeps_of_step(
            Name::field("simulation.integration_step_s"),
            sim.control_rate_hz,
            sim.integration_step_s,
        )?;
        Ok((ticks, substeps))
    }

    /// The tuning configuration: spec, bounds, population, generations, algorithm parameters,
    /// constraint handling and search scale of this file.
    pub(crate) fn tuning(&self) -> Result<TuningConfig, ConfigError> {
        let o = &self.optimizer;
        if o.generations == 0 {
            return Err(rule("optimizer.generations", "must be at least 1"));
        }
        Ok(TuningConfig::paper()
            .algorithm(o.chosen()?)
            .generations(o.generations)
            .bounds(self.bounds)
            .spec(self.spec)
            .scale(o.scale.scale()))
    }

    /// The tracking scenario of the given kind with this file's robot, timing, feed-forward
    /// and (for the robustness and mass-mismatch kinds) noise, disturbance and plant masses.
    ///
    /// [`ScenarioKind::Nominal`] ignores the robustness section. [`ScenarioKind::Robustness`]
    /// uses its noise and disturbance with the nominal plant masses unless
    /// `robustness.plant_mass_scale` differs from 1, in which case the scenario is labelled a
    /// mass-mismatch study (PAPER-NOTES point 18).
    pub(crate) fn scenario(&self, kind: ScenarioKind) -> Result<Scenario, ConfigError> {
        self.scenario_with(kind, false)
    }

    /// [`Config::scenario`] for a **streamed** run (`run_*_streaming`): the file's timing without
    /// the reference sampled at its rate, so that the run's memory does not grow with
    /// `simulation.control_rate_hz` (issue #14, item 2). A held run of it samples the
    /// reference for itself.
    pub(crate) fn streamed_scenario(&self, kind: ScenarioKind) -> Result<Scenario, ConfigError> {
        self.scenario_with(kind, true)
    }

    /// [`Config::scenario`], with the timing streamed or held.
    fn scenario_with(&self, kind: ScenarioKind, streamed: bool) -> Result<Scenario, ConfigError> {
        let nominal = self.robot.masses;
        let r = &self.robustness;
        let sim = &self.simulation;
        // Checked before the reference is sampled at the rate (it holds one point per tick).
        let (_, substeps) = self.tracking_size()?;
        let timing = Timing::new(sim.control_rate_hz, substeps)
            .map_err(value("simulation.control_rate_hz"))?;
        let mismatch = (r.plant_mass_scale - 1.0).abs() > 0.0;
        let base = match kind {
            ScenarioKind::Nominal => Scenario::nominal(),
            ScenarioKind::MassMismatch => Scenario::mass_mismatch(nominal),
            _ if mismatch => Scenario::mass_mismatch(nominal),
            _ => Scenario::robustness(),
        };
        let base = base
            .with_geometry(self.robot.geometry)
            .map_err(value("robot.geometry"))?;
        let timed = if streamed {
            base.with_streamed_timing(timing)
        } else {
            base.with_timing(timing)
        };
        let mut scenario = timed
            .map_err(value("simulation.control_rate_hz"))?
            .with_model_parameters(nominal)
            .with_plant_parameters(nominal)
            .with_feed_forward(if sim.feedforward {
                FeedForward::DesiredAcceleration
            } else {
                FeedForward::None
            });
        if kind != ScenarioKind::Nominal {
            let disturbance = SinusoidalDisturbance::new(
                Vector3::repeat(r.disturbance_amplitude_nm),
                Vector3::from(r.disturbance_frequencies_rad_s),
                r.disturbance_start_s,
                r.disturbance_end_s,
            )
            .map_err(value("robustness.disturbance_amplitude_nm"))?;
            scenario = scenario
                .with_noise_amplitude(r.noise_deg.to_radians())
                .map_err(value("robustness.noise_deg"))?
                .with_seed(r.seed)
                .with_disturbance(Some(disturbance))
                .with_plant_parameters(scale_masses(&nominal, r.plant_mass_scale)?);
        }
        Ok(scenario)
    }

    /// The paper's tables are for its own robot; with another robot, simulation or robustness
    /// scenario in the file, comparing to them is meaningless and the comparison is left out.
    pub(crate) fn is_paper_robot(&self) -> bool {
        self.robot == RobotConfig::default()
            && self.simulation == SimulationConfig::default()
            && self.robustness == RobustnessConfig::default()
    }

    /// The reproduction this file describes, with `seeds` overriding `optimizer.seeds`.
    pub(crate) fn plan(&self, seeds: Option<u64>) -> Result<ReproductionPlan, ConfigError> {
        Ok(ReproductionPlan::paper()
            .with_tuning(self.tuning()?)
            .with_algorithms(self.optimizer.study_algorithms())
            .with_scenarios(
                self.scenario(ScenarioKind::Nominal)?,
                self.scenario(ScenarioKind::Robustness)?,
            )
            .with_seeds(seeds.unwrap_or(self.optimizer.seeds))
            .map_err(value("optimizer.seeds"))?
            .compare_with_paper(self.is_paper_robot()))
    }
}

/// Every mass of `p` (m1, m1j, m2, m3, m4) times `scale`; inertia Im and g unchanged.
fn scale_masses(p: &DeltaParameters, scale: f64) -> Result<DeltaParameters, ConfigError> {
    p.with_upper_arm_mass(p.upper_arm_mass() * scale)
        .and_then(|p| p.with_elbow_mass(p.elbow_mass() * scale))
        .and_then(|p| p.with_lower_arm_mass(p.lower_arm_mass() * scale))
        .and_then(|p| p.with_platform_mass(p.platform_mass() * scale))
        .and_then(|p| p.with_load_mass(p.load_mass() * scale))
        .map_err(value("robustness.plant_mass_scale"))
}

fn rule(field: &'static str, reason: &'static str) -> ConfigError {
    ConfigError::Rule {
        field,
        line: None,
        reason,
    }
}

fn value<E: Into<delta_pid::Error>>(field: &'static str) -> impl FnOnce(E) -> ConfigError {
    move |e| ConfigError::Value {
        field,
        line: None,
        source: e.into(),
    }
}

fn positive(field: &'static str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(rule(field, "must be finite and positive"))
    }
}

fn non_negative(field: &'static str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(rule(field, "must be finite and non-negative"))
    }
}

/// The other field of a rule between two fields.
fn related_field(field: &str) -> Option<&'static str> {
    match field {
        "simulation.integration_step_s" => Some("simulation.control_rate_hz"),
        "robustness.disturbance_end_s" => Some("robustness.disturbance_start_s"),
        _ => None,
    }
}

/// The text of the file at `path`: a regular file of at most [`limits::MAX_CONFIG_BYTES`].
pub(crate) fn read_capped(path: &Path) -> std::io::Result<String> {
    use std::io::Read as _;
    let too_big = |len: u64| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "is {len} bytes or more, past the limit of {} bytes of a configuration file",
                limits::MAX_CONFIG_BYTES
            ),
        )
    };
    let not_regular = || {
        std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "is not a regular file (a folder, FIFO or device); give a TOML file",
        )
    };
    // Before opening: opening a FIFO blocks until a writer comes.
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(not_regular());
    }
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(not_regular());
    }
    if meta.len() > limits::MAX_CONFIG_BYTES {
        return Err(too_big(meta.len()));
    }
    let mut bytes = Vec::new();
    file.take(limits::MAX_CONFIG_BYTES + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limits::MAX_CONFIG_BYTES {
        return Err(too_big(bytes.len() as u64));
    }
    String::from_utf8(bytes).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("is not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )
    })
}

/// The first array of the document whose length differs from the same field's in `typed` (the
/// configuration as read, serialised again): its dotted path, offset, expected and found lengths.
fn array_length_mismatch(
    table: &dyn toml_edit::TableLike,
    typed: &toml::Table,
    prefix: &str,
) -> Option<(String, usize, usize, usize)> {
    for (key, item) in table.iter() {
        let path = if prefix.is_empty() {
            key.to_string()
        } else {
            format!("{prefix}.{key}")
        };
        let Some(value) = typed.get(key) else {
            continue;
        };
        if let (Some(inner), Some(inner_typed)) = (item.as_table_like(), value.as_table()) {
            if let Some(found) = array_length_mismatch(inner, inner_typed, &path) {
                return Some(found);
            }
            continue;
        }
        if let (Some(written), Some(read)) = (item.as_array(), value.as_array())
            && written.len() != read.len()
        {
            let at = item.span().map_or(0, |s| s.start);
            return Some((path, at, read.len(), written.len()));
        }
    }
    None
}

/// The leaf fields written under `sections` of the document `text` (dotted paths, in the
/// order written) with their byte offsets.
fn written_fields(text: &str, sections: &[&str]) -> Vec<(String, usize)> {
    fn leaves(table: &dyn toml_edit::TableLike, prefix: &str, out: &mut Vec<(String, usize)>) {
        for (key, item) in table.iter() {
            let path = format!("{prefix}.{key}");
            match item.as_table_like() {
                Some(inner) => leaves(inner, &path, out),
                None => out.push((path, item.span().map_or(0, |s| s.start))),
            }
        }
    }
    let mut out = Vec::new();
    if let Ok(doc) = toml_edit::ImDocument::parse(text) {
        for section in sections {
            if let Some(table) = doc.as_table().get(section).and_then(|i| i.as_table_like()) {
                leaves(table, section, &mut out);
            }
        }
    }
    out.sort_by_key(|(_, at)| *at);
    out
}

/// The leaf fields written under the dotted `section` of the document `text`, each as
/// `field = value` (as written), with its byte offset, in the order written.
fn written_values(text: &str, section: &str) -> Vec<(String, usize)> {
    let Ok(doc) = toml_edit::ImDocument::parse(text) else {
        return Vec::new();
    };
    let mut table: &dyn toml_edit::TableLike = doc.as_table();
    for part in section.split('.') {
        match table.get(part).and_then(|i| i.as_table_like()) {
            Some(inner) => table = inner,
            None => return Vec::new(),
        }
    }
    let mut out: Vec<(String, usize)> = table
        .iter()
        .filter_map(|(key, item)| {
            let v = item.as_value()?;
            let at = item.span().map_or(0, |s| s.start);
            let shown = text
                .get(v.span()?)
                .map_or_else(|| v.to_string(), str::to_owned);
            Some((format!("{section}.{key} = {}", shown.trim()), at))
        })
        .collect();
    out.sort_by_key(|(_, at)| *at);
    out
}

/// The fields of an error as the file writes them (`written`: field and byte offset), with the
/// line of the first; the library's own `fields` and `line` when the file writes none.
fn as_written(
    text: &str,
    written: &[(String, usize)],
    fields: String,
    line: Option<usize>,
) -> (String, Option<usize>) {
    match written.first() {
        None => (fields, line),
        Some((_, at)) => (
            written
                .iter()
                .map(|(f, _)| f.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            Some(line_of_offset(text, *at)),
        ),
    }
}

/// 1-based line of a byte offset.
pub(crate) fn line_of_offset(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// The dotted path of the innermost key whose value contains `offset` in the parsed document.
pub(crate) fn field_at(
    table: &dyn toml_edit::TableLike,
    offset: usize,
    prefix: &str,
) -> Option<String> {
    for (key, item) in table.iter() {
        let path = if prefix.is_empty() {
            key.to_string()
        } else {
            format!("{prefix}.{key}")
        };
        if let Some(inner) = item.as_table_like()
            && let Some(found) = field_at(inner, offset, &path)
        {
            return Some(found);
        }
        let in_value = item.span().is_some_and(|s| s.contains(&offset));
        let at_key = table
            .get_key_value(key)
            .and_then(|(k, _)| k.span())
            .is_some_and(|s| s.contains(&offset));
        if in_value || at_key {
            return Some(path);
        }
    }
    None
}

/// The key of the table at `path` that `message` names (`key = …` or `key_…`), with where it is
/// written; `None` unless exactly one key matches.
fn key_named_in(
    root: &dyn toml_edit::TableLike,
    path: &str,
    message: &str,
) -> Option<(String, usize)> {
    let mut table = root;
    for part in path.split('.') {
        table = table.get(part)?.as_table_like()?;
    }
    let named = |key: &str| {
        message.match_indices(key).any(|(i, _)| {
            let before = message[..i].chars().next_back();
            let after = message[i + key.len()..].chars().next();
            !before.is_some_and(|c| c.is_alphanumeric() || c == '_')
                && matches!(after, Some(' ' | '_' | ':' | '=' | ',') | None)
        })
    };
    let mut found = table.iter().filter(|(k, _)| named(k));
    let (key, _) = found.next()?;
    if found.next().is_some() {
        return None;
    }
    let at = offset_of_field(table, key)?;
    Some((key.to_owned(), at))
}

/// Where the key of a dotted `field` is written in the parsed document, if it is.
pub(crate) fn offset_of_field(table: &dyn toml_edit::TableLike, field: &str) -> Option<usize> {
    let (head, rest) = field.split_once('.').unwrap_or((field, ""));
    let (key, item) = table.get_key_value(head)?;
    if rest.is_empty() {
        return key.span().or_else(|| item.span()).map(|s| s.start);
    }
    offset_of_field(item.as_table_like()?, rest)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_algorithm_without_a_section_runs_as_itself() {
        // Regression: `algorithm = "cmaes"` used to fall through to the PSO-DE section.
        for name in ["cmaes", "jde", "lshade"] {
            let c =
                Config::from_toml_str(&format!("[optimizer]\nalgorithm = \"{name}\"\n")).unwrap();
            let expected: AnyAlgorithm = name.parse().unwrap();
            assert_eq!(c.optimizer.chosen().unwrap(), expected, "{name}");
        }
    }

    #[test]
    fn jde_lshade_cmaes_sections_reach_the_algorithm() {
        let c = Config::from_toml_str(
            "[optimizer]\nalgorithm = \"jde\"\n[optimizer.jde]\npopulation = 30\ntau1 = 0.2\n\
             [optimizer.lshade]\nmemory_size = 5\n[optimizer.cmaes]\nsigma = 0.2\nrestarts = 2\n\
             eigen_schedule = \"tutorial\"\n",
        )
        .unwrap();
        let jde = Jde::default()
            .with_population(30)
            .unwrap()
            .with_tau(0.2, 0.1)
            .unwrap();
        assert_eq!(c.optimizer.chosen().unwrap(), jde.into());
        let lshade = Lshade::default().with_memory_size(5).unwrap();
        assert_eq!(
            c.optimizer.settings_of(Lshade::default().into()),
            lshade.into()
        );
        let cmaes = CmaEs::default()
            .with_sigma(0.2)
            .unwrap()
            .with_restarts(2)
            .with_eigen_schedule(delta_pid::swarm_opt::EigenSchedule::Tutorial);
        assert_eq!(
            c.optimizer.settings_of(CmaEs::default().into()),
            cmaes.into()
        );
        // swarm-opt's rules validate these sections too.
        for bad in [
            "[optimizer.jde]\ntau1 = 1.5\n",
            "[optimizer.lshade]\np = 0.0\n",
            "[optimizer.cmaes]\nsigma = -1.0\n",
        ] {
            assert!(Config::from_toml_str(bad).is_err(), "{bad}");
        }
    }

    /// `variant = "jso"` with jSO's settings is swarm-opt's `Lshade::JSO`.
    #[test]
    fn lshade_section_takes_the_jso_variant() {
        let c = Config::from_toml_str(
            "[optimizer.lshade]\nvariant = \"jso\"\nmemory_size = 5\narchive_rate = 1.0\np = 0.5\n",
        )
        .unwrap();
        let jso = Lshade::JSO.with_p(0.5).unwrap();
        assert_eq!(
            c.optimizer.settings_of(Lshade::default().into()),
            jso.into()
        );
        assert!(Config::from_toml_str("[optimizer.lshade]\nvariant = \"shade\"\n").is_err());
    }

    #[test]
    fn optimizer_settings_reach_the_tuning_config() {
        use delta_pid::swarm_opt::{BoundaryHandling, DeStrategy, UpdateOrder};
        let c = Config::from_toml_str(
            "[optimizer]\nscale = \"log\"\n\
             [optimizer.pso_de]\nboundary = \"reflect\"\norder = \"synchronous\"\n\
             constraints = { resample = { max_retries = 20 } }\n\
             [optimizer.pso_de.swarm]\nchi = 0.7\nvelocity_clamp = 0.25\n\
             [optimizer.pso_de.variation]\nf = 0.6\ncr = 0.8\nstrategy = \"best1-bin\"\n",
        )
        .unwrap();
        let t = c.tuning().unwrap();
        let AnyAlgorithm::PsoDe(a) = t.optimizer() else {
            panic!("PSO-DE is the default choice")
        };
        assert_eq!(
            a,
            PsoDe::default()
                .with_chi(0.7)
                .and_then(|a| a.with_velocity_clamp(0.25))
                .and_then(|a| a.with_f(0.6))
                .and_then(|a| a.with_cr(0.8))
                .unwrap()
                .with_strategy(DeStrategy::Best1Bin)
                .with_boundary(BoundaryHandling::Reflect)
                .with_update_order(UpdateOrder::Synchronous)
                .with_constraint_handling(ConstraintHandling::resample())
        );
        assert_eq!(t.search_scale(), SearchScale::Logarithmic);
        assert_eq!(
            Config::default().tuning().unwrap(),
            TuningConfig::paper(),
            "the default file is the paper's tuning setting"
        );
        assert_eq!(
            Config::default().optimizer.study_algorithms(),
            AnyAlgorithm::PAPER
        );
        let de = Config::from_toml_str(
            "[optimizer]\nalgorithm = \"de\"\n[optimizer.de]\npopulation = 4\n",
        )
        .unwrap();
        assert_eq!(
            de.tuning().unwrap().optimizer(),
            AnyAlgorithm::from(De::default().with_population(4).unwrap())
        );
        let err = Config::from_toml_str("[optimizer]\nalgorithm = \"genetic\"\n").unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("optimizer.algorithm (line 2)"), "{msg}");
    }

    #[test]
    fn optimizer_values_are_validated_by_swarm_opt() {
        // The builders' rules: chi in (0, 1], CR in [0, 1], NP >= 4 for DE but >= 1 for PSO.
        for (text, needle) in [
            ("[optimizer.pso.swarm]\nchi = 1.5\n", "chi"),
            ("[optimizer.de]\npopulation = 3\n", "at least 4"),
            ("[optimizer.pso_de.variation]\ncr = -0.1\n", "CR"),
            ("[optimizer.pso_de.swarm]\nomega = 0.5\n", "omega"),
        ] {
            let err = Config::from_toml_str(text).unwrap_err();
            assert!(err.to_string().contains(needle), "{text}: {err}");
            assert!(err.to_string().contains("line"), "{text}: {err}");
        }
        assert!(Config::from_toml_str("[optimizer.pso]\npopulation = 2\n").is_ok());
    }

    #[test]
    fn empty_file_is_the_paper() {
        assert_eq!(Config::from_toml_str("").unwrap(), Config::default());
        assert_eq!(Config::default().robot.dynamics(), DeltaDynamics::paper());
        assert_eq!(Config::default().spec, LoopSpec::paper());
    }

    #[test]
    fn default_file_round_trips() {
        let text = Config::default_toml();
        assert_eq!(Config::from_toml_str(&text).unwrap(), Config::default());
    }

    #[test]
    fn partial_sections_keep_the_other_defaults() {
        let c = Config::from_toml_str("[robot.masses]\nload_mass = 0.3\n").unwrap();
        assert_eq!(
            c.robot.masses,
            DeltaParameters::paper().with_load_mass(0.3).unwrap()
        );
        assert_eq!(c.robot.geometry, DeltaGeometry::paper());
        let c = Config::from_toml_str("[spec]\nphase_margin_deg = 50.0\n").unwrap();
        let spec = LoopSpec::builder().phase_margin_deg(50.0).unwrap().build();
        assert_eq!(c.spec, spec);
        assert_ne!(spec, LoopSpec::paper());
    }

    #[test]
    fn malformed_file_names_the_line() {
        let err = Config::from_toml_str("[robot.masses]\nload_mass = \"heavy\"\n").unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("line 2"), "{msg}");
        assert!(msg.contains("robot.masses.load_mass"), "{msg}");
        let err = Config::from_toml_str("[robot]\nmass_of_everything = 1.0\n").unwrap_err();
        assert!(err.to_string().contains("mass_of_everything"), "{err}");
        let err = Config::from_toml_str("[robot\n").unwrap_err();
        assert!(err.to_string().contains("line 1"), "{err}");
    }

    #[test]
    fn out_of_range_values_name_field_and_line() {
        let cases = [
            ("[spec]\n\ncrossover_range = [200.0, 20.0]\n", "spec", 1),
            ("[bounds]\nkp = [10.0, 1.0]\n", "bounds.kp", 2),
            ("[optimizer]\ngenerations = 0\n", "optimizer.generations", 2),
            (
                "[optimizer.de]\n\npopulation = 2\n",
                "optimizer.de.population",
                3,
            ),
            (
                "[robot.geometry]\nlower_arm = -0.5\n",
                "robot.geometry.lower_arm",
                2,
            ),
            (
                "[robot.masses]\n\nload_mass = -0.5\n",
                "robot.masses.load_mass",
                3,
            ),
            (
                "[simulation]\nintegration_step_s = 0.01\n",
                "simulation.integration_step_s",
                2,
            ),
            (
                "[robustness]\ndisturbance_start_s = 5.0\ndisturbance_end_s = 4.0\n",
                "robustness.disturbance_end_s",
                3,
            ),
        ];
        for (text, field, line) in cases {
            let err = Config::from_toml_str(text).unwrap_err();
            let msg = err.to_string();
            assert!(msg.contains(field), "{text}: {msg}");
            assert!(msg.contains(&format!("line {line}")), "{text}: {msg}");
        }
    }

    #[test]
    fn a_robot_without_inertia_is_refused_by_its_model_before_any_run() {
        let text = "[robot.masses]\nupper_arm_mass = 0.0\nelbow_mass = 0.0\n\
                    lower_arm_mass = 0.0\nplatform_mass = 0.0\nload_mass = 0.0\n\
                    motor_inertia = 0.0\n";
        let err = Config::from_toml_str(text).unwrap_err();
        assert!(matches!(err, ConfigError::Model { .. }), "{err}");
        let msg = err.to_string();
        assert!(
            msg.contains("robot.masses.upper_arm_mass = 0.0") && msg.contains("(line 2)"),
            "{msg}"
        );
        assert!(msg.contains("not positive definite"), "{msg}");
        // One massless link is a valid robot: M(theta) keeps the others' inertia.
        assert!(Config::from_toml_str("[robot.masses]\nupper_arm_mass = 0.0\n").is_ok());
    }

    #[test]
    fn config_drives_the_scenarios() {
        // A heavier load in the plant only: the robustness scenario becomes a mass-mismatch study.
        let config = Config::from_toml_str("[robustness]\nplant_mass_scale = 1.2\n").unwrap();
        let s = config.scenario(ScenarioKind::Robustness).unwrap();
        assert!(s.has_mass_mismatch());
        assert!(!config.is_paper_robot());
        let nominal = Config::default()
            .scenario(ScenarioKind::Robustness)
            .unwrap();
        assert!(!nominal.has_mass_mismatch());
        // The default file gives exactly the paper's scenarios.
        assert_eq!(nominal, Scenario::robustness());
        assert_eq!(
            Config::default().scenario(ScenarioKind::Nominal).unwrap(),
            Scenario::nominal()
        );
        assert_eq!(
            Config::default().plan(None).unwrap(),
            ReproductionPlan::paper()
        );
    }
}
