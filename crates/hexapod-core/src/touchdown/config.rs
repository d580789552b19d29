//! The settings of the touchdown detector and of the extended lowering of Algorithm 1.

/// The gradient norm of the believed ground (dimensionless, rise over run: about 1.1°)
/// above which [`TouchdownConfig::slope_snap`] applies.
pub const SLOPE_SNAP_GRADIENT: f64 = 0.02;

/// Settings of the closed loop of paper §IV (Algorithm 1). `ControllerConfig::touchdown =
/// Some(..)` switches it on; `None` is the stock open-loop (NUKE-like) controller.
///
/// The defaults are for the PhantomX on AX-12A servos (Present Load: 10 bits of the 1.5 N·m
/// stall torque, ROBOTIS calls it "inferred from internal output value, not a torque sensor":
/// ROBOTIS e-Manual, AX-12A control table, Present Load) at a 50 Hz control rate. Each
/// default is stated once, with its reason, in [`TouchdownConfig::default`]; the module
/// documentation of [`super`] explains how each field enters the test and how to tune it.
/// In scenario files and Python dicts an optional setting (`ground_threshold`, `leash`,
/// `slope_snap`, `snap_above`, `seat_threshold`, `impact_threshold`, `side_force`,
/// `vertical_speed`) is a number, or `false` to switch it off.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct TouchdownConfig {
    /// Standard deviation of the sensed-load noise per joint (N·m): reading noise and the
    /// servo's load estimation error.
    pub load_noise: f64,
    /// Relative error of the model torques (fraction of |τ|): unmodelled friction, gear
    /// backlash, link inertia errors.
    pub model_error: f64,
    /// Alarm threshold h of the CUSUM of log-likelihood ratios (dimensionless, > 0):
    /// contact is declared when S_k = max(0, S_(k−1) + llr_k) exceeds it: a single reading
    /// must be e^h times likelier under contact, or several readings together.
    pub threshold: f64,
    /// Fewest consecutive ticks of evidence that can declare contact (≥ 1): each tick adds
    /// at most threshold / min_ticks to the CUSUM.
    pub min_ticks: u32,
    /// Swing progress τ ∈ [0.5, 1] from which the test runs: the lowering part of the swing
    /// (§IV: "both situations happen in the leg-lowering part of the swing phase only").
    pub start_progress: f64,
    /// How far a foot that reached its planned touchdown without contact is lowered at a
    /// time (m; paper footnote 4 uses 1 cm). Half of it is also the tolerance
    /// within which a sensed touchdown counts as on the believed ground (the foot is then
    /// held at the planned height rather than the sensed one).
    pub step: f64,
    /// Speed at which the endpoint moves down during one lowering step (m/s, > 0): the step
    /// is a ramp, so that when contact is sensed the goal is at most a tick's travel below
    /// the ground.
    pub search_speed: f64,
    /// How far below its planned touchdown a foot may be lowered in all (m); a foot that
    /// finds no ground there lands anyway and is reported as not found.
    pub max_depth: f64,
    /// Joint speed below which a lowering leg counts as stopped (rad/s), Algorithm 1 line 13
    /// `is_motors_stop`.
    pub stop_speed: f64,
    /// Joint position error (measured − commanded) below which a lowering leg has reached
    /// its target (rad).
    pub stop_error: f64,
    /// Longest wait at one search depth (s): a leg that has neither stopped nor sensed
    /// contact by then is stalled against something and is taken as in contact.
    pub step_timeout: f64,
    /// The stance-force model of the "touched down" hypothesis (Algorithm 1, lines 5-7):
    /// `paper`, (53)'s minimum norm, `compliant`, the share of the load the leg's servo
    /// springs would give it, or `deflection`, what the other legs' servo deflections
    /// leave of the body's load ([`crate::dynamics::StanceForces`]).
    pub stance_forces: crate::dynamics::StanceForces,
    /// The CUSUM threshold where contact is expected: while a foot waits at its planned
    /// touchdown (the gait waiting for it, searching at depth 0) and is measured near the
    /// believed ground (its FK height, less the compliance sag, in the band of
    /// [`Self::expects_contact`], on level ground or a slope). One tick of evidence may then
    /// declare contact, and one tick against it releases the foot (dimensionless, > 0).
    /// Elsewhere, and with `None`, [`Self::threshold`] and [`Self::min_ticks`] decide: a
    /// foot loaded away from where the ground should be (a shin on an obstacle's edge, a
    /// foot on the edge of a step) needs the longer evidence.
    #[cfg_attr(feature = "serde", serde(with = "off_or_value"))]
    pub ground_threshold: Option<f64>,
    /// How long the body keeps walking while the gait waits for a leg at or below its
    /// planned touchdown (s, ≥ 0), per wait: the gait's clock stands still (the waiting
    /// swing does not end and no other leg lifts off) but the stance legs push on, so a
    /// stride grows by at most the body speed times this. 0 stops the body as the gait waits
    /// (the paper's legs "reach ground and stop right on before moving to the push phase").
    pub wait_walk: f64,
    /// How far a tested foot's goal may lead the measured foot downwards (m, > 0, world z):
    /// while a leg lowers or searches, its goal is kept at or above the foot's measured
    /// height (FK of the measured angles) minus this, so that a foot stopped by ground it
    /// was not expected to meet is not pushed past it while the test decides. Such a push
    /// also lifts the body, and the foot, held where it was measured in the planned body's
    /// frame, then stays that much low for its stance. `None`: no leash.
    #[cfg_attr(feature = "serde", serde(with = "off_or_value"))]
    pub leash: Option<f64>,
    /// How close to the believed ground (m, ≥ 0) a touchdown sensed where the believed
    /// ground slopes (gradient over [`SLOPE_SNAP_GRADIENT`]) must be to be held on the
    /// believed ground rather than where it was sensed. On a slope a height error is a
    /// misplaced terrain (drifting odometry, a misplaced map, the body slipping behind its
    /// plan), which the terrain-aided odometry learns only from feet held where they were
    /// sensed. `None`: as on level ground ([`Self::expects_contact`]).
    #[cfg_attr(feature = "serde", serde(with = "off_or_value"))]
    pub slope_snap: Option<f64>,
    /// How far above the believed ground (m, ≥ 0) a touchdown may be sensed and still be
    /// where contact was expected ([`Self::expects_contact`]), so held on the believed
    /// ground where it is level (gradient at most [`SLOPE_SNAP_GRADIENT`]); below it half a
    /// [`Self::step`] applies. On level ground a foot stopped a few millimetres high is
    /// mostly a shin resting on an edge the foot hangs beside: held there, it slides off in
    /// stance and tilts the body; held on the believed ground, the leg presses on as the
    /// stock controller's does and slides off as it lands. A real rise of that height costs
    /// an overstep of at most this. `None`: half a [`Self::step`], as below.
    #[cfg_attr(feature = "serde", serde(with = "off_or_value"))]
    pub snap_above: Option<f64>,
    /// The log-likelihood ratio (dimensionless, may be negative) from which a searching foot
    /// seated on level believed ground ([`Self::seated`]) is declared in contact in one
    /// tick. Such a foot has stopped where the plan expects the ground, so contact is likely
    /// before any load shows: a negative value declares it unless the load speaks against
    /// it (−5: the reading is e⁵ times likelier in the air). A foot declared on this test
    /// alone is released only by [`Self::threshold`] and [`Self::min_ticks`]' evidence, not
    /// by one tick. `None`: off.
    #[cfg_attr(feature = "serde", serde(with = "off_or_value"))]
    pub seat_threshold: Option<f64>,
    /// The log-likelihood ratio (dimensionless, > 0) from which one tick says that a
    /// lowering or searching foot touches ([`super::LegTouchdown::struck`]), if the force
    /// its sensed loads show points more up than sideways ([`super::Evidence::upright`]).
    /// This is the contact estimate ([`super::LegTouchdown::touching`]) only: the hold still
    /// waits for [`Self::threshold`] over [`Self::min_ticks`], because a foot that strikes
    /// an edge loads its servos as one that lands, and slides off within a tick or two.
    /// `None`: the estimate waits for the hold.
    #[cfg_attr(feature = "serde", serde(with = "off_or_value"))]
    pub impact_threshold: Option<f64>,
    /// The horizontal force (N, > 0, world) the sensed loads of a lowering or searching
    /// foot must show ([`super::Evidence::tangential`]) for the contact estimate to say it
    /// touches something although the force is not upright: a foot pressed against an
    /// obstacle's side, which the hold must not take for ground. `None`: off.
    #[cfg_attr(feature = "serde", serde(with = "off_or_value"))]
    pub side_force: Option<f64>,
    /// How far above the point it is held at (m, ≥ 0, world z) a held foot may be measured
    /// (its height less the stance legs' compliance sag) and still touch
    /// ([`super::LegTouchdown::arriving`]): higher, the load that stopped the leg rests on
    /// something else, mostly a shin on an edge the foot hangs beside. The estimate only.
    pub arrival_band: f64,
    /// How far above level believed ground (m, ≥ 0) a searching foot is seated on it
    /// ([`Self::seated`]); below it, half a [`Self::step`].
    pub seat_band: f64,
    /// The fastest mean vertical speed of a swing (m/s, > 0): the gait's step is lengthened
    /// (never shortened) so that the lifting and the lowering halves of its shortest swing
    /// each take at least lift height / this, a pace the servos follow; the body keeps the
    /// commanded speed, so the strides grow. `None`: the command's gait as it is.
    #[cfg_attr(feature = "serde", serde(with = "off_or_value"))]
    pub vertical_speed: Option<f64>,
    /// How much faster than commanded the body may walk to make up the time the gait stood
    /// still at touchdowns (dimensionless, ≥ 0: up to 1 + this times the commanded twist,
    /// within the stride budget; at most one gait cycle is made up). 0: time lost waiting
    /// is lost.
    pub catch_up: f64,
}

