//! `montecarlo`: the distribution of the tracking errors over an uncertainty set of plants
//! (`delta_pid::robustness`), per controller; CSV of every run and SVG box plots with `--out`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use delta_pid::control::AdrcReference;
use delta_pid::robustness::{
    ControllerSummary, FrictionUncertainty, Interval, MonteCarlo, RunOutcome, Stats, Study,
    StudyController, Uncertainty,
};
use delta_pid::simulation::{Controller, JointController};
use serde::Deserialize;
use serde_json::json;

use crate::Output;
use crate::args::{parallel_pid, parse_list, standard_pid};
use crate::commands::controller_choice::{self, BeyondPidArgs};
use crate::config::{field_at, line_of_offset, offset_of_field};
use crate::error::CliError;
use crate::report::figure::{Figure, Panel, Reference, Series};

/// A controller of the study (`--controller`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum StudyChoice {
    /// The robust PID of eq. 32.
    RobustPid,
    /// The baseline of ref. [2].
    AngelViola,
    /// Your PID: --kp --ti --td [--tf] (standard form) or --parallel-gains KP,KI,KD,TF.
    #[value(alias = "pid")]
    Custom,
    /// A fractional-order PID: --kp --ki --kd --lambda --mu [--tf] [--oustaloup-band WB,WH].
    Fopid,
    /// A linear ADRC in the computed-torque loop: --wc --wo [--b0] [--adrc-reference ...].
    Adrc,
}

impl StudyChoice {
    fn name(self) -> &'static str {
        match self {
            Self::RobustPid => "robust-pid",
            Self::AngelViola => "angel-viola",
            Self::Custom => "custom",
            Self::Fopid => "fopid",
            Self::Adrc => "adrc",
        }
    }

    fn parse(kind: &str) -> Option<Self> {
        <Self as ValueEnum>::from_str(kind, false).ok()
    }
}

/// Arguments of `montecarlo`.
#[derive(Debug, Args)]
pub(crate) struct MonteCarloArgs {
    /// The controllers, comma-separated; every one runs on the same draws (default, without
    /// --config: robust-pid,angel-viola). custom, fopid and adrc take the gain flags as
    /// `simulate` does; more of them, each with its label, go in a --config file.
    #[arg(long, value_enum, value_delimiter = ',')]
    pub(crate) controller: Vec<StudyChoice>,
    /// Custom standard-form gain Kp (with --ti and --td), or the FOPID's Kp.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) kp: Option<f64>,
    /// Custom integral time Ti in s (> 0; `inf` for no integral action).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) ti: Option<f64>,
    /// Custom derivative time Td in s (>= 0).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) td: Option<f64>,
    /// Filter time constant Tf in s of the custom PID or the FOPID (default: eq. 23).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) tf: Option<f64>,
    /// Custom parallel-form gains Kp,Ki,Kd,Tf: C(s) = (Kp + Ki/s + Kd s)/(Tf s + 1).
    #[arg(long, value_name = "KP,KI,KD,TF", allow_hyphen_values = true)]
    pub(crate) parallel_gains: Option<String>,
    /// The FOPID's and the ADRC's parameters (as for `simulate`; --no-ctc is not supported here).
    #[command(flatten)]
    pub(crate) beyond: BeyondPidArgs,
    /// A controllers file (TOML): `[[controller]]` entries, each with `kind` (robust-pid,
    /// angel-viola, custom, fopid, adrc), an optional `label` (default: the kind) and the kind's
    /// parameters named as the flags (kp, ti, td, tf, parallel_gains = [KP, KI, KD, TF]; kp, ki,
    /// kd, lambda, mu, tf, oustaloup_band = [WB, WH]; wc, wo, b0, adrc_reference). They run
    /// after the --controller ones.
    #[arg(long, value_name = "FILE.toml")]
    pub(crate) config: Option<PathBuf>,
    /// Runs per controller.
    #[arg(long, default_value_t = 1000)]
    pub(crate) runs: u64,
    /// Seed of the study (run i draws from ChaCha8 seeded with it, stream i).
    #[arg(long, default_value_t = 2023)]
    pub(crate) seed: u64,
    /// The uncertainty set (TOML; absent fields take the defaults, see the README). Without it:
    /// masses and motor inertia ±10 %, load 0.1-0.3 kg, friction, backlash 0.1-0.3°, ±0.5 mm.
    #[arg(long, value_name = "FILE.toml")]
    pub(crate) uncertainty: Option<PathBuf>,
    /// Run serially (the default runs on every core; the results are the same bits).
    #[arg(long)]
    pub(crate) serial: bool,
    /// Print one JSON object (the uncertainty set and one summary per controller).
    #[arg(long)]
    pub(crate) json: bool,
    /// Write montecarlo.csv (every run) and SVG box plots (montecarlo_rms.svg,
    /// montecarlo_max.svg) into DIR.
    #[arg(long, value_name = "DIR")]
    pub(crate) out: Option<PathBuf>,
}

