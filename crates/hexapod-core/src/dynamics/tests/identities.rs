//! Energy identities of the recursion (56)-(57), independent of the Lagrangian reference.

use super::*;
use crate::dynamics::STANDARD_GRAVITY;
use crate::dynamics::reference::{self, Coordinates, MassMatrix, coordinates};

fn set_coordinates(state: &mut State, x: &Coordinates, xd: &Coordinates, xdd: &Coordinates) {
    for (m, v) in [
        (&mut state.joints.q, x),
        (&mut state.joints.qd, xd),
        (&mut state.joints.qdd, xdd),
    ] {
        *m = v.fixed_rows::<18>(0).into_owned();
    }
    for (m, v) in [
        (&mut state.body.q, x),
        (&mut state.body.qd, xd),
        (&mut state.body.qdd, xdd),
    ] {
        *m = v.fixed_rows::<6>(18).into_owned();
    }
}

/// [τ_a; τ_b] of the recursion.
fn inverse_dynamics(
    dm: &DynamicsModel,
    x: &Coordinates,
    xd: &Coordinates,
    xdd: &Coordinates,
) -> Coordinates {
    let mut state = State::default();
    set_coordinates(&mut state, x, xd, xdd);
    let mut d = DynamicsData::new(dm);
    d.update(dm, &state).expect("finite");
    Coordinates::from_fn(|i, _| {
        if i < 18 {
            d.tau_a()[i]
        } else {
            d.tau_b()[i - 18]
        }
    })
}

/// M(X) from the recursion alone: column k is the inverse dynamics of Ẍ = e_k at rest
/// without gravity.
fn rnea_mass_matrix(model: &HexapodModel, x: &Coordinates) -> MassMatrix {
    let dm = DynamicsModel::new(model).with_gravity(0.0);
    let zero = Coordinates::zeros();
    let mut m = MassMatrix::zeros();
    for k in 0..24 {
        let e = Coordinates::from_fn(|i, _| f64::from(u8::from(i == k)));
        m.set_column(k, &inverse_dynamics(&dm, x, &zero, &e));
    }
    m
}

/// Energy-rate identities along X(t) = X + Ẋ t + Ẍ t²/2:
/// dT/dt = Ẋᵀ (Q − ∂U/∂X) without gravity (so Ẋᵀ(Ṁ − 2C)Ẋ = 0), and
/// d(T + U)/dt = Ẋᵀ Q with gravity, Q the recursion's [τ_a; τ_b] and U of (55).
#[test]
fn power_equals_rate_of_energy() {
    let model = robot();
    let mut rng = Rng::new(57);
    let h = 1e-5;
    for case in 0..4 {
        let s = random_state(&model, &mut rng);
        let (x, xd, xdd) = coordinates(&s);
        let at = |t: f64| (x + xd * t + xdd * (0.5 * t * t), xd + xdd * t);
        let kinetic = |t: f64| {
            let (xt, xdt) = at(t);
            0.5 * (xdt.transpose() * rnea_mass_matrix(&model, &xt) * xdt)[(0, 0)]
        };
        let potential = |t: f64| reference::potential_energy(&model, STANDARD_GRAVITY, &at(t).0);
        let t_dot = (kinetic(h) - kinetic(-h)) / (2.0 * h);
        let u_dot = (potential(h) - potential(-h)) / (2.0 * h);

        let free = DynamicsModel::new(&model).with_gravity(0.0);
        let power = xd.dot(&inverse_dynamics(&free, &x, &xd, &xdd));
        assert!(
            (t_dot - power).abs() < 1e-7 * (1.0 + power.abs()),
            "case {case}: dT/dt {t_dot} vs power {power}"
        );
        let heavy = DynamicsModel::new(&model);
        let power = xd.dot(&inverse_dynamics(&heavy, &x, &xd, &xdd));
        assert!(
            (t_dot + u_dot - power).abs() < 1e-7 * (1.0 + power.abs()),
            "case {case}: d(T+U)/dt {} vs power {power}",
            t_dot + u_dot
        );
        // At zero acceleration only the Coriolis/centrifugal terms do work: Ẋᵀ C Ẋ = ½ Ẋᵀ Ṁ Ẋ.
        let (xp, xm) = (x + xd * h, x - xd * h);
        let m_dot = (rnea_mass_matrix(&model, &xp) - rnea_mass_matrix(&model, &xm)) / (2.0 * h);
        let c_xd = inverse_dynamics(&free, &x, &xd, &Coordinates::zeros());
        let half = 0.5 * (xd.transpose() * m_dot * xd)[(0, 0)];
        assert!(
            (xd.dot(&c_xd) - half).abs() < 1e-7 * (1.0 + half.abs()),
            "case {case}: Ẋᵀ C Ẋ {} vs ½ Ẋᵀ Ṁ Ẋ {half}",
            xd.dot(&c_xd)
        );
        assert!(
            half.abs() > 1e-4,
            "case {case}: Coriolis power too small to test"
        );
    }
}
