//! The toy model of `tests/common/toy.rs`, for the unit tests.
#![allow(dead_code)]

use crate::{
    DefaultExperiment, Dependencies, Environment, Log, Model, ModelError, ModelInfo, ModelResult, Package,
    VariableTable, Variables, checks, state,
};

include!("../tests/common/toy.rs");

/// A model with several table mistakes at once.
#[derive(Debug, Clone)]
pub struct Broken;

impl Model for Broken {
    fn info() -> ModelInfo {
        ModelInfo { model_name: "Broken", model_identifier: "broken model", ..Toy::info() }
    }
    fn variables() -> VariableTable<Self> {
        let mut t = VariableTable::new();
        t.real("p", |_: &Broken| 1.0).parameter(); // no setter
        t.real("p", |_: &Broken| 1.0).output(); // duplicate name
        t.integer("i", |_: &Broken| 1).output().variability(crate::Variability::Continuous);
        t.real("x", |_: &Broken| f64::NAN).input().set_real(|_, _| Ok(())); // NaN start
        t.real("in range", |_: &Broken| 5.0).parameter().max(1.0).set_real(|_, _| Ok(()));
        t.real("o", |_: &Broken| 0.0).output().initial(crate::Initial::Exact); // start, no setter
        t.real("in", |_: &Broken| 0.0).input().initial(crate::Initial::Exact).set_real(|_, _| Ok(()));
        t
    }
    fn new(_env: &Environment) -> ModelResult<Self> {
        Ok(Broken)
    }
    fn initialize(&mut self, _start_time: f64, _log: &mut Log) -> ModelResult {
        Ok(())
    }
    fn do_step(&mut self, _time: f64, _step: f64, _log: &mut Log) -> ModelResult {
        Ok(())
    }
}

#[cfg(test)]
mod xml_tests {
    use super::*;
    use crate::xml::{self, GUID_PLACEHOLDER};
    use fmi_rs::model_description::fmi2::{Causality, ModelDescription, VariableType};

    fn parsed() -> (String, ModelDescription) {
        let text = xml::model_description::<Toy>().expect("toy description");
        let md = ModelDescription::from_string(&text).expect("parses");
        (text, md)
    }

