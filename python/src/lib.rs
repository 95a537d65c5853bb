//! `lumbar._native`: the Rust side of the Python package `lumbar`, a thin layer over the
//! facade crate. Each function takes the Python API's arguments, checks them as the command
//! line checks its flags (the same library checks, the same messages, named by the Python
//! argument), runs the library with the GIL released and returns plain data: JSON text from
//! the library's serialisers (`lumbar::report`, `lumbar::si_json`) or columns of numbers that
//! `lumbar/__init__.py` assembles into DataFrames. Everything is in SI (N, N m, mm, kPa).

use std::sync::Arc;

use lumbar::anatomy::scale::{AreaRule, PLAUSIBLE_STATURE_MM, Scaling};
use lumbar::anatomy::{AnatomyError, MuscleGroup, PerGroup, PerLevel, Subject};
use lumbar::geom::si::{Kilograms, Kilopascals, Newtons, Quantity, UnitSystem};
use lumbar::geom::{Angle, Pounds, Psi};
use lumbar::report::frames::{Columns, frame_json_with};
use lumbar::report::lift::{SummaryJson, load_json};
use lumbar::report::{Inputs, Solve, SolveReport, Used};
use lumbar::response::point::Defaulted;
use lumbar::response::{Input, ResponseError};
use lumbar::scenarios::ScenarioError;
use lumbar::scenarios::equalise::Equalisation;
use lumbar::scenarios::file::Reaction;
use lumbar::scenarios::lift::checks::UnitChecks;
use lumbar::scenarios::lift::{Dynamics, Lift, LiftSpec, Motion, Summary, WeightsRule};
use lumbar::scenarios::point::{LoadCase, PointResult, PointSolver, Start};
use lumbar::scenarios::response::{PointFields, PreparedPosture, describe};
use lumbar::scenarios::sweep::{Alpha0, Axis, SweepPoint, SweepSpec};
use lumbar::scenarios::units::{Fields, ForceFields, columns, force_columns};
use lumbar::statics::Weights;
use lumbar::studies::population::{self, Person, PopulationError, Sample, Sex, SexFilter};
use lumbar::studies::sweep::SweepError;
use pyo3::conversion::FromPyObjectOwned;
use pyo3::create_exception;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

create_exception!(
    lumbar,
    LumbarError,
    PyValueError,
    "Bad input to lumbar: the message names the argument, the value and the fix."
);
create_exception!(
    lumbar,
    InputError,
    LumbarError,
    "An argument is out of the model's range or malformed (the command line's `argument ...` errors)."
);
create_exception!(
    lumbar,
    SubjectError,
    LumbarError,
    "A subject file cannot be read or is invalid; the message names the file and the field."
);
create_exception!(
    lumbar,
    MotionError,
    LumbarError,
    "A motion (a lift's frames) cannot be read; the message names the line and the column."
);
create_exception!(
    lumbar,
    InfeasibleError,
    LumbarError,
    "No muscle activities satisfy the constraints (for example T_LIM too low for the load)."
);
create_exception!(
    lumbar,
    ModelError,
    LumbarError,
    "The model cannot be run on this input (a posture appendix A cannot place, say)."
);

/// Bad input, as the command line reports it.
enum Bad {
    /// `argument `NAME`: PROBLEM`.
    Argument(&'static str, String),
    Subject(String),
    Motion(String),
    Infeasible(String),
    Model(String),
}

impl From<Bad> for PyErr {
    fn from(b: Bad) -> PyErr {
        match b {
            Bad::Argument(arg, problem) => {
                InputError::new_err(format!("argument `{arg}`: {problem}"))
            }
            Bad::Subject(m) => SubjectError::new_err(m),
            Bad::Motion(m) => MotionError::new_err(m),
            Bad::Infeasible(m) => InfeasibleError::new_err(m),
            Bad::Model(m) => ModelError::new_err(m),
        }
    }
}

impl From<ScenarioError> for Bad {
    fn from(e: ScenarioError) -> Bad {
        Bad::Model(e.to_string())
    }
}

impl From<ResponseError> for Bad {
    fn from(e: ResponseError) -> Bad {
        Bad::Model(e.to_string())
    }
}

fn arg(name: &'static str, problem: impl Into<String>) -> Bad {
    Bad::Argument(name, problem.into())
}

/// A subject: the built-in reference, one read from a file, or one scaled.
#[pyclass(name = "Subject", module = "lumbar", frozen)]
#[derive(Clone)]
struct PySubject {
    inner: Arc<Subject>,
    /// How outputs name it: a path, or `reference (built in)`.
    origin: String,
}

impl PySubject {
    fn reference_subject() -> PySubject {
        PySubject {
            inner: Arc::new(lumbar::reference_subject()),
            origin: "reference (built in)".into(),
        }
    }
}

fn subject_or_reference(s: Option<&PySubject>) -> PySubject {
    s.cloned().unwrap_or_else(PySubject::reference_subject)
}

#[pymethods]
impl PySubject {
    /// The built-in reference subject: one adult male, 1758 mm and 77 kg, calibrated to the
    /// thesis's Table 8.1 (docs/reference-subject.md).
    #[staticmethod]
    fn reference() -> PySubject {
        PySubject::reference_subject()
    }

    /// A subject file (TOML, docs/subject-format.md). Raises SubjectError naming the file and
    /// the field when it cannot be read or is invalid.
    #[staticmethod]
    fn from_file(path: std::path::PathBuf) -> PyResult<PySubject> {
        let file = std::fs::File::open(&path)
            .map_err(|e| Bad::Subject(format!("cannot read `{}`: {e}", path.display())))?;
        // Read within the subject file's caps (1 MiB, lines of 64 KiB), as the command line.
        let s = Subject::from_reader(file)
            .map_err(|e| Bad::Subject(format!("{}: {e}", path.display())))?;
        Ok(PySubject {
            inner: Arc::new(s),
            origin: path.display().to_string(),
        })
    }

    /// A subject file's text (TOML), as read.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<PySubject> {
        let s = Subject::from_toml_str(text).map_err(|e| Bad::Subject(format!("<text>: {e}")))?;
        Ok(PySubject {
            inner: Arc::new(s),
            origin: "<text>".into(),
        })
    }

    /// A subject scaled to a stature (cm) and body mass (kg), as `lumbar subject scale`
    /// scales it: lengths by the stature ratio, segment masses by the mass ratio, muscle areas
    /// by `areas` (`mass^(2/3)`, `stature^2` or `unchanged`). `from_` is the subject scaled
    /// (default: the reference).
    #[staticmethod]
    #[pyo3(signature = (*, stature_cm, mass_kg, sex = "male", from_ = None, areas = "mass^(2/3)"))]
    fn scale(
        stature_cm: f64,
        mass_kg: f64,
        sex: &str,
        from_: Option<&PySubject>,
        areas: &str,
    ) -> PyResult<PySubject> {
        let source = subject_or_reference(from_);
        Ok(scaled(&source, stature_cm, mass_kg, sex, areas)?)
    }

