//! A catalogue of SI units for `<UnitDefinitions>` of `modelDescription.xml`.
//!
//! A unit is named as in FMI/Modelica practice: factors joined by `.`, an optional single
//! `/` before the denominator, exponents written directly after the symbol (`m/s2`,
//! `kg.m2`, `s-1`). Every unit is defined by its exponents of the SI base units
//! (kg, m, s, A, K, mol, cd, plus rad as FMI treats it) and by `factor` / `offset`:
//! `value_in_base_units = factor * value + offset`.
//!
//! A model may only use units listed here: [`crate::xml::model_description`] fails with a
//! clear message for any other unit, so that a typo cannot slip into an FMU.

/// One unit of the catalogue.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// The name a variable refers to, e.g. `"N.m"`.
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad (in this order).
    pub exponents: [i32; 8],
    /// `value_in_base_units = factor * value + offset`.
    pub factor: f64,
    pub offset: f64,
}

/// Names of the base units, in the order of [`Unit::exponents`]; also the attribute names
/// of `<BaseUnit>`.
pub const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// A unit of exponents of [`BASE_UNITS`] (kg, m, s, A, K, mol, cd, rad).
const fn u(name: &'static str, exponents: [i32; 8]) -> Unit {
    Unit { name, exponents, factor: 1.0, offset: 0.0 }
}

const fn scaled(unit: Unit, name: &'static str, factor: f64) -> Unit {
    Unit { name, factor, ..unit }
}

const DEG: f64 = std::f64::consts::PI / 180.0;

