//! Prescribed wheel torques: drive and brake torque at each wheel as
//! piecewise-linear functions of time, held at the ends.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::validate::Section;

/// Torque tables over `time_s`, one row per wheel (FL, FR, RL, RR).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueSchedule {
    pub time_s: Vec<f64>,
    /// Drive torque, N·m, positive forward: `[wheel][sample]`.
    pub drive_torque_nm: [Vec<f64>; 4],
    /// Brake torque capacity, N·m, ≥ 0: `[wheel][sample]`.
    pub brake_torque_nm: [Vec<f64>; 4],
}

impl TorqueSchedule {
    /// Checks the axis and the tables under a key prefix.
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let section = Section::new(prefix);
        section.finite_list("time_s", &self.time_s, 1)?;
        if let Some(index) = self.time_s.windows(2).position(|pair| pair[1] <= pair[0]) {
            return Err(section.fail(
                format!("time_s[{}]", index + 1),
                self.time_s[index + 1],
                "must be strictly increasing",
            ));
        }
        for (name, table) in [("drive_torque_nm", &self.drive_torque_nm), ("brake_torque_nm", &self.brake_torque_nm)] {
            for (wheel, row) in table.iter().enumerate() {
                let key = format!("{name}[{wheel}]");
                if row.len() != self.time_s.len() {
                    return Err(section.fail(
                        &key,
                        format!("{} values", row.len()),
                        &format!("needs {} values, one per time_s", self.time_s.len()),
                    ));
                }
                section.finite_list(&key, row, 1)?;
                if name == "brake_torque_nm" {
                    if let Some(value) = row.iter().find(|value| **value < 0.0) {
                        return Err(section.fail(&key, value, "brake torque must be >= 0"));
                    }
                }
            }
        }
        Ok(())
    }

    fn interpolate(&self, row: &[f64], time_s: f64) -> f64 {
        let times = &self.time_s;
        if time_s <= times[0] {
            return row[0];
        }
        let last = times.len() - 1;
        if time_s >= times[last] {
            return row[last];
        }
        let upper = times.partition_point(|&time| time <= time_s);
        let lower = upper - 1;
        let weight = (time_s - times[lower]) / (times[upper] - times[lower]);
        row[lower] + weight * (row[upper] - row[lower])
    }

    /// Drive and brake torques of every wheel at `time_s`.
    pub fn at(&self, time_s: f64) -> ([f64; 4], [f64; 4]) {
        let mut drive = [0.0; 4];
        let mut brake = [0.0; 4];
        for wheel in 0..4 {
            drive[wheel] = self.interpolate(&self.drive_torque_nm[wheel], time_s);
            brake[wheel] = self.interpolate(&self.brake_torque_nm[wheel], time_s);
        }
        (drive, brake)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds() {
        let row = vec![0.0, 100.0];
        let schedule = TorqueSchedule {
            time_s: vec![0.0, 10.0],
            drive_torque_nm: [row.clone(), row.clone(), vec![0.0, 0.0], vec![0.0, 0.0]],
            brake_torque_nm: [vec![0.0, 0.0], vec![0.0, 0.0], vec![0.0, 0.0], vec![5.0, 5.0]],
        };
        schedule.validate("input.torque").unwrap();
        let (drive, brake) = schedule.at(5.0);
        assert_eq!(drive, [50.0, 50.0, 0.0, 0.0]);
        assert_eq!(brake[3], 5.0);
        assert_eq!(schedule.at(20.0).0[0], 100.0);
        let mut bad = schedule.clone();
        bad.brake_torque_nm[0] = vec![-1.0, 0.0];
        assert!(bad.validate("input.torque").is_err());
    }
}
