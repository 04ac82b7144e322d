//! `modelDescription.xml` (FMI 2.0, Co-Simulation) generated from [`Model::info`] and
//! [`Model::variables`].
//!
//! * Value reference = position in the variable table; the `ScalarVariable` index used by
//!   `<ModelStructure>` is that position + 1.
//! * Start values are read from `M::new(&Environment::default())` through the getters, so
//!   they are written only once (in the model's constructor).
//! * The GUID is derived from the content: the XML is generated with [`GUID_PLACEHOLDER`],
//!   hashed (two 64-bit FNV-1a hashes with different offset bases), and the 128-bit result
//!   is formatted as `{8-4-4-4-12}`. A change of any variable, unit, start value or model
//!   information therefore changes the GUID, and `fmi2Instantiate` refuses a stale
//!   `modelDescription.xml`.
//!
//! The table is checked before anything is written; all problems are reported together.

use std::any::TypeId;
use std::collections::{BTreeSet, HashMap};
use std::fmt::Write as _;
use std::sync::{Arc, Mutex, OnceLock};

use crate::logger::LOG_CATEGORIES;
use crate::model::{Environment, Model, ModelInfo};
use crate::units;
use crate::variables::{Access, Causality, Initial, VarType, Variability, Variable, VariableTable, default_initial};

/// The GUID written while hashing the content.
pub const GUID_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// The `modelDescription.xml` of `M` (cached per model type).
///
/// Fails with a readable list of problems when the variable table is inconsistent: an
/// unknown unit, an illegal causality/variability/initial combination, a parameter or input
/// without setter, a non-finite or out-of-range start value, a duplicate name, ...
pub fn model_description<M: Model>() -> Result<String, String> {
    cached::<M>().map(|(xml, _)| xml)
}

/// The GUID of `M`'s model description, as written into it (cached per model type).
pub fn guid<M: Model>() -> Result<String, String> {
    cached::<M>().map(|(_, guid)| guid)
}

/// Parses `xml` with `fmi-rs` and runs its FMI 2.0 validation; returns the problems found.
/// Meant for build tools and tests (the layer itself does not need it at run time).
pub fn validate(xml: &str) -> Result<(), Vec<String>> {
    use fmi_rs::model_description::fmi2::ModelDescription;
    let md = ModelDescription::from_string(xml).map_err(|e| vec![format!("cannot parse: {e}")])?;
    let problems: Vec<String> = {
        let _guard = NAME_PARSER.lock().unwrap_or_else(|e| e.into_inner());
        md.validate().into_iter().map(|p| p.message).collect()
    };
    if problems.is_empty() { Ok(()) } else { Err(problems) }
}

/// fmi-rs checks structured names with a flex/bison parser that keeps global state; calls
/// from several threads (parallel tests, several models) are serialised through this lock.
static NAME_PARSER: Mutex<()> = Mutex::new(());

fn check_structured_name(name: &str) -> Result<(), String> {
    let _guard = NAME_PARSER.lock().unwrap_or_else(|e| e.into_inner());
    fmi_rs::model_description::validation::validate_structured_variable_name(name)
}

type Cached = Arc<Result<(String, String), String>>;

fn cached<M: Model>() -> Result<(String, String), String> {
    static CACHE: OnceLock<Mutex<HashMap<TypeId, Cached>>> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    let key = TypeId::of::<M>();
    // A panic while generating (inside a model hook) must not poison the cache, so the
    // lock is held only for look-up and insertion.
    if let Some(hit) = cache.lock().unwrap_or_else(|e| e.into_inner()).get(&key).cloned() {
        return (*hit).clone();
    }
    let result = Arc::new(generate::<M>());
    cache.lock().unwrap_or_else(|e| e.into_inner()).entry(key).or_insert_with(|| result.clone());
    (*result).clone()
}

fn generate<M: Model>() -> Result<(String, String), String> {
    let info = M::info();
    let table = M::variables();
    let model = M::new(&Environment::default()).map_err(|e| {
        format!(
            "model '{}': cannot create the model with a default environment to read its start values: {e}",
            info.model_name
        )
    })?;
    let body = Description::new(&info, &table, &model)?;
    let draft = body.render(GUID_PLACEHOLDER);
    let guid = guid_of(draft.as_bytes());
    Ok((body.render(&guid), guid))
}

