//! `#[derive(Variables)]`: names, order, kinds, ranges, checks and codecs as declared.

use fmi2_export::{Access, Causality, OneBased, Scalar, VarType, Variability, VariableTable, Variables, checks};

const LEGS: [&str; 2] = ["1", "2"];
const AXES: [&str; 3] = ["x", "y", "z"];
const LIMITS: [f64; 3] = [0.5, 1.0, 1.5];

#[derive(Debug, Clone, Copy, PartialEq)]
enum Engine {
    Fast = 1,
    Exact = 2,
}

impl Scalar for Engine {
    type Fmi = i32;
    fn to_fmi(&self) -> i32 {
        *self as i32
    }
    fn from_fmi(v: i32) -> Result<Self, String> {
        match v {
            1 => Ok(Engine::Fast),
            2 => Ok(Engine::Exact),
            _ => Err("must be 1 or 2".into()),
        }
    }
}

#[derive(Debug, Clone, Default)]
struct Inner {
    offset: [f64; 3],
    first: usize,
}

#[derive(Debug, Clone, Variables)]
struct Sensors {
    #[fmi(output, group = "leg", name = "leg[{leg}].force", index(leg = LEGS), unit = "N",
          description = "force of leg {leg}")]
    force: [f64; 2],
    #[fmi(output, group = "leg", name = "leg[{leg}].sole.{axis}", index(leg = LEGS, axis = AXES), unit = "m")]
    sole: [[f64; 3]; 2],
    #[fmi(output, group = "leg", name = "leg[{leg}].loaded", index(leg = LEGS))]
    loaded: [bool; 2],
}

#[derive(Debug, Clone, Variables)]
struct Model {
    #[fmi(input, name = "current[{axis}]", index(axis = AXES), unit = "A", min = -LIMITS[axis], max = LIMITS[axis])]
    current: [f64; 3],
    #[fmi(flatten)]
    sensors: Sensors,
    #[fmi(parameter, name = "step", unit = "s", min = 0.0, max = 1.0, check = checks::positive)]
    step: f64,
    #[fmi(tunable, name = "gain", unit = "1")]
    gain: f64,
    #[fmi(parameter, name = "engine", min = 1, max = 2)]
    engine: Engine,
    #[fmi(parameter, name = "inner.offset.{axis}", path = offset, index(axis = AXES), unit = "m")]
    #[fmi(parameter, name = "inner.first", path = first, with = OneBased, min = 1, max = 2)]
    inner: Inner,
    #[fmi(calculated_parameter, name = "rate", unit = "1/s")]
    rate: f64,
    #[fmi(local, name = "count")]
    count: u32,
    #[allow(dead_code)] // a field without #[fmi] declares nothing
    not_a_variable: String,
}

fn model() -> Model {
    Model {
        current: [0.1, 0.2, 0.3],
        sensors: Sensors { force: [10.0, 20.0], sole: [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], loaded: [true, false] },
        step: 0.001,
        gain: 2.0,
        engine: Engine::Exact,
        inner: Inner { offset: [7.0, 8.0, 9.0], first: 1 },
        rate: 1000.0,
        count: 7,
        not_a_variable: String::new(),
    }
}

fn table() -> VariableTable<Model> {
    VariableTable::declared()
}

fn real(t: &VariableTable<Model>, name: &str) -> (f64, bool) {
    match &t.by_name(name).unwrap().1.access {
        Access::Real { get, set } => (get(&model()), set.is_some()),
        _ => panic!("{name} is not a Real"),
    }
}

#[test]
fn variables_come_in_declaration_order_with_groups_interleaved_and_templates_expanded() {
    let t = table();
    let names: Vec<&str> = t.variables().iter().map(|v| v.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "current[x]",
            "current[y]",
            "current[z]",
            "leg[1].force",
            "leg[1].sole.x",
            "leg[1].sole.y",
            "leg[1].sole.z",
            "leg[1].loaded",
            "leg[2].force",
            "leg[2].sole.x",
            "leg[2].sole.y",
            "leg[2].sole.z",
            "leg[2].loaded",
            "step",
            "gain",
            "engine",
            "inner.offset.x",
            "inner.offset.y",
            "inner.offset.z",
            "inner.first",
            "rate",
            "count",
        ]
    );
    assert_eq!(t.by_name("leg[2].force").unwrap().1.description, "force of leg 2");
}

