//! The recursion (56)-(57) against the literal Lagrangian of (54)-(57) in `reference`.

use super::*;
use crate::dynamics::STANDARD_GRAVITY;
use crate::dynamics::reference::{self, coordinates};

/// [τ_a; τ_b] of the recursion, in the order of X (52).
fn rnea_forces(model: &HexapodModel, state: &State) -> reference::Coordinates {
    let d = evaluate(model, state);
    reference::Coordinates::from_fn(|i, _| {
        if i < 18 {
            d.tau_a()[i]
        } else {
            d.tau_b()[i - 18]
        }
    })
}

/// (56)-(57): RNEA equals M Ẍ + Christoffel terms + ∂U/∂X on random states, to the accuracy
/// of the finite differences of M.
#[test]
fn rnea_matches_the_lagrangian_on_random_states() {
    let model = robot();
    let mut rng = Rng::new(56);
    for case in 0..4 {
        let state = random_state(&model, &mut rng);
        let (x, xd, xdd) = coordinates(&state);
        let lagrange = reference::generalized_forces(&model, STANDARD_GRAVITY, &x, &xd, &xdd);
        let rnea = rnea_forces(&model, &state);
        let err = max_abs(&(rnea - lagrange));
        assert!(
            err < 1e-8 * (1.0 + max_abs(&lagrange)),
            "case {case}: |RNEA - Lagrange| = {err:e}\nRNEA {rnea}\nLagrange {lagrange}"
        );
        // The velocity terms matter: the comparison must not be dominated by gravity.
        let static_part = reference::generalized_forces(
            &model,
            STANDARD_GRAVITY,
            &x,
            &reference::Coordinates::zeros(),
            &reference::Coordinates::zeros(),
        );
        assert!(max_abs(&(lagrange - static_part)) > 1e-2);
    }
}

/// The mass matrix (54): the recursion's columns M e_k (no gravity, no velocity) equal the
/// Jacobian sum, and M is symmetric positive definite.
#[test]
fn mass_matrix_by_jacobians_equals_rnea_columns_and_is_spd() {
    let model = robot();
    let dm = DynamicsModel::new(&model).with_gravity(0.0);
    let mut data = DynamicsData::new(&dm);
    let mut rng = Rng::new(54);
    for _ in 0..3 {
        let mut state = random_state(&model, &mut rng);
        let (x, _, _) = coordinates(&state);
        let m = reference::mass_matrix(&model, &x);
        assert!((m - m.transpose()).amax() < 1e-15 * m.amax().max(1.0));
        let eig = m.symmetric_eigen().eigenvalues;
        assert!(eig.min() > 1e-7, "M not positive definite: {}", eig.min());
        state.body.qd = Vector6::zeros();
        state.joints.qd = SVector::zeros();
        for k in 0..24 {
            state.body.qdd = Vector6::from_fn(|i, _| f64::from(u8::from(i + 18 == k)));
            state.joints.qdd = SVector::from_fn(|i, _| f64::from(u8::from(i == k)));
            data.update(&dm, &state).expect("finite");
            for i in 0..24 {
                let rnea = if i < 18 {
                    data.tau_a()[i]
                } else {
                    data.tau_b()[i - 18]
                };
                assert!(
                    (rnea - m[(i, k)]).abs() < 1e-12,
                    "M[{i},{k}]: RNEA {rnea} vs Jacobians {}",
                    m[(i, k)]
                );
            }
        }
        // Total mass on the translational block.
        for k in 18..21 {
            assert!((m[(k, k)] - model.total_mass()).abs() < 1e-12);
        }
    }
}

/// (55): at rest the recursion gives exactly the gradient of the potential energy.
#[test]
fn gravity_terms_are_the_gradient_of_the_potential() {
    let model = robot();
    let mut rng = Rng::new(55);
    for _ in 0..4 {
        let s = random_state(&model, &mut rng);
        let state = State {
            body: Motion::at_rest(s.body.q),
            joints: Motion::at_rest(s.joints.q),
        };
        let (x, _, _) = coordinates(&state);
        let grad = reference::gravity_forces(&model, STANDARD_GRAVITY, &x);
        let rnea = rnea_forces(&model, &state);
        assert!(max_abs(&(rnea - grad)) < 1e-9, "{rnea} vs {grad}");
        // ∂U/∂z is the total weight, ∂U/∂x = ∂U/∂y = 0.
        assert!((rnea[20] - model.total_mass() * STANDARD_GRAVITY).abs() < 1e-12);
        assert!(rnea[18].abs() < 1e-12 && rnea[19].abs() < 1e-12);
    }
}
