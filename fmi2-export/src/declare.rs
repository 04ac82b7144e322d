//! Variables declared on the fields of a model's structs: `#[derive(Variables)]`
//! (crate `fmi2-export-derive`) writes, for every `#[fmi(...)]` attribute, one call of
//! [`VariableTable::declare_field`]; this module holds what that code needs.
//!
//! A field is reached from the model through an [`At`] (getter and mutable accessor,
//! composed along the path of flattened fields); its Rust type is converted to the FMI type
//! by a [`Codec`] ([`Plain`] for the [`Scalar`] types). Names and descriptions are templates
//! whose `{key}` placeholders are replaced by the [`Labels`] of the enclosing indices.

use std::fmt::Display;
use std::sync::Arc;

use crate::error::ModelError;
use crate::variables::{Access, Causality, Getter, Setter, VarType, Variability, Variable, VariableTable};

/// A struct whose fields declare FMI variables. Implemented by `#[derive(Variables)]`.
pub trait Variables: 'static {
    /// Appends the struct's variables to `t`, in declaration order; `at` reaches the struct
    /// inside the model `M`; `labels` are those of enclosing indices.
    fn declare<M: 'static>(t: &mut VariableTable<M>, at: &At<M, Self>, labels: &Labels)
    where
        Self: Sized;
}

type Get<M, S> = Arc<dyn Fn(&M) -> &S + Send + Sync>;
type GetMut<M, S> = Arc<dyn Fn(&mut M) -> &mut S + Send + Sync>;

/// Where a value of type `S` sits inside a model `M`.
pub struct At<M, S> {
    get: Get<M, S>,
    get_mut: GetMut<M, S>,
}

impl<M, S> Clone for At<M, S> {
    fn clone(&self) -> Self {
        Self { get: self.get.clone(), get_mut: self.get_mut.clone() }
    }
}

fn shared<M, S, F: Fn(&M) -> &S>(f: F) -> F {
    f
}

fn exclusive<M, S, F: Fn(&mut M) -> &mut S>(f: F) -> F {
    f
}

impl<M: 'static> At<M, M> {
    /// The model itself.
    pub fn root() -> Self {
        Self { get: Arc::new(shared(|m: &M| m)), get_mut: Arc::new(exclusive(|m: &mut M| m)) }
    }
}

impl<M: 'static, S: 'static> At<M, S> {
    /// The part of `S` that `get` and `get_mut` reach.
    pub fn then<T: 'static>(
        &self,
        get: impl Fn(&S) -> &T + Send + Sync + 'static,
        get_mut: impl Fn(&mut S) -> &mut T + Send + Sync + 'static,
    ) -> At<M, T> {
        let (outer, outer_mut) = (self.get.clone(), self.get_mut.clone());
        At {
            get: Arc::new(shared(move |m: &M| get(outer(m)))),
            get_mut: Arc::new(exclusive(move |m: &mut M| get_mut(outer_mut(m)))),
        }
    }

    pub fn get<'a>(&self, m: &'a M) -> &'a S {
        (self.get)(m)
    }

    pub fn get_mut<'a>(&self, m: &'a mut M) -> &'a mut S {
        (self.get_mut)(m)
    }
}

/// The labels of the indices a declaration is inside of, e.g. `leg` → `"3"`.
#[derive(Debug, Clone, Default)]
pub struct Labels(Vec<(&'static str, String)>);

impl Labels {
    /// These labels and `key` → `label`.
    pub fn with(&self, key: &'static str, label: impl Display) -> Labels {
        let mut l = self.0.clone();
        l.push((key, label.to_string()));
        Labels(l)
    }

    /// `template` with every `{key}` replaced by its label.
    ///
    /// # Panics
    /// On a placeholder without a label: a declaration error, found when the table is first
    /// built (by `cargo xtask fmus`, which writes the model description from it).
    pub fn expand(&self, template: &str) -> String {
        let mut out = template.to_string();
        for (key, label) in &self.0 {
            out = out.replace(&format!("{{{key}}}"), label);
        }
        assert!(!out.contains('{'), "`{template}`: a placeholder has no index label (labels: {:?})", self.0);
        out
    }
}

/// The FMI 2.0 types a variable can have here.
pub trait FmiType: Copy + Display + Send + Sync + 'static {
    const TYPE: VarType;
    fn access<M>(get: Getter<M, Self>, set: Option<Setter<M, Self>>) -> Access<M>;
}

impl FmiType for f64 {
    const TYPE: VarType = VarType::Real;
    fn access<M>(get: Getter<M, Self>, set: Option<Setter<M, Self>>) -> Access<M> {
        Access::Real { get, set }
    }
}

impl FmiType for i32 {
    const TYPE: VarType = VarType::Integer;
    fn access<M>(get: Getter<M, Self>, set: Option<Setter<M, Self>>) -> Access<M> {
        Access::Integer { get, set }
    }
}

impl FmiType for bool {
    const TYPE: VarType = VarType::Boolean;
    fn access<M>(get: Getter<M, Self>, set: Option<Setter<M, Self>>) -> Access<M> {
        Access::Boolean { get, set }
    }
}

/// A Rust type stored in a field that maps to one FMI type (an enum to an Integer, ...).
pub trait Scalar: Sized + 'static {
    type Fmi: FmiType;
    fn to_fmi(&self) -> Self::Fmi;
    /// The value set through FMI; `Err` says what is wrong with it ("must be ...").
    fn from_fmi(v: Self::Fmi) -> Result<Self, String>;
}

