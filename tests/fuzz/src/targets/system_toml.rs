//! The TOML system loader: `System::load` on a generated system file next to a pool of
//! real and broken FMUs (see [`crate::fmus`]) and CSV input files, with command-line
//! overrides read from the file's leading `#!` lines:
//!
//! ```text
//! #! stop-time 2.5
//! #! step 0.001
//! #! algorithm gauss-seidel
//! #! threads never
//! #! set mass1.k=3      (parsed by ParameterOverride::from_str)
//! ```
//!
//! Properties: no panic, no hang; a refused file gets an error naming it; a loaded system
//! keeps its invariants (finite times with a step that fits the run, an order that is a
//! permutation, references to existing instances), `check_setting` answers for any
//! setting, and a system without CSV inputs exported as SSP loads back the same.

use std::path::{Path, PathBuf};

use fmi2::model_description::{BaseType, Causality};
use master::load::{Overrides, ParameterOverride};
use master::system::{AlgorithmKind, System, Threads};

use crate::fmus::{Pool, PoolFmu};
use crate::harness::{Target, Verdict};
use crate::rng::Rng;
use crate::values;

/// Instance names the generators use (the CSV files' columns name some of them).
const INSTANCES: &[&str] = &["mass1", "mass2", "beam", "car", "flow", "t", "a.b", ""];

/// The keys a system file knows, and some it does not.
const KEYS: &[&str] = &[
    "start_time",
    "stop_time",
    "step",
    "algorithm",
    "parallel",
    "initial_exchange",
    "order",
    "outputs",
    "instance",
    "connection",
    "input",
    "name",
    "fmu",
    "parameters",
    "from",
    "to",
    "gain",
    "offset",
    "file",
    "unknown_key",
];

/// Tokens for byte-level mutations of TOML text.
const TOKENS: &[&str] = &[
    "[[instance]]\n",
    "[[connection]]\n",
    "[[input]]\n",
    "[instance]\n",
    "= ",
    "\"",
    "'",
    "\"\"\"",
    "{",
    "}",
    "[",
    "]",
    ",",
    ".",
    "\n",
    "#",
    "\\u0000",
    "\\",
    "nan",
    "inf",
    "1e-300",
    "1e300",
    "step = 1e-9\n",
    "stop_time = 1e12\n",
    "#! set mass1.k=",
    "#! step ",
    "#! stop-time ",
];

/// CSV input files next to the system file, by name.
const CSV_FILES: &[(&str, &str)] = &[
    (
        "forces.csv",
        "time,mass1.force,mass2.force\n0,0,0\n0.5,1,-1\n1,0,0\n",
    ),
    ("force1.csv", "time,mass1.force\n0,0\n0.5,1\n0.5,2\n1,0\n"),
    (
        "typed.csv",
        "time,t.u_real,t.u_discrete,t.u_int,t.u_bool,t.u_enum\n0,0,0,1,0,1\n0.5,1,2,2,1,3\n1,1,2,2,1,3\n",
    ),
    ("string.csv", "time,t.u_string\n0,1\n"),
    ("bad.csv", "time,mass1.force\n0,x\n"),
    ("empty.csv", ""),
];

/// Hand-written seeds for what the scenarios do not use: every base type, a Gauss-Seidel
/// order, outputs, a single-instance FMU used twice.
const EXTRA_SEEDS: &[&str] = &[
    r#"stop_time = 1.0
step = 0.1
outputs = ["t.y_real", "t.y_int", "t.y_bool", "t.y_enum", "t.y_string"]

[[instance]]
name = "t"
fmu = "Typed.fmu"
parameters = { p_real = 2.0, p_int = 3, p_bool = true, p_enum = 2, p_string = "s", length = 1.5 }

[[input]]
file = "typed.csv"
"#,
    r#"stop_time = 1.0
step = 0.25
algorithm = "gauss-seidel"
order = ["mass2", "mass1"]
parallel = false
initial_exchange = false

[[instance]]
name = "mass1"
fmu = "Oscillator.fmu"

[[instance]]
name = "mass2"
fmu = "Once.fmu"

[[connection]]
from = "mass1.x"
to = "mass2.force"
gain = -2.0
offset = 0.5

[[input]]
file = "force1.csv"
"#,
];