impl Default for TouchdownConfig {
    /// The PhantomX defaults; the source gives the reason next to each value.
    fn default() -> Self {
        TouchdownConfig {
            // ≈ 20 Present Load units.
            load_noise: 0.03,
            model_error: 0.15,
            // A single reading must be e⁸ ≈ 3000 times likelier under contact.
            threshold: 8.0,
            // 40 ms at 50 Hz.
            min_ticks: 2,
            // The whole lowering half of the swing.
            start_progress: 0.5,
            // Paper footnote 4.
            step: 0.010,
            // A 10 mm step in 0.2 s; an AX-12A femur at full speed moves a PhantomX foot
            // about 0.6 m/s.
            search_speed: 0.05,
            max_depth: 0.05,
            stop_speed: 0.3,
            // About 10 AX-12A ticks (0.0051 rad each).
            stop_error: 0.05,
            step_timeout: 0.5,
            // The paper's model until the compliant one is proven in Algorithm 1.
            stance_forces: crate::dynamics::StanceForces::Paper,
            // One tick decides where more than half the predicted support shows
            // (`hexapod experiment paper`, 30 seeds, obstacle / ramp, 4 → 1, a held foot
            // released at most once per swing in both): accuracy 93.1 / 97.3 % → 94.0 /
            // 98.6 %, mean latency 0.46 / 0.24 → 0.36 / 0.12 ticks, travelled / commanded
            // 0.733 / 0.797 → 0.753 / 0.820, obstacle max tilt mean / worst 1.80° / 3.31° →
            // 1.80° / 3.22°, ramp worst tilt 0.43° → 0.49°; 2 and 0.5 were worse on tilt.
            // Without the release limit a threshold of 1 let two feet release each other in
            // turn (an obstacle seed at 0.09 travelled / commanded). Without the
            // on-the-believed-ground condition the obstacle's worst tilt over 30 seeds rose
            // 3.29° → 4.37° (feet loaded by their shins on the block's edges); with one tick
            // everywhere (min_ticks 1) the mean rose to 2.49°.
            ground_threshold: Some(1.0),
            // Off: the obstacle course tilts more. Measured with slope_snap 1 mm
            // (`hexapod experiment paper`, 10 seeds) at 0.2 s: travelled / commanded
            // 0.718 → 0.816 (obstacle) and 0.741 → 0.890 (ramp), oversteps 19.1 → 14.4 and
            // 0.0 → 0.0, hanging legs 2.4 → 2.1 and 0 → 0, but the obstacle's max tilt
            // mean / worst 1.53° / 2.19° → 2.11° / 3.83° (ramp 0.32° / 0.40° → 0.56° /
            // 0.61°), mean latency 1.46 → 1.6 ticks. Without slope_snap the ramp's planned
            // body climbs away from the true one, which slips behind its plan (0.1 s:
            // oversteps 1.6 → 23.3, max tilt 0.80° → 1.61°).
            wait_walk: 0.0,
            // 8 mm, with snap_above 10 mm, against both off (`hexapod experiment paper`,
            // obstacle / ramp, with vertical_speed and catch_up). 10 seeds: obstacle max
            // tilt mean / worst 1.72° / 2.94° → 0.96° / 2.01°, below stock's on every seed
            // (4 seeds were not), oversteps 10.7 → 6.2, hanging legs 2.6 → 1.3, accuracy
            // 96.1 / 98.9 % → 97.5 / 98.3 %, ramp tilt 0.45° / 0.60° → 0.36° / 0.40°.
            // 30 seeds: obstacle tilt 1.75° / 4.57° → 1.06° / 3.43°, below stock's on 27
            // seeds (22 before), oversteps 10.3 → 6.2. A foot stopped early is no longer
            // pushed 14-26 mm past the block's top while the test decides; that push lifted
            // the body, so the foot was also held ~7 mm low for its whole stance. Leash
            // alone (10 seeds): 1.14° / 2.01°, two seeds above stock (shins held on edges,
            // see snap_above); 6 mm: 2.53° / 4.98° (goals no longer lead lagging servos);
            // 10 mm: 1.18° / 1.66° but 6 seeds of 30 above stock. The true body runs ahead
            // of the planned one more (flat walk travelled / commanded 1.030 → 1.096).
            leash: Some(0.008),
            // 1 mm (`hexapod experiment paper`, 10 seeds): on the ramp travelled /
            // commanded 0.704 → 0.741, oversteps 1.6 → 0.0, max tilt mean / worst
            // 0.80° / 1.13° → 0.32° / 0.40°, detection accuracy 86.0 % → 86.6 %, mean
            // latency 1.52 → 1.36 ticks, hanging legs 0 and falls 0 unchanged; the
            // obstacle course is believed level, so nothing changes there. 0 mm: ramp
            // tilt 0.62° / 0.70°, oversteps 0.1; 2 mm: see the commit history. Without it
            // (half a step, 5 mm) feet up to 5 mm off the believed slope are held on it,
            // so the terrain-aided odometry never sees the misplacement until a search.
            slope_snap: Some(0.001),
            // One lowering step; measured with `leash` (see there). Alone (10 seeds) it
            // removes the shin holds but not the push: 1.57° / 2.82°, 3 seeds above stock;
            // 8 mm (with the leash, 30 seeds): 4 seeds above stock, 3 with 10 mm.
            snap_above: Some(0.010),
            // −5 against off (`hexapod experiment paper`, obstacle / ramp). 10 seeds:
            // accuracy 97.5 / 99.2 % → 98.3 / 99.2 %, obstacle max tilt mean / worst
            // 0.96° / 2.01° → 0.90° / 2.01° (ramp 0.36° / 0.44° → 0.35° / 0.48°), hanging
            // legs 1.3 → 0.9. 60 seeds: accuracy 97.2 / 99.0 % → 97.8 / 99.0 %, mean
            // latency 0.26 → 0.19 ticks, obstacle tilt 1.48° / 4.63° → 1.42° / 4.63°, above
            // stock's on 6 seeds (8 before). Seeds 1-30, on which the other settings were
            // tuned, alone say otherwise (1.06° → 1.31°, 3 seeds above stock either way);
            // the fresh seeds 31-60 say 1.89° → 1.54°, 5 → 3 seeds above stock. Only below
            // the planned touchdown (seeds 1-30): 97.7 %, 1.19° / 3.38°.
            seat_threshold: Some(-5.0),
            // The plain test's threshold, in one tick. Estimate only (`hexapod experiment
            // paper`, 10 seeds, obstacle / ramp, alone): accuracy 98.28 / 99.18 % → 98.59 /
            // 99.23 %, the first-tick misses 92 / 50 → 45 / 50. Deciding the hold on it
            // instead raised the obstacle's max tilt mean / worst 0.90° / 2.01° → 1.98° /
            // 3.59° (feet held on the block's edges slid off in stance); 2 and 4 estimate
            // as 8 on the obstacle course.
            impact_threshold: Some(8.0),
            // Estimate only (10 seeds, obstacle, with impact_threshold): the false contacts
            // with a link touching 81 → 17 of 15,585 samples, wrong samples 220 → 160; 1 mm,
            // 2 mm, 4 mm: 247, 172, 170 (at 1 mm feet on the ground read as arriving).
            arrival_band: 0.003,
            // Estimate only. The horizontal force the sensed loads show in the air is under
            // 0.7 N in 95 % of the lowering ticks (seeds 11-60 of the obstacle course); 2 N
            // (`hexapod experiment paper`, 60 seeds, obstacle / ramp): accuracy 98.27 /
            // 99.09 % → 98.51 / 99.10 %, the sideways misses 762 → 534; 10 seeds 98.97 /
            // 99.23 % → 98.99 / 99.24 %. 1.5 N and 3 N: the same on the 10 seeds' obstacle.
            side_force: Some(2.0),
            // One AX-12A position unit at the foot is ~0.8 mm; the foot on level ground
            // settles within ~0.1 mm of its goal.
            seat_band: 0.001,
            // A 40 mm swing in 148 ms per half (NUKE's tripod: 98 ms, which the AX-12A does
            // not follow). With catch_up (`hexapod experiment paper`, 30 seeds, obstacle /
            // ramp, against both off): travelled / commanded 0.753 / 0.820 → 0.997 / 0.999,
            // obstacle oversteps 20.3 → 10.3 (stock 23.5), hanging legs 3.2 → 1.9 (stock
            // 41.2), accuracy 94.0 / 98.6 % → 96.1 / 98.7 %, max tilt mean / worst 1.80° /
            // 3.22° → 1.75° / 4.57° (obstacle) and 0.33° / 0.49° → 0.46° / 0.64° (ramp).
            // 0.24 m/s: oversteps 9.2, obstacle tilt 1.86° / 3.31°, ramp 0.47° / 0.72°;
            // 0.30 m/s: oversteps 13.1. Alone (no catch_up) the ratio is 0.828 / 0.864.
            vertical_speed: Some(0.27),
            // Up to twice the commanded speed. Alone (no vertical_speed, 30 seeds) it walks
            // 0.985 / 1.051 of the commanded distance, but the obstacle's max tilt rises to
            // 2.39° / 4.01° and accuracy falls to 93.3 / 97.7 %; with it, see above. With
            // vertical_speed, 0.5: 0.992 / 0.997, accuracy 96.0 / 98.4 %; 2: 0.995 / 0.998,
            // 96.1 / 98.5 %; oversteps 10.7 and 10.4 (30 seeds).
            catch_up: 1.0,
        }
    }
}