/// The parameters of one controller, from the flags or from a `[[controller]]` entry.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ControllerEntry {
    kind: String,
    label: Option<String>,
    kp: Option<f64>,
    ti: Option<f64>,
    td: Option<f64>,
    tf: Option<f64>,
    parallel_gains: Option<[f64; 4]>,
    ki: Option<f64>,
    kd: Option<f64>,
    lambda: Option<f64>,
    mu: Option<f64>,
    oustaloup_band: Option<[f64; 2]>,
    wc: Option<f64>,
    wo: Option<f64>,
    b0: Option<f64>,
    adrc_reference: Option<String>,
}

/// The controllers file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ControllersFile {
    #[serde(default)]
    controller: Vec<ControllerEntry>,
}

impl ControllerEntry {
    /// The fields given (by their file names).
    fn given(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        let mut add = |name, set: bool| {
            if set {
                v.push(name);
            }
        };
        add("kp", self.kp.is_some());
        add("ti", self.ti.is_some());
        add("td", self.td.is_some());
        add("tf", self.tf.is_some());
        add("parallel_gains", self.parallel_gains.is_some());
        add("ki", self.ki.is_some());
        add("kd", self.kd.is_some());
        add("lambda", self.lambda.is_some());
        add("mu", self.mu.is_some());
        add("oustaloup_band", self.oustaloup_band.is_some());
        add("wc", self.wc.is_some());
        add("wo", self.wo.is_some());
        add("b0", self.b0.is_some());
        add("adrc_reference", self.adrc_reference.is_some());
        v
    }
}

/// The parameters each kind takes.
fn allowed(kind: StudyChoice) -> &'static [&'static str] {
    match kind {
        StudyChoice::RobustPid | StudyChoice::AngelViola => &[],
        StudyChoice::Custom => &["kp", "ti", "td", "tf", "parallel_gains"],
        StudyChoice::Fopid => &["kp", "ki", "kd", "lambda", "mu", "tf", "oustaloup_band"],
        StudyChoice::Adrc => &["wc", "wo", "b0", "adrc_reference"],
    }
}