/// The TOML system loader target.
pub struct SystemToml {
    pool: Pool,
    seeds: Vec<String>,
    seed_bytes: Vec<Vec<u8>>,
    file: PathBuf,
    exported: PathBuf,
}

impl Target for SystemToml {
    const NAME: &'static str = "system_toml";
    const EXTENSION: &'static str = "toml";

    fn new(work: &Path) -> Result<Self, String> {
        let pool = Pool::install(work)?;
        let root = e2e::artifacts::workspace_root();
        for name in ["oscillator-force.csv", "vehicle-aero.csv"] {
            std::fs::copy(root.join("scenarios").join(name), work.join(name))
                .map_err(|e| format!("{name}: {e}"))?;
        }
        for (name, text) in CSV_FILES {
            std::fs::write(work.join(name), text).map_err(|e| format!("{name}: {e}"))?;
        }
        let (seeds, must_load) = seeds(&root, &pool)?;
        let mut target = Self {
            pool,
            seed_bytes: seeds.iter().map(|s| s.clone().into_bytes()).collect(),
            seeds,
            file: work.join("system.toml"),
            exported: work.join("exported.ssp"),
        };
        for seed in must_load {
            if target.check(seed.as_bytes())? != Verdict::Accepted {
                return Err(format!("a seed is refused:\n{seed}"));
            }
        }
        Ok(target)
    }

    fn generate(&mut self, rng: &mut Rng) -> Vec<u8> {
        let mut text = match rng.below(3) {
            0 => generated(rng, &self.pool),
            _ => rng.pick(&self.seeds).clone(),
        };
        if rng.one_in(2) {
            if let Ok(mut table) = text.parse::<toml::Table>() {
                for _ in 0..rng.small_count(4) {
                    mutate_table(rng, &mut table, &self.pool);
                }
                text = toml::to_string(&table).unwrap_or(text);
            }
        }
        if rng.one_in(4) {
            text = overrides_header(rng, &self.pool) + &text;
        }
        let mut bytes = text.into_bytes();
        if rng.one_in(3) {
            crate::mutate::mutate(rng, &mut bytes, TOKENS, &self.seed_bytes, 4);
        }
        bytes
    }

    fn check(&mut self, input: &[u8]) -> Result<Verdict, String> {
        let overrides = overrides(input)?;
        std::fs::write(&self.file, input).map_err(|e| format!("{}: {e}", self.file.display()))?;
        let system = match System::load(&self.file, &overrides) {
            Err(e) => return refused(&e.to_string(), &self.file),
            Ok(system) => system,
        };
        check_system(&system)?;
        let mut rng = Rng::new(hash(input));
        for _ in 0..4 {
            let setting = random_setting(&mut rng, &system, &self.pool);
            if let Err(message) = system.check_setting(&setting) {
                if message.trim().is_empty() {
                    return Err("check_setting refused a setting with an empty message".into());
                }
            }
        }
        if system.signals.is_empty() && rng.one_in(12) {
            check_ssp_round_trip(&system, &self.exported)?;
        }
        Ok(Verdict::Accepted)
    }
}

/// The scenarios (FMU paths pointed at the pool) and the extra seeds; the second list holds
/// those that must load, as every one whose FMUs are all loadable pool FMUs does.
fn seeds(root: &Path, pool: &Pool) -> Result<(Vec<String>, Vec<String>), String> {
    let mut seeds = Vec::new();
    let mut must_load = Vec::new();
    let dir = root.join("scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    for path in files {
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let pointed = text.replace("\"../target/fmu/", "\"");
        let all_in_pool = pointed
            .parse::<toml::Table>()
            .map_err(|e| format!("{}: {e}", path.display()))?
            .get("instance")
            .and_then(|i| i.as_array())
            .into_iter()
            .flatten()
            .filter_map(|i| i.get("fmu")?.as_str())
            .all(|fmu| pool.get(fmu).is_some_and(|f| f.loads));
        if all_in_pool {
            must_load.push(pointed.clone());
        }
        seeds.push(pointed);
    }
    for extra in EXTRA_SEEDS {
        must_load.push(extra.to_string());
        seeds.push(extra.to_string());
    }
    Ok((seeds, must_load))
}