/// A [`TouchdownConfig`] field out of its range.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("touchdown.{field} = {value} must be {expected}")]
pub struct TouchdownConfigError {
    /// The field's name.
    pub field: &'static str,
    /// The value given.
    pub value: f64,
    /// The accepted range, in words.
    pub expected: &'static str,
}

impl TouchdownConfig {
    /// Whether a touchdown sensed `error` (m, sensed minus believed height, world z) off the
    /// believed ground is where contact was expected: from half a [`Self::step`] below it
    /// to [`Self::snap_above`] (`None`: half a step) above it, whatever the slope. There the
    /// [`Self::ground_threshold`]'s one tick may decide. On a slope this band, not
    /// [`Self::slope_snap`], says where contact was expected: a foot sensed 1-5 mm off a
    /// misplaced ramp is on time (`hexapod experiment paper`, 30 seeds, ramp, against
    /// slope_snap's band: accuracy 97.8 % → 99.0 %, mean latency 0.22 → 0.08 ticks).
    pub fn expects_contact(&self, error: f64) -> bool {
        let half = 0.5 * self.step;
        (-half..=self.snap_above.unwrap_or(half)).contains(&error)
    }

    /// Whether a searching foot measured `error` (m, as in [`Self::expects_contact`]) off
    /// the believed ground, where its gradient has norm `slope`, is seated on it, for
    /// [`Self::seat_threshold`]: the ground is level there (gradient at most
    /// [`SLOPE_SNAP_GRADIENT`]) and the foot is from half a [`Self::step`] below it to
    /// [`Self::seat_band`] above it. Where the believed ground slopes, a foot a millimetre
    /// off it may be off a misplaced ramp, which the hold must see (see
    /// [`Self::slope_snap`]).
    pub fn seated(&self, error: f64, slope: f64) -> bool {
        slope <= SLOPE_SNAP_GRADIENT && (-0.5 * self.step..=self.seat_band).contains(&error)
    }

