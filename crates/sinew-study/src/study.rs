//! Study files: a base scenario, the parameters to vary and their design
//! (format in `docs/studies.md`), and the runs they expand to.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_yaml::Value;
use sha2::{Digest, Sha256};

use crate::design::{self, Distribution, Prng, Sampling};
use crate::error::StudyError;
use crate::overrides::{Document, ParamPath};

/// How parameters combine into runs (`design:`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Combination {
    /// Every combination of every parameter's values (the last parameter varies fastest).
    #[default]
    Factorial,
    /// Run k takes every parameter's k-th value: value lists of `samples`
    /// entries side by side, distributions sampled jointly.
    Joint,
}

/// Whether values replace the base value or multiply it (`mode:`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// The value is the parameter's value, in the field's SI unit.
    #[default]
    Absolute,
    /// The value is a factor applied to the base model's or scenario's value.
    Scale,
}

/// A grid of values (`grid:`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values, ≥ 1 (`from` alone when 1).
    pub steps: usize,
    /// Equal ratios instead of equal differences (both ends > 0).
    #[serde(default)]
    pub log: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParameter {
    path: String,
    #[serde(default)]
    values: Option<Vec<f64>>,
    #[serde(default)]
    grid: Option<Grid>,
    // `{ uniform: { low, high } }`: a one-key map names the variant.
    #[serde(default, with = "serde_yaml::with::singleton_map")]
    distribution: Option<Distribution>,
    #[serde(default)]
    mode: Mode,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStudy {
    #[serde(default)]
    description: Option<String>,
    scenario: PathBuf,
    #[serde(default)]
    design: Combination,
    #[serde(default)]
    samples: Option<usize>,
    #[serde(default)]
    sampling: Sampling,
    #[serde(default)]
    seed: u64,
    parameters: Vec<RawParameter>,
}

/// Where a parameter's values come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// Listed values.
    Values(Vec<f64>),
    /// A grid.
    Grid(Grid),
    /// Samples of a distribution.
    Distribution(Distribution),
}

/// One varied parameter.
#[derive(Debug, Clone)]
pub struct Parameter {
    /// The path as written (`model.muscles.biceps.max_isometric_force`); the table's column name.
    pub name: String,
    /// The parsed path.
    pub path: ParamPath,
    /// Values, grid or distribution.
    pub source: Source,
    /// Absolute values or scale factors.
    pub mode: Mode,
    /// Line of the parameter's `path:` in the study file.
    pub line: Option<usize>,
    /// The base model's or scenario's value (`None`: the field is absent there).
    pub base: Option<f64>,
}

/// One run of a study: its index and the value of every parameter (after
/// scaling: the value the model or scenario gets).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// 0-based index in the design.
    pub index: usize,
    /// One value per parameter, in the study's parameter order.
    pub values: Vec<f64>,
}

/// A run's resolved inputs: the model and scenario YAML with the overrides applied.
#[derive(Debug, Clone)]
pub struct ResolvedRun {
    /// The run.
    pub spec: RunSpec,
    /// Model YAML text.
    pub model_yaml: String,
    /// Scenario YAML text.
    pub scenario_yaml: String,
    /// Hex SHA-256 of the resolved model YAML, the URDF and the resolved scenario YAML.
    pub hash: String,
}

/// A loaded study: the base files, the parameters and the runs.
#[derive(Debug, Clone)]
pub struct Study {
    /// The study file.
    pub file: PathBuf,
    /// Its name (file stem).
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// The base scenario, as named (resolved against the study file's directory).
    pub scenario_path: PathBuf,
    /// The model the scenario names (resolved against the scenario's directory).
    pub model_path: PathBuf,
    /// The URDF the model names (resolved against the model's directory).
    pub urdf_path: PathBuf,
    /// URDF text (not varied).
    pub urdf_text: String,
    /// Parsed base scenario.
    pub scenario: Value,
    /// Parsed base model.
    pub model: Value,
    /// The varied parameters.
    pub parameters: Vec<Parameter>,
    /// How they combine.
    pub design: Combination,
    /// Seed of the sampled values.
    pub seed: u64,
    /// Every run, in index order.
    pub runs: Vec<RunSpec>,
}

/// Most runs a study may expand to.
pub const MAX_RUNS: usize = 1_000_000;

fn read(path: &Path) -> Result<String, StudyError> {
    std::fs::read_to_string(path).map_err(|e| StudyError::io(path, e))
}

/// 1-based lines of the `path:` keys of the study file, in order (the
/// parameters' lines; block and flow style both).
fn path_lines(text: &str) -> Vec<usize> {
    let mut lines = Vec::new();
    let mut in_params = false;
    for (i, line) in text.lines().enumerate() {
        let code = line.split(" #").next().unwrap_or("");
        if !line.starts_with([' ', '-', '\t']) && !line.trim().is_empty() && !line.trim_start().starts_with('#') {
            in_params = code.trim_start().starts_with("parameters:");
        }
        if !in_params {
            continue;
        }
        let bytes = code.as_bytes();
        let mut from = 0;
        while let Some(k) = code[from..].find("path:") {
            let at = from + k;
            if at == 0 || matches!(bytes[at - 1], b' ' | b'-' | b'{' | b',' | b'\t') {
                lines.push(i + 1);
            }
            from = at + 5;
        }
    }
    lines
}

