//! Reads a run's MCAP log back into what a viewer draws: the `/tf` frames composed into world
//! poses, the `/markers` feet, support polygon and obstacles, and the `/terrain` grid, each
//! `/tf` and `/markers` message paired by its log time.

use foxglove::Decode;
use foxglove::messages::{FrameTransforms, Grid, SceneUpdate};
use hexapod::core::{Isometry3, LegId, UnitQuaternion, Vector3};
use nalgebra::{Quaternion, Translation3};
use std::collections::HashMap;
use std::path::Path;

/// One logged control tick as a viewer sees it (world frame, m).
#[derive(Debug, Clone)]
pub struct LoggedTick {
    /// Log time (ns).
    pub time: u64,
    /// Every `/tf` child frame's world pose, composed along its parents up to `world`.
    pub frames: HashMap<String, Isometry3<f64>>,
    /// The `feet` spheres' centres, in leg order.
    pub feet: Vec<Vector3<f64>>,
    /// Whether each foot sphere is drawn in the contact colour (green).
    pub feet_in_contact: Vec<bool>,
    /// The support polygon's vertices (empty if none is drawn).
    pub polygon: Vec<Vector3<f64>>,
    /// The obstacle cubes: centre pose, edge lengths, drawn red (hidden from the controller).
    pub obstacles: Vec<(Isometry3<f64>, Vector3<f64>, bool)>,
}

impl LoggedTick {
    /// The world pose of `frame`, which the log must hold.
    pub fn frame(&self, frame: &str) -> &Isometry3<f64> {
        self.frames
            .get(frame)
            .unwrap_or_else(|| panic!("t = {} ns: no /tf frame {frame}", self.time))
    }

    /// The world position of `leg`'s `<leg>_foot` frame.
    pub fn foot_frame(&self, leg: LegId) -> Vector3<f64> {
        self.frame(&format!("{}_foot", leg.name()))
            .translation
            .vector
    }
}

/// The whole log: the ticks in log order and the terrain grid.
pub struct LoggedRun {
    /// One entry per `/tf` message, with the `/markers` message of the same log time.
    pub ticks: Vec<LoggedTick>,
    /// The `/terrain` grid.
    pub terrain: Grid,
}

fn iso(
    t: Option<foxglove::messages::Vector3>,
    q: Option<foxglove::messages::Quaternion>,
) -> Isometry3<f64> {
    let t = t.expect("translation");
    let q = q.expect("rotation");
    Isometry3::from_parts(
        Translation3::new(t.x, t.y, t.z),
        UnitQuaternion::from_quaternion(Quaternion::new(q.w, q.x, q.y, q.z)),
    )
}

fn pose(p: Option<foxglove::messages::Pose>) -> Isometry3<f64> {
    let p = p.expect("pose");
    iso(p.position, p.orientation)
}

/// Composes each child frame's pose along its parents to `world`.
fn world_poses(tf: &FrameTransforms) -> HashMap<String, Isometry3<f64>> {
    let parent: HashMap<&str, (&str, Isometry3<f64>)> = tf
        .transforms
        .iter()
        .map(|t| {
            (
                t.child_frame_id.as_str(),
                (t.parent_frame_id.as_str(), iso(t.translation, t.rotation)),
            )
        })
        .collect();
    parent
        .keys()
        .map(|&child| {
            let mut pose = Isometry3::identity();
            let mut frame = child;
            while frame != "world" {
                let (up, local) = parent
                    .get(frame)
                    .unwrap_or_else(|| panic!("/tf frame {frame} has no parent"));
                pose = local * pose;
                frame = up;
            }
            (child.to_owned(), pose)
        })
        .collect()
}

/// A green (contact) sphere, as `hexapod::recorder` colours it; grey is swing.
fn is_contact_colour(c: Option<foxglove::messages::Color>) -> bool {
    let c = c.expect("sphere colour");
    c.g > 0.7 && c.r < 0.3
}