    /// Whether a touchdown sensed `error` (m, as in [`Self::expects_contact`]) off the
    /// believed ground, where its gradient has norm `slope`, is held on the believed ground
    /// rather than where it was sensed: within [`Self::slope_snap`] of it where the ground
    /// slopes (gradient over [`SLOPE_SNAP_GRADIENT`]), else where contact was expected.
    pub fn holds_on_belief(&self, error: f64, slope: f64) -> bool {
        match self.slope_snap {
            Some(t) if slope > SLOPE_SNAP_GRADIENT => error.abs() <= t,
            _ => self.expects_contact(error),
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`TouchdownConfigError`] naming the first bad field.
    pub fn validate(&self) -> Result<(), TouchdownConfigError> {
        let check = |field, value: f64, ok: bool, expected| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(TouchdownConfigError {
                    field,
                    value,
                    expected,
                })
            }
        };
        check(
            "load_noise",
            self.load_noise,
            self.load_noise > 0.0,
            "> 0 N·m",
        )?;
        check(
            "model_error",
            self.model_error,
            self.model_error >= 0.0,
            "≥ 0",
        )?;
        check("threshold", self.threshold, self.threshold > 0.0, "> 0")?;
        if let Some(h) = self.ground_threshold {
            check("ground_threshold", h, h > 0.0, "> 0")?;
        }
        let n = f64::from(self.min_ticks);
        check("min_ticks", n, self.min_ticks >= 1, "≥ 1")?;
        let p = self.start_progress;
        check("start_progress", p, (0.5..=1.0).contains(&p), "in [0.5, 1]")?;
        check("step", self.step, self.step > 0.0, "> 0 m")?;
        check(
            "search_speed",
            self.search_speed,
            self.search_speed > 0.0,
            "> 0 m/s",
        )?;
        check("max_depth", self.max_depth, self.max_depth >= 0.0, "≥ 0 m")?;
        check(
            "stop_speed",
            self.stop_speed,
            self.stop_speed > 0.0,
            "> 0 rad/s",
        )?;
        check(
            "stop_error",
            self.stop_error,
            self.stop_error > 0.0,
            "> 0 rad",
        )?;
        check("wait_walk", self.wait_walk, self.wait_walk >= 0.0, "≥ 0 s")?;
        if let Some(t) = self.slope_snap {
            check("slope_snap", t, t >= 0.0, "≥ 0 m")?;
        }
        if let Some(t) = self.snap_above {
            check("snap_above", t, t >= 0.0, "≥ 0 m")?;
        }
        if let Some(t) = self.seat_threshold {
            check("seat_threshold", t, t.is_finite(), "a finite number")?;
        }
        if let Some(t) = self.impact_threshold {
            check("impact_threshold", t, t > 0.0, "> 0")?;
        }
        if let Some(f) = self.side_force {
            check("side_force", f, f > 0.0, "> 0 N")?;
        }
        check(
            "arrival_band",
            self.arrival_band,
            self.arrival_band >= 0.0,
            "≥ 0 m",
        )?;
        check("seat_band", self.seat_band, self.seat_band >= 0.0, "≥ 0 m")?;
        if let Some(l) = self.leash {
            check("leash", l, l > 0.0, "> 0 m")?;
        }
        if let Some(v) = self.vertical_speed {
            check("vertical_speed", v, v > 0.0, "> 0 m/s")?;
        }
        check("catch_up", self.catch_up, self.catch_up >= 0.0, "≥ 0")?;
        check(
            "step_timeout",
            self.step_timeout,
            self.step_timeout > 0.0,
            "> 0 s",
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "toml")]
    #[test]
    fn an_optional_setting_is_switched_off_by_false_and_round_trips() {
        use std::string::ToString;
        let parse = |text: &str| toml::from_str::<TouchdownConfig>(text);
        let c = parse(
            "ground_threshold = false\nslope_snap = 0.002\nleash = 4\nvertical_speed = false\n\
             snap_above = false\nseat_threshold = -5\nimpact_threshold = false\n",
        )
        .unwrap();
        assert_eq!(
            (
                c.ground_threshold,
                c.slope_snap,
                c.leash,
                c.vertical_speed,
                c.snap_above,
                c.seat_threshold,
                c.impact_threshold
            ),
            (None, Some(0.002), Some(4.0), None, None, Some(-5.0), None)
        );
        assert_eq!(parse(&toml::to_string(&c).unwrap()).unwrap(), c);
        let d = TouchdownConfig::default();
        assert_eq!(parse("").unwrap(), d);
        assert_eq!(parse(&toml::to_string(&d).unwrap()).unwrap(), d);
        for bad in ["ground_threshold = true", "slope_snap = \"off\""] {
            let e = parse(bad).unwrap_err().to_string();
            assert!(
                e.contains(&bad[..bad.find(' ').unwrap()])
                    && e.contains("a number, or false to switch it off"),
                "{e}"
            );
        }
    }

    #[test]
    fn defaults_are_valid_and_each_bad_field_is_named() {
        assert_eq!(TouchdownConfig::default().validate(), Ok(()));
        let bad = [
            TouchdownConfig {
                load_noise: 0.0,
                ..Default::default()
            },
            TouchdownConfig {
                threshold: 0.0,
                ..Default::default()
            },
            TouchdownConfig {
                model_error: -0.1,
                ..Default::default()
            },
            TouchdownConfig {
                start_progress: 0.2,
                ..Default::default()
            },
            TouchdownConfig {
                step: f64::NAN,
                ..Default::default()
            },
        ];
        let fields: [&str; 5] = [
            "load_noise",
            "threshold",
            "model_error",
            "start_progress",
            "step",
        ];
        for (c, f) in bad.iter().zip(fields) {
            assert_eq!(c.validate().unwrap_err().field, f);
        }
    }

    #[test]
    fn a_negative_or_non_finite_wait_walk_is_refused_by_name() {
        for bad in [-0.01, f64::NAN, f64::INFINITY] {
            let c = TouchdownConfig {
                wait_walk: bad,
                ..TouchdownConfig::default()
            };
            let e = c.validate().unwrap_err();
            assert_eq!(e.field, "wait_walk");
            assert_eq!(e.expected, "≥ 0 s");
        }
        let off = TouchdownConfig {
            wait_walk: 0.0,
            ..TouchdownConfig::default()
        };
        assert_eq!(off.validate(), Ok(()));
    }

    #[test]
    fn leash_slope_snap_and_pace_are_checked_and_the_snap_applies_on_slopes_only() {
        for (c, field) in [
            (
                TouchdownConfig {
                    leash: Some(0.0),
                    ..TouchdownConfig::default()
                },
                "leash",
            ),
            (
                TouchdownConfig {
                    slope_snap: Some(-0.001),
                    ..TouchdownConfig::default()
                },
                "slope_snap",
            ),
            (
                TouchdownConfig {
                    snap_above: Some(f64::NAN),
                    ..TouchdownConfig::default()
                },
                "snap_above",
            ),
            (
                TouchdownConfig {
                    slope_snap: Some(f64::NAN),
                    ..TouchdownConfig::default()
                },
                "slope_snap",
            ),
            (
                TouchdownConfig {
                    vertical_speed: Some(0.0),
                    ..TouchdownConfig::default()
                },
                "vertical_speed",
            ),
            (
                TouchdownConfig {
                    seat_threshold: Some(f64::NEG_INFINITY),
                    ..TouchdownConfig::default()
                },
                "seat_threshold",
            ),
            (
                TouchdownConfig {
                    seat_band: -0.001,
                    ..TouchdownConfig::default()
                },
                "seat_band",
            ),
            (
                TouchdownConfig {
                    impact_threshold: Some(0.0),
                    ..TouchdownConfig::default()
                },
                "impact_threshold",
            ),
            (
                TouchdownConfig {
                    side_force: Some(-2.0),
                    ..TouchdownConfig::default()
                },
                "side_force",
            ),
            (
                TouchdownConfig {
                    arrival_band: -0.003,
                    ..TouchdownConfig::default()
                },
                "arrival_band",
            ),
            (
                TouchdownConfig {
                    catch_up: -0.5,
                    ..TouchdownConfig::default()
                },
                "catch_up",
            ),
            (
                TouchdownConfig {
                    catch_up: f64::INFINITY,
                    ..TouchdownConfig::default()
                },
                "catch_up",
            ),
        ] {
            assert_eq!(c.validate().unwrap_err().field, field);
        }
        assert_eq!(TouchdownConfig::default().slope_snap, Some(0.001));
    }

    #[test]
    fn a_touchdown_is_held_on_the_believed_ground_up_to_the_snaps() {
        let d = TouchdownConfig::default();
        assert_eq!(d.snap_above, Some(0.010));
        // Level ground: up to 10 mm above, 5 mm below (half a step).
        for (error, slope, on) in [
            (0.0099, 0.0, true),
            (0.0101, 0.0, false),
            (-0.0049, 0.0, true),
            (-0.0051, 0.0, false),
            (0.0099, SLOPE_SNAP_GRADIENT, true),
            // A 10° slope: the slope snap, 1 mm, both ways.
            (0.0009, 0.176, true),
            (0.0011, 0.176, false),
            (-0.0011, 0.176, false),
        ] {
            assert_eq!(d.holds_on_belief(error, slope), on, "{error} m at {slope}");
        }
        // Contact is expected in the level band on the slope too.
        for (error, expected) in [
            (0.0099, true),
            (0.0101, false),
            (-0.0049, true),
            (-0.0051, false),
        ] {
            assert_eq!(d.expects_contact(error), expected, "{error} m");
        }
        let symmetric = TouchdownConfig {
            snap_above: None,
            ..d
        };
        assert!(symmetric.holds_on_belief(0.0049, 0.0));
        assert!(!symmetric.holds_on_belief(0.0051, 0.0));
        assert!(!symmetric.expects_contact(0.0051));
        // Without a slope snap a slope is held on the belief as level ground is.
        let level = TouchdownConfig {
            slope_snap: None,
            ..d
        };
        assert!(level.holds_on_belief(0.0099, 0.176));
        assert!(level.holds_on_belief(-0.0049, 0.176));
        assert!(!level.holds_on_belief(-0.0051, 0.176));
    }

    #[test]
    fn a_searching_foot_is_seated_within_its_band_on_level_ground_only() {
        let d = TouchdownConfig::default();
        assert_eq!(d.seat_band, 0.001);
        for (error, slope, seated) in [
            (0.0009, 0.0, true),
            (0.0011, 0.0, false),
            (-0.0049, 0.0, true),
            (-0.0051, 0.0, false),
            (0.0, SLOPE_SNAP_GRADIENT, true),
            (0.0, 0.021, false),
            (0.0, 0.176, false),
        ] {
            assert_eq!(d.seated(error, slope), seated, "{error} m at {slope}");
        }
        assert_eq!(d.seat_threshold, Some(-5.0));
        // A zero band seats only a foot at or below the believed ground.
        let tight = TouchdownConfig {
            seat_threshold: Some(3.0),
            seat_band: 0.0,
            ..d
        };
        assert_eq!(tight.validate(), Ok(()));
        assert!(tight.seated(0.0, 0.0) && !tight.seated(1e-6, 0.0));
    }
}