/// 128-bit content hash formatted as a GUID: two FNV-1a-64 with different offset bases;
/// the version nibble is set to 8 ("custom", RFC 9562) and the variant bits to `10`.
pub fn guid_of(bytes: &[u8]) -> String {
    fn fnv1a(basis: u64, bytes: &[u8]) -> u64 {
        bytes.iter().fold(basis, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
    }
    let hi = fnv1a(0xcbf2_9ce4_8422_2325, bytes);
    let lo = fnv1a(0x6c62_272e_07bb_0142, bytes);
    let hi = (hi & !0xf000) | 0x8000; // version 8
    let lo = (lo & !(0b11 << 62)) | (0b10 << 62); // variant 10
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        hi >> 32,
        (hi >> 16) & 0xffff,
        hi & 0xffff,
        lo >> 48,
        lo & 0xffff_ffff_ffff
    )
}

/// Text of an XML attribute value, escaped. Characters that XML 1.0 cannot carry are
/// rejected by [`check_text`] before.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
    out
}

fn check_text(what: &str, text: &str) -> Result<(), String> {
    match text.chars().find(|&c| (c < ' ' && !matches!(c, '\n' | '\r' | '\t')) || c == '\u{fffe}' || c == '\u{ffff}') {
        Some(c) => Err(format!("{what} contains the character U+{:04X}, which XML cannot carry", c as u32)),
        None => Ok(()),
    }
}

/// A Real as the shortest text that parses back to the same `f64`.
fn real(v: f64) -> String {
    debug_assert!(v.is_finite());
    format!("{v:?}")
}

/// Values of `initial` the standard allows for a (legal) causality/variability pair.
fn allowed_initials(c: Causality, v: Variability) -> &'static [Initial] {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    match (c, v) {
        (C::Output | C::Local, V::Constant) => &[I::Exact],
        (C::Parameter, _) => &[I::Exact],
        (C::CalculatedParameter, _) | (C::Local, V::Fixed | V::Tunable) => &[I::Calculated, I::Approx],
        (C::Output | C::Local, _) => &[I::Calculated, I::Exact, I::Approx],
        (C::Input | C::Independent, _) => &[],
    }
}

/// One variable, checked and ready to print.
struct Row {
    name: String,
    description: String,
    causality: Causality,
    variability: Variability,
    /// Written only when it differs from the default.
    initial: Option<Initial>,
    effective_initial: Option<Initial>,
    ty: VarType,
    unit: Option<&'static str>,
    min: Option<String>,
    max: Option<String>,
    start: Option<String>,
}

struct Description {
    info: ModelInfo,
    /// `canSerializeFMUstate`: the model in its start state offers [`Model::serialize`].
    can_serialize: bool,
    rows: Vec<Row>,
    units: Vec<&'static units::Unit>,
}

impl Description {
    fn new<M: Model>(info: &ModelInfo, table: &VariableTable<M>, model: &M) -> Result<Self, String> {
        let mut problems = Vec::new();
        let mut p = |msg: String| problems.push(msg);

        for (what, text) in [
            ("modelName", info.model_name),
            ("modelIdentifier", info.model_identifier),
            ("description", info.description),
            ("author", info.package.authors),
            ("version", info.package.version),
            ("license", info.package.license),
        ] {
            if let Err(e) = check_text(what, text) {
                p(e);
            }
        }
        if info.model_name.is_empty() {
            p("modelName is empty".into());
        }
        if info.model_identifier.is_empty()
            || !info.model_identifier.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            || info.model_identifier.starts_with(|c: char| c.is_ascii_digit())
        {
            p(format!(
                "modelIdentifier '{}' must be a C identifier (it names the shared library and the function prefix)",
                info.model_identifier
            ));
        }
        if let Some(d) = info.default_experiment {
            let finite = d.start_time.is_finite() && d.stop_time.is_finite() && d.step_size.is_finite();
            if !finite || d.stop_time <= d.start_time || d.step_size <= 0.0 {
                p(format!(
                    "DefaultExperiment needs finite times, stopTime > startTime and stepSize > 0 (got start {:?} s, stop {:?} s, step {:?} s)",
                    d.start_time, d.stop_time, d.step_size
                ));
            }
        }
        if table.is_empty() {
            p("the model has no variables (FMI 2.0 requires at least one ScalarVariable)".into());
        }

        let mut names = HashMap::new();
        let mut used_units = BTreeSet::new();
        let mut rows = Vec::with_capacity(table.len());
        for (vr, var) in table.variables().iter().enumerate() {
            let before = problems.len();
            let mut p = |msg: String| problems.push(format!("variable '{}' (vr {vr}): {msg}", var.name));
            if let Some(first) = names.insert(var.name.as_str(), vr) {
                p(format!("duplicate name (also vr {first})"));
            }
            check_variable(var, &mut p);
            if let Some(unit) = var.unit {
                match units::lookup(unit) {
                    Some(u) => {
                        used_units.insert(u.name);
                    }
                    None => p(format!(
                        "unit '{unit}' is not in the unit catalogue (fmi2_export::units); known units: {}",
                        units::catalogue().iter().map(|u| u.name).collect::<Vec<_>>().join(", ")
                    )),
                }
            }
            let start = start_value(var, model).unwrap_or_else(|e| {
                p(e);
                None
            });
            if problems.len() > before {
                continue;
            }
            let default = default_initial(var.causality, var.variability).ok().flatten();
            rows.push(Row {
                name: var.name.clone(),
                description: var.description.clone(),
                causality: var.causality,
                variability: var.variability,
                initial: var.initial.filter(|&i| Some(i) != default),
                effective_initial: var.effective_initial(),
                ty: var.access.var_type(),
                unit: var.unit,
                min: bound(var, var.min),
                max: bound(var, var.max),
                start,
            });
        }
        if !problems.is_empty() {
            return Err(format!(
                "model '{}': invalid variable table / model information:\n  - {}",
                info.model_name,
                problems.join("\n  - ")
            ));
        }
        let units = used_units.into_iter().filter_map(units::lookup).collect();
        Ok(Self { info: info.clone(), can_serialize: model.serialize().is_some(), rows, units })
    }