/// Why an entry is refused.
#[derive(Debug)]
enum EntryError {
    /// A field's value (its file name) and the message.
    Field(String, String),
    /// A required field is missing (its file name; `parallel_gains` is the alternative to the
    /// standard-form gains).
    Missing(&'static str),
    /// Another problem.
    Other(String),
}

/// The field a flag error names (`--parallel-gains` → `parallel_gains`).
fn field_of_flag(flag: &str) -> String {
    flag.trim_start_matches("--").replace('-', "_")
}

/// Builds the controller of `entry` of kind `kind` with the shared parsers of `simulate`
/// (`crate::args`, `controller_choice`); errors name the entry's field.
fn build(kind: StudyChoice, e: &ControllerEntry) -> Result<JointController, EntryError> {
    if let Some(bad) = e.given().into_iter().find(|f| !allowed(kind).contains(f)) {
        return Err(EntryError::Field(
            bad.to_owned(),
            format!("{bad} does not belong to kind {}", kind.name()),
        ));
    }
    let missing = EntryError::Missing;
    let flagged = |err: CliError| match err {
        CliError::Flag { flag, source } => {
            EntryError::Field(field_of_flag(&flag), source.to_string())
        }
        other => EntryError::Other(other.to_string()),
    };
    let beyond = BeyondPidArgs {
        ki: e.ki,
        kd: e.kd,
        lambda: e.lambda,
        mu: e.mu,
        wc: e.wc,
        wo: e.wo,
        b0: e.b0,
        adrc_reference: None,
        oustaloup_band: e.oustaloup_band.map(|[a, b]| format!("{a},{b}")),
        no_ctc: false,
    };
    Ok(match kind {
        StudyChoice::RobustPid => JointController::Pid(Controller::RobustPid),
        StudyChoice::AngelViola => JointController::Pid(Controller::AngelViola),
        StudyChoice::Custom => {
            let standard = e.kp.is_some() || e.ti.is_some() || e.td.is_some() || e.tf.is_some();
            let pid = match (standard, e.parallel_gains) {
                (true, Some(_)) => {
                    return Err(EntryError::Field(
                        "parallel_gains".into(),
                        "give either kp, ti, td [, tf] or parallel_gains, not both".into(),
                    ));
                }
                (false, Some(g)) => Controller::Parallel(parallel_pid(g).map_err(flagged)?),
                (_, None) => {
                    let kp = e.kp.ok_or(missing("kp"))?;
                    let ti = e.ti.ok_or(missing("ti"))?;
                    let td = e.td.ok_or(missing("td"))?;
                    Controller::Standard(standard_pid(kp, ti, td, e.tf).map_err(flagged)?)
                }
            };
            JointController::Pid(pid)
        }
        StudyChoice::Fopid => {
            for (f, v) in [
                ("kp", e.kp),
                ("ki", e.ki),
                ("kd", e.kd),
                ("lambda", e.lambda),
                ("mu", e.mu),
            ] {
                if v.is_none() {
                    return Err(missing(f));
                }
            }
            let gains = controller_choice::fopid(e.kp, e.tf, &beyond).map_err(flagged)?;
            let band = controller_choice::band(&beyond).map_err(flagged)?;
            let spec = crate::config::Config::default().spec;
            controller_choice::check_band(&spec, &gains, &band)
                .map_err(|err| EntryError::Field("oustaloup_band".into(), err.to_string()))?;
            JointController::Fopid { gains, band }
        }
        StudyChoice::Adrc => {
            for (f, v) in [("wc", e.wc), ("wo", e.wo)] {
                if v.is_none() {
                    return Err(missing(f));
                }
            }
            let design = controller_choice::adrc(&beyond).map_err(flagged)?;
            let reference = match e.adrc_reference.as_deref() {
                None | Some("position") => AdrcReference::Position,
                Some("derivatives") => AdrcReference::Derivatives,
                Some(other) => {
                    return Err(EntryError::Field(
                        "adrc_reference".into(),
                        format!("'{other}': expected position or derivatives"),
                    ));
                }
            };
            JointController::Adrc { design, reference }
        }
    })
}

/// The `--controller` list with the gain flags.
fn flag_controllers(args: &MonteCarloArgs) -> Result<Vec<StudyController>, CliError> {
    let a = &args.beyond;
    if a.no_ctc {
        return Err(CliError::Usage(
            "montecarlo runs the ADRC in the computed-torque loop only (no --no-ctc)".into(),
        ));
    }
    let has = |k| args.controller.contains(&k);
    for (i, c) in args.controller.iter().enumerate() {
        if args.controller[..i].contains(c) {
            return Err(CliError::Usage(format!(
                "--controller lists {} twice (label more of a kind apart in a --config file)",
                c.name()
            )));
        }
    }
    if has(StudyChoice::Custom) && has(StudyChoice::Fopid) {
        return Err(CliError::Usage(
            "--controller custom and fopid would share --kp and --tf: put one of them in a              --config file"
                .into(),
        ));
    }
    let parallel_gains = match &args.parallel_gains {
        None => None,
        Some(text) => {
            let usage = |m: String| CliError::Usage(format!("--parallel-gains: {m}"));
            let v = parse_list(text).map_err(usage)?;
            Some(<[f64; 4]>::try_from(v.as_slice()).map_err(|_| {
                usage(format!(
                    "expected four comma-separated numbers, got {}",
                    v.len()
                ))
            })?)
        }
    };
    let adrc_reference = a.adrc_reference.map(|r| {
        match r {
            controller_choice::ReferenceChoice::Position => "position",
            controller_choice::ReferenceChoice::Derivatives => "derivatives",
        }
        .to_owned()
    });
    let band = match &a.oustaloup_band {
        None => None,
        Some(_) => {
            let b = controller_choice::band(a)?;
            Some([b.omega_b(), b.omega_h()])
        }
    };
    // Every flag must belong to a listed kind.
    let flags: [(&str, bool, &[StudyChoice]); 14] = [
        (
            "--kp",
            args.kp.is_some(),
            &[StudyChoice::Custom, StudyChoice::Fopid],
        ),
        ("--ti", args.ti.is_some(), &[StudyChoice::Custom]),
        ("--td", args.td.is_some(), &[StudyChoice::Custom]),
        (
            "--tf",
            args.tf.is_some(),
            &[StudyChoice::Custom, StudyChoice::Fopid],
        ),
        (
            "--parallel-gains",
            parallel_gains.is_some(),
            &[StudyChoice::Custom],
        ),
        ("--ki", a.ki.is_some(), &[StudyChoice::Fopid]),
        ("--kd", a.kd.is_some(), &[StudyChoice::Fopid]),
        ("--lambda", a.lambda.is_some(), &[StudyChoice::Fopid]),
        ("--mu", a.mu.is_some(), &[StudyChoice::Fopid]),
        ("--oustaloup-band", band.is_some(), &[StudyChoice::Fopid]),
        ("--wc", a.wc.is_some(), &[StudyChoice::Adrc]),
        ("--wo", a.wo.is_some(), &[StudyChoice::Adrc]),
        ("--b0", a.b0.is_some(), &[StudyChoice::Adrc]),
        (
            "--adrc-reference",
            adrc_reference.is_some(),
            &[StudyChoice::Adrc],
        ),
    ];
    for (flag, given, kinds) in flags {
        if given && !kinds.iter().any(|k| has(*k)) {
            let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
            return Err(CliError::Usage(format!(
                "{flag} needs --controller {}",
                names.join(" or ")
            )));
        }
    }
    let mut out = Vec::new();
    for &kind in &args.controller {
        let pick = |v: Option<f64>, k: &[StudyChoice]| if k.contains(&kind) { v } else { None };
        let pid = [StudyChoice::Custom];
        let both = [StudyChoice::Custom, StudyChoice::Fopid];
        let fo = [StudyChoice::Fopid];
        let ad = [StudyChoice::Adrc];
        let entry = ControllerEntry {
            kind: kind.name().to_owned(),
            label: None,
            kp: pick(args.kp, &both),
            ti: pick(args.ti, &pid),
            td: pick(args.td, &pid),
            tf: pick(args.tf, &both),
            parallel_gains: parallel_gains.filter(|_| kind == StudyChoice::Custom),
            ki: pick(a.ki, &fo),
            kd: pick(a.kd, &fo),
            lambda: pick(a.lambda, &fo),
            mu: pick(a.mu, &fo),
            oustaloup_band: band.filter(|_| kind == StudyChoice::Fopid),
            wc: pick(a.wc, &ad),
            wo: pick(a.wo, &ad),
            b0: pick(a.b0, &ad),
            adrc_reference: adrc_reference.clone().filter(|_| kind == StudyChoice::Adrc),
        };
        let controller = build(kind, &entry).map_err(|err| match err {
            EntryError::Field(f, message) => {
                CliError::Usage(format!("--{}: {message}", f.replace('_', "-")))
            }
            EntryError::Missing("kp" | "ti" | "td") if kind == StudyChoice::Custom => {
                CliError::Usage(
                    "--controller custom needs --kp, --ti and --td, or --parallel-gains \
                     KP,KI,KD,TF"
                        .into(),
                )
            }
            EntryError::Missing(f) => CliError::Usage(format!(
                "--controller {} needs --{}",
                kind.name(),
                f.replace('_', "-")
            )),
            EntryError::Other(message) => CliError::Usage(message),
        })?;
        out.push(StudyController::new(kind.name(), controller));
    }
    Ok(out)
}

/// Parses a controllers file's text; errors name the entry's field and its line.
fn parse_controllers(text: &str, path: &Path) -> Result<Vec<StudyController>, CliError> {
    let doc = toml_edit::ImDocument::parse(text).ok();
    let fail =
        |field: Option<String>, offset: Option<usize>, message: String| CliError::StudyFile {
            path: path.to_path_buf(),
            field,
            line: offset.map(|o| line_of_offset(text, o)),
            message,
        };
    let file: ControllersFile = toml::from_str(text).map_err(|e| {
        let offset = e.span().map(|s| s.start);
        // Inside entry i: its key, named `controller[i].key`.
        let in_entry = |doc: &toml_edit::ImDocument<&str>, o: usize| {
            let tables = doc.get("controller")?.as_array_of_tables()?;
            tables
                .iter()
                .enumerate()
                .find_map(|(i, t)| field_at(t, o, &format!("controller[{}]", i + 1)))
        };
        let field = match (&doc, offset) {
            (Some(doc), Some(o)) => in_entry(doc, o).or_else(|| field_at(doc.as_table(), o, "")),
            _ => None,
        };
        let message = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
        fail(field, offset, message)
    })?;
    if file.controller.is_empty() {
        return Err(fail(
            Some("controller".into()),
            None,
            "no [[controller]] entry".into(),
        ));
    }
    // Where entry i (or its key) is written.
    let tables = doc
        .as_ref()
        .and_then(|d| d.get("controller"))
        .and_then(|c| c.as_array_of_tables());
    let offset_in = |i: usize, key: Option<&str>| {
        let table = tables?.get(i)?;
        key.and_then(|k| offset_of_field(table, k))
            .or_else(|| offset_of_field(table, "kind"))
            .or_else(|| {
                table
                    .iter()
                    .next()
                    .and_then(|(k, _)| offset_of_field(table, k))
            })
    };
    let mut out: Vec<StudyController> = Vec::new();
    for (i, entry) in file.controller.iter().enumerate() {
        let name = |f: Option<&str>| match f {
            Some(f) => format!("controller[{}].{f}", i + 1),
            None => format!("controller[{}]", i + 1),
        };
        let Some(kind) = StudyChoice::parse(&entry.kind) else {
            return Err(fail(
                Some(name(Some("kind"))),
                offset_in(i, Some("kind")),
                format!(
                    "'{}': expected robust-pid, angel-viola, custom, fopid or adrc",
                    entry.kind
                ),
            ));
        };
        let controller = build(kind, entry).map_err(|err| match err {
            EntryError::Field(f, message) => {
                fail(Some(name(Some(&f))), offset_in(i, Some(&f)), message)
            }
            EntryError::Missing(f) => fail(
                Some(name(None)),
                offset_in(i, None),
                if kind == StudyChoice::Custom {
                    "kind custom needs kp, ti and td, or parallel_gains".to_owned()
                } else {
                    format!("kind {} needs {f}", kind.name())
                },
            ),
            EntryError::Other(message) => fail(Some(name(None)), offset_in(i, None), message),
        })?;
        let label = entry
            .label
            .clone()
            .unwrap_or_else(|| kind.name().to_owned());
        if label.trim().is_empty() {
            return Err(fail(
                Some(name(Some("label"))),
                offset_in(i, Some("label")),
                "empty label".into(),
            ));
        }
        out.push(StudyController::new(label, controller));
    }
    Ok(out)
}

/// Reads `--config FILE`.
fn load_controllers(path: &Path) -> Result<Vec<StudyController>, CliError> {
    // A regular file of at most 1 MiB (never a FIFO or device: issue #14, item 2).
    let text = crate::config::read_capped(path).map_err(|e| CliError::StudyFile {
        path: path.to_path_buf(),
        field: None,
        line: None,
        message: e.to_string(),
    })?;
    parse_controllers(&text, path)
}

/// The study's controllers: the `--controller` list, then the file's entries; by default the
/// paper's two. Labels must be distinct.
fn controllers(args: &MonteCarloArgs) -> Result<Vec<StudyController>, CliError> {
    let mut out = flag_controllers(args)?;
    let from_flags = out.len();
    if let Some(path) = &args.config {
        let file = load_controllers(path)?;
        for (i, c) in file.into_iter().enumerate() {
            if let Some(j) = out.iter().position(|d| d.label() == c.label()) {
                let first = if j < from_flags {
                    format!("--controller {}", out[j].label())
                } else {
                    format!("controller[{}]", j - from_flags + 1)
                };
                let text = crate::config::read_capped(path).unwrap_or_default();
                let line = toml_edit::ImDocument::parse(text.as_str())
                    .ok()
                    .and_then(|d| {
                        let t = d.get("controller")?.as_array_of_tables()?.get(i)?;
                        offset_of_field(t, "label").or_else(|| offset_of_field(t, "kind"))
                    })
                    .map(|o| line_of_offset(&text, o));
                return Err(CliError::StudyFile {
                    path: path.clone(),
                    field: Some(format!("controller[{}].label", i + 1)),
                    line,
                    message: format!(
                        "label '{}' is already used by {first}: give each controller its own",
                        c.label()
                    ),
                });
            }
            out.push(c);
        }
    } else if out.is_empty() {
        out = vec![
            StudyController::from(Controller::RobustPid),
            StudyController::from(Controller::AngelViola),
        ];
    }
    Ok(out)
}

/// One line describing a controller (text report and JSON).
pub(crate) fn describe(c: &StudyController) -> String {
    match c.controller() {
        JointController::Pid(pid) => {
            let g = pid.gains();
            format!(
                "PID parallel Kp = {}, Ki = {}, Kd = {}, Tf = {}",
                g.kp(),
                g.ki(),
                g.kd(),
                g.tf()
            )
        }
        JointController::Fopid { gains: f, band } => format!(
            "FOPID Kp = {}, Ki = {}, Kd = {}, lambda = {}, mu = {}, Tf = {} (Oustaloup N = {} on [{}, {}] rad/s)",
            f.kp(),
            f.ki(),
            f.kd(),
            f.lambda(),
            f.mu(),
            f.tf(),
            band.order(),
            band.omega_b(),
            band.omega_h()
        ),
        JointController::Adrc { design, reference } => format!(
            "ADRC wc = {}, wo = {}, b0 = {}, reference {reference:?}, in the CTC loop",
            design.omega_c(),
            design.omega_o(),
            design.b0()
        ),
        other => other.name().to_owned(),
    }
}

/// The uncertainty file: flat keys, each with its unit in the name.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct UncertaintyFile {
    mass_percent: f64,
    inertia_percent: f64,
    load_mass_kg: [f64; 2],
    friction: bool,
    friction_coulomb_nm: [f64; 2],
    friction_viscous_nms: [f64; 2],
    backlash: bool,
    backlash_deg: [f64; 2],
    geometry_mm: f64,
}