    /// The subject's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_owned()
    }

    /// Stature, mm (None if the file does not state it).
    #[getter]
    fn stature_mm(&self) -> Option<f64> {
        self.inner.anthropometry().map(|a| a.stature_mm)
    }

    /// Body mass, kg (None if the file does not state it).
    #[getter]
    fn body_mass_kg(&self) -> Option<f64> {
        self.inner.anthropometry().map(|a| a.body_mass_kg)
    }

    /// Where the subject came from: its file's path, or `reference (built in)`.
    #[getter]
    fn origin(&self) -> String {
        self.origin.clone()
    }

    /// The subject file's text (TOML): `open("me.toml", "w").write(s.to_toml())`.
    fn to_toml(&self) -> String {
        self.inner.to_toml_string()
    }

    /// The summary `lumbar check` prints.
    fn summary(&self) -> String {
        self.inner.summary().to_string()
    }

    fn __repr__(&self) -> String {
        match self.inner.anthropometry() {
            Some(a) => format!(
                "Subject({:?}: {} mm, {} kg)",
                self.inner.name(),
                a.stature_mm,
                a.body_mass_kg
            ),
            None => format!("Subject({:?})", self.inner.name()),
        }
    }

    fn __reduce__(&self, py: Python<'_>) -> PyResult<(Py<PyAny>, (String, String))> {
        let cls = py.get_type::<PySubject>().getattr("_from_pickle")?.unbind();
        Ok((cls, (self.inner.to_toml_string(), self.origin.clone())))
    }

    /// Rebuilds a subject from its file's text (pickling, for Dask workers).
    #[staticmethod]
    fn _from_pickle(text: &str, origin: String) -> PyResult<PySubject> {
        let mut s = PySubject::from_toml(text)?;
        s.origin = origin;
        Ok(s)
    }
}

fn scaled(
    source: &PySubject,
    stature_cm: f64,
    mass_kg: f64,
    sex: &str,
    areas: &str,
) -> Result<PySubject, Bad> {
    if sex != "male" {
        return Err(arg(
            "sex",
            format!(
                "`{sex}`: the model's subjects are male (segment mass fractions and muscle \
                 areas by sex are not in the library); give \"male\""
            ),
        ));
    }
    let area_rule = AreaRule::from_name(areas).ok_or_else(|| {
        arg(
            "areas",
            format!("`{areas}` is not a rule; use mass^(2/3), stature^2 or unchanged"),
        )
    })?;
    let stature_mm = stature_cm * 10.0;
    let scaling = Scaling {
        stature_mm,
        body_mass_kg: mass_kg,
        area_rule,
    };
    let s = source.inner.scaled(&scaling).map_err(|e| match &e {
        AnatomyError::MissingAnthropometry { .. } => {
            Bad::Subject(format!("{}: {e}", source.origin))
        }
        AnatomyError::OutOfRange { field, .. } | AnatomyError::NonFinite { field, .. }
            if field.starts_with("stature") =>
        {
            let (lo, hi) = PLAUSIBLE_STATURE_MM;
            arg(
                "stature_cm",
                format!(
                    "{stature_cm} is a stature of {stature_mm} mm; an adult's is {} to {} cm \
                     ({lo} to {hi} mm)",
                    lo / 10.0,
                    hi / 10.0
                ),
            )
        }
        AnatomyError::OutOfRange { field, .. } if field == "body_mass_kg" => arg(
            "mass_kg",
            format!("{mass_kg} kg: a body mass must be positive"),
        ),
        AnatomyError::OutOfRange {
            field, value: bmi, ..
        } if field.starts_with("body mass index") => {
            let (lo, hi) = lumbar::anatomy::scale::PLAUSIBLE_BMI_KG_PER_M2;
            arg(
                "mass_kg",
                format!(
                    "{mass_kg} kg with a stature of {stature_cm} cm is a body mass index of \
                     {bmi:.1} kg/m^2; an adult's is {lo} to {hi} kg/m^2"
                ),
            )
        }
        _ => arg("mass_kg", format!("{mass_kg} kg: {e}")),
    })?;
    Ok(PySubject {
        inner: Arc::new(s),
        origin: format!("{} scaled to {stature_mm} mm, {mass_kg} kg", source.origin),
    })
}

/// `weights=`: None (Table 8.1's for the load), "table-8-1", or P1..P5.
#[derive(Clone, Debug)]
enum WeightsArg {
    Table81,
    Values(Vec<f64>),
}

fn weights_arg(w: Option<&Bound<'_, PyAny>>) -> Result<Option<WeightsArg>, Bad> {
    let Some(w) = w else { return Ok(None) };
    if let Ok(s) = w.cast::<PyString>() {
        let s = s.to_string();
        return if s == "table-8-1" {
            Ok(Some(WeightsArg::Table81))
        } else {
            Err(arg(
                "weights",
                format!("`{s}` is not a preset; give P1,P2,P3,P4,P5 or the preset `table-8-1`"),
            ))
        };
    }
    w.extract::<Vec<f64>>()
        .map(|v| Some(WeightsArg::Values(v)))
        .map_err(|_| {
            arg(
                "weights",
                "give five numbers P1,P2,P3,P4,P5 or the preset `table-8-1`",
            )
        })
}

fn five<const N: usize>(name: &'static str, v: &[f64], what: &str) -> Result<[f64; N], Bad> {
    v.try_into().map_err(|_| {
        arg(
            name,
            format!("expected {N} numbers ({what}), got {}", v.len()),
        )
    })
}

impl WeightsArg {
    fn at(&self, load_lb: f64) -> Result<Weights, Bad> {
        match self {
            WeightsArg::Values(v) => Weights::new(five::<5>("weights", v, "P1,P2,P3,P4,P5")?)
                .map_err(|e| arg("weights", e.to_string())),
            WeightsArg::Table81 => lumbar::scenarios::table_8_1::weights_at(load_lb)
                .map_err(|e| arg("weights", e.to_string())),
        }
    }
}

/// The load in lb from exactly one of `load_kg`, `load_n`, `load_lb`, and its argument.
fn load(kg: Option<f64>, n: Option<f64>, lb: Option<f64>) -> Result<(Pounds, &'static str), Bad> {
    match (kg, n, lb) {
        (Some(kg), None, None) => Ok((Kilograms(kg).weight(), "load_kg")),
        (None, Some(n), None) => Ok((Pounds::from(Newtons(n)), "load_n")),
        (None, None, Some(lb)) => Ok((Pounds(lb), "load_lb")),
        _ => Err(arg(
            "load_kg",
            "give exactly one of load_kg (a mass held in the hands), load_n or load_lb",
        )),
    }
}

/// A load error's message with the load as given, in kg or N (the number as the caller gave
/// it, not converted back from lb).
fn given_in_si(problem: String, load_arg: &str, given: f64) -> String {
    let unit = match load_arg {
        "load_kg" => "kg",
        "load_n" => "N",
        _ => return problem,
    };
    let lb = if unit == "kg" {
        Kilograms(given).weight().0
    } else {
        Pounds::from(Newtons(given)).0
    };
    let lb = if lb.is_finite() && lb.abs() < 1e6 {
        format!("{lb:.2} lb")
    } else {
        format!("{lb:e} lb")
    };
    format!("{given} {unit} ({lb}): {problem}")
}

fn t_lim(n: Option<f64>, lb: Option<f64>) -> Result<(Option<Pounds>, &'static str), Bad> {
    match (n, lb) {
        (Some(n), None) => Ok((Some(Pounds::from(Newtons(n))), "t_lim_n")),
        (None, Some(lb)) => Ok((Some(Pounds(lb)), "t_lim_lb")),
        (None, None) => Ok((None, "t_lim_n")),
        _ => Err(arg("t_lim_n", "give one of t_lim_n and t_lim_lb, not both")),
    }
}