#[test]
fn kinds_types_units_and_ranges_are_as_declared() {
    let t = table();
    let v = |n: &str| t.by_name(n).unwrap().1;
    assert_eq!((v("current[y]").causality, v("current[y]").variability), (Causality::Input, Variability::Continuous));
    assert_eq!((v("current[z]").min, v("current[z]").max), (Some(-1.5), Some(1.5)));
    assert_eq!(v("current[z]").unit, Some("A"));
    assert_eq!(
        (v("leg[1].loaded").causality, v("leg[1].loaded").variability),
        (Causality::Output, Variability::Discrete)
    );
    assert_eq!(v("leg[1].loaded").access.var_type(), VarType::Boolean);
    assert_eq!((v("step").causality, v("step").variability), (Causality::Parameter, Variability::Fixed));
    assert_eq!(v("gain").variability, Variability::Tunable);
    assert_eq!(v("engine").access.var_type(), VarType::Integer);
    assert_eq!((v("rate").causality, v("rate").variability), (Causality::CalculatedParameter, Variability::Fixed));
    assert_eq!((v("count").causality, v("count").access.var_type()), (Causality::Local, VarType::Integer));
    // only inputs and parameters are settable
    for var in t.variables() {
        let settable = matches!(var.causality, Causality::Input | Causality::Parameter);
        assert_eq!(var.access.settable(), settable, "{}", var.name);
    }
}

#[test]
fn getters_read_and_setters_write_the_declared_field() {
    let t = table();
    assert_eq!(real(&t, "leg[2].sole.y"), (5.0, false));
    assert_eq!(real(&t, "inner.offset.z"), (9.0, true));
    let mut m = model();
    match &t.by_name("current[y]").unwrap().1.access {
        Access::Real { set: Some(set), .. } => set(&mut m, -0.25).unwrap(),
        _ => panic!(),
    }
    assert_eq!(m.current, [0.1, -0.25, 0.3]);
    match &t.by_name("inner.first").unwrap().1.access {
        Access::Integer { get, set: Some(set) } => {
            assert_eq!(get(&m), 2, "index 1 is 2 in FMI");
            set(&mut m, 1).unwrap();
            assert_eq!(m.inner.first, 0);
            let e = set(&mut m, 0).unwrap_err();
            assert_eq!(e.message, "inner.first must be ≥ 1, got 0");
        }
        _ => panic!(),
    }
    match &t.by_name("engine").unwrap().1.access {
        Access::Integer { get, set: Some(set) } => {
            assert_eq!(get(&m), 2);
            set(&mut m, 1).unwrap();
            assert_eq!(m.engine, Engine::Fast);
            assert_eq!(set(&mut m, 3).unwrap_err().message, "engine must be 1 or 2, got 3");
            assert_eq!(m.engine, Engine::Fast, "a refused value leaves the field as it was");
        }
        _ => panic!(),
    }
    match &t.by_name("step").unwrap().1.access {
        Access::Real { set: Some(set), .. } => {
            assert_eq!(set(&mut m, 0.0).unwrap_err().message, "step must be > 0, got 0");
            assert_eq!(m.step, 0.001);
        }
        _ => panic!(),
    }
}

#[derive(Debug, Clone, Variables)]
struct Misspelt {
    #[fmi(output, name = "leg[{leg}].force", index(legs = LEGS))]
    force: [f64; 2],
}

#[test]
#[should_panic(expected = "`leg[{leg}].force`: a placeholder has no index label")]
fn a_placeholder_without_an_index_is_refused_when_the_table_is_built() {
    let _ = VariableTable::<Misspelt>::declared();
}
