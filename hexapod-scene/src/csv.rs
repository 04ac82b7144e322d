//! The columns of a result CSV the scene needs (the master's `time,plant.body.x,...` table,
//! or a plant-only one without the `plant.` prefix).

use hexapod_model::gait::BodyPose;
use hexapod_model::kinematics::LegAngles;
use hexapod_model::params::{JOINT_NAMES, JOINTS, LEG_LABELS, LEGS};

/// The run as the scene needs it, row by row.
pub struct Run {
    pub time: Vec<f64>,
    pub pose: Vec<BodyPose>,
    pub angles: Vec<[LegAngles; LEGS]>,
}

/// Read `text` (a CSV with a header line), keeping every `every`-th row (the first always).
pub fn parse(text: &str, every: usize, source: &str) -> Result<Run, String> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().ok_or_else(|| format!("{source} is empty"))?.split(',').collect();
    let column = |name: &str| -> Result<usize, String> {
        header
            .iter()
            .position(|h| *h == format!("plant.{name}") || *h == name)
            .ok_or_else(|| format!("{source} has no column plant.{name} (nor {name})"))
    };
    let time = header.iter().position(|h| *h == "time").ok_or_else(|| format!("{source} has no time column"))?;
    let body: Vec<usize> = ["body.x", "body.y", "body.z", "body.yaw", "body.pitch", "body.roll"]
        .iter()
        .map(|n| column(n))
        .collect::<Result<_, _>>()?;
    let mut joints = [[0usize; JOINTS]; LEGS];
    for leg in 0..LEGS {
        for j in 0..JOINTS {
            joints[leg][j] = column(&format!("leg[{}].{}.angle", LEG_LABELS[leg], JOINT_NAMES[j]))?;
        }
    }
    let mut run = Run { time: Vec::new(), pose: Vec::new(), angles: Vec::new() };
    for (k, line) in lines.enumerate() {
        if line.is_empty() || k % every.max(1) != 0 {
            continue;
        }
        let values: Vec<f64> = line
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{source}, data row {}: {e}", k + 1))?;
        if values.len() != header.len() {
            return Err(format!("{source}, data row {}: {} values for {} columns", k + 1, values.len(), header.len()));
        }
        let v = |i: usize| values[i];
        run.time.push(v(time));
        run.pose.push(BodyPose {
            x: v(body[0]),
            y: v(body[1]),
            z: v(body[2]),
            yaw: v(body[3]),
            pitch: v(body[4]),
            roll: v(body[5]),
        });
        run.angles.push(std::array::from_fn(|leg| std::array::from_fn(|j| v(joints[leg][j]))));
    }
    Ok(run)
}
