//! A payload on the body (plant parameters `payload.*`): both engines carry its weight, and an
//! off-centre payload moves the centre of pressure under the whole robot's CoG.

use hexapod_model::bodies::Payload;
use hexapod_model::params::{GRAVITY, TOTAL_MASS};
use hexapod_plant::{EngineKind, Plant, PlantParams};
use nalgebra::Vector2;

/// Standing 2 s: (Σ sole force, centre of pressure of the soles, body position) at the end.
fn stand(params: PlantParams) -> (f64, Vector2<f64>, Vector2<f64>, f64) {
    let mut plant = Plant::initialized(params);
    plant.advance(1); // rapier computes the mass properties in its first step
    let (mass, _) = plant.world().unwrap().total_inertia();
    let steps = (2.0 / plant.params.step).round() as usize;
    plant.advance(steps - 1);
    let o = &plant.out;
    let force: f64 = o.foot_force.iter().sum();
    let cop = o.foot_force.iter().zip(&o.sole).map(|(f, s)| *f * s.xy()).sum::<Vector2<f64>>() / force;
    (force, cop, o.position.xy(), mass)
}

#[test]
fn each_engine_carries_an_off_centre_payload_where_the_centre_of_gravity_is() {
    let payload = Payload { mass: 5.0, x: 0.05, y: -0.03, z: 0.1 };
    for engine in [EngineKind::Reduced, EngineKind::Rapier] {
        let (_, cop0, body0, mass0) = stand(PlantParams { engine, ..PlantParams::default() });
        let (force, cop, body, mass) = stand(PlantParams { engine, payload, ..PlantParams::default() });
        let total = TOTAL_MASS + payload.mass;
        assert!((mass0 - TOTAL_MASS).abs() < 1e-9 && (mass - total).abs() < 1e-9, "{engine:?}: mass {mass} kg");
        // Criterion (ours): the springs carry the weight within 1 %, as without a payload
        // (tests/contact.rs); the centre of pressure is under the CoG within 1 mm (the body's
        // small tilt under the uneven load moves the CoG's projection by less than that).
        assert!((force - total * GRAVITY).abs() < 0.01 * total * GRAVITY, "{engine:?}: total force {force} N");
        // The whole robot's CoG: the unloaded robot's (its centre of pressure standing, relative
        // to the body) and the payload at r_p from the body (yaw 0: body axes = world axes).
        let r_p = Vector2::new(payload.x, payload.y);
        let cog = (TOTAL_MASS * (cop0 - body0 + body) + payload.mass * (body + r_p)) / total;
        eprintln!("{engine:?}: force {force:.2} N, centre of pressure {cop:?}, CoG {cog:?}");
        assert!((cop - cog).norm() < 1e-3, "{engine:?}: centre of pressure {cop:?} vs CoG {cog:?}");
    }
}