/// A refusal must name the file and say something.
pub fn refused(message: &str, file: &Path) -> Result<Verdict, String> {
    let named = format!("{}: ", file.display());
    match message.strip_prefix(&named) {
        Some(rest) if !rest.trim().is_empty() => Ok(Verdict::Refused),
        _ => Err(format!(
            "the error does not name the file or says nothing: {message}"
        )),
    }
}

/// The `#!` lines at the start of the input as overrides.
fn overrides(input: &[u8]) -> Result<Overrides, String> {
    let mut overrides = Overrides::default();
    let text = String::from_utf8_lossy(input);
    for line in text.lines().map_while(|l| l.strip_prefix("#! ")) {
        let (key, value) = line.split_once(' ').unwrap_or((line, ""));
        match key {
            "stop-time" => overrides.stop_time = value.trim().parse().ok(),
            "step" => overrides.step = value.trim().parse().ok(),
            "algorithm" => overrides.algorithm = value.trim().parse::<AlgorithmKind>().ok(),
            "threads" => {
                overrides.threads = match value.trim() {
                    "always" => Some(Threads::Always),
                    "never" => Some(Threads::Never),
                    "auto" => Some(Threads::Auto),
                    _ => None,
                }
            }
            "set" => match value.parse::<ParameterOverride>() {
                Ok(setting) => overrides.parameters.push(setting),
                Err(message) if message.trim().is_empty() => {
                    return Err(format!("--set {value}: refused with an empty message"));
                }
                Err(_) => {}
            },
            _ => {}
        }
    }
    Ok(overrides)
}

/// What every loaded system must hold.
pub fn check_system(system: &System) -> Result<(), String> {
    let (start, stop, step) = (system.start_time, system.stop_time, system.step);
    if !(start.is_finite() && stop.is_finite() && stop > start) {
        return Err(format!("loaded with start {start} s and stop {stop} s"));
    }
    if !(step.is_finite() && step > 0.0 && step <= stop - start) {
        return Err(format!(
            "loaded with step {step} s for a run from {start} to {stop} s"
        ));
    }
    let count = system.instances.len();
    if count == 0 {
        return Err("loaded without instances".into());
    }
    let mut order = system.order.clone();
    order.sort_unstable();
    if order != (0..count).collect::<Vec<_>>() {
        return Err(format!(
            "the order {:?} is not a permutation of {count} instances",
            system.order
        ));
    }
    let references = system
        .connections
        .iter()
        .flat_map(|c| [&c.from, &c.to])
        .chain(&system.outputs)
        .chain(system.signals.iter().map(|s| &s.variable));
    for variable in references {
        if variable.instance >= count {
            return Err(format!(
                "{} refers to instance {} of {count}",
                variable.path, variable.instance
            ));
        }
    }
    Ok(())
}

/// Exported as SSP and loaded back, a system keeps its instances, connections, start
/// values and times.
fn check_ssp_round_trip(system: &System, package: &Path) -> Result<(), String> {
    if let Err(e) = master::ssp::export(system, package) {
        return Err(format!(
            "a loaded system without CSV inputs cannot be exported: {e}"
        ));
    }
    let back = System::load(package, &Overrides::default())
        .map_err(|e| format!("an exported system does not load back: {e}"))?;
    let names = |s: &System| {
        s.instances
            .iter()
            .map(|i| i.name.clone())
            .collect::<Vec<_>>()
    };
    let starts = |s: &System| {
        s.instances
            .iter()
            .map(|i| i.start_values.len())
            .collect::<Vec<_>>()
    };
    let times = |s: &System| [s.start_time, s.stop_time, s.step].map(f64::to_bits);
    let connections = |s: &System| {
        s.connections
            .iter()
            .map(|c| {
                (
                    c.from.path.clone(),
                    c.to.path.clone(),
                    c.gain.to_bits(),
                    c.offset.to_bits(),
                )
            })
            .collect::<Vec<_>>()
    };
    if names(system) != names(&back)
        || starts(system) != starts(&back)
        || times(system) != times(&back)
        || connections(system) != connections(&back)
        || system.order != back.order
        || system.algorithm != back.algorithm
    {
        return Err(format!(
            "the SSP round trip changed the system: instances {:?} -> {:?}, start values {:?} -> {:?}, times {:?} -> {:?}, connections {:?} -> {:?}",
            names(system),
            names(&back),
            starts(system),
            starts(&back),
            [system.start_time, system.stop_time, system.step],
            [back.start_time, back.stop_time, back.step],
            connections(system),
            connections(&back)
        ));
    }
    Ok(())
}