    fn render(&self, guid: &str) -> String {
        let info = &self.info;
        let mut x = String::with_capacity(4096 + 256 * self.rows.len());
        let opt = |x: &mut String, name: &str, value: &str| {
            if !value.is_empty() {
                let _ = write!(x, "\n  {name}=\"{}\"", escape(value));
            }
        };
        x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription\n  fmiVersion=\"2.0\"");
        opt(&mut x, "modelName", info.model_name);
        opt(&mut x, "guid", guid);
        opt(&mut x, "description", info.description);
        opt(&mut x, "author", info.package.authors);
        opt(&mut x, "version", info.package.version);
        opt(&mut x, "copyright", info.package.authors);
        opt(&mut x, "license", info.package.license);
        opt(&mut x, "generationTool", concat!("fmi2-export ", env!("CARGO_PKG_VERSION")));
        x.push_str("\n  variableNamingConvention=\"structured\"\n  numberOfEventIndicators=\"0\">\n");

        let _ = writeln!(
            x,
            "  <CoSimulation\n    modelIdentifier=\"{}\"\n    needsExecutionTool=\"false\"\n    \
             canHandleVariableCommunicationStepSize=\"{}\"\n    canInterpolateInputs=\"false\"\n    \
             maxOutputDerivativeOrder=\"0\"\n    canRunAsynchronuously=\"false\"\n    \
             canBeInstantiatedOnlyOncePerProcess=\"false\"\n    canNotUseMemoryManagementFunctions=\"true\"\n    \
             canGetAndSetFMUstate=\"true\"\n    canSerializeFMUstate=\"{}\"\n    \
             providesDirectionalDerivative=\"false\"/>",
            escape(info.model_identifier),
            info.variable_step_size,
            self.can_serialize
        );

        if !self.units.is_empty() {
            x.push_str("  <UnitDefinitions>\n");
            for u in &self.units {
                let _ = write!(x, "    <Unit name=\"{}\">\n      <BaseUnit", escape(u.name));
                for (name, e) in units::BASE_UNITS.iter().zip(u.exponents) {
                    if e != 0 {
                        let _ = write!(x, " {name}=\"{e}\"");
                    }
                }
                if u.factor != 1.0 {
                    let _ = write!(x, " factor=\"{}\"", real(u.factor));
                }
                if u.offset != 0.0 {
                    let _ = write!(x, " offset=\"{}\"", real(u.offset));
                }
                x.push_str("/>\n    </Unit>\n");
            }
            x.push_str("  </UnitDefinitions>\n");
        }

        x.push_str("  <LogCategories>\n");
        for (name, description) in LOG_CATEGORIES {
            let _ = writeln!(x, "    <Category name=\"{name}\" description=\"{}\"/>", escape(description));
        }
        x.push_str("  </LogCategories>\n");

        if let Some(d) = info.default_experiment {
            let _ = writeln!(
                x,
                "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
                real(d.start_time),
                real(d.stop_time),
                real(d.step_size)
            );
        }

