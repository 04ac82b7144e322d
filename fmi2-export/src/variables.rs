//! The variable table: each variable is declared once, with its accessors. Models declare
//! their variables on their fields with `#[derive(Variables)]` ([`crate::declare`]), which
//! writes the table; the builder below is the table's own API (the derive's code, and models
//! with a variable that is no field):
//!
//! ```ignore
//! let mut t = VariableTable::new();
//! t.real("body.z", |m: &Plant| m.out.z)
//!     .output().unit("m").description("height of the body's CoG above z = 0");
//! t.real("contact.stiffness", |m: &Plant| m.p.k)
//!     .parameter().set_real(|m, v| { m.p.k = v; Ok(()) }).unit("N/m").min(0.0);
//! ```
//! The value reference of a variable is its position in the table.
//!
//! The layer checks the table when it writes `modelDescription.xml` (see [`crate::xml`]):
//! legal causality/variability/initial combinations, a setter for every parameter and
//! input, units from [`crate::units`], structured names, start values within min/max.

use crate::error::ModelResult;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
}

impl VarType {
    pub fn as_str(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
        }
    }
}

pub type Getter<M, T> = Box<dyn Fn(&M) -> T + Send + Sync>;
pub type Setter<M, T> = Box<dyn Fn(&mut M, T) -> ModelResult + Send + Sync>;

/// Typed accessors of one variable.
pub enum Access<M> {
    Real { get: Getter<M, f64>, set: Option<Setter<M, f64>> },
    Integer { get: Getter<M, i32>, set: Option<Setter<M, i32>> },
    Boolean { get: Getter<M, bool>, set: Option<Setter<M, bool>> },
}

impl<M> Access<M> {
    pub fn var_type(&self) -> VarType {
        match self {
            Access::Real { .. } => VarType::Real,
            Access::Integer { .. } => VarType::Integer,
            Access::Boolean { .. } => VarType::Boolean,
        }
    }
    pub fn settable(&self) -> bool {
        match self {
            Access::Real { set, .. } => set.is_some(),
            Access::Integer { set, .. } => set.is_some(),
            Access::Boolean { set, .. } => set.is_some(),
        }
    }
}

