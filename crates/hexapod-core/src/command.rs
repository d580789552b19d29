//! Operator commands and their limits: the walking twist (x-speed, y-speed and z-rotation
//! speed of paper §II-A) and the user-imposed body pose of eq (8) (Mov of eq (13) and
//! RotZ_b, RotY, RotX), with speed, acceleration and rate limiting.
//!
//! A command outside its limits is saturated, and the saturation is reported in
//! [`Saturation`] (not silent); a non-finite command is an error.

use crate::gait::{Gait, GaitKind};
use nalgebra::Vector3;

/// Planar body velocity in the horizontal gait frame T_tr (x forward, y left).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Twist {
    /// Forward speed v_x (m/s).
    pub vx: f64,
    /// Leftward speed v_y (m/s).
    pub vy: f64,
    /// Yaw rate ω_z, positive counter-clockwise seen from above (rad/s).
    pub yaw_rate: f64,
}

impl Twist {
    /// A twist from v_x, v_y (m/s) and ω_z (rad/s).
    pub const fn new(vx: f64, vy: f64, yaw_rate: f64) -> Twist {
        Twist { vx, vy, yaw_rate }
    }

    /// True if every component is exactly zero: the robot is commanded to stand.
    pub fn is_zero(&self) -> bool {
        self.vx == 0.0 && self.vy == 0.0 && self.yaw_rate == 0.0
    }
}

/// User-imposed body pose relative to the gait frame: bodyPos of Mov (13) and the angles of
/// RotZ_b, RotY, RotX in (8), R = Rz(yaw) · Ry(pitch) · Rx(roll).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyPose {
    /// Translation bodyPos_x, bodyPos_y, bodyPos_z (m), eq (13).
    pub position: Vector3<f64>,
    /// Roll, the angle of RotX (rad).
    pub roll: f64,
    /// Pitch, the angle of RotY (rad).
    pub pitch: f64,
    /// Yaw, the angle of RotZ_b (rad).
    pub yaw: f64,
}

/// What the operator asks for in one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    /// Walking velocity.
    pub twist: Twist,
    /// Body pose over the feet.
    pub pose: BodyPose,
    /// The gait to walk with; a change takes effect at the next safe phase.
    pub gait: Gait,
    /// Swing lift height z_gait at the apex (m), latched at each lift-off.
    pub lift_height: f64,
}

/// The gait of [`Command::default`].
const DEFAULT_GAIT: GaitKind = GaitKind::Tripod;

impl Default for Command {
    /// Stand still in the neutral pose, tripod gait, 30 mm lift.
    fn default() -> Self {
        Command {
            twist: Twist::default(),
            pose: BodyPose::default(),
            gait: DEFAULT_GAIT.gait(),
            lift_height: 0.030,
        }
    }
}

/// A [`Command`] as settings files and Python dicts spell it (serde): `vx`, `vy` (m/s, body
/// frame), `yaw_rate` (rad/s), `gait` (a [`GaitKind`] name), `lift_height` (m) and `pose`
/// `[x, y, z, roll, pitch, yaw]` (m, rad) and `step_time` (s, the duration of one gait step,
/// NUKE's `tranTime`: [`Gait::with_transition_time`]); omitted keys take
/// [`Command::default`]'s values and the gait's own step time.
#[cfg(feature = "serde")]
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CommandDesc {
    /// Forward speed v_x (m/s).
    pub vx: f64,
    /// Leftward speed v_y (m/s).
    pub vy: f64,
    /// Yaw rate ω_z (rad/s).
    pub yaw_rate: f64,
    /// The built-in gait.
    pub gait: GaitKind,
    /// Swing lift height (m).
    pub lift_height: f64,
    /// Body pose x, y, z (m), roll, pitch, yaw (rad), as [`BodyPose`].
    pub pose: [f64; 6],
    /// Duration of one step of the gait (s); `None`: the built-in gait's own.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step_time: Option<f64>,
}

