//! `cargo xtask robot`: the robot as JSON, from hexapod-model's one description of its bodies
//! (`hexapod_model::bodies`), so that another engine (the MuJoCo model of the benchmark) is
//! built from the same numbers, never typed twice.

use hexapod_model::bodies::{self, POINTS};
use hexapod_model::params::{self, JOINT_LIMITS, JOINT_NAMES, JOINTS, LEGS};
use hexapod_plant::PlantParams;
use serde_json::{Value, json};

fn v3(v: &nalgebra::Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

/// The JSON document: the body and each leg's links at the zero configuration (body frame),
/// their joints, the sole points, the contact parameters and the initial state.
pub fn document() -> Value {
    let p = PlantParams::default();
    let g = p.geometry;
    let body = bodies::body();
    let legs: Vec<Value> = (0..LEGS)
        .map(|leg| {
            let links = bodies::leg_links(leg, &g);
            let knee = links[2].joint;
            json!({
                "leg": leg + 1,
                "links": (0..JOINTS).map(|j| {
                    let l = &links[j];
                    json!({
                        "name": format!("leg{}_{}", leg + 1, JOINT_NAMES[j]),
                        "joint": v3(&l.joint),
                        "axis": v3(&l.axis),
                        "range": [-JOINT_LIMITS[j], JOINT_LIMITS[j]],
                        "end": v3(&l.end),
                        "mass": l.mass.mass,
                        "com": v3(&l.mass.com),
                        "inertia": v3(&l.mass.inertia),
                        "initial_angle": p.initial.angles[leg][j],
                    })
                }).collect::<Vec<_>>(),
                "sole_points_from_knee": bodies::sole_points(leg, &g).iter().map(|s| v3(&(s - knee))).collect::<Vec<_>>(),
            })
        })
        .collect();
    let sink = params::TOTAL_MASS * params::GRAVITY / ((LEGS * POINTS) as f64 * p.contact.stiffness);
    json!({
        "description": "The hexapod of the 6-DoF control paper as hexapod-model describes it: SI units, body frame x right, y forward, z up; each link frame has its origin at its joint and the body's orientation at the zero configuration (all angles 0).",
        "gravity": params::GRAVITY,
        "total_mass": params::TOTAL_MASS,
        "physics_step": p.step,
        "body": { "mass": body.mass, "com": v3(&body.com), "inertia": v3(&body.inertia) },
        "legs": legs,
        "link_radius": bodies::LINK_RADIUS,
        "contact": {
            "stiffness_per_point": p.contact.stiffness,
            "damping_per_point": p.contact.damping,
            "friction": p.contact.friction,
            "stick_damping_per_point": p.contact.stick_damping,
            "points": LEGS * POINTS,
        },
        "actuators": params::ACTUATORS.iter().zip(JOINT_NAMES).map(|(a, n)| json!({"joint": n, "a": a.a, "b": a.b})).collect::<Vec<_>>(),
        "initial": {
            "body_z": -bodies::lowest_point(&g, &p.initial.angles) - sink,
            "static_sinking": sink,
        },
    })
}

pub fn run() -> Result<(), String> {
    println!("{}", serde_json::to_string_pretty(&document()).map_err(|e| e.to_string())?);
    Ok(())
}