fn protocol(bracket: Option<f64>) -> Result<Equalisation, Bad> {
    let within = Equalisation::within_disc();
    let bracket = bracket.unwrap_or(within.bracket);
    if !(bracket.is_finite() && bracket > 0.0) {
        return Err(arg(
            "bracket",
            format!("{bracket} is not a positive number of disc depths"),
        ));
    }
    Ok(Equalisation { bracket, ..within })
}

/// The centers of reaction: fixed fractions (`reaction=`), or the Table 8.1 protocol
/// (`equalise=True`, the default when no `reaction` is given).
fn reaction(
    fractions: Option<&[f64]>,
    equalise: Option<bool>,
    bracket: Option<f64>,
) -> Result<Reaction, Bad> {
    match (fractions, equalise) {
        (Some(_), Some(true)) => Err(arg(
            "reaction",
            "give fixed centers of reaction or equalise=True, not both",
        )),
        (Some(f), _) => {
            if bracket.is_some() {
                return Err(arg("bracket", "applies to equalise=True only"));
            }
            Ok(Reaction::Fractions(five::<5>(
                "reaction",
                f,
                "one fraction per level, L1/L2 first",
            )?))
        }
        (None, Some(false)) => {
            if bracket.is_some() {
                return Err(arg("bracket", "applies to equalise=True only"));
            }
            Ok(Reaction::Fractions([0.0; 5]))
        }
        (None, _) => Ok(Reaction::Equalise(protocol(bracket)?)),
    }
}

fn input_name(input: Input, load_arg: &'static str, t_lim_arg: &'static str) -> &'static str {
    match input {
        Input::Loads => load_arg,
        Input::Angles => "flexion_deg",
        Input::Alpha0 => "alpha0_deg",
        Input::Weights => "weights",
        Input::TLim => t_lim_arg,
        _ => "reaction",
    }
}

/// Given activities are finite, >= 0 (eq. 7.3) and at most the largest maximum stress a
/// subject file may give (the command line's `--activity-psi` check, here in kPa).
fn check_activities(kpa: &[f64; 7], k: &PerGroup<f64>) -> Result<(), Bad> {
    let max_kpa = lumbar::anatomy::max_stress::FILE_MAX_STRESS_KPA.1;
    for g in MuscleGroup::ALL {
        let x = kpa[g.index()];
        let bad = |why: String| {
            arg(
                "activity_kpa",
                format!("the activity of {g} is {x} kPa; {why}"),
            )
        };
        if !x.is_finite() {
            return Err(bad("it must be a finite number".into()));
        }
        if x < 0.0 {
            return Err(bad(
                "an activity is a muscle's stress in tension, >= 0 (eq. 7.3)".into(),
            ));
        }
        if k[g] > Psi::from(Kilopascals(max_kpa)).0 {
            return Err(bad(format!(
                "at most {max_kpa} kPa, the largest maximum muscle stress a subject file may give (the literature's maxima span about 300-1000 kPa)"
            )));
        }
    }
    Ok(())
}

/// A call's keyword arguments as `lumbar/__init__.py` passes them: a dict by argument name,
/// `None` for one not given. A value of the wrong type raises pyo3's TypeError with the note
/// `while processing 'NAME'`, as for a positional argument.
struct Kwargs<'a, 'py>(&'a Bound<'py, PyDict>);

impl<'py> Kwargs<'_, 'py> {
    /// The argument `name`, unless it is absent or `None`.
    fn any(&self, name: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        Ok(self.0.get_item(name)?.filter(|v| !v.is_none()))
    }

    /// The argument `name` as a `T`, unless it is absent or `None`.
    fn get<T: FromPyObjectOwned<'py>>(&self, name: &str) -> PyResult<Option<T>> {
        let Some(v) = self.any(name)? else {
            return Ok(None);
        };
        v.extract::<T>().map(Some).map_err(|e| {
            let e: PyErr = e.into();
            // As pyo3 notes an argument's extraction error (Python >= 3.11 has add_note).
            let _ = e.value(self.0.py()).call_method1(
                pyo3::intern!(self.0.py(), "add_note"),
                (format!("while processing '{name}'"),),
            );
            e
        })
    }

    /// The required argument `name` as a `T`.
    fn required<T: FromPyObjectOwned<'py>>(&self, name: &'static str) -> PyResult<T> {
        self.get(name)?
            .ok_or_else(|| PyTypeError::new_err(format!("missing required argument '{name}'")))
    }

    /// A flag: `False` unless given true.
    fn flag(&self, name: &str) -> PyResult<bool> {
        Ok(self.get(name)?.unwrap_or(false))
    }
}

/// The options that solve, sweep and lift share (those a call does not take are absent),
/// checked as the command line checks its flags, with the same messages.
struct Options {
    /// `weights=`: P1..P5 or the preset `table-8-1` (None: Table 8.1's for the load).
    weights: Option<WeightsArg>,
    /// `alpha0_deg=` (None: Table 8.1's rule for the load).
    alpha0_deg: Option<f64>,
    /// T_LIM, and the argument that gave it (`t_lim_n` or `t_lim_lb`).
    t_lim: (Option<Pounds>, &'static str),
    /// `reaction=`: fixed centers of reaction, as given.
    reaction: Option<Vec<f64>>,
    /// `equalise=`, as given.
    equalise: Option<bool>,
    /// `bracket=`, as given.
    bracket: Option<f64>,
    /// `enforce_max_stress=`.
    enforce_max_stress: bool,
    /// `start=` (default `neighbour`).
    start: Start,
    /// `threads=` (None: one per core).
    threads: Option<usize>,
}

impl Options {
    fn new(kw: &Kwargs<'_, '_>) -> PyResult<Options> {
        let weights = weights_arg(kw.any("weights")?.as_ref())?;
        let alpha0_deg = kw.get("alpha0_deg")?;
        let t_lim = t_lim(kw.get("t_lim_n")?, kw.get("t_lim_lb")?)?;
        let start = match kw.get::<String>("start")? {
            Some(s) => start(&s)?,
            None => Start::Neighbour,
        };
        Ok(Options {
            weights,
            alpha0_deg,
            t_lim,
            reaction: kw.get("reaction")?,
            equalise: kw.get("equalise")?,
            bracket: kw.get("bracket")?,
            enforce_max_stress: kw.flag("enforce_max_stress")?,
            start,
            threads: kw.get("threads")?,
        })
    }

    /// The centers of reaction: fixed, or the Table 8.1 protocol ([`reaction`]).
    fn reaction(&self) -> Result<Reaction, Bad> {
        reaction(self.reaction.as_deref(), self.equalise, self.bracket)
    }

    /// P1..P5 over many loads (a sweep, a lift): fixed, or Table 8.1's for each load.
    fn weights_rule(&self) -> Result<WeightsRule, Bad> {
        Ok(match &self.weights {
            // Fixed weights do not depend on the load.
            Some(w @ WeightsArg::Values(_)) => WeightsRule::Fixed(w.at(0.0)?),
            Some(WeightsArg::Table81) | None => WeightsRule::Table81,
        })
    }

    /// ALPHA_0 over many loads: fixed, or Table 8.1's rule for each load.
    fn alpha0(&self) -> Alpha0 {
        self.alpha0_deg
            .map_or_else(Alpha0::from_table_8_1, Alpha0::FixedDeg)
    }