        x.push_str("  <ModelVariables>\n");
        for (vr, r) in self.rows.iter().enumerate() {
            let _ = write!(
                x,
                "    <!-- index {} -->\n    <ScalarVariable\n      name=\"{}\"\n      valueReference=\"{vr}\"",
                vr + 1,
                escape(&r.name)
            );
            if !r.description.is_empty() {
                let _ = write!(x, "\n      description=\"{}\"", escape(&r.description));
            }
            let _ = write!(
                x,
                "\n      causality=\"{}\"\n      variability=\"{}\"",
                r.causality.as_str(),
                r.variability.as_str()
            );
            if let Some(i) = r.initial {
                let _ = write!(x, "\n      initial=\"{}\"", i.as_str());
            }
            let _ = write!(x, ">\n      <{}", r.ty.as_str());
            if let Some(u) = r.unit {
                let _ = write!(x, " unit=\"{}\"", escape(u));
            }
            for (name, value) in [("min", &r.min), ("max", &r.max), ("start", &r.start)] {
                if let Some(v) = value {
                    let _ = write!(x, " {name}=\"{v}\"");
                }
            }
            x.push_str("/>\n    </ScalarVariable>\n");
        }
        x.push_str("  </ModelVariables>\n");

        x.push_str("  <ModelStructure>\n");
        let unknowns = |x: &mut String, element: &str, selected: Vec<usize>, dependencies: Option<&str>| {
            if !selected.is_empty() {
                let _ = writeln!(x, "    <{element}>");
                for i in selected {
                    match dependencies {
                        Some(d) => {
                            let _ = writeln!(x, "      <Unknown index=\"{}\" dependencies=\"{d}\"/>", i + 1);
                        }
                        None => {
                            let _ = writeln!(x, "      <Unknown index=\"{}\"/>", i + 1);
                        }
                    }
                }
                let _ = writeln!(x, "    </{element}>");
            }
        };
        let deps = info.dependencies;
        // At communication points the knowns are the inputs: none, or all (attribute absent).
        let output_deps = (!deps.feedthrough).then(String::new);
        unknowns(&mut x, "Outputs", self.output_positions(), output_deps.as_deref());
        // In Initialization Mode the knowns are the inputs and the variables with initial exact.
        let initial_deps = (!deps.initial_on_inputs).then(|| self.initial_knowns_without_inputs());
        unknowns(&mut x, "InitialUnknowns", self.initial_unknown_positions(), initial_deps.as_deref());
        x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
        x
    }

    /// The `ScalarVariable` indices (ascending, space-separated) of the variables with initial
    /// exact: the knowns of Initialization Mode other than the inputs.
    fn initial_knowns_without_inputs(&self) -> String {
        let known = |r: &Row| r.causality != Causality::Input && r.effective_initial == Some(Initial::Exact);
        let indices: Vec<String> =
            (0..self.rows.len()).filter(|&i| known(&self.rows[i])).map(|i| (i + 1).to_string()).collect();
        indices.join(" ")
    }

    /// Table positions of `<Outputs>`: exactly the variables with causality output.
    fn output_positions(&self) -> Vec<usize> {
        (0..self.rows.len()).filter(|&i| self.rows[i].causality == Causality::Output).collect()
    }

    /// Table positions of `<InitialUnknowns>` (FMI 2.0, section 2.2.8): outputs with
    /// initial approx or calculated, and every calculated parameter. (Continuous states and
    /// derivatives are not exposed: a Co-Simulation FMU has no `<Derivatives>` here.)
    fn initial_unknown_positions(&self) -> Vec<usize> {
        (0..self.rows.len())
            .filter(|&i| {
                let r = &self.rows[i];
                match r.causality {
                    Causality::Output => matches!(r.effective_initial, Some(Initial::Approx | Initial::Calculated)),
                    Causality::CalculatedParameter => true,
                    _ => false,
                }
            })
            .collect()
    }
}