/// (De)serialises an optional setting as its value or `false` (off): TOML has no null, so a
/// setting that is on by default (`ground_threshold`, `slope_snap`) is switched off in a
/// scenario file by `= false`; JSON `null` (Python `None`) is off too.
#[cfg(feature = "serde")]
mod off_or_value {
    use core::fmt;
    use serde::Serializer;
    use serde::de::{self, Deserializer, Visitor};

    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(x) => s.serialize_f64(*x),
            None => s.serialize_bool(false),
        }
    }

    struct OffOrValue;

    impl<'de> Visitor<'de> for OffOrValue {
        type Value = Option<f64>;

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a number, or false to switch it off")
        }

        fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
            Ok(Some(v))
        }

        fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
            Ok(Some(v as f64))
        }

        fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
            Ok(Some(v as f64))
        }

        fn visit_bool<E: de::Error>(self, v: bool) -> Result<Self::Value, E> {
            if v {
                Err(E::invalid_value(de::Unexpected::Bool(true), &self))
            } else {
                Ok(None)
            }
        }

        fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
            Ok(None)
        }

        fn visit_none<E: de::Error>(self) -> Result<Self::Value, E> {
            Ok(None)
        }

        fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
            d.deserialize_any(OffOrValue)
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        d.deserialize_any(OffOrValue)
    }
}
