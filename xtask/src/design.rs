//! `cargo xtask design [--params FILE.toml]`: the controller's LQI designs as JSON.
//!
//! The parameters are the controller FMU's own, by name (e.g. `"posture.Kt" = 1.0`), applied
//! through its variable table, so the design is exactly what the FMU computes at
//! initialisation. Entries: posture for both support sets with K_t = `posture.Kt` and
//! K_t = 1 N m/A (Sec. 5); walking for both support sets with the middle leg at +5° and −5°.

use std::path::Path;

use fmi2_export::{Access, Environment, Model};
use hexapod_controller::design::{self, Lqi, POSTURE_STATES, WALKING_STATES};
use hexapod_controller::{Controller, DesignParams};
use serde_json::{Map, Value, json};

/// Builds a controller with the parameters of `file` (TOML: name = value) applied.
pub fn controller_with(file: Option<&Path>) -> Result<Controller, String> {
    let mut c = Controller::new(&Environment::default()).map_err(|e| e.to_string())?;
    let Some(file) = file else { return Ok(c) };
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let table: toml::Table = text.parse().map_err(|e| format!("{}: {e}", file.display()))?;
    let vars = Controller::variables();
    for (name, value) in table {
        let (_, var) =
            vars.by_name(&name).ok_or_else(|| format!("{}: unknown controller variable {name}", file.display()))?;
        let bad = || format!("{}: {name} cannot take {value}", file.display());
        let result = match (&var.access, &value) {
            (Access::Real { set: Some(set), .. }, toml::Value::Float(v)) => set(&mut c, *v),
            (Access::Real { set: Some(set), .. }, toml::Value::Integer(v)) => set(&mut c, *v as f64),
            (Access::Integer { set: Some(set), .. }, toml::Value::Integer(v)) => {
                set(&mut c, i32::try_from(*v).map_err(|_| bad())?)
            }
            (Access::Boolean { set: Some(set), .. }, toml::Value::Boolean(v)) => set(&mut c, *v),
            _ => return Err(bad()),
        };
        result.map_err(|e| format!("{}: {name}: {e}", file.display()))?;
    }
    Ok(c)
}

fn parameters(c: &Controller) -> Map<String, Value> {
    let mut map = Map::new();
    for var in Controller::variables().variables() {
        if var.causality != fmi2_export::Causality::Parameter {
            continue;
        }
        let v = match &var.access {
            Access::Real { get, .. } => json!(get(c)),
            Access::Integer { get, .. } => json!(get(c)),
            Access::Boolean { get, .. } => json!(get(c)),
        };
        map.insert(var.name.clone(), v);
    }
    map
}

pub fn run(params: Option<&Path>) -> Result<(), String> {
    let c = controller_with(params)?;
    let d = c.params.design;
    let g = c.params.geometry;
    let mut posture: Vec<(Lqi, f64)> = Vec::new();
    let mut kts = vec![d.kt];
    if d.kt != 1.0 {
        kts.push(1.0);
    }
    for kt in kts {
        let dk = DesignParams { kt, ..d };
        for set in [1, 2] {
            posture.push((design::posture(set, &dk, &g)?, kt));
        }
    }
    let five = 5f64.to_radians();
    let mut walking = Vec::new();
    for set in [1, 2] {
        for middle in [five, -five] {
            let mut w = design::walking(set, middle, &d, &g)?;
            w.name = format!("{} ({:.6} rad)", w.name, middle);
            walking.push((w, middle));
        }
    }
    let walking: Vec<Value> = walking
        .into_iter()
        .map(|(w, middle)| {
            let mut v = serde_json::to_value(&w).expect("designs serialise");
            v["middle_angle"] = json!(middle);
            v
        })
        .collect();
    let posture: Vec<Value> = posture
        .into_iter()
        .map(|(p, kt)| {
            let mut v = serde_json::to_value(&p).expect("designs serialise");
            v["Kt"] = json!(kt);
            v
        })
        .collect();
    let out = json!({
        "parameters": parameters(&c),
        "state_order": {"posture": POSTURE_STATES, "walking": WALKING_STATES},
        "input_order": {
            "posture": ["i_a2", "i_b2", "i_c2"],
            "walking": ["tau_a1", "tau_b1", "tau_c1", "F_axy", "F_bxy", "F_cxy"]
        },
        "units": {
            "posture": "e: m s, rad s; thigh: rad, rad/s; z: m, m/s; pitch, roll: rad, rad/s; inputs: A",
            "walking": "e: m s, rad s; x, y: m, m/s; yaw: rad, rad/s; inputs: N m (tau), N (F)"
        },
        "posture": posture,
        "walking": walking,
    });
    println!("{}", serde_json::to_string_pretty(&out).map_err(|e| e.to_string())?);
    Ok(())
}