#[cfg(feature = "serde")]
impl Default for CommandDesc {
    fn default() -> Self {
        let c = Command::default();
        CommandDesc {
            vx: c.twist.vx,
            vy: c.twist.vy,
            yaw_rate: c.twist.yaw_rate,
            gait: DEFAULT_GAIT,
            lift_height: c.lift_height,
            pose: [0.0; 6],
            step_time: None,
        }
    }
}

#[cfg(feature = "serde")]
impl TryFrom<CommandDesc> for Command {
    type Error = crate::gait::GaitError;

    /// The command `d` describes.
    ///
    /// # Errors
    /// [`crate::gait::GaitError::TransitionTime`] for a `step_time` that is not finite and
    /// positive.
    fn try_from(d: CommandDesc) -> Result<Self, Self::Error> {
        let [x, y, z, roll, pitch, yaw] = d.pose;
        let gait = d.gait.gait().with_step_time(d.step_time)?;
        Ok(Command {
            twist: Twist::new(d.vx, d.vy, d.yaw_rate),
            pose: BodyPose {
                position: Vector3::new(x, y, z),
                roll,
                pitch,
                yaw,
            },
            gait,
            lift_height: d.lift_height,
        })
    }
}

/// Bounds and rate limits of the commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandLimits {
    /// Largest planar speed √(v_x² + v_y²) (m/s).
    pub max_speed: f64,
    /// Largest |ω_z| (rad/s).
    pub max_yaw_rate: f64,
    /// Largest rate of change of (v_x, v_y), as a vector (m/s²).
    pub max_acceleration: f64,
    /// Largest rate of change of ω_z (rad/s²).
    pub max_yaw_acceleration: f64,
    /// Largest |bodyPos| per axis x, y, z (m).
    pub max_body_offset: Vector3<f64>,
    /// Largest |roll|, |pitch|, |yaw| of the body pose (rad).
    pub max_body_angles: Vector3<f64>,
    /// Largest speed of each bodyPos component (m/s).
    pub max_body_speed: f64,
    /// Largest rate of each body angle (rad/s).
    pub max_body_rate: f64,
    /// Largest lift height (m).
    pub max_lift_height: f64,
    /// Largest distance the body may travel during one push (m): the stride, which the
    /// legs' workspace bounds. With the push time T_push of the gait, the commanded twist is
    /// scaled down until |v| T_push / max_stride + |ω_z| T_push / max_stride_angle ≤ 1.
    pub max_stride: f64,
    /// Largest body rotation during one push (rad); see `max_stride`.
    pub max_stride_angle: f64,
}

impl Default for CommandLimits {
    /// 0.12 m/s, 0.8 rad/s, 0.5 m/s², 3 rad/s², body ±30 mm (z ±25 mm) and ±0.2 rad moving at
    /// 0.1 m/s and 1 rad/s, lift ≤ 60 mm, strides ≤ 80 mm and ≤ 0.3 rad: within the
    /// PhantomX workspace at the default stance for every built-in gait and any direction
    /// (the `hexapod-core` test `limits_keep_every_gait_reachable` checks it).
    fn default() -> Self {
        CommandLimits {
            max_speed: 0.12,
            max_yaw_rate: 0.8,
            max_acceleration: 0.5,
            max_yaw_acceleration: 3.0,
            max_body_offset: Vector3::new(0.03, 0.03, 0.025),
            max_body_angles: Vector3::new(0.2, 0.2, 0.2),
            max_body_speed: 0.1,
            max_body_rate: 1.0,
            max_lift_height: 0.06,
            max_stride: 0.08,
            max_stride_angle: 0.3,
        }
    }
}