    /// The worker threads (`threads=`, 1 to 256; default one per core).
    fn pool(&self) -> Result<rayon::ThreadPool, Bad> {
        pool(self.threads)
    }
}

/// A load case's validation error named by the Python argument; when the load is at fault,
/// with the load as the caller gave it (in kg or N, lb beside).
fn case_error(
    e: ResponseError,
    load_arg: &'static str,
    t_lim_arg: &'static str,
    given: f64,
) -> Bad {
    match e {
        ResponseError::Input {
            input: Input::Loads,
            problem,
        } => arg(load_arg, given_in_si(problem, load_arg, given)),
        ResponseError::Input { input, problem } => {
            arg(input_name(input, load_arg, t_lim_arg), problem)
        }
        other => Bad::from(other),
    }
}

/// One point, as `lumbar solve --units si --format json` reports it (the JSON text).
#[pyfunction]
fn solve(
    py: Python<'_>,
    subject: Option<&PySubject>,
    kwargs: &Bound<'_, PyDict>,
) -> PyResult<String> {
    let kw = Kwargs(kwargs);
    let subject_given = subject;
    let subject = subject_or_reference(subject);
    let s = &*subject.inner;
    let (load_kg, load_n) = (kw.get("load_kg")?, kw.get("load_n")?);
    let (load, load_arg) = load(load_kg, load_n, kw.get("load_lb")?)?;
    let flexion_deg: f64 = kw.required("flexion_deg")?;
    let activity_kpa: Option<Vec<f64>> = kw.get("activity_kpa")?;
    let o = Options::new(&kw)?;
    let weights = o
        .weights
        .clone()
        .unwrap_or(WeightsArg::Table81)
        .at(load.0)?;
    let alpha0_deg = o
        .alpha0_deg
        .unwrap_or_else(|| Alpha0::from_table_8_1().at(load.0));
    let (t_lim, t_lim_arg) = o.t_lim;
    let evaluated = activity_kpa.is_some();
    if evaluated && (o.equalise == Some(true) || o.enforce_max_stress) {
        return Err(arg(
            "activity_kpa",
            "evaluates the system at given activities: leave out equalise and enforce_max_stress",
        )
        .into());
    }
    let reaction = if evaluated {
        reaction(o.reaction.as_deref(), Some(false), o.bracket)?
    } else {
        o.reaction()?
    };
    let fractions = PerLevel(match reaction {
        Reaction::Fractions(f) => f,
        Reaction::Equalise(_) => [0.0; 5],
    });
    let case = LoadCase {
        load,
        flexion: Angle::from_degrees(flexion_deg),
        alpha0: Angle::from_degrees(alpha0_deg),
        weights,
        t_lim,
        reaction: Reaction::Fractions(fractions.0),
        enforce_max_stress: false,
    };
    let given = load_kg.or(load_n).unwrap_or(load.0);
    case.validate(s)
        .map_err(|e| case_error(e, load_arg, t_lim_arg, given))?;
    let inputs = Inputs {
        flexion_deg,
        alpha0_deg,
        load_lb: load.0,
    };
    let units = UnitSystem::Si;
    let defaulted = Defaulted {
        alpha0: o.alpha0_deg.is_none(),
        weights: o.weights.is_none() && !evaluated,
        reaction: !evaluated && o.reaction.is_none() && o.equalise.is_none(),
    };
    let mut defaults = Vec::new();
    if subject_given.is_none() {
        defaults.push("subject");
    }
    defaults.extend(defaulted.names());
    let used = |weights: Option<Weights>| Used {
        subject: subject.origin.clone(),
        weights: weights.map(|w| w.as_array()),
        defaults: defaults.clone(),
    };
    let weights_given = o.weights.is_some();
    let enforce_max_stress = o.enforce_max_stress;
    let json = py.detach(move || -> Result<String, Bad> {
        let prepared = PreparedPosture::new(s, case.alpha0, case.flexion)?;
        let system = prepared.system(&fractions, load).map_err(Bad::from)?;
        if let Some(kpa) = activity_kpa {
            let kpa = five::<7>(
                "activity_kpa",
                &kpa,
                "one activity per group, Table 5.1 order",
            )?;
            let k = PerGroup(kpa.map(|x| Psi::from(Kilopascals(x)).0));
            check_activities(&kpa, &k)?;
            let objective = weights_given.then(|| system.objective_terms(&weights, &k));
            let mut r = SolveReport::new(
                s,
                units,
                "evaluated",
                inputs,
                &PointFields::new(&fractions, &system.evaluate(&k)),
                Solve {
                    objective,
                    ..Solve::default()
                },
            );
            r.used = Some(used(weights_given.then_some(weights)));
            return Ok(r.to_json_pretty());
        }
        let case = LoadCase {
            reaction,
            enforce_max_stress,
            ..case
        };
        case.validate(s)
            .map_err(|e| case_error(e, load_arg, t_lim_arg, given))?;
        let point = PointSolver::default().solve(&prepared, &case);
        SolveReport::of(s, inputs, &case, &point, units)
            .map(|mut r| {
                r.used = Some(used(Some(weights)));
                r.to_json_pretty()
            })
            .ok_or_else(|| Bad::Infeasible(point.outcome.error().unwrap_or_default().to_owned()))
    })?;
    Ok(json)
}

/// A column of a DataFrame: numbers (None where a point has no value), text or flags.
enum Column {
    Number(Vec<Option<f64>>),
    Text(Vec<Option<String>>),
    Flag(Vec<Option<bool>>),
    Count(Vec<usize>),
}

impl Column {
    fn into_py(self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(match self {
            Column::Number(v) => PyList::new(py, v)?.into_any().unbind(),
            Column::Text(v) => PyList::new(py, v)?.into_any().unbind(),
            Column::Flag(v) => PyList::new(py, v)?.into_any().unbind(),
            Column::Count(v) => PyList::new(py, v)?.into_any().unbind(),
        })
    }
}

/// Named columns, in order.
struct Table {
    names: Vec<String>,
    columns: Vec<Column>,
}

impl Table {
    fn into_py(self, py: Python<'_>) -> PyResult<(Vec<String>, Vec<Py<PyAny>>)> {
        let cols = self
            .columns
            .into_iter()
            .map(|c| c.into_py(py))
            .collect::<PyResult<_>>()?;
        Ok((self.names, cols))
    }
}

/// An axis: "FROM:TO:STEP", one number, or (FROM, TO, STEP).
fn axis(name: &'static str, v: Option<&Bound<'_, PyAny>>) -> Result<Axis, Bad> {
    if let Some(s) = v.and_then(|v| v.cast::<PyString>().ok()) {
        let s = s.to_string();
        Axis::parse(&s).map_err(|e| arg(name, format!("`{s}`: {e}")))
    } else if let Some(x) = v.and_then(|v| v.extract::<f64>().ok()) {
        Axis::new(x, x, 1.0).map_err(|e| arg(name, format!("{x}: {e}")))
    } else if let Some((a, b, c)) = v.and_then(|v| v.extract::<(f64, f64, f64)>().ok()) {
        Axis::new(a, b, c).map_err(|e| arg(name, format!("({a}, {b}, {c}): {e}")))
    } else {
        Err(arg(
            name,
            "give \"FROM:TO:STEP\", one number, or (FROM, TO, STEP)",
        ))
    }
}

fn start(s: &str) -> Result<Start, Bad> {
    match s {
        "neighbour" => Ok(Start::Neighbour),
        "full-protocol" => Ok(Start::FullProtocol),
        _ => Err(arg(
            "start",
            format!("`{s}`: give \"neighbour\" or \"full-protocol\""),
        )),
    }
}

/// The loads as given, in kg or N, beside the lb axis the model runs on.
struct GivenLoads {
    kg: bool,
    axis: Axis,
}

fn sweep_error(
    e: SweepError,
    load_arg: &'static str,
    t_lim_arg: &'static str,
    given: Option<&GivenLoads>,
) -> Bad {
    match e {
        SweepError::Input { input, problem } => {
            let name = match input {
                Input::Loads => load_arg,
                Input::Angles => "angles_deg",
                other => input_name(other, load_arg, t_lim_arg),
            };
            let problem = match (input, given) {
                (Input::Loads, Some(g)) => format!(
                    "{}:{}:{} {}: {problem}",
                    g.axis.from(),
                    g.axis.to(),
                    g.axis.step(),
                    if g.kg { "kg" } else { "N" }
                ),
                _ => problem,
            };
            arg(name, problem)
        }
        other => arg(load_arg, other.to_string()),
    }
}

/// A sweep's settings from its keyword arguments, validated: the spec, the loads as given (in
/// kg or N), the load's argument and the options.
struct SweepSettings {
    spec: SweepSpec,
    given: Option<GivenLoads>,
    load_arg: &'static str,
    options: Options,
}

fn sweep_settings(s: &Subject, kw: &Kwargs<'_, '_>) -> PyResult<SweepSettings> {
    let (given, loads, load_arg) =
        match (kw.any("loads_kg")?, kw.any("loads_n")?, kw.any("loads_lb")?) {
            (Some(a), None, None) => {
                let axis = axis("loads_kg", Some(&a))?;
                let to_lb = |x: f64| Kilograms(x).weight().0;
                let lb = Axis::new(to_lb(axis.from()), to_lb(axis.to()), to_lb(axis.step()))
                    .map_err(|e| arg("loads_kg", e.to_string()))?;
                (Some(GivenLoads { kg: true, axis }), lb, "loads_kg")
            }
            (None, Some(a), None) => {
                let axis = axis("loads_n", Some(&a))?;
                let to_lb = |x: f64| Pounds::from(Newtons(x)).0;
                let lb = Axis::new(to_lb(axis.from()), to_lb(axis.to()), to_lb(axis.step()))
                    .map_err(|e| arg("loads_n", e.to_string()))?;
                (Some(GivenLoads { kg: false, axis }), lb, "loads_n")
            }
            (None, None, Some(a)) => (None, axis("loads_lb", Some(&a))?, "loads_lb"),
            _ => {
                return Err(arg(
                    "loads_kg",
                    "give exactly one of loads_kg (masses held in the hands), loads_n or loads_lb",
                )
                .into());
            }
        };
    let angles = axis("angles_deg", kw.any("angles_deg")?.as_ref())?;
    let o = Options::new(kw)?;
    let spec = SweepSpec {
        loads_lb: loads,
        angles_deg: angles,
        alpha0: o.alpha0(),
        weights: o.weights_rule()?,
        t_lim: o.t_lim.0,
        reaction: o.reaction()?,
        start: o.start,
        enforce_max_stress: o.enforce_max_stress,
    };
    spec.validate(s)
        .map_err(|e| sweep_error(e, load_arg, o.t_lim.1, given.as_ref()))?;
    Ok(SweepSettings {
        spec,
        given,
        load_arg,
        options: o,
    })
}

/// The number of load rows of a sweep (its settings checked as [`sweep`] checks them).
#[pyfunction]
fn sweep_rows(subject: Option<&PySubject>, kwargs: &Bound<'_, PyDict>) -> PyResult<usize> {
    let subject = subject_or_reference(subject);
    Ok(sweep_settings(&subject.inner, &Kwargs(kwargs))?
        .spec
        .loads_lb
        .len())
}

/// A sweep's points as the columns of `lumbar sweep --units si`'s points.csv.
#[pyfunction]
fn sweep(
    py: Python<'_>,
    subject: Option<&PySubject>,
    kwargs: &Bound<'_, PyDict>,
) -> PyResult<(Vec<String>, Vec<Py<PyAny>>)> {
    let kw = Kwargs(kwargs);
    let subject = subject_or_reference(subject);
    let s = &*subject.inner;
    let SweepSettings {
        spec,
        given,
        load_arg,
        options: o,
    } = sweep_settings(s, &kw)?;
    let pool = o.pool()?;
    // `rows=(FIRST, END)`: load rows FIRST..END only (a partition of a Dask sweep), each row
    // run as the whole sweep runs it.
    let rows: Option<(usize, usize)> = kw.get("rows")?;
    if let Some((first, end)) = rows
        && !(first < end && end <= spec.loads_lb.len())
    {
        return Err(arg(
            "rows",
            format!(
                "({first}, {end}) is not a range of the {} load rows",
                spec.loads_lb.len()
            ),
        )
        .into());
    }
    let table = py.detach(|| -> Result<Table, Bad> {
        let (points, first) = match rows {
            None => {
                let run = pool
                    .install(|| lumbar::scenarios::sweep::run(s, &spec, &|_| {}))
                    .map_err(|e| sweep_error(e, load_arg, o.t_lim.1, given.as_ref()))?;
                (run.points, 0)
            }
            Some((first, end)) => {
                let rows: Vec<Vec<SweepPoint>> = pool.install(|| {
                    use rayon::prelude::*;
                    (first..end)
                        .into_par_iter()
                        .map(|i| lumbar::scenarios::sweep::run_row(s, &spec, i))
                        .collect()
                });
                (rows.into_iter().flatten().collect(), first)
            }
        };
        Ok(sweep_table(
            s,
            &points,
            spec.angles_deg.len(),
            first,
            given.as_ref(),
        ))
    })?;
    table.into_py(py)
}

/// The columns of a table of points that follow its own leading ones: `status`, `error`,
/// `within_thesis_range`, `spread` and the point's fields in SI, as points.csv and people.csv
/// order them.
struct PointColumns {
    status: Vec<Option<String>>,
    error: Vec<Option<String>>,
    within: Vec<Option<bool>>,
    spread: Vec<Option<f64>>,
    fields: Vec<Vec<Option<f64>>>,
}

impl PointColumns {
    /// The columns' names.
    fn names() -> Vec<String> {
        let mut names: Vec<String> = ["status", "error", "within_thesis_range", "spread"]
            .map(String::from)
            .to_vec();
        names.extend(columns(UnitSystem::Si));
        names
    }