impl Default for UncertaintyFile {
    fn default() -> Self {
        let u = Uncertainty::default();
        let f = u.friction.expect("friction on by default");
        let b = u.backlash_deg.expect("backlash on by default");
        Self {
            mass_percent: u.mass_percent,
            inertia_percent: u.inertia_percent,
            load_mass_kg: [u.load_mass.min, u.load_mass.max],
            friction: true,
            friction_coulomb_nm: [f.coulomb.min, f.coulomb.max],
            friction_viscous_nms: [f.viscous.min, f.viscous.max],
            backlash: true,
            backlash_deg: [b.min, b.max],
            geometry_mm: u.geometry_mm,
        }
    }
}

impl UncertaintyFile {
    fn uncertainty(&self) -> Uncertainty {
        let interval = |[a, b]: [f64; 2]| Interval::new(a, b);
        Uncertainty {
            mass_percent: self.mass_percent,
            inertia_percent: self.inertia_percent,
            load_mass: interval(self.load_mass_kg),
            friction: self.friction.then(|| FrictionUncertainty {
                coulomb: interval(self.friction_coulomb_nm),
                viscous: interval(self.friction_viscous_nms),
            }),
            backlash_deg: self.backlash.then(|| interval(self.backlash_deg)),
            geometry_mm: self.geometry_mm,
        }
    }
}