impl CommandLimits {
    /// The fraction of the stride budget that `twist` held for a push of `push_time` s uses:
    /// |v| T_push / max_stride + |ω_z| T_push / max_stride_angle (dimensionless; over 1 is
    /// beyond the legs' workspace).
    pub fn stride_share(&self, twist: &Twist, push_time: f64) -> f64 {
        crate::math::hypot(twist.vx, twist.vy) * push_time / self.max_stride
            + twist.yaw_rate.abs() * push_time / self.max_stride_angle
    }

    /// Checks that every limit is finite and positive.
    ///
    /// # Errors
    /// [`CommandError::Limit`] naming the first bad limit.
    pub fn validate(&self) -> Result<(), CommandError> {
        let named = [
            ("max_speed", self.max_speed),
            ("max_yaw_rate", self.max_yaw_rate),
            ("max_acceleration", self.max_acceleration),
            ("max_yaw_acceleration", self.max_yaw_acceleration),
            ("max_body_offset.x", self.max_body_offset.x),
            ("max_body_offset.y", self.max_body_offset.y),
            ("max_body_offset.z", self.max_body_offset.z),
            ("max_body_angles.roll", self.max_body_angles.x),
            ("max_body_angles.pitch", self.max_body_angles.y),
            ("max_body_angles.yaw", self.max_body_angles.z),
            ("max_body_speed", self.max_body_speed),
            ("max_body_rate", self.max_body_rate),
            ("max_lift_height", self.max_lift_height),
            ("max_stride", self.max_stride),
            ("max_stride_angle", self.max_stride_angle),
        ];
        for (name, value) in named {
            if !(value.is_finite() && value > 0.0) {
                return Err(CommandError::Limit { name, value });
            }
        }
        Ok(())
    }
}

/// A command or limit that cannot be used.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum CommandError {
    /// A command component is NaN or infinite.
    #[error("command {name} = {value} is not finite")]
    NonFinite {
        /// The component (`twist.vx`, `pose.roll`, ...).
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The lift height is negative.
    #[error("command lift_height = {value} m must not be negative")]
    NegativeLift {
        /// Its value (m).
        value: f64,
    },
    /// A limit is not finite and positive.
    #[error("command limit {name} = {value} must be finite and positive")]
    Limit {
        /// The limit.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

/// Which parts of the last command were saturated at their limits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Saturation {
    /// √(v_x² + v_y²) exceeded `max_speed` (scaled down, direction kept).
    pub speed: bool,
    /// |ω_z| exceeded `max_yaw_rate`.
    pub yaw_rate: bool,
    /// A bodyPos component exceeded `max_body_offset`.
    pub body_offset: bool,
    /// A body angle exceeded `max_body_angles`.
    pub body_angles: bool,
    /// The lift height exceeded `max_lift_height`.
    pub lift_height: bool,
    /// The twist would have exceeded `max_stride` / `max_stride_angle` for the gait's push
    /// time (scaled down, direction kept).
    pub stride: bool,
}

impl Saturation {
    /// True if anything was saturated.
    pub fn any(&self) -> bool {
        self.speed
            || self.yaw_rate
            || self.body_offset
            || self.body_angles
            || self.lift_height
            || self.stride
    }

    /// The saturated parts, by the names of their fields (`speed`, `yaw_rate`,
    /// `body_offset`, `body_angles`, `lift_height`, `stride`), in that order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> {
        [
            (self.speed, "speed"),
            (self.yaw_rate, "yaw_rate"),
            (self.body_offset, "body_offset"),
            (self.body_angles, "body_angles"),
            (self.lift_height, "lift_height"),
            (self.stride, "stride"),
        ]
        .into_iter()
        .filter_map(|(on, name)| on.then_some(name))
    }

    /// The parts saturated in `self` or in `other`.
    pub fn union(&self, other: &Saturation) -> Saturation {
        Saturation {
            speed: self.speed || other.speed,
            yaw_rate: self.yaw_rate || other.yaw_rate,
            body_offset: self.body_offset || other.body_offset,
            body_angles: self.body_angles || other.body_angles,
            lift_height: self.lift_height || other.lift_height,
            stride: self.stride || other.stride,
        }
    }
}

