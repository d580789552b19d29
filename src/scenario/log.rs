//! The MCAP log of a simulated scenario run: the recorder with the run's metadata, the
//! terrain grid and the obstacle markers (the `hexapod sim` log, also written by the Python
//! `Simulation`).

use super::BuiltScenario;
use crate::recorder::{ObstacleMarker, Recorder, RecorderError};
use hexapod_core::{Isometry3, Terrain, UnitQuaternion, Vector3};
use std::collections::BTreeMap;
use std::path::Path;

impl BuiltScenario {
    /// A recorder writing `path` for a run of this scenario: the `run` metadata (scenario
    /// name, file, `scenario_toml` text, seed, gait, version), the terrain sampled every
    /// 0.02 m over the ground rectangle, and the obstacles.
    ///
    /// # Errors
    /// [`RecorderError`] if the file cannot be created.
    pub fn recorder(&self, path: &Path, scenario_toml: &str) -> Result<Recorder, RecorderError> {
        self.recorder_with(path, scenario_toml, BTreeMap::new())
    }

    /// [`BuiltScenario::recorder`] with `extra` metadata entries (e.g. the platform of a
    /// hardware run) added to the `run` metadata.
    ///
    /// # Errors
    /// [`RecorderError`] if the file cannot be created.
    pub fn recorder_with(
        &self,
        path: &Path,
        scenario_toml: &str,
        extra: BTreeMap<String, String>,
    ) -> Result<Recorder, RecorderError> {
        let s = &self.scenario;
        let mut metadata = BTreeMap::from([
            ("scenario".to_owned(), s.name.clone()),
            ("scenario_file".to_owned(), s.source.display().to_string()),
            ("scenario_toml".to_owned(), scenario_toml.to_owned()),
            ("seed".to_owned(), s.seed.to_string()),
            ("gait".to_owned(), s.command.gait.name().to_owned()),
            (
                "hexapod_version".to_owned(),
                env!("CARGO_PKG_VERSION").to_owned(),
            ),
        ]);
        metadata.extend(extra);
        let mut recorder = Recorder::create(path, &self.model, &self.urdf, metadata)?;
        let g = &s.ground;
        recorder.record_terrain(&self.terrain as &dyn Terrain, g.min, g.max, 0.02);
        recorder.set_obstacles(
            self.scene
                .obstacles
                .iter()
                .map(|o| ObstacleMarker {
                    pose: Isometry3::from_parts(
                        Vector3::from(o.center).into(),
                        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), o.yaw),
                    ),
                    size: Vector3::from(o.size),
                    hidden: o.hidden_from_controller,
                })
                .collect(),
        );
        Ok(recorder)
    }
}