    #[test]
    fn toy_description_passes_fmi_rs_validation() {
        let (text, md) = parsed();
        // (fmi-rs's validate() directly would race with other tests on its global name parser.)
        assert_eq!(xml::validate(&text), Ok(()), "{text}");
        let cs = md.coSimulation.as_ref().expect("CoSimulation element");
        assert_eq!(cs.modelIdentifier, "toy");
        assert!(cs.canHandleVariableCommunicationStepSize);
        assert!(cs.canGetAndSetFMUstate && cs.canNotUseMemoryManagementFunctions);
        assert!(cs.canSerializeFMUstate && !cs.providesDirectionalDerivative && !cs.needsExecutionTool);
        assert!(!cs.canBeInstantiatedOnlyOncePerProcess);
        assert_eq!(md.modelName, "Toy");
        assert_eq!(md.description.as_deref(), Some("First-order lag <test> & \"quotes\""));
        let names: Vec<_> = md.logCategories.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "logEvents",
                "logStatusWarning",
                "logStatusDiscard",
                "logStatusError",
                "logStatusFatal",
                "logCalls",
                "logAll"
            ]
        );
        let de = md.defaultExperiment.as_ref().unwrap();
        assert_eq!(de.stopTime.as_deref(), Some("10.0"));
        assert_eq!(de.stepSize.as_deref(), Some("0.1"));
    }

    #[test]
    fn variables_in_value_reference_order_with_start_values() {
        let (_, md) = parsed();
        assert_eq!(md.modelVariables.len(), vr::COUNT as usize);
        for (i, v) in md.modelVariables.iter().enumerate() {
            assert_eq!(v.valueReference, i as u32, "{}", v.name);
        }
        let start = |name: &str| md.variable_by_name(name).unwrap().variableType.start().clone();
        assert_eq!(start("u").as_deref(), Some("0.0"));
        assert_eq!(start("enable").as_deref(), Some("true"));
        assert_eq!(start("tau").as_deref(), Some("1.0"));
        assert_eq!(start("substeps").as_deref(), Some("10"));
        assert_eq!(start("y"), None, "calculated output has no start");
        assert_eq!(start("rate"), None, "calculated parameter has no start");
        let tau = md.variable_by_name("tau").unwrap();
        assert_eq!(tau.causality, Causality::Parameter);
        match &tau.variableType {
            VariableType::Real { unit, min, max, .. } => {
                assert_eq!(unit.as_deref(), Some("s"));
                assert_eq!(min.as_deref(), Some("0.0"));
                assert_eq!(max.as_deref(), Some("1000.0"));
            }
            other => panic!("tau is {other:?}"),
        }
        match &md.variable_by_name("substeps").unwrap().variableType {
            VariableType::Integer { min, max, .. } => {
                assert_eq!((min.as_deref(), max.as_deref()), (Some("1"), Some("100")));
            }
            other => panic!("substeps is {other:?}"),
        }
    }

    #[test]
    fn model_structure_indices() {
        let (text, md) = parsed();
        let outputs: Vec<u32> = md.outputs.iter().map(|u| u.index).collect();
        // y, above, steps: value references 2, 3, 4 -> indices 3, 4, 5.
        assert_eq!(outputs, [vr::Y + 1, vr::ABOVE + 1, vr::STEPS + 1]);
        let initial: Vec<u32> = md.initialUnknowns.iter().map(|u| u.index).collect();
        // the outputs (initial calculated) and the calculated parameter rate, ascending.
        assert_eq!(initial, [vr::Y + 1, vr::ABOVE + 1, vr::STEPS + 1, vr::RATE + 1]);
        // No feedthrough: the outputs depend on no input; in Initialization Mode every initial
        // unknown depends on the variables with initial exact (tau, gain, substeps, y0).
        assert!(md.outputs.iter().all(|u| u.dependencies.as_deref() == Some(&[][..])), "{text}");
        let exact = [vr::TAU + 1, vr::GAIN + 1, vr::SUBSTEPS + 1, vr::Y0 + 1];
        assert!(md.initialUnknowns.iter().all(|u| u.dependencies.as_deref() == Some(&exact[..])), "{text}");
        assert!(md.derivatives.is_empty());
        assert!(text.contains("<Unknown index=\"10\" dependencies=\"6 7 8 9\"/>"), "{text}");
    }

    #[test]
    fn only_used_units_with_base_units() {
        let (text, _) = parsed();
        let units: Vec<&str> = text
            .match_indices("<Unit name=\"")
            .map(|(i, m)| {
                let rest = &text[i + m.len()..];
                &rest[..rest.find('"').unwrap()]
            })
            .collect();
        assert_eq!(units, ["1", "1/s", "m", "m/s", "s"]);
        assert!(text.contains("<Unit name=\"m/s\">\n      <BaseUnit m=\"1\" s=\"-1\"/>"), "{text}");
        assert!(text.contains("<Unit name=\"1\">\n      <BaseUnit/>"));
    }

    #[test]
    fn guid_is_content_hash() {
        let (text, md) = parsed();
        let guid = xml::guid::<Toy>().unwrap();
        assert_eq!(md.guid, guid);
        assert_eq!(xml::guid_of(text.replace(&guid, GUID_PLACEHOLDER).as_bytes()), guid);
        assert_ne!(xml::guid::<BadUnitFree>().unwrap(), guid);
    }

    #[test]
    fn unknown_unit_is_a_clear_error() {
        let err = xml::model_description::<BadUnit>().unwrap_err();
        assert!(err.contains("'distance'") && err.contains("unit 'furlong' is not in the unit catalogue"), "{err}");
        assert!(xml::guid::<BadUnit>().is_err());
    }

    #[test]
    fn table_mistakes_are_all_reported() {
        let err = xml::model_description::<Broken>().unwrap_err();
        for needle in [
            "modelIdentifier 'broken model' must be a C identifier",
            "variable 'p' (vr 0): a parameter needs a setter",
            "variable 'p' (vr 1): duplicate name (also vr 0)",
            "variable 'i' (vr 2): a Integer cannot be continuous",
            "variable 'x' (vr 3): start value NaN is not finite",
            "variable 'in range' (vr 4): start value 5.0 is outside [min, max]",
            "variable 'o' (vr 5): initial exact lets the importer set its start value, so it needs a setter",
            "variable 'in' (vr 6): initial exact is not allowed for causality input",
        ] {
            assert!(err.contains(needle), "missing '{needle}' in:\n{err}");
        }
    }

    /// Same as the toy but with another start value: the GUID must change.
    #[derive(Debug, Clone)]
    struct BadUnitFree(Toy);

    impl Model for BadUnitFree {
        fn info() -> ModelInfo {
            Toy::info()
        }
        fn variables() -> VariableTable<Self> {
            let mut t = VariableTable::new();
            t.real("y", |m: &BadUnitFree| m.0.y).output().unit("m");
            t
        }
        fn new(env: &Environment) -> ModelResult<Self> {
            Toy::new(env).map(BadUnitFree)
        }
        fn initialize(&mut self, t: f64, log: &mut Log) -> ModelResult {
            self.0.initialize(t, log)
        }
        fn do_step(&mut self, t: f64, h: f64, log: &mut Log) -> ModelResult {
            self.0.do_step(t, h, log)
        }
    }
}

#[cfg(test)]
#[test]
#[ignore = "prints the toy's modelDescription.xml"]
fn print_toy_description() {
    println!("{}", crate::xml::model_description::<Toy>().unwrap());
}