/// The YAML of `path`, parsed.
fn parse_yaml(path: &Path, text: &str) -> Result<Value, StudyError> {
    serde_yaml::from_str(text).map_err(|e| {
        StudyError::invalid(path, e.location().map(|l| l.line()), "<file>", "YAML", e.to_string())
    })
}

/// The string at a top-level key of a document.
fn top_string(doc: &Value, key: &str, file: &Path) -> Result<PathBuf, StudyError> {
    doc.get(key).and_then(Value::as_str).map(PathBuf::from).ok_or_else(|| {
        StudyError::invalid(file, None, key, "a file name", doc.get(key).map_or("nothing".into(), crate::overrides::kind))
    })
}

impl Study {
    /// Reads a study file, the scenario, model and URDF it builds on, checks
    /// every parameter path against them and expands the design into runs.
    /// Values are not yet checked by the model and scenario validation (the
    /// runner does that for every run before any starts).
    pub fn load(file: &Path) -> Result<Study, StudyError> {
        let text = read(file)?;
        let raw: RawStudy = serde_yaml::from_str(&text).map_err(|e| {
            let msg = e.to_string();
            let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
            StudyError::invalid(file, e.location().map(|l| l.line()), "<study>", "a study (docs/studies.md)", msg)
        })?;
        let dir = file.parent().unwrap_or(Path::new(""));
        let scenario_path = dir.join(&raw.scenario);
        let scenario_text = read(&scenario_path)?;
        let scenario = parse_yaml(&scenario_path, &scenario_text)?;
        let model_path = scenario_path.parent().unwrap_or(Path::new("")).join(top_string(&scenario, "model", &scenario_path)?);
        let model_text = read(&model_path)?;
        let model = parse_yaml(&model_path, &model_text)?;
        let urdf_path = model_path.parent().unwrap_or(Path::new("")).join(top_string(&model, "urdf", &model_path)?);
        let urdf_text = read(&urdf_path)?;

        let lines = path_lines(&text);
        let line_of = |i: usize| lines.get(i).copied();
        if raw.parameters.is_empty() {
            return Err(StudyError::invalid(file, None, "parameters", "at least one parameter", "none"));
        }
        let mut parameters = Vec::new();
        for (i, p) in raw.parameters.into_iter().enumerate() {
            let field = format!("parameters[{i}]");
            let bad = |what: &str, expected: String, found: String| StudyError::invalid(file, line_of(i), format!("{field}{what}"), expected, found);
            let path = ParamPath::parse(&p.path).map_err(|e| bad(".path", e, format!("`{}`", p.path)))?;
            if parameters.iter().any(|q: &Parameter| q.name == p.path) {
                return Err(bad(".path", "each path once".into(), format!("`{}` again", p.path)));
            }
            let root = match path.document {
                Document::Model => &model,
                Document::Scenario => &scenario,
            };
            let base = path.get(root).map_err(|e| bad(".path", e, format!("`{}`", p.path)))?;
            if p.mode == Mode::Scale && base.is_none() {
                return Err(bad(".mode", format!("a value at `{}` to scale (the base file has none)", p.path), "scale".into()));
            }
            let source = match (p.values, p.grid, p.distribution) {
                (Some(v), None, None) if !v.is_empty() && v.iter().all(|x| x.is_finite()) => Source::Values(v),
                (Some(v), None, None) => return Err(bad(".values", "a non-empty list of finite numbers".into(), format!("{v:?}"))),
                (None, Some(g), None) => {
                    if g.steps == 0 || !g.from.is_finite() || !g.to.is_finite() || (g.log && (g.from <= 0.0 || g.to <= 0.0)) {
                        return Err(bad(".grid", "steps ≥ 1 and finite ends (> 0 with log: true)".into(), format!("from {} to {} in {} steps", g.from, g.to, g.steps)));
                    }
                    Source::Grid(g)
                }
                (None, None, Some(d)) => {
                    d.check().map_err(|e| bad(".distribution", e, format!("{d:?}")))?;
                    Source::Distribution(d)
                }
                _ => return Err(bad("", "exactly one of `values`, `grid` or `distribution`".into(), "none or several".into())),
            };
            parameters.push(Parameter { name: p.path, path, source, mode: p.mode, line: line_of(i), base });
        }
        let runs = expand(file, &parameters, raw.design, raw.samples, raw.sampling, raw.seed)?;
        let name = file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "study".into());
        Ok(Study {
            file: file.to_path_buf(),
            name,
            description: raw.description,
            scenario_path,
            model_path,
            urdf_path,
            urdf_text,
            scenario,
            model,
            parameters,
            design: raw.design,
            seed: raw.seed,
            runs,
        })
    }

    /// The runs whose index is `shard` modulo `of` (`0 ≤ shard < of`).
    pub fn shard(&self, shard: usize, of: usize) -> Vec<usize> {
        (0..self.runs.len()).filter(|i| i % of.max(1) == shard).collect()
    }

    /// Run `index` with its overrides applied. An error names the study
    /// file's line of the offending parameter.
    pub fn resolve(&self, index: usize) -> Result<ResolvedRun, StudyError> {
        let spec = self.runs[index].clone();
        let (mut model, mut scenario) = (self.model.clone(), self.scenario.clone());
        for (p, &v) in self.parameters.iter().zip(&spec.values) {
            let root = match p.path.document {
                Document::Model => &mut model,
                Document::Scenario => &mut scenario,
            };
            p.path.set(root, v).map_err(|e| StudyError::invalid(&self.file, p.line, &p.name, e, format!("{v} in run {index}")))?;
        }
        let dump = |v: &Value| serde_yaml::to_string(v).expect("a parsed YAML value serializes");
        let (model_yaml, scenario_yaml) = (dump(&model), dump(&scenario));
        let hash = run_hash(&model_yaml, &self.urdf_text, &scenario_yaml);
        Ok(ResolvedRun { spec, model_yaml, scenario_yaml, hash })
    }
}