    fn with_capacity(n: usize) -> PointColumns {
        PointColumns {
            status: Vec::with_capacity(n),
            error: Vec::with_capacity(n),
            within: Vec::with_capacity(n),
            spread: Vec::with_capacity(n),
            fields: vec![Vec::with_capacity(n); columns(UnitSystem::Si).len()],
        }
    }

    /// A solved point (None in the fields of one without values).
    fn push(&mut self, p: &PointResult) {
        self.status.push(Some(p.status().name().to_owned()));
        self.error.push(p.outcome.error().map(str::to_owned));
        let v = p.values();
        self.within.push(v.map(|v| v.within_thesis_range));
        self.spread.push(v.and_then(|v| v.spread));
        let fields = v.map(|v| Fields::new(&v.fields, UnitSystem::Si));
        push_row(&mut self.fields, fields.as_ref().map(Fields::arrays));
    }

    /// A point that could not be set up: `failed`, and why.
    fn push_failed(&mut self, error: &str) {
        self.status.push(Some("failed".to_owned()));
        self.error.push(Some(error.to_owned()));
        self.within.push(None);
        self.spread.push(None);
        push_row::<0>(&mut self.fields, None);
    }

    fn into_columns(self) -> Vec<Column> {
        let mut out = vec![
            Column::Text(self.status),
            Column::Text(self.error),
            Column::Flag(self.within),
            Column::Number(self.spread),
        ];
        out.extend(self.fields.into_iter().map(Column::Number));
        out
    }
}

/// One row's values, the arrays' elements in order, into `cols` (None in every column for a
/// row without values).
fn push_row<const N: usize>(cols: &mut [Vec<Option<f64>>], arrays: Option<[&[f64]; N]>) {
    match arrays {
        Some(arrays) => {
            for (col, &x) in cols.iter_mut().zip(arrays.iter().flat_map(|a| a.iter())) {
                col.push(Some(x));
            }
        }
        None => cols.iter_mut().for_each(|col| col.push(None)),
    }
}

/// The points of a sweep as points.csv's columns in SI; the first is in load row `first_row`.
fn sweep_table(
    s: &Subject,
    points: &[SweepPoint],
    angles: usize,
    first_row: usize,
    given: Option<&GivenLoads>,
) -> Table {
    let units = UnitSystem::Si;
    let n = points.len();
    let forces = force_columns(s, units);
    let mut names = vec![
        Quantity::Force.field("load", units),
        "flexion_deg".into(),
        "alpha0_deg".into(),
    ];
    names.extend(PointColumns::names());
    names.extend(
        [
            "objective",
            "active_constraints",
            "qp_solves",
            "from_neighbour",
        ]
        .map(String::from),
    );
    names.extend(forces.iter().cloned());
    names.push("warnings".into());
    let mut load = Vec::with_capacity(n);
    let mut flexion = Vec::with_capacity(n);
    let mut alpha0 = Vec::with_capacity(n);
    let mut point = PointColumns::with_capacity(n);
    let mut objective = Vec::with_capacity(n);
    let mut active = Vec::with_capacity(n);
    let mut qp_solves = Vec::with_capacity(n);
    let mut from_neighbour = Vec::with_capacity(n);
    let mut force_cols: Vec<Vec<Option<f64>>> = vec![Vec::with_capacity(n); forces.len()];
    let mut warnings = Vec::with_capacity(n);
    let mut given_col = Vec::with_capacity(n);
    for (k, p) in points.iter().enumerate() {
        let i = first_row + k / angles.max(1);
        let given_value = given.map(|g| g.axis.value(i));
        match given {
            Some(g) if !g.kg => load.push(given_value),
            _ => load.push(Some(Quantity::Force.convert(units, p.load_lb))),
        }
        if given.is_some_and(|g| g.kg) {
            given_col.push(given_value);
        }
        flexion.push(Some(p.flexion_deg));
        alpha0.push(Some(p.alpha0_deg));
        point.push(&p.result);
        let v = p.result.values();
        objective.push(v.map(|v| v.objective));
        active.push(v.map(|v| {
            v.active
                .iter()
                .map(|&k| describe(k))
                .collect::<Vec<_>>()
                .join("; ")
        }));
        qp_solves.push(p.result.qp_solves);
        from_neighbour.push(Some(p.result.from_neighbour));
        let f = v.map(|v| v.forces(s));
        push_row(
            &mut force_cols,
            ForceFields::new(f.as_ref(), units, false).arrays(),
        );
        warnings.push(f.map(|f| {
            f.over_max_stress()
                .iter()
                .map(|o| o.message(units))
                .collect::<Vec<_>>()
                .join("; ")
        }));
    }
    let mut columns = vec![
        Column::Number(load),
        Column::Number(flexion),
        Column::Number(alpha0),
    ];
    columns.extend(point.into_columns());
    columns.push(Column::Number(objective));
    columns.push(Column::Text(active));
    columns.push(Column::Count(qp_solves));
    columns.push(Column::Flag(from_neighbour));
    columns.extend(force_cols.into_iter().map(Column::Number));
    columns.push(Column::Text(warnings));
    if given.is_some_and(|g| g.kg) {
        names.push("load_kg".into());
        columns.push(Column::Number(given_col));
    }
    Table { names, columns }
}

/// A motion error in Python's terms: a setting of the lift (the dynamics' cutoff, too few
/// frames for rates) names its argument; anything else is the motion's, named by
/// `motion_name` (the command line's `--motion` message).
fn lift_error(e: lumbar::scenarios::lift::MotionError, motion_name: &str) -> Bad {
    use lumbar::scenarios::lift::MotionError;
    match e {
        MotionError::Setting {
            input: "--cutoff-hz",
            problem,
        } => arg("cutoff_hz", problem),
        MotionError::Setting {
            input: "--dynamics",
            problem,
        } => arg("dynamics", problem),
        other => Bad::Motion(format!("{motion_name}: {other}")),
    }
}

/// A lift: frames.csv's text and summary.json's, in SI (the command line's serialisers,
/// `lumbar::report::frames` and `lumbar::report::lift`).
#[pyfunction]
#[pyo3(signature = (subject, motion_text, motion_name, kwargs, motion_path = None))]
fn lift(
    py: Python<'_>,
    subject: Option<&PySubject>,
    motion_text: Option<String>,
    motion_name: String,
    kwargs: &Bound<'_, PyDict>,
    motion_path: Option<std::path::PathBuf>,
) -> PyResult<(String, String)> {
    let kw = Kwargs(kwargs);
    let subject = subject_or_reference(subject);
    let s = &*subject.inner;
    // A file streams through as `lumbar lift` reads it (lines of at most 64 KiB, no size cap);
    // a DataFrame's text is already in memory.
    let reader: Box<dyn std::io::BufRead + Send> = match (motion_path, motion_text) {
        (Some(path), _) => Box::new(std::io::BufReader::new(open_motion(&path)?)),
        (None, Some(text)) => Box::new(std::io::Cursor::new(text.into_bytes())),
        (None, None) => return Err(arg("motion", "is required: a path or a DataFrame").into()),
    };
    let motion = Motion::new(reader).map_err(|e| lift_error(e, &motion_name))?;
    let o = Options::new(&kw)?;
    if motion.header().has_alpha0() && o.alpha0_deg.is_some() {
        return Err(arg(
            "alpha0_deg",
            "the motion file gives ALPHA_0 per frame (its alpha0_deg column); leave this out",
        )
        .into());
    }
    let cutoff_hz: Option<f64> = kw.get("cutoff_hz")?;
    let dynamics = kw.flag("dynamics")?;
    if cutoff_hz.is_some() && !dynamics {
        return Err(arg("cutoff_hz", "applies to dynamics=True only").into());
    }
    let spec = LiftSpec {
        alpha0: Some(o.alpha0()),
        weights: o.weights_rule()?,
        t_lim: o.t_lim.0,
        reaction: o.reaction()?,
        start: o.start,
        enforce_max_stress: o.enforce_max_stress,
        dynamics: dynamics.then(|| Dynamics {
            cutoff_hz: cutoff_hz.unwrap_or(lumbar::kinematics::dynamics::DEFAULT_CUTOFF_HZ),
        }),
    };
    let units = UnitSystem::Si;
    let (csv_text, summary) = py.detach(|| -> Result<(String, String), Bad> {
        let motion_error = |e| lift_error(e, &motion_name);
        let mut lift = Lift::new(s, spec, motion).map_err(motion_error)?;
        let header = lift.header().clone();
        let extra = header.extra_names();
        let columns = Columns::with_motion(s, units, &extra);
        let columns = if lift.is_dynamic() {
            columns.with_dynamics(units)
        } else {
            columns
        };
        let mut csv = csv::Writer::from_writer(Vec::new());
        let csv_error = |e: csv::Error| Bad::Model(e.to_string());
        csv.write_record(&columns.names).map_err(csv_error)?;
        let mut summary = Summary::new();
        let mut checks = UnitChecks::new();
        for f in &mut lift {
            let f = f.map_err(motion_error)?;
            let value = serde_json::to_value(frame_json_with(s, &f, units, &extra))
                .unwrap_or_else(|e| unreachable!("serialisable: {e}"));
            csv.write_record(columns.row(&value)).map_err(csv_error)?;
            summary.push(&f);
            checks.push(&f.frame);
        }
        let summary = summary.finish();
        let warnings = checks.warnings(s, &header);
        let json = serde_json::to_string_pretty(&SummaryJson {
            motion: motion_name.clone(),
            subject: &subject.origin,
            qp_solves: lift.qp_solves(),
            summary: summary.in_units(units),
            load: load_json(&header, &checks, units),
            warnings: &warnings,
            notes: header.notes(),
        })
        .unwrap_or_else(|e| unreachable!("serialisable: {e}"));
        let text = csv.into_inner().map_err(|e| Bad::Model(e.to_string()))?;
        Ok((String::from_utf8_lossy(&text).into_owned(), json))
    })?;
    Ok((csv_text, summary))
}

/// Table 8.1 as `lumbar reproduce table-8-1 --units si --format json` writes it.
#[pyfunction]
#[pyo3(signature = (subject, bracket))]
fn reproduce_table_8_1(
    py: Python<'_>,
    subject: Option<&PySubject>,
    bracket: Option<f64>,
) -> PyResult<String> {
    let subject = subject_or_reference(subject);
    let protocol = protocol(bracket)?;
    let s = &*subject.inner;
    let json = py.detach(|| -> Result<String, Bad> {
        let table = lumbar::scenarios::table_8_1::run(s, &protocol)?;
        Ok(lumbar::si_json::json_text(&table, UnitSystem::Si))
    })?;
    Ok(json)
}

/// A person as Python holds them: (source_id, sex, stature_mm, mass_kg, hip_acromion_mm).
type PersonTuple = (Option<u64>, &'static str, f64, f64, f64);

/// A population sample: (source_id, sex, stature_mm, mass_kg, hip_acromion_mm) per person.
#[pyfunction]
#[pyo3(signature = (source, n, sex, seed))]
fn population_sample(source: &str, n: usize, sex: &str, seed: u64) -> PyResult<Vec<PersonTuple>> {
    let filter = SexFilter::parse(sex).map_err(|e| population_error(&e))?;
    let sample = match source {
        "ansur2" => Sample::Ansur2 { sex: filter },
        "parametric" => Sample::Parametric { sex: filter },
        _ => {
            return Err(arg(
                "sample",
                format!("`{source}`: give \"ansur2\" or \"parametric\""),
            )
            .into());
        }
    };
    let people = population::sample(&sample, n, seed).map_err(|e| population_error(&e))?;
    Ok(people
        .iter()
        .map(|p| {
            (
                p.source_id,
                p.sex.name(),
                p.stature_mm,
                p.mass_kg,
                p.hip_acromion_mm,
            )
        })
        .collect())
}

fn population_error(e: &PopulationError) -> Bad {
    match e {
        PopulationError::Input { input, problem } => arg(input, problem.clone()),
    }
}

/// One task over people: their rows (the person, then the point in SI).
#[pyfunction]
#[pyo3(signature = (subject, people, load_kg, flexion_deg, threads))]
fn population_run(
    py: Python<'_>,
    subject: Option<&PySubject>,
    people: Vec<(Option<u64>, String, f64, f64, f64)>,
    load_kg: f64,
    flexion_deg: f64,
    threads: Option<usize>,
) -> PyResult<(Vec<String>, Vec<Py<PyAny>>)> {
    let subject = subject_or_reference(subject);
    let s = &*subject.inner;
    let people = people_of(people);
    let task = population::Task::table_8_1(load_kg, flexion_deg);
    let case = task.case().map_err(|e| arg("load_kg", e))?;
    case.validate(s)
        .map_err(|e| case_error(e, "load_kg", "t_lim_n", load_kg))?;
    let pool = pool(threads)?;
    let table = py.detach(|| {
        let rows = pool.install(|| population::run(s, &people, &task));
        population_table(&rows)
    });
    table.into_py(py)
}

fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Bad> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 || n > 256 {
            return Err(arg("threads", format!("is {n}; give 1 to 256")));
        }
        pool = pool.num_threads(n);
    }
    pool.build().map_err(|e| arg("threads", e.to_string()))
}

