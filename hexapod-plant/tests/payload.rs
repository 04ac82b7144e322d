//! A payload on the body (plant parameters `payload.*`): both engines carry its weight, and an
//! off-centre payload moves the centre of pressure under the whole robot's CoG.

use hexapod_model::bodies::Payload;
use hexapod_model::params::{GRAVITY, TOTAL_MASS};
use hexapod_plant::{EngineKind, Plant, PlantParams};

#[test]
fn each_engine_carries_an_off_centre_payload_where_the_centre_of_gravity_is() {
    let payload = Payload { mass: 5.0, x: 0.05, y: -0.03, z: 0.1 };
    for engine in [EngineKind::Reduced, EngineKind::Rapier] {
        let mut plant = Plant::initialized(PlantParams { engine, payload, ..PlantParams::default() });
        plant.advance(1); // rapier computes the mass properties in its first step
        let (mass, _) = plant.world().unwrap().total_inertia();
        let total = TOTAL_MASS + payload.mass;
        assert!((mass - total).abs() < 1e-9, "{engine:?}: total mass {mass} kg, expected {total} kg");
        let steps = (2.0 / plant.params.step).round() as usize;
        plant.advance(steps - 1);
        let o = &plant.out;
        let force: f64 = o.foot_force.iter().sum();
        // Criterion (ours): the springs carry the weight within 1 %, as without a payload
        // (tests/contact.rs); the centre of pressure is under the CoG within 1 mm (the body's
        // small tilt under the uneven load moves the CoG's projection by less than that).
        assert!((force - total * GRAVITY).abs() < 0.01 * total * GRAVITY, "{engine:?}: total force {force} N");
        let cop = o.foot_force.iter().zip(&o.sole).map(|(f, s)| f * s.xy()).sum::<nalgebra::Vector2<f64>>() / force;
        // The whole robot's CoG: the unloaded robot's is the body's origin (symmetric stance),
        // the payload moves it by m_p r_p / M (yaw 0: body axes = world axes).
        let cog = o.position.xy() + payload.mass / total * nalgebra::Vector2::new(payload.x, payload.y);
        eprintln!("{engine:?}: force {force:.2} N, centre of pressure {cop:?}, CoG {cog:?}, roll {} pitch {}", o.roll, o.pitch);
        assert!((cop - cog).norm() < 1e-3, "{engine:?}: centre of pressure {cop:?} vs CoG {cog:?}");
    }
}