/// The file's key for a field the library names.
fn file_field(library: &str) -> &'static str {
    match library {
        "mass_percent" => "mass_percent",
        "inertia_percent" => "inertia_percent",
        "load_mass" => "load_mass_kg",
        "friction.coulomb" => "friction_coulomb_nm",
        "friction.viscous" => "friction_viscous_nms",
        "backlash_deg" => "backlash_deg",
        "geometry_mm" => "geometry_mm",
        _ => "",
    }
}

/// Parses an uncertainty file's text; errors name the field and its line.
fn parse_uncertainty(text: &str, path: &Path) -> Result<Uncertainty, CliError> {
    let doc = toml_edit::ImDocument::parse(text).ok();
    let fail =
        |field: Option<String>, offset: Option<usize>, message: String| CliError::Uncertainty {
            path: path.to_path_buf(),
            field,
            line: offset.map(|o| line_of_offset(text, o)),
            message,
        };
    let file: UncertaintyFile = toml::from_str(text).map_err(|e| {
        let offset = e.span().map(|s| s.start);
        let field = match (&doc, offset) {
            (Some(doc), Some(o)) => field_at(doc.as_table(), o, ""),
            _ => None,
        };
        let message = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
        fail(field, offset, message)
    })?;
    let uncertainty = file.uncertainty();
    uncertainty.validate().map_err(|e| {
        let field = match &e {
            delta_pid::Error::InvalidParameter { name, .. } => file_field(name),
            _ => "",
        };
        let offset = doc
            .as_ref()
            .and_then(|d| offset_of_field(d.as_table(), field));
        fail(
            (!field.is_empty()).then(|| field.to_owned()),
            offset,
            e.to_string(),
        )
    })?;
    Ok(uncertainty)
}