fn population_table(rows: &[population::PersonResult]) -> Table {
    let mut names: Vec<String> = population::PERSON_COLUMNS.map(String::from).to_vec();
    names.extend(PointColumns::names());
    names.push("qp_solves".into());
    let n = rows.len();
    let mut id = Vec::with_capacity(n);
    let mut sex = Vec::with_capacity(n);
    let mut st = Vec::with_capacity(n);
    let mut mass = Vec::with_capacity(n);
    let mut h = Vec::with_capacity(n);
    let mut point = PointColumns::with_capacity(n);
    let mut qp = Vec::with_capacity(n);
    for r in rows {
        id.push(r.person.source_id.map(|x| x as f64));
        sex.push(Some(r.person.sex.name().to_owned()));
        st.push(Some(r.person.stature_mm));
        mass.push(Some(r.person.mass_kg));
        h.push(Some(r.person.hip_acromion_mm));
        match &r.result {
            Ok(p) => {
                point.push(p);
                qp.push(p.qp_solves);
            }
            Err(e) => {
                point.push_failed(e);
                qp.push(0);
            }
        }
    }
    let mut columns = vec![
        Column::Number(id),
        Column::Text(sex),
        Column::Number(st),
        Column::Number(mass),
        Column::Number(h),
    ];
    columns.extend(point.into_columns());
    columns.push(Column::Count(qp));
    Table { names, columns }
}