/// Hex SHA-256 identifying a run: the resolved model YAML, the URDF and the
/// resolved scenario YAML, each followed by a NUL byte.
pub fn run_hash(model_yaml: &str, urdf: &str, scenario_yaml: &str) -> String {
    let mut h = Sha256::new();
    for part in [model_yaml, urdf, scenario_yaml] {
        h.update(part.as_bytes());
        h.update([0u8]);
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// A parameter's value list for `n` samples (distributions: from `p`).
fn levels(p: &Parameter, probabilities: Option<&[f64]>) -> Vec<f64> {
    let raw = match &p.source {
        Source::Values(v) => v.clone(),
        Source::Grid(g) => design::grid(g.from, g.to, g.steps, g.log),
        Source::Distribution(d) => probabilities.unwrap_or(&[]).iter().map(|&u| d.quantile(u)).collect(),
    };
    match p.mode {
        Mode::Absolute => raw,
        Mode::Scale => raw.iter().map(|f| f * p.base.unwrap_or(f64::NAN)).collect(),
    }
}

/// The design's runs.
fn expand(file: &Path, params: &[Parameter], design: Combination, samples: Option<usize>, sampling: Sampling, seed: u64) -> Result<Vec<RunSpec>, StudyError> {
    let sampled: Vec<usize> = (0..params.len()).filter(|&i| matches!(params[i].source, Source::Distribution(_))).collect();
    let n = match (samples, sampled.is_empty()) {
        (Some(0), _) => return Err(StudyError::invalid(file, None, "samples", "a number of samples ≥ 1", "0")),
        (Some(n), _) => n,
        (None, false) => return Err(StudyError::invalid(file, None, "samples", "the number of samples of the `distribution` parameters", "none")),
        (None, true) => 0,
    };
    let mut rng = Prng::new(seed);
    let probs = match design {
        Combination::Joint => design::probabilities(&mut rng, sampling, sampled.len(), n),
        // Factorial: each sampled parameter gets its own n samples, one dimension each.
        Combination::Factorial => (0..sampled.len()).flat_map(|_| design::probabilities(&mut rng, sampling, 1, n)).collect(),
    };
    let level_lists: Vec<Vec<f64>> = params
        .iter()
        .enumerate()
        .map(|(i, p)| levels(p, sampled.iter().position(|&s| s == i).map(|k| probs[k].as_slice())))
        .collect();
    let rows = match design {
        Combination::Factorial => {
            let count = level_lists.iter().try_fold(1usize, |acc, l| acc.checked_mul(l.len()).filter(|&c| c <= MAX_RUNS));
            if count.is_none() {
                return Err(StudyError::invalid(file, None, "parameters", format!("at most {MAX_RUNS} runs"), "a larger factorial design"));
            }
            design::factorial(&level_lists)
        }
        Combination::Joint => {
            let n = if sampled.is_empty() { samples.unwrap_or(level_lists[0].len()) } else { n };
            for (i, l) in level_lists.iter().enumerate() {
                if l.len() != n {
                    return Err(StudyError::invalid(file, params[i].line, format!("parameters[{i}]"), format!("{n} values (design: joint takes run k's value from every parameter's k-th)"), format!("{} values", l.len())));
                }
            }
            if n > MAX_RUNS {
                return Err(StudyError::invalid(file, None, "samples", format!("at most {MAX_RUNS} runs"), n.to_string()));
            }
            (0..n).map(|k| level_lists.iter().map(|l| l[k]).collect()).collect()
        }
    };
    Ok(rows.into_iter().enumerate().map(|(index, values)| RunSpec { index, values }).collect())
}