/// Reads `--uncertainty FILE`, or the default set.
fn load_uncertainty(path: Option<&Path>) -> Result<Uncertainty, CliError> {
    match path {
        None => Ok(Uncertainty::default()),
        Some(p) => {
            let text = crate::config::read_capped(p).map_err(|e| CliError::Uncertainty {
                path: p.to_path_buf(),
                field: None,
                line: None,
                message: e.to_string(),
            })?;
            parse_uncertainty(&text, p)
        }
    }
}

/// `delta-pid montecarlo`.
pub(crate) fn run(args: &MonteCarloArgs) -> Output {
    crate::limits::count(
        crate::limits::Name::flag("--runs"),
        args.runs,
        1,
        crate::limits::MAX_MC_RUNS,
    )?;
    let uncertainty = load_uncertainty(args.uncertainty.as_deref())?;
    let mc = MonteCarlo::new(uncertainty, args.runs, args.seed)
        .map_err(|e| CliError::Flag {
            flag: "--runs".into(),
            source: e,
        })?
        .with_parallel(!args.serial);
    let controllers = controllers(args)?;
    // Every controller runs --runs times (issue #14: the total work is bounded, whatever the
    // number of controllers in the file).
    crate::limits::Estimate::study_runs(args.runs as f64 * controllers.len() as f64, 12_001, 1)
        .driven_by([
            crate::limits::Name::flag("--runs"),
            crate::limits::Name::flag(if args.config.is_some() {
                "--config"
            } else {
                "--controller"
            }),
        ])
        .check()?;
    // Refuse a bad or unwritable output before any work; written whole or not at all.
    let staged = match &args.out {
        Some(dir) => Some(crate::atomic::StagedDir::begin(
            "--out",
            dir,
            &["montecarlo.csv"],
        )?),
        None => None,
    };
    let started = std::time::Instant::now();
    let study = mc.run(&controllers).map_err(CliError::failed)?;
    let wall = started.elapsed().as_secs_f64();
    let mut written = Vec::new();
    if let Some(staged) = staged {
        written = write_outputs(&study, staged.path()).map_err(|e| staged.in_target(e))?;
        staged.commit()?;
    }
    let described: Vec<(String, String)> = controllers
        .iter()
        .map(|c| (c.label().to_owned(), describe(c)))
        .collect();
    if args.json {
        let list: Vec<serde_json::Value> = described
            .iter()
            .map(|(label, d)| json!({"label": label, "controller": d}))
            .collect();
        let value = json!({
            "controllers": list,
            "runs_per_controller": study.runs_per_controller,
            "seed": study.seed,
            "uncertainty": study.uncertainty,
            "summaries": study.summaries,
            "files": written,
        });
        return Ok(format!("{value}\n"));
    }
    Ok(text_report(&study, &described, wall, &written))
}