/// A population's summary (JSON) from its L5/S1 compression and shear, N (None: no values).
#[pyfunction]
fn population_summary(
    compression_n: Vec<Option<f64>>,
    shear_n: Vec<Option<f64>>,
    equalised: usize,
) -> String {
    let s = population::summarise_values(&compression_n, &shear_n, equalised);
    serde_json::to_string_pretty(&s).unwrap_or_else(|e| unreachable!("serialisable: {e}"))
}

fn people_of(people: Vec<(Option<u64>, String, f64, f64, f64)>) -> Vec<Person> {
    people
        .into_iter()
        .map(|(id, sex, st, m, h)| Person {
            source_id: id,
            sex: if sex == "female" {
                Sex::Female
            } else {
                Sex::Male
            },
            stature_mm: st,
            mass_kg: m,
            hip_acromion_mm: h,
        })
        .collect()
}

/// The largest load at each posture for which `share` of the people stay under the limit:
/// the text of `lumbar population --max-load`'s max-load.json without the sample's inputs.
#[pyfunction]
#[pyo3(signature = (subject, people, angles_deg, share, limit, limit_n, bracket_kg, tolerance_kg, threads))]
#[allow(
    clippy::too_many_arguments,
    reason = "the Python signature's arguments"
)]
fn population_max_load(
    py: Python<'_>,
    subject: Option<&PySubject>,
    people: Vec<(Option<u64>, String, f64, f64, f64)>,
    angles_deg: &Bound<'_, PyAny>,
    share: f64,
    limit: &str,
    limit_n: Option<f64>,
    bracket_kg: (f64, f64),
    tolerance_kg: f64,
    threads: Option<usize>,
) -> PyResult<String> {
    use lumbar::studies::population::max_load::{self, MaxLoadReport, MaxLoadSpec};
    let angles: Vec<f64> = match angles_deg.extract::<String>() {
        Ok(text) => Axis::parse(&text)
            .map_err(|e| arg("angles_deg", e.to_string()))?
            .values(),
        Err(_) => angles_deg.extract()?,
    };
    let spec = MaxLoadSpec {
        limit: max_load::limit_named(limit, limit_n).map_err(|e| population_error(&e))?,
        share,
        bracket_kg,
        tolerance_kg,
    };
    spec.check().map_err(|e| population_error(&e))?;
    let subject = subject_or_reference(subject);
    let s = &*subject.inner;
    let people = people_of(people);
    let pool = pool(threads)?;
    let answers = py
        .detach(|| {
            pool.install(|| {
                let cohort = population::Cohort::new(s, people);
                max_load::max_loads(&cohort, &angles, &spec)
            })
        })
        .map_err(|e| match e {
            PopulationError::Input {
                input: "flexion_deg",
                problem,
            } => arg("angles_deg", problem),
            e => population_error(&e),
        })?;
    let report = MaxLoadReport::new(&spec, answers);
    Ok(serde_json::to_string_pretty(&report).unwrap_or_else(|e| unreachable!("serialisable: {e}")))
}