/// Reads the log at `path`.
pub fn read(path: &Path) -> LoggedRun {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut tfs = Vec::new();
    let mut markers: HashMap<u64, SceneUpdate> = HashMap::new();
    let mut terrain = None;
    for m in mcap::MessageStream::new(&bytes).expect("MCAP") {
        let m = m.expect("message");
        match m.channel.topic.as_str() {
            "/tf" => tfs.push((
                m.log_time,
                FrameTransforms::decode(&m.data[..]).expect("/tf"),
            )),
            "/markers" => {
                let u = SceneUpdate::decode(&m.data[..]).expect("/markers");
                assert!(
                    markers.insert(m.log_time, u).is_none(),
                    "two /markers at {}",
                    m.log_time
                );
            }
            "/terrain" => terrain = Some(Grid::decode(&m.data[..]).expect("/terrain")),
            _ => {}
        }
    }
    let ticks = tfs
        .into_iter()
        .map(|(time, tf)| {
            let update = markers
                .remove(&time)
                .unwrap_or_else(|| panic!("no /markers at the /tf time {time} ns"));
            let entity = |id: &str| {
                update
                    .entities
                    .iter()
                    .find(|e| e.id == id)
                    .unwrap_or_else(|| panic!("t = {time} ns: no {id} entity"))
            };
            let feet = entity("feet");
            let polygon = entity("support_polygon");
            for e in &update.entities {
                assert_eq!(e.frame_id, "world", "{}", e.id);
            }
            LoggedTick {
                time,
                frames: world_poses(&tf),
                feet: feet
                    .spheres
                    .iter()
                    .map(|s| pose(s.pose).translation.vector)
                    .collect(),
                feet_in_contact: feet
                    .spheres
                    .iter()
                    .map(|s| is_contact_colour(s.color))
                    .collect(),
                polygon: polygon
                    .lines
                    .iter()
                    .flat_map(|l| l.points.iter().map(|p| Vector3::new(p.x, p.y, p.z)))
                    .collect(),
                obstacles: entity("obstacles")
                    .cubes
                    .iter()
                    .map(|c| {
                        let s = c.size.expect("cube size");
                        let red = c.color.expect("cube colour").r > 0.8;
                        (pose(c.pose), Vector3::new(s.x, s.y, s.z), red)
                    })
                    .collect(),
            }
        })
        .collect();
    assert!(
        markers.is_empty(),
        "/markers without /tf at {:?}",
        markers.keys()
    );
    LoggedRun {
        ticks,
        terrain: terrain.expect("a /terrain grid"),
    }
}

/// Checks what the log draws agrees with itself: each foot sphere sits on its `/tf` foot
/// frame to 1 mm, the colours mark the `contact` flags, and the support polygon's vertices
/// are exactly the feet in contact (each to 1 mm), counter-clockwise seen from above.
pub fn check_markers_on_frames(tick: &LoggedTick, contact: &[bool; 6]) {
    let t = tick.time as f64 * 1e-9;
    assert_eq!(tick.feet.len(), 6, "t = {t}: foot spheres");
    for leg in LegId::ALL {
        let i = leg.index();
        let off = (tick.feet[i] - tick.foot_frame(leg)).norm();
        assert!(
            off < 1e-3,
            "t = {t} s: {leg:?} sphere {off} m from its /tf foot frame"
        );
    }
    assert_eq!(
        &tick.feet_in_contact[..],
        &contact[..],
        "t = {t} s: foot colours"
    );
    let stance: Vec<Vector3<f64>> = LegId::ALL
        .iter()
        .filter(|l| contact[l.index()])
        .map(|&l| tick.foot_frame(l))
        .collect();
    if stance.len() < 2 {
        assert!(
            tick.polygon.is_empty(),
            "t = {t} s: polygon of {} feet",
            stance.len()
        );
        return;
    }
    assert_eq!(
        tick.polygon.len(),
        stance.len(),
        "t = {t} s: polygon vertices"
    );
    for v in &tick.polygon {
        let nearest = stance
            .iter()
            .map(|f| (f - v).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-3,
            "t = {t} s: polygon vertex {v:?} is {nearest} m from every stance foot"
        );
    }
    let c = tick.polygon.iter().sum::<Vector3<f64>>() / tick.polygon.len() as f64;
    let angles: Vec<f64> = tick
        .polygon
        .iter()
        .map(|p| (p.y - c.y).atan2(p.x - c.x))
        .collect();
    assert!(
        angles.windows(2).all(|w| w[0] <= w[1]),
        "t = {t} s: polygon not counter-clockwise"
    );
}

/// The largest distance (m) between two poses' origins, and the angle (rad) between them.
pub fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}