/// Writes the CSV and the box plots; returns the file names.
pub(crate) fn write_outputs(study: &Study, dir: &Path) -> Result<Vec<String>, CliError> {
    let csv = dir.join("montecarlo.csv");
    std::fs::write(&csv, runs_csv(study)).map_err(CliError::io(&csv))?;
    let names: Vec<&str> = study
        .summaries
        .iter()
        .map(|s| s.controller.as_str())
        .collect();
    box_plot_figure(study, &names, Metric::Rms).write_svg(&dir.join("montecarlo_rms.svg"))?;
    box_plot_figure(study, &names, Metric::Max).write_svg(&dir.join("montecarlo_max.svg"))?;
    Ok(vec![
        "montecarlo.csv".into(),
        "montecarlo_rms.svg".into(),
        "montecarlo_max.svg".into(),
    ])
}

/// One row per run: controller, draw, how it ended, its errors (empty when it did not complete).
pub(crate) fn runs_csv(study: &Study) -> String {
    let mut out = String::from(
        "controller,index,status,time_s,joint,load_mass_kg,backlash_deg,noise_seed,\
         rms_x_mm,rms_y_mm,rms_z_mm,max_x_mm,max_y_mm,max_z_mm,\
         rms_theta1_deg,rms_theta2_deg,rms_theta3_deg,max_theta1_deg,max_theta2_deg,max_theta3_deg\n",
    );
    for r in &study.runs {
        let backlash = r.backlash_deg.map_or_else(String::new, |b| b.to_string());
        let (status, time, joint, metrics) = match &r.outcome {
            RunOutcome::Completed(m) => ("completed", String::new(), String::new(), Some(m)),
            RunOutcome::Diverged { time } => ("diverged", time.to_string(), String::new(), None),
            RunOutcome::JointLimit { time, joint } => {
                ("joint-limit", time.to_string(), joint.to_string(), None)
            }
            RunOutcome::Failed { .. } => ("failed", String::new(), String::new(), None),
        };
        let _ = write!(
            out,
            "{},{},{status},{time},{joint},{},{backlash},{}",
            r.controller, r.index, r.load_mass_kg, r.noise_seed
        );
        match metrics {
            Some(m) => {
                for v in m
                    .rms_position_mm
                    .iter()
                    .chain(&m.max_position_mm)
                    .chain(&m.rms_joint_deg)
                    .chain(&m.max_joint_deg)
                {
                    let _ = write!(out, ",{v}");
                }
            }
            None => out.push_str(&",".repeat(12)),
        }
        out.push('\n');
    }
    out
}

/// Which error a box plot shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Metric {
    /// RMS position error per axis.
    Rms,
    /// Maximum position error per axis.
    Max,
}