/// A motion file opened for reading, or the message the command line gives.
fn open_motion(path: &std::path::Path) -> Result<std::fs::File, Bad> {
    std::fs::File::open(path)
        .map_err(|e| Bad::Motion(format!("cannot read `{}`: {e}", path.display())))
}

/// A motion file's text for a population (held in memory for every person, and sent to each
/// worker), read within [`population::MOTION`]'s caps as `lumbar population --motion` reads it.
#[pyfunction]
fn population_motion_text(path: std::path::PathBuf) -> PyResult<String> {
    let file = open_motion(&path)?;
    Ok(lumbar::anatomy::input::read_text(file, population::MOTION)
        .map_err(|e| Bad::Motion(format!("{}: {e}", path.display())))?)
}

/// Each person lifting a motion: their rows (who they are, then their peaks over the motion),
/// the columns of `lumbar population --motion`'s people.csv.
#[pyfunction]
#[pyo3(signature = (subject, people, motion_text, motion_name, load_kg, threads))]
fn population_lift(
    py: Python<'_>,
    subject: Option<&PySubject>,
    people: Vec<(Option<u64>, String, f64, f64, f64)>,
    motion_text: String,
    motion_name: String,
    load_kg: Option<f64>,
    threads: Option<usize>,
) -> PyResult<(Vec<String>, Vec<Py<PyAny>>)> {
    use lumbar::studies::lift::{LoadColumn, MotionOptions};
    let subject = subject_or_reference(subject);
    let s = &*subject.inner;
    let task = population::LiftTask {
        motion: motion_text.into_bytes(),
        options: MotionOptions {
            load: load_kg.map(|kg| (LoadColumn::Kilograms, kg)),
            ..MotionOptions::default()
        },
        spec: LiftSpec::table_8_1_equalised(),
    };
    let people = people_of(people);
    let pool = pool(threads)?;
    let rows = py.detach(|| {
        pool.install(|| {
            let cohort = population::Cohort::new(s, people);
            cohort
                .check_lift(&task)
                .map_err(|e| Bad::Motion(format!("{motion_name}: {e}")))?;
            Ok::<_, Bad>(cohort.lift(&task))
        })
    })?;
    let names: Vec<String> = population::PERSON_COLUMNS
        .into_iter()
        .chain(population::LIFT_COLUMNS)
        .map(String::from)
        .collect();
    let person = |f: fn(&Person) -> Option<f64>| rows.iter().map(|r| f(&r.person)).collect();
    let summary = |r: &population::PersonLift| r.result.as_ref().ok().map(|(s, _)| s.clone());
    let peak = |f: fn(&lumbar::studies::lift::Peak) -> f64, compression: bool| {
        Column::Number(
            rows.iter()
                .map(|r| {
                    let s = summary(r)?;
                    let p = if compression {
                        s.peak_compression_l5s1
                    } else {
                        s.peak_shear_l5s1
                    };
                    p.map(|p| f(&p))
                })
                .collect(),
        )
    };
    let mut columns = vec![
        Column::Number(person(|p| p.source_id.map(|x| x as f64))),
        Column::Text(
            rows.iter()
                .map(|r| Some(r.person.sex.name().to_owned()))
                .collect(),
        ),
        Column::Number(person(|p| Some(p.stature_mm))),
        Column::Number(person(|p| Some(p.mass_kg))),
        Column::Number(person(|p| Some(p.hip_acromion_mm))),
        Column::Text(rows.iter().map(|r| Some(r.status().to_owned())).collect()),
        Column::Text(
            rows.iter()
                .map(|r| r.result.as_ref().err().cloned())
                .collect(),
        ),
        Column::Number(
            rows.iter()
                .map(|r| summary(r).map(|s| s.frames as f64))
                .collect(),
        ),
        Column::Number(
            rows.iter()
                .map(|r| summary(r).map(|_| r.frames_equalised() as f64))
                .collect(),
        ),
        Column::Number(
            rows.iter()
                .map(|r| summary(r).map(|s| s.frames_without_values.len() as f64))
                .collect(),
        ),
    ];
    for compression in [true, false] {
        columns.push(peak(|p| p.value_n, compression));
        columns.push(peak(|p| p.time_s, compression));
        columns.push(peak(|p| p.frame as f64, compression));
        columns.push(peak(|p| p.flexion_deg, compression));
    }
    columns.push(Column::Count(
        rows.iter()
            .map(|r| r.result.as_ref().map_or(0, |(_, q)| *q))
            .collect(),
    ));
    Table { names, columns }.into_py(py)
}

/// The library's version.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<PySubject>()?;
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_rows, m)?)?;
    m.add_function(wrap_pyfunction!(lift, m)?)?;
    m.add_function(wrap_pyfunction!(reproduce_table_8_1, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(population_sample, m)?)?;
    m.add_function(wrap_pyfunction!(population_run, m)?)?;
    m.add_function(wrap_pyfunction!(population_summary, m)?)?;
    m.add_function(wrap_pyfunction!(population_max_load, m)?)?;
    m.add_function(wrap_pyfunction!(population_lift, m)?)?;
    m.add_function(wrap_pyfunction!(population_motion_text, m)?)?;
    m.add("LumbarError", py.get_type::<LumbarError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("SubjectError", py.get_type::<SubjectError>())?;
    m.add("MotionError", py.get_type::<MotionError>())?;
    m.add("InfeasibleError", py.get_type::<InfeasibleError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    Ok(())
}