/// One scalar variable.
pub struct Variable<M> {
    pub name: String,
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` means: the default of the standard for this causality/variability.
    pub initial: Option<Initial>,
    /// SI unit of a Real, written as in the unit catalogue (`crate::units`).
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub access: Access<M>,
}

impl<M> Variable<M> {
    /// Whether the model description carries a start value for this variable
    /// (FMI 2.0, section 2.2.7: inputs, parameters, and `initial` exact or approx).
    pub fn has_start(&self) -> bool {
        match self.effective_initial() {
            Some(Initial::Exact) | Some(Initial::Approx) => true,
            Some(Initial::Calculated) => false,
            None => matches!(self.causality, Causality::Input),
        }
    }

    /// `initial` as the standard defines it when the attribute is left out.
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial.or_else(|| default_initial(self.causality, self.variability).ok().flatten())
    }
}

/// `initial` as the standard defines it when the attribute is absent; `None` for
/// combinations that are illegal in FMI 2.0 (and for input/independent, which have none).
pub(crate) fn default_initial(c: Causality, v: Variability) -> Result<Option<Initial>, ()> {
    use Causality as C;
    use Variability as V;
    match (c, v) {
        (C::Output | C::Local, V::Constant) => Ok(Some(Initial::Exact)),
        (C::Parameter, V::Fixed | V::Tunable) => Ok(Some(Initial::Exact)),
        (C::CalculatedParameter, V::Fixed | V::Tunable) => Ok(Some(Initial::Calculated)),
        (C::Local, V::Fixed | V::Tunable) => Ok(Some(Initial::Calculated)),
        (C::Input, V::Discrete | V::Continuous) => Ok(None),
        (C::Output | C::Local, V::Discrete | V::Continuous) => Ok(Some(Initial::Calculated)),
        (C::Independent, V::Continuous) => Ok(None),
        _ => Err(()),
    }
}

/// All variables of a model, in value-reference order.
pub struct VariableTable<M> {
    vars: Vec<Variable<M>>,
}

impl<M> Default for VariableTable<M> {
    fn default() -> Self {
        Self { vars: Vec::new() }
    }
}

impl<M> VariableTable<M> {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn variables(&self) -> &[Variable<M>] {
        &self.vars
    }

    pub fn len(&self) -> usize {
        self.vars.len()
    }

    pub fn is_empty(&self) -> bool {
        self.vars.is_empty()
    }

    /// The variable with value reference `vr`.
    pub fn get(&self, vr: u32) -> Option<&Variable<M>> {
        self.vars.get(vr as usize)
    }

    pub fn by_name(&self, name: &str) -> Option<(u32, &Variable<M>)> {
        self.vars.iter().position(|v| v.name == name).map(|i| (i as u32, &self.vars[i]))
    }

    pub(crate) fn push_variable(&mut self, v: Variable<M>) {
        self.vars.push(v);
    }

    fn push(&mut self, name: impl Into<String>, access: Access<M>) -> VarBuilder<'_, M> {
        self.vars.push(Variable {
            name: name.into(),
            description: String::new(),
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: None,
            unit: None,
            min: None,
            max: None,
            access,
        });
        VarBuilder { var: self.vars.last_mut().expect("just pushed") }
    }

    pub fn real(
        &mut self,
        name: impl Into<String>,
        get: impl Fn(&M) -> f64 + Send + Sync + 'static,
    ) -> VarBuilder<'_, M> {
        self.push(name, Access::Real { get: Box::new(get), set: None })
    }

    pub fn integer(
        &mut self,
        name: impl Into<String>,
        get: impl Fn(&M) -> i32 + Send + Sync + 'static,
    ) -> VarBuilder<'_, M> {
        self.push(name, Access::Integer { get: Box::new(get), set: None })
    }

    pub fn boolean(
        &mut self,
        name: impl Into<String>,
        get: impl Fn(&M) -> bool + Send + Sync + 'static,
    ) -> VarBuilder<'_, M> {
        self.push(name, Access::Boolean { get: Box::new(get), set: None })
    }
}

/// Fluent setter of a variable's attributes, returned by [`VariableTable::real`] & co.
pub struct VarBuilder<'a, M> {
    var: &'a mut Variable<M>,
}

impl<M> VarBuilder<'_, M> {
    pub fn description(self, d: impl Into<String>) -> Self {
        self.var.description = d.into();
        self
    }
    pub fn unit(self, u: &'static str) -> Self {
        self.var.unit = Some(u);
        self
    }
    pub fn min(self, v: f64) -> Self {
        self.var.min = Some(v);
        self
    }
    pub fn max(self, v: f64) -> Self {
        self.var.max = Some(v);
        self
    }
    pub fn causality(self, c: Causality) -> Self {
        self.var.causality = c;
        self
    }
    pub fn variability(self, v: Variability) -> Self {
        self.var.variability = v;
        self
    }
    pub fn initial(self, i: Initial) -> Self {
        self.var.initial = Some(i);
        self
    }
    /// Input: continuous for Reals, discrete otherwise. Needs a setter.
    pub fn input(self) -> Self {
        let variability =
            if self.var.access.var_type() == VarType::Real { Variability::Continuous } else { Variability::Discrete };
        self.causality(Causality::Input).variability(variability)
    }
    /// Output: continuous for Reals, discrete otherwise; `initial` calculated.
    pub fn output(self) -> Self {
        let variability =
            if self.var.access.var_type() == VarType::Real { Variability::Continuous } else { Variability::Discrete };
        self.causality(Causality::Output).variability(variability)
    }
    /// Fixed parameter (settable before `fmi2ExitInitializationMode`). Needs a setter.
    pub fn parameter(self) -> Self {
        self.causality(Causality::Parameter).variability(Variability::Fixed)
    }
    /// Tunable parameter (also settable between steps). Needs a setter.
    pub fn tunable(self) -> Self {
        self.causality(Causality::Parameter).variability(Variability::Tunable)
    }
    /// Value computed from parameters at initialisation.
    pub fn calculated_parameter(self) -> Self {
        self.causality(Causality::CalculatedParameter).variability(Variability::Fixed)
    }

    pub fn set_real(self, set: impl Fn(&mut M, f64) -> ModelResult + Send + Sync + 'static) -> Self {
        match &mut self.var.access {
            Access::Real { set: s, .. } => *s = Some(Box::new(set)),
            _ => panic!("set_real on non-Real variable {}", self.var.name),
        }
        self
    }
    pub fn set_integer(self, set: impl Fn(&mut M, i32) -> ModelResult + Send + Sync + 'static) -> Self {
        match &mut self.var.access {
            Access::Integer { set: s, .. } => *s = Some(Box::new(set)),
            _ => panic!("set_integer on non-Integer variable {}", self.var.name),
        }
        self
    }
    pub fn set_boolean(self, set: impl Fn(&mut M, bool) -> ModelResult + Send + Sync + 'static) -> Self {
        match &mut self.var.access {
            Access::Boolean { set: s, .. } => *s = Some(Box::new(set)),
            _ => panic!("set_boolean on non-Boolean variable {}", self.var.name),
        }
        self
    }
}