/// One panel per axis x, y, z; per controller a box (quartiles), the median, whiskers from the
/// 5th to the 95th percentile and the worst case as a point.
pub(crate) fn box_plot_figure(study: &Study, names: &[&str], metric: Metric) -> Figure {
    let what = match metric {
        Metric::Rms => "RMS",
        Metric::Max => "maximum",
    };
    let legend = names
        .iter()
        .enumerate()
        .map(|(i, n)| format!("{} = {n}", i + 1))
        .collect::<Vec<_>>()
        .join(", ");
    let panels = ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(axis, a)| {
            let mut panel = Panel::new(
                format!(
                    "{what} position error in {a} over {} runs (box: quartiles, whiskers: 5-95 %)",
                    study.runs_per_controller
                ),
                format!("controller ({legend})"),
                format!("{what} error {a} (mm)"),
            );
            for (c, s) in study.summaries.iter().enumerate() {
                let stats = match metric {
                    Metric::Rms => s.rms_position_mm[axis],
                    Metric::Max => s.max_position_mm[axis],
                };
                panel = box_of(panel, c, &stats, &summary_label(s));
            }
            panel
        })
        .collect();
    Figure::new(panels)
}

fn summary_label(s: &ControllerSummary) -> String {
    let failed = s.diverged + s.joint_limit + s.failed;
    if failed == 0 {
        s.controller.clone()
    } else {
        format!("{} ({failed} not completed)", s.controller)
    }
}

/// The box of controller number `c` (drawn at x = c + 1) into `panel`.
fn box_of(panel: Panel, c: usize, s: &Stats, label: &str) -> Panel {
    let x = (c + 1) as f64;
    let (l, r) = (x - 0.25, x + 0.25);
    let frame = vec![(l, s.p25), (r, s.p25), (r, s.p75), (l, s.p75), (l, s.p25)];
    panel
        .with(Series::new(label, c, frame))
        .with(Series::new("", c, vec![(l, s.median), (r, s.median)]))
        .with(Series::new("", c, vec![(x, s.p75), (x, s.p95)]).light())
        .with(Series::new("", c, vec![(x, s.p25), (x, s.p5)]).light())
        .with(Series::new("", c, vec![(x - 0.1, s.p95), (x + 0.1, s.p95)]).light())
        .with(Series::new("", c, vec![(x - 0.1, s.p5), (x + 0.1, s.p5)]).light())
        .reference(Reference::Point {
            label: format!("worst case, {}", c + 1),
            x,
            y: s.worst,
        })
}

/// The readable table.
fn text_report(
    study: &Study,
    described: &[(String, String)],
    wall: f64,
    written: &[String],
) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Monte-Carlo study: {} runs per controller, seed {} ({wall:.2} s wall)",
        study.runs_per_controller, study.seed
    );
    for s in &study.summaries {
        let _ = writeln!(
            out,
            "\n{}: {} completed, {} diverged, {} hit a joint limit, {} failed",
            s.controller, s.completed, s.diverged, s.joint_limit, s.failed
        );
        if let Some((_, d)) = described.iter().find(|(l, _)| *l == s.controller) {
            let _ = writeln!(out, "  {d}");
        }
        let _ = writeln!(
            out,
            "  {:<14} {:>8} {:>8} {:>8} {:>8} {:>8}",
            "error (mm)", "mean", "median", "p5", "p95", "worst"
        );
        for (name, stats) in [("RMS", &s.rms_position_mm), ("max", &s.max_position_mm)] {
            for (axis, st) in ["x", "y", "z"].iter().zip(stats) {
                let _ = writeln!(
                    out,
                    "  {:<14} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3}",
                    format!("{name} {axis}"),
                    st.mean,
                    st.median,
                    st.p5,
                    st.p95,
                    st.worst
                );
            }
        }
    }
    if !written.is_empty() {
        let _ = writeln!(out, "\nwrote {}", written.join(", "));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_errors_name_the_field_and_line() {
        let p = Path::new("u.toml");
        let err = parse_uncertainty("geometry_mm = 0.2\nmass_percent = 100\n", p).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("mass_percent") && msg.contains("line 2"),
            "{msg}"
        );
        let err = parse_uncertainty("backlash_deg = [-0.1, 0.3]\n", p).unwrap_err();
        assert!(err.to_string().contains("backlash_deg (line 1)"), "{err}");
        let err = parse_uncertainty("\n\ninertia_percent = nan\n", p).unwrap_err();
        assert!(
            err.to_string().contains("inertia_percent (line 3)"),
            "{err}"
        );
        let err = parse_uncertainty("mass_percnt = 1\n", p).unwrap_err();
        assert!(err.to_string().contains("line 1"), "{err}");
        let ok = parse_uncertainty("friction = false\nload_mass_kg = [0.2, 0.2]\n", p).unwrap();
        assert!(ok.friction.is_none());
        assert_eq!(ok.load_mass, Interval::fixed(0.2));
        assert_eq!(ok.backlash_deg, Uncertainty::default().backlash_deg);
    }
}