macro_rules! identity_scalar {
    ($($t:ty),*) => {$(
        impl Scalar for $t {
            type Fmi = $t;
            fn to_fmi(&self) -> $t {
                *self
            }
            fn from_fmi(v: $t) -> Result<$t, String> {
                Ok(v)
            }
        }
    )*};
}
identity_scalar!(f64, i32, bool);

impl Scalar for u32 {
    type Fmi = i32;
    fn to_fmi(&self) -> i32 {
        i32::try_from(*self).unwrap_or(i32::MAX)
    }
    fn from_fmi(v: i32) -> Result<u32, String> {
        u32::try_from(v).map_err(|_| "must be ≥ 0".to_string())
    }
}

/// The conversion between a field of type `T` and its FMI value (`with = ...`).
pub trait Codec<T>: 'static {
    type Fmi: FmiType;
    fn to_fmi(v: &T) -> Self::Fmi;
    fn from_fmi(v: Self::Fmi) -> Result<T, String>;
}

/// The [`Scalar`] conversion (the default).
pub struct Plain;

impl<T: Scalar> Codec<T> for Plain {
    type Fmi = T::Fmi;
    fn to_fmi(v: &T) -> T::Fmi {
        v.to_fmi()
    }
    fn from_fmi(v: T::Fmi) -> Result<T, String> {
        T::from_fmi(v)
    }
}

/// A 0-based index stored in Rust, 1-based in FMI (leg 1 is index 0).
pub struct OneBased;

impl Codec<usize> for OneBased {
    type Fmi = i32;
    fn to_fmi(v: &usize) -> i32 {
        i32::try_from(*v + 1).unwrap_or(i32::MAX)
    }
    fn from_fmi(v: i32) -> Result<usize, String> {
        usize::try_from(v).ok().and_then(|v| v.checked_sub(1)).ok_or_else(|| "must be ≥ 1".to_string())
    }
}

/// Checks a field may name with `check = ...`, beyond the declared min/max.
pub mod checks {
    /// Strictly positive (a step, a period, a stiffness: the minimum 0 itself is excluded).
    pub fn positive(v: &f64) -> Result<(), String> {
        if *v > 0.0 { Ok(()) } else { Err("must be > 0".to_string()) }
    }
}

/// A check at set beyond min/max: `Err` says what is wrong ("must be > 0").
pub type Check<T> = fn(&T) -> Result<(), String>;

/// One declared variable, as `#[derive(Variables)]` writes it.
pub struct FieldDecl<T> {
    pub name: String,
    pub description: String,
    pub causality: Causality,
    /// A parameter that may also be set between steps.
    pub tunable: bool,
    /// Inputs and parameters: the layer may write the field.
    pub settable: bool,
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub check: Option<Check<T>>,
}

impl<M: 'static> VariableTable<M> {
    /// The table of a model whose fields declare its variables.
    pub fn declared() -> Self
    where
        M: Variables,
    {
        let mut t = Self::new();
        M::declare(&mut t, &At::root(), &Labels::default());
        t
    }

    /// Appends the variable of field `at` (the code `#[derive(Variables)]` writes).
    pub fn declare_field<T: 'static, C: Codec<T>>(&mut self, at: At<M, T>, d: FieldDecl<T>) {
        let reader = at.clone();
        let get: Getter<M, C::Fmi> = Box::new(move |m: &M| C::to_fmi(reader.get(m)));
        let set = d.settable.then(|| {
            let (name, check) = (d.name.clone(), d.check);
            Box::new(move |m: &mut M, v: C::Fmi| {
                let bad = |e: String| ModelError::error(format!("{name} {e}, got {v}"));
                let x = C::from_fmi(v).map_err(bad)?;
                if let Some(check) = check {
                    check(&x).map_err(bad)?;
                }
                *at.get_mut(m) = x;
                Ok(())
            }) as Setter<M, C::Fmi>
        });
        let continuous = if C::Fmi::TYPE == VarType::Real { Variability::Continuous } else { Variability::Discrete };
        let variability = match d.causality {
            Causality::Parameter if d.tunable => Variability::Tunable,
            Causality::Parameter | Causality::CalculatedParameter => Variability::Fixed,
            _ => continuous,
        };
        self.push_variable(Variable {
            name: d.name,
            description: d.description,
            causality: d.causality,
            variability,
            initial: None,
            unit: d.unit,
            min: d.min,
            max: d.max,
            access: C::Fmi::access(get, set),
        });
    }
}