#[rustfmt::skip]
static CATALOGUE: &[Unit] = &[
    //               kg  m   s   A   K  mol cd rad
    u("1", [0, 0, 0, 0, 0, 0, 0, 0]),
    // base units
    u("kg", [1, 0, 0, 0, 0, 0, 0, 0]),
    u("m", [0, 1, 0, 0, 0, 0, 0, 0]),
    u("s", [0, 0, 1, 0, 0, 0, 0, 0]),
    u("A", [0, 0, 0, 1, 0, 0, 0, 0]),
    u("K", [0, 0, 0, 0, 1, 0, 0, 0]),
    u("mol", [0, 0, 0, 0, 0, 1, 0, 0]),
    u("cd", [0, 0, 0, 0, 0, 0, 1, 0]),
    u("rad", [0, 0, 0, 0, 0, 0, 0, 1]),
    // kinematics
    u("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
    u("m/s2", [0, 1, -2, 0, 0, 0, 0, 0]),
    u("m/s3", [0, 1, -3, 0, 0, 0, 0, 0]),
    u("rad/s", [0, 0, -1, 0, 0, 0, 0, 1]),
    u("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1]),
    u("m2", [0, 2, 0, 0, 0, 0, 0, 0]),
    u("m3", [0, 3, 0, 0, 0, 0, 0, 0]),
    u("1/s", [0, 0, -1, 0, 0, 0, 0, 0]),
    u("s-1", [0, 0, -1, 0, 0, 0, 0, 0]),
    u("Hz", [0, 0, -1, 0, 0, 0, 0, 0]),
    u("1/s2", [0, 0, -2, 0, 0, 0, 0, 0]),
    u("1/m", [0, -1, 0, 0, 0, 0, 0, 0]),
    u("m/rad", [0, 1, 0, 0, 0, 0, 0, -1]),
    u("rad/m", [0, -1, 0, 0, 0, 0, 0, 1]),
    // mechanics
    u("kg/s", [1, 0, -1, 0, 0, 0, 0, 0]),
    u("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0]),
    u("kg/m3", [1, -3, 0, 0, 0, 0, 0, 0]),
    u("N", [1, 1, -2, 0, 0, 0, 0, 0]),
    u("N.m", [1, 2, -2, 0, 0, 0, 0, 0]),
    u("N.s", [1, 1, -1, 0, 0, 0, 0, 0]),
    u("N.m.s", [1, 2, -1, 0, 0, 0, 0, 0]),
    u("N/m", [1, 0, -2, 0, 0, 0, 0, 0]),
    u("N.s/m", [1, 0, -1, 0, 0, 0, 0, 0]),
    u("N.m/rad", [1, 2, -2, 0, 0, 0, 0, -1]),
    u("N.m.s/rad", [1, 2, -1, 0, 0, 0, 0, -1]),
    u("N.m.s2/rad", [1, 2, 0, 0, 0, 0, 0, -1]),
    u("Pa", [1, -1, -2, 0, 0, 0, 0, 0]),
    u("J", [1, 2, -2, 0, 0, 0, 0, 0]),
    u("W", [1, 2, -3, 0, 0, 0, 0, 0]),
    // electrics and electromechanics
    u("V", [1, 2, -3, -1, 0, 0, 0, 0]),
    u("Ohm", [1, 2, -3, -2, 0, 0, 0, 0]),
    u("H", [1, 2, -2, -2, 0, 0, 0, 0]),
    u("C", [0, 0, 1, 1, 0, 0, 0, 0]),
    u("A/s", [0, 0, -1, 1, 0, 0, 0, 0]),
    u("N.m/A", [1, 2, -2, -1, 0, 0, 0, 0]),
    u("N/A", [1, 1, -2, -1, 0, 0, 0, 0]),
    u("V.s/rad", [1, 2, -2, -1, 0, 0, 0, -1]),
    u("A/rad", [0, 0, 0, 1, 0, 0, 0, -1]),
    u("A.s/rad", [0, 0, 1, 1, 0, 0, 0, -1]),
    u("A/m", [0, -1, 0, 1, 0, 0, 0, 0]),
    u("V/A", [1, 2, -3, -2, 0, 0, 0, 0]),
    u("V/rad", [1, 2, -3, -1, 0, 0, 0, -1]),
    u("1/A", [0, 0, 0, -1, 0, 0, 0, 0]),
    // scaled units (factor to the base units)
    scaled(u("", [0, 1, 0, 0, 0, 0, 0, 0]), "mm", 1e-3),
    scaled(u("", [0, 0, 1, 0, 0, 0, 0, 0]), "ms", 1e-3),
    scaled(u("", [0, 0, 0, 0, 0, 0, 0, 1]), "deg", DEG),
    scaled(u("", [0, 0, -1, 0, 0, 0, 0, 1]), "deg/s", DEG),
    scaled(u("", [0, 0, -1, 0, 0, 0, 0, 1]), "rpm", 2.0 * std::f64::consts::PI / 60.0),
    scaled(u("", [0, 0, 0, 1, 0, 0, 0, 0]), "mA", 1e-3),
    scaled(u("", [1, 1, -2, 0, 0, 0, 0, 0]), "kN", 1e3),
    scaled(u("", [1, -1, -2, 0, 0, 0, 0, 0]), "bar", 1e5),
    Unit { name: "degC", exponents: [0, 0, 0, 0, 1, 0, 0, 0], factor: 1.0, offset: 273.15 },
];

/// Every unit a model may use.
pub fn catalogue() -> &'static [Unit] {
    CATALOGUE
}

/// The unit called `name`, if it is in the catalogue.
pub fn lookup(name: &str) -> Option<&'static Unit> {
    CATALOGUE.iter().find(|u| u.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn required_units_are_present() {
        for name in [
            "m",
            "s",
            "rad",
            "rad/s",
            "rad/s2",
            "m/s",
            "m/s2",
            "N",
            "N.m",
            "A",
            "kg",
            "kg.m2",
            "N/m",
            "N.s/m",
            "N.m/A",
            "N.m.s/rad",
            "A/rad",
            "A.s/rad",
            "1/s",
            "Hz",
            "W",
            "V",
            "1",
            "s-1",
        ] {
            assert!(lookup(name).is_some(), "unit {name} missing");
        }
        assert!(lookup("furlong").is_none());
    }

    #[test]
    fn names_are_unique_and_dimensions_consistent() {
        let mut names: Vec<_> = catalogue().iter().map(|u| u.name).collect();
        names.sort_unstable();
        let n = names.len();
        names.dedup();
        assert_eq!(n, names.len(), "duplicate unit name");
        assert!(names.iter().all(|n| !n.is_empty()));
        // N.m/A (torque constant) = V.s/rad up to rad; W = N.m/s; V = W/A.
        let e = |n: &str| lookup(n).unwrap().exponents;
        assert_eq!(e("N.m"), e("J"));
        assert_eq!(e("W"), [1, 2, -3, 0, 0, 0, 0, 0]);
        assert_eq!(e("V"), [1, 2, -3, -1, 0, 0, 0, 0]);
        assert_eq!(e("N.m.s/rad"), [1, 2, -1, 0, 0, 0, 0, -1]);
        assert_eq!(e("1/s"), e("s-1"));
        assert_eq!(lookup("deg").unwrap().factor, std::f64::consts::PI / 180.0);
    }
}