/// The rate-limited command state: what the controller actually executes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CommandState {
    /// The twist after saturation and acceleration limiting.
    pub twist: Twist,
    /// The body pose after saturation and rate limiting.
    pub pose: BodyPose,
    /// The lift height after saturation (m).
    pub lift_height: f64,
    /// Saturation flags of the last update.
    pub saturation: Saturation,
}

/// Moves `current` towards `target` by at most `step`, reaching it exactly when closer.
#[inline]
fn approach(current: f64, target: f64, step: f64) -> f64 {
    let d = target - current;
    if d.abs() <= step {
        target
    } else {
        current + step.copysign(d)
    }
}

/// Clamps `value` to ±`limit`, setting `flag` if it had to.
#[inline]
fn saturate(value: f64, limit: f64, flag: &mut bool) -> f64 {
    if value.abs() > limit {
        *flag = true;
        limit.copysign(value)
    } else {
        value
    }
}

/// Rejects a non-finite command component.
fn finite(name: &'static str, value: f64) -> Result<(), CommandError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(CommandError::NonFinite { name, value })
    }
}

impl CommandState {
    /// Advances the state by `dt` seconds towards `command`: saturates the command at
    /// `limits` (the stride limits for pushes of `push_time` seconds, the longest push of
    /// the gait), then limits the twist's acceleration and the pose's rates.
    ///
    /// # Errors
    /// [`CommandError::NonFinite`] or [`CommandError::NegativeLift`]; the state is then
    /// unchanged.
    pub fn update(
        &mut self,
        command: &Command,
        limits: &CommandLimits,
        push_time: f64,
        dt: f64,
    ) -> Result<(), CommandError> {
        let (t, p) = (&command.twist, &command.pose);
        finite("twist.vx", t.vx)?;
        finite("twist.vy", t.vy)?;
        finite("twist.yaw_rate", t.yaw_rate)?;
        finite("pose.x", p.position.x)?;
        finite("pose.y", p.position.y)?;
        finite("pose.z", p.position.z)?;
        finite("pose.roll", p.roll)?;
        finite("pose.pitch", p.pitch)?;
        finite("pose.yaw", p.yaw)?;
        finite("lift_height", command.lift_height)?;
        if command.lift_height < 0.0 {
            return Err(CommandError::NegativeLift {
                value: command.lift_height,
            });
        }
        let mut sat = Saturation::default();

        // Twist: saturate, then limit the acceleration (planar part as a vector).
        let (mut vx, mut vy) = (t.vx, t.vy);
        let speed = crate::math::hypot(vx, vy);
        if speed > limits.max_speed {
            sat.speed = true;
            let k = limits.max_speed / speed;
            vx *= k;
            vy *= k;
        }
        let mut yaw_rate = saturate(t.yaw_rate, limits.max_yaw_rate, &mut sat.yaw_rate);
        let stride = limits.stride_share(&Twist::new(vx, vy, yaw_rate), push_time);
        if stride > 1.0 {
            sat.stride = true;
            vx /= stride;
            vy /= stride;
            yaw_rate /= stride;
        }
        let (dvx, dvy) = (vx - self.twist.vx, vy - self.twist.vy);
        let dv = crate::math::hypot(dvx, dvy);
        let max_dv = limits.max_acceleration * dt;
        if dv <= max_dv {
            self.twist.vx = vx;
            self.twist.vy = vy;
        } else {
            self.twist.vx += dvx * max_dv / dv;
            self.twist.vy += dvy * max_dv / dv;
        }
        self.twist.yaw_rate = approach(
            self.twist.yaw_rate,
            yaw_rate,
            limits.max_yaw_acceleration * dt,
        );

        // Pose: saturate each component, then rate-limit it.
        let lin = limits.max_body_speed * dt;
        for i in 0..3 {
            let target = saturate(
                p.position[i],
                limits.max_body_offset[i],
                &mut sat.body_offset,
            );
            self.pose.position[i] = approach(self.pose.position[i], target, lin);
        }
        let ang = limits.max_body_rate * dt;
        let a = &limits.max_body_angles;
        let roll = saturate(p.roll, a.x, &mut sat.body_angles);
        let pitch = saturate(p.pitch, a.y, &mut sat.body_angles);
        let yaw = saturate(p.yaw, a.z, &mut sat.body_angles);
        self.pose.roll = approach(self.pose.roll, roll, ang);
        self.pose.pitch = approach(self.pose.pitch, pitch, ang);
        self.pose.yaw = approach(self.pose.yaw, yaw, ang);

        self.lift_height = saturate(
            command.lift_height,
            limits.max_lift_height,
            &mut sat.lift_height,
        );
        self.saturation = sat;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(cmd: &Command, ticks: usize, dt: f64) -> CommandState {
        let mut s = CommandState::default();
        for _ in 0..ticks {
            s.update(cmd, &CommandLimits::default(), 0.1, dt).unwrap();
        }
        s
    }

    #[test]
    fn acceleration_is_limited_and_the_target_is_reached_exactly() {
        let lim = CommandLimits::default();
        let cmd = Command {
            twist: Twist::new(0.06, -0.08, 0.5),
            ..Command::default()
        };
        let mut s = CommandState::default();
        s.update(&cmd, &lim, 0.1, 0.01).unwrap();
        // 0.5 m/s² for 10 ms along the direction (0.6, −0.8).
        assert!((s.twist.vx - 0.003).abs() < 1e-15 && (s.twist.vy + 0.004).abs() < 1e-15);
        assert!((s.twist.yaw_rate - 0.03).abs() < 1e-15);
        let s = run(&cmd, 100, 0.01);
        assert_eq!(s.twist, cmd.twist);
        assert!(!s.saturation.any());
    }

    #[test]
    fn out_of_range_commands_are_saturated_and_flagged() {
        let mut cmd = Command {
            twist: Twist::new(0.3, 0.4, -5.0),
            ..Command::default()
        };
        cmd.pose.position = Vector3::new(0.0, 0.5, 0.0);
        cmd.pose.pitch = -1.0;
        cmd.lift_height = 1.0;
        let s = run(&cmd, 2000, 0.01);
        assert!((s.twist.vx - 0.12 * 0.6).abs() < 1e-12 && (s.twist.vy - 0.12 * 0.8).abs() < 1e-12);
        assert_eq!(s.twist.yaw_rate, -0.8);
        assert_eq!(s.pose.position.y, 0.03);
        assert_eq!(s.pose.pitch, -0.2);
        assert_eq!(s.lift_height, 0.06);
        let f = s.saturation;
        assert!(f.speed && f.yaw_rate && f.body_offset && f.body_angles && f.lift_height);
    }

    #[test]
    fn saturated_parts_are_named_in_field_order_and_joined_by_union() {
        let a = Saturation {
            stride: true,
            yaw_rate: true,
            ..Saturation::default()
        };
        let b = Saturation {
            speed: true,
            ..Saturation::default()
        };
        let names = |s: &Saturation| s.names().collect::<alloc::vec::Vec<_>>();
        assert_eq!(names(&a), ["yaw_rate", "stride"]);
        assert_eq!(names(&a.union(&b)), ["speed", "yaw_rate", "stride"]);
        assert_eq!(Saturation::default().names().count(), 0);
        assert_eq!(a.union(&Saturation::default()), a);
    }

    #[test]
    fn huge_finite_speeds_saturate_in_their_direction_instead_of_overflowing() {
        // 1e200² overflows: a plain sqrt(vx² + vy²) gives inf, k = 0 and the robot stands.
        let cmd = Command {
            twist: Twist::new(3e200, -4e200, 0.0),
            ..Command::default()
        };
        let s = run(&cmd, 2000, 0.01);
        assert!((s.twist.vx - 0.12 * 0.6).abs() < 1e-12, "{:?}", s.twist);
        assert!((s.twist.vy + 0.12 * 0.8).abs() < 1e-12, "{:?}", s.twist);
        assert!(s.saturation.speed);
        let tiny = crate::math::hypot(3e-200, 4e-200);
        assert!((tiny / 5e-200 - 1.0).abs() < 1e-15, "underflow: {tiny}");
    }

    #[test]
    fn long_pushes_scale_the_twist_down_to_the_stride_budget() {
        let cmd = Command {
            twist: Twist::new(0.1, 0.0, 0.5),
            ..Command::default()
        };
        let mut s = CommandState::default();
        for _ in 0..1000 {
            s.update(&cmd, &CommandLimits::default(), 1.0, 0.01)
                .unwrap();
        }
        // 0.1 m/s · 1 s / 0.08 m + 0.5 rad/s · 1 s / 0.3 rad = 2.9167: scaled by 1 / 2.9167.
        let k = 1.0 / (0.1 / 0.08 + 0.5 / 0.3);
        assert!((s.twist.vx - 0.1 * k).abs() < 1e-12 && (s.twist.yaw_rate - 0.5 * k).abs() < 1e-12);
        assert!(s.saturation.stride && !s.saturation.speed);
        let mut s = CommandState::default();
        s.update(&cmd, &CommandLimits::default(), 0.1, 0.01)
            .unwrap();
        assert!(!s.saturation.stride);
    }

    #[test]
    fn pose_is_rate_limited() {
        let mut cmd = Command::default();
        cmd.pose.position.z = 0.02;
        cmd.pose.roll = 0.1;
        let mut s = CommandState::default();
        s.update(&cmd, &CommandLimits::default(), 0.1, 0.02)
            .unwrap();
        assert!((s.pose.position.z - 0.002).abs() < 1e-15);
        assert!((s.pose.roll - 0.02).abs() < 1e-15);
    }

    #[test]
    fn bad_commands_are_errors_naming_the_field() {
        let mut s = CommandState::default();
        let mut cmd = Command::default();
        cmd.pose.pitch = f64::NAN;
        let e = s
            .update(&cmd, &CommandLimits::default(), 0.1, 0.01)
            .unwrap_err();
        assert!(
            matches!(
                e,
                CommandError::NonFinite {
                    name: "pose.pitch",
                    ..
                }
            ),
            "{e:?}"
        );
        cmd.pose.pitch = 0.0;
        cmd.lift_height = -0.01;
        assert_eq!(
            s.update(&cmd, &CommandLimits::default(), 0.1, 0.01),
            Err(CommandError::NegativeLift { value: -0.01 })
        );
        let lim = CommandLimits {
            max_body_rate: 0.0,
            ..CommandLimits::default()
        };
        assert_eq!(
            lim.validate(),
            Err(CommandError::Limit {
                name: "max_body_rate",
                value: 0.0
            })
        );
    }

    #[cfg(feature = "toml")]
    #[test]
    fn a_command_file_sets_the_step_time_of_its_gait() {
        let parse = |text: &str| toml::from_str::<CommandDesc>(text).unwrap();
        let slow = Command::try_from(parse("gait = \"tripod\"\nstep_time = 0.15")).unwrap();
        assert_eq!(
            slow.gait,
            GaitKind::Tripod.gait().with_transition_time(0.15).unwrap()
        );
        let own = Command::try_from(parse("gait = \"ripple\"")).unwrap();
        assert_eq!(own.gait, GaitKind::Ripple.gait());
        let d = parse("step_time = 0.2\nvx = 0.05");
        assert_eq!(parse(&toml::to_string(&d).unwrap()), d);
        assert_eq!(
            Command::try_from(parse("step_time = -0.1")),
            Err(crate::gait::GaitError::TransitionTime { value: -0.1 })
        );
    }
}