/// FNV-1a of the input: the seed of the checks' own random choices, so a saved input
/// replays the same checks.
fn hash(input: &[u8]) -> u64 {
    input.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// A `--set` for `check_setting`: mostly a variable of one of the system's instances.
fn random_setting(rng: &mut Rng, system: &System, pool: &Pool) -> ParameterOverride {
    let instance = rng.pick(&system.instances);
    let file = instance
        .fmu_path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let variable = pool
        .get(&file)
        .filter(|f| !f.variables.is_empty())
        .map(|f| rng.pick(&f.variables).clone());
    ParameterOverride {
        instance: if rng.one_in(8) {
            values::string(rng)
        } else {
            instance.name.clone()
        },
        variable: match variable {
            Some(v) if !rng.one_in(8) => v.name,
            _ => values::string(rng),
        },
        value: random_value(rng, None),
    }
}

/// A TOML value: of `kind` mostly, when given, else of any type.
fn random_value(rng: &mut Rng, kind: Option<BaseType>) -> toml::Value {
    let kind = match kind {
        Some(kind) if !rng.one_in(6) => Some(kind),
        _ => None,
    };
    match kind.map_or(rng.below(7), |k| match k {
        BaseType::Real => 0,
        BaseType::Integer | BaseType::Enumeration => 1,
        BaseType::Boolean => 2,
        BaseType::String => 3,
    }) {
        0 => toml::Value::Float(values::number(rng).parse().unwrap_or(0.5)),
        1 => toml::Value::Integer(match rng.below(3) {
            0 => rng.between(0, 4) as i64,
            1 => values::number(rng).parse().unwrap_or(-1),
            _ => rng.next_u64() as i64,
        }),
        2 => toml::Value::Boolean(rng.one_in(2)),
        3 => toml::Value::String(values::string(rng)),
        4 => toml::Value::Array((0..rng.below(3)).map(|_| random_value(rng, None)).collect()),
        5 => {
            let mut table = toml::Table::new();
            table.insert(rng.pick(KEYS).to_string(), toml::Value::Integer(1));
            toml::Value::Table(table)
        }
        _ => "1979-05-27T07:32:00Z"
            .parse()
            .map(toml::Value::Datetime)
            .unwrap_or(toml::Value::Boolean(false)),
    }
}

/// Times (s) at the edges of a run's length: long runs, tiny steps, and steps that are
/// powers of two (exact in binary, so no rounding ends a walk over the steps early).
const TIMES: &[f64] = &[
    0.5,
    0.25,
    0.0009765625,
    9.313225746154785e-10,
    1e-9,
    1e-300,
    1e7,
    4e8,
    1e9,
    1e12,
    1e300,
    -1.0,
    0.0,
];

/// A sane time in seconds mostly, an edge or interesting number otherwise.
fn time_value(rng: &mut Rng, sane: f64) -> toml::Value {
    match rng.below(8) {
        0 => random_value(rng, None),
        1 => toml::Value::Float(values::number(rng).parse().unwrap_or(sane)),
        2 | 3 => toml::Value::Float(*rng.pick(TIMES)),
        _ => toml::Value::Float(sane),
    }
}

/// `instance.variable` naming a variable of `fmu` with `causality` mostly.
fn variable_path(rng: &mut Rng, instance: &str, fmu: &PoolFmu, causality: Causality) -> String {
    let matching: Vec<&str> = fmu
        .variables
        .iter()
        .filter(|v| v.causality == causality || rng.one_in(10))
        .map(|v| v.name.as_str())
        .collect();
    let variable = if matching.is_empty() || rng.one_in(10) {
        values::string(rng)
    } else {
        rng.pick(&matching).to_string()
    };
    format!("{instance}.{variable}")
}

/// A system file from scratch: instances of pool FMUs with parameters of their own
/// variables (values of the variable's type mostly), connections from outputs to inputs,
/// CSV inputs, outputs, an order, and the top-level settings.
fn generated(rng: &mut Rng, pool: &Pool) -> String {
    let loadable: Vec<&PoolFmu> = pool.loadable().collect();
    let count = if rng.one_in(10) { 0 } else { rng.between(1, 3) };
    let mut instances: Vec<(String, &PoolFmu)> = Vec::new();
    let mut tables = Vec::new();
    for default_name in &INSTANCES[..count] {
        let name = if rng.one_in(6) {
            rng.pick(INSTANCES).to_string()
        } else {
            default_name.to_string()
        };
        let fmu = if rng.one_in(8) {
            rng.pick(&pool.fmus)
        } else {
            *rng.pick(&loadable)
        };
        let mut parameters = toml::Table::new();
        for _ in 0..rng.between(0, 4) {
            if fmu.variables.is_empty() {
                break;
            }
            let variable = rng.pick(&fmu.variables);
            if variable.causality == Causality::Parameter || rng.one_in(4) {
                parameters.insert(
                    variable.name.clone(),
                    random_value(rng, Some(variable.kind)),
                );
            }
        }
        let mut table = toml::Table::new();
        table.insert("name".into(), toml::Value::String(name.clone()));
        table.insert("fmu".into(), toml::Value::String(fmu.file.clone()));
        if !parameters.is_empty() {
            table.insert("parameters".into(), toml::Value::Table(parameters));
        }
        tables.push(toml::Value::Table(table));
        instances.push((name, fmu));
    }
    let mut file = toml::Table::new();
    file.insert("stop_time".into(), time_value(rng, 1.0));
    file.insert("step".into(), time_value(rng, 0.1));
    if rng.one_in(3) {
        file.insert("start_time".into(), time_value(rng, 0.0));
    }
    if rng.one_in(3) {
        let algorithm = *rng.pick(&["jacobi", "gauss-seidel", "newton"]);
        file.insert("algorithm".into(), toml::Value::String(algorithm.into()));
    }
    if rng.one_in(4) {
        let parallel = match rng.below(4) {
            0 => toml::Value::Boolean(true),
            1 => toml::Value::Boolean(false),
            2 => toml::Value::String("auto".into()),
            _ => random_value(rng, None),
        };
        file.insert("parallel".into(), parallel);
    }
    if rng.one_in(4) {
        file.insert(
            "initial_exchange".into(),
            toml::Value::Boolean(rng.one_in(2)),
        );
    }
    if !instances.is_empty() && rng.one_in(3) {
        let mut order: Vec<toml::Value> = instances
            .iter()
            .map(|(n, _)| toml::Value::String(n.clone()))
            .collect();
        for _ in 0..order.len() {
            let (a, b) = (rng.below(order.len()), rng.below(order.len()));
            order.swap(a, b);
        }
        if rng.one_in(4) {
            order.pop();
        }
        file.insert("order".into(), toml::Value::Array(order));
    }
    if !instances.is_empty() && rng.one_in(3) {
        let outputs = (0..rng.between(0, 3))
            .map(|_| {
                let (name, fmu) = rng.pick(&instances);
                toml::Value::String(variable_path(rng, name, fmu, Causality::Output))
            })
            .collect();
        file.insert("outputs".into(), toml::Value::Array(outputs));
    }
    file.insert("instance".into(), toml::Value::Array(tables));
    if !instances.is_empty() {
        let mut connections = Vec::new();
        for _ in 0..rng.between(0, 3) {
            let (from, from_fmu) = rng.pick(&instances);
            let (to, to_fmu) = rng.pick(&instances);
            let mut table = toml::Table::new();
            table.insert(
                "from".into(),
                toml::Value::String(variable_path(rng, from, from_fmu, Causality::Output)),
            );
            table.insert(
                "to".into(),
                toml::Value::String(variable_path(rng, to, to_fmu, Causality::Input)),
            );
            for key in ["gain", "offset"] {
                if rng.one_in(3) {
                    table.insert(key.into(), time_value(rng, 2.0));
                }
            }
            connections.push(toml::Value::Table(table));
        }
        if !connections.is_empty() {
            file.insert("connection".into(), toml::Value::Array(connections));
        }
    }
    if rng.one_in(4) {
        let names: Vec<&str> = CSV_FILES
            .iter()
            .map(|(n, _)| *n)
            .chain(["oscillator-force.csv", "vehicle-aero.csv", "missing.csv"])
            .collect();
        let mut table = toml::Table::new();
        table.insert(
            "file".into(),
            toml::Value::String(rng.pick(&names).to_string()),
        );
        file.insert(
            "input".into(),
            toml::Value::Array(vec![toml::Value::Table(table)]),
        );
    }
    toml::to_string(&file).unwrap_or_default()
}

/// Changes one place of a parsed system file: a value replaced, a key added or removed,
/// an array element copied or removed.
fn mutate_table(rng: &mut Rng, table: &mut toml::Table, pool: &Pool) {
    if table.is_empty() || rng.one_in(4) {
        let key = rng.pick(KEYS).to_string();
        let value = match key.as_str() {
            "fmu" => toml::Value::String(rng.pick(&pool.fmus).file.clone()),
            _ => random_value(rng, None),
        };
        table.insert(key, value);
        return;
    }
    let keys: Vec<String> = table.keys().cloned().collect();
    let key = rng.pick(&keys).clone();
    let Some(value) = table.get_mut(&key) else {
        return;
    };
    match value {
        toml::Value::Table(inner) if !rng.one_in(4) => mutate_table(rng, inner, pool),
        toml::Value::Array(items) if !items.is_empty() && !rng.one_in(4) => {
            let index = rng.below(items.len());
            match rng.below(3) {
                0 => {
                    let copy = items[index].clone();
                    items.push(copy);
                }
                1 => {
                    items.remove(index);
                }
                _ => match &mut items[index] {
                    toml::Value::Table(inner) => mutate_table(rng, inner, pool),
                    other => *other = random_value(rng, None),
                },
            }
        }
        _ => {
            if rng.one_in(5) {
                table.remove(&key);
            } else {
                table.insert(key, random_value(rng, None));
            }
        }
    }
}

/// `#!` override lines: times, algorithm, threads and `--set`s of pool variables.
fn overrides_header(rng: &mut Rng, pool: &Pool) -> String {
    let mut header = String::new();
    for _ in 0..rng.small_count(4) {
        header += &match rng.below(5) {
            0 => format!("#! stop-time {:?}\n", rng.pick(TIMES)),
            1 if rng.one_in(2) => format!("#! step {:?}\n", rng.pick(TIMES)),
            1 => format!("#! step {}\n", values::number(rng)),
            2 => format!(
                "#! algorithm {}\n",
                rng.pick(&["jacobi", "gauss-seidel", "x"])
            ),
            3 => format!("#! threads {}\n", rng.pick(&["always", "never", "auto"])),
            _ => {
                let fmu = rng.pick(&pool.fmus);
                let variable = fmu
                    .variables
                    .first()
                    .map(|_| rng.pick(&fmu.variables).name.clone())
                    .unwrap_or_else(|| values::string(rng));
                let value = match rng.below(3) {
                    0 => values::number(rng),
                    1 => values::string(rng),
                    _ => random_value(rng, None).to_string(),
                };
                format!(
                    "#! set {}.{variable}={}\n",
                    rng.pick(INSTANCES),
                    value.replace('\n', " ")
                )
            }
        };
    }
    header
}