fn check_variable<M>(var: &Variable<M>, p: &mut impl FnMut(String)) {
    if var.name.is_empty() {
        p("empty name".into());
    } else if let Err(e) = check_structured_name(&var.name) {
        p(format!("name does not follow the structured naming convention: {e}"));
    }
    if let Err(e) = check_text("name", &var.name) {
        p(e);
    }
    if let Err(e) = check_text("description", &var.description) {
        p(e);
    }
    let ty = var.access.var_type();
    let (c, v) = (var.causality, var.variability);
    if ty != VarType::Real && v == Variability::Continuous {
        p(format!("a {} cannot be continuous (use discrete)", ty.as_str()));
    }
    match default_initial(c, v) {
        Err(()) => p(format!("causality {} with variability {} is not allowed by FMI 2.0", c.as_str(), v.as_str())),
        Ok(_) => {
            if let Some(i) = var.initial
                && !allowed_initials(c, v).contains(&i)
            {
                p(format!(
                    "initial {} is not allowed for causality {} / variability {}",
                    i.as_str(),
                    c.as_str(),
                    v.as_str()
                ));
            }
        }
    }
    let needs_setter = matches!(c, Causality::Parameter | Causality::Input);
    if needs_setter && !var.access.settable() {
        p(format!("a {} needs a setter (set_real / set_integer / set_boolean)", c.as_str()));
    }
    if !needs_setter
        && v != Variability::Constant
        && matches!(var.effective_initial(), Some(Initial::Exact | Initial::Approx))
        && !var.access.settable()
    {
        p(format!(
            "initial {} lets the importer set its start value, so it needs a setter",
            var.effective_initial().map_or("", Initial::as_str)
        ));
    }
    if v == Variability::Constant && var.access.settable() {
        p("a constant cannot have a setter".into());
    }
    if var.unit.is_some() && ty != VarType::Real {
        p("only Real variables have a unit".into());
    }
    match ty {
        VarType::Boolean if var.min.is_some() || var.max.is_some() => p("a Boolean has no min/max".into()),
        VarType::Integer => {
            for b in [var.min, var.max].into_iter().flatten() {
                if b.fract() != 0.0 || !(f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(&b) {
                    p(format!("Integer bound {b:?} is not an Integer"));
                }
            }
        }
        _ => {
            for b in [var.min, var.max].into_iter().flatten() {
                if !b.is_finite() {
                    p(format!("bound {b:?} is not finite"));
                }
            }
        }
    }
    if let (Some(lo), Some(hi)) = (var.min, var.max)
        && lo > hi
    {
        p(format!("min {lo:?} > max {hi:?}"));
    }
}

fn bound<M>(var: &Variable<M>, b: Option<f64>) -> Option<String> {
    b.map(|b| match var.access.var_type() {
        VarType::Integer => format!("{}", b as i32),
        _ => real(b),
    })
}

/// The `start` attribute, read through the getter from a fresh model.
fn start_value<M>(var: &Variable<M>, model: &M) -> Result<Option<String>, String> {
    if !var.has_start() {
        return Ok(None);
    }
    let in_range = |v: f64| var.min.is_none_or(|lo| v >= lo) && var.max.is_none_or(|hi| v <= hi);
    let text = match &var.access {
        Access::Real { get, .. } => {
            let v = get(model);
            if !v.is_finite() {
                return Err(format!("start value {v:?} is not finite"));
            }
            if !in_range(v) {
                return Err(format!("start value {v:?} is outside [min, max]"));
            }
            real(v)
        }
        Access::Integer { get, .. } => {
            let v = get(model);
            if !in_range(f64::from(v)) {
                return Err(format!("start value {v} is outside [min, max]"));
            }
            v.to_string()
        }
        Access::Boolean { get, .. } => get(model).to_string(),
    };
    Ok(Some(text))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_round_trip() {
        for v in [0.0, -0.0, 1.0, 0.1, 1.0 / 3.0, 1e-300, 6.02214076e23, f64::MAX, f64::MIN_POSITIVE, 5e-324] {
            let s = real(v);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{s}");
            assert!(!s.contains("inf") && !s.contains("NaN"));
        }
    }

    #[test]
    fn escaping() {
        assert_eq!(escape(r#"a<b & "c" 'd'>"#), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
        assert_eq!(escape("x\ny"), "x&#10;y");
        assert!(check_text("d", "bell\u{7}").is_err());
        assert!(check_text("d", "tab\tok").is_ok());
    }

    #[test]
    fn guid_format_and_sensitivity() {
        let a = guid_of(b"abc");
        let b = guid_of(b"abd");
        assert_ne!(a, b);
        assert_eq!(a, guid_of(b"abc"));
        assert_eq!(a.len(), 38);
        let parts: Vec<_> = a.trim_matches(['{', '}']).split('-').map(str::len).collect();
        assert_eq!(parts, [8, 4, 4, 4, 12]);
        assert!(a.starts_with('{') && a.ends_with('}'));
        assert_eq!(a.as_bytes()[15], b'8', "version nibble: {a}");
    }

    #[test]
    fn default_initials_match_standard() {
        use Causality as C;
        use Variability as V;
        assert_eq!(default_initial(C::Parameter, V::Fixed), Ok(Some(Initial::Exact)));
        assert_eq!(default_initial(C::Output, V::Continuous), Ok(Some(Initial::Calculated)));
        assert_eq!(default_initial(C::Input, V::Continuous), Ok(None));
        assert!(default_initial(C::Parameter, V::Continuous).is_err());
        assert!(default_initial(C::Input, V::Fixed).is_err());
        assert!(default_initial(C::Output, V::Fixed).is_err());
        assert!(default_initial(C::Independent, V::Discrete).is_err());
    }
}
