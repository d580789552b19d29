"""Cross-check of `hexapod dynamics torques` against Pinocchio (pip package `pin`).

Not part of CI (Pinocchio is a large optional dependency). Usage:

    python3 -m venv /tmp/pinenv && /tmp/pinenv/bin/pip install pin==4.1.0
    cargo build -p hexapod
    /tmp/pinenv/bin/python crates/hexapod-core/src/dynamics/tests/pinocchio_crosscheck.py \
        target/debug/hexapod robots/phantomx_mk2.urdf

Random states in hexapod's conventions (X_b = [x, y, z, rot_x, rot_y, rot_z], R = Rz Ry Rx,
plain Euler-angle rates) are mapped to Pinocchio's free flyer (v = [R^T p_dot; E_b eta_dot],
a = dv/dt), rnea gives the body wrench W and the joint torques, tau_b = Psi^T W; the
constrained torques use Pinocchio's own foot Jacobians (LOCAL_WORLD_ALIGNED) and the
minimum-norm contact forces of eq (53). Prints the largest differences.
"""

import json
import subprocess
import sys

import numpy as np
import pinocchio as pin

LEGS = ["lf", "lm", "lr", "rf", "rm", "rr"]
JOINTS = ["coxa", "femur", "tibia"]


def euler(eta):
    a, b, c = eta
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rz = np.array([[np.cos(c), -np.sin(c), 0], [np.sin(c), np.cos(c), 0], [0, 0, 1]])
    r = rz @ ry @ rx
    e_b = np.array(
        [
            [1, 0, -np.sin(b)],
            [0, np.cos(a), np.sin(a) * np.cos(b)],
            [0, -np.sin(a), np.cos(a) * np.cos(b)],
        ]
    )
    return r, e_b


def pinocchio_torques(model, data, s):
    bq, bqd, bqdd = (np.array(s["body"][k]) for k in ("q", "qd", "qdd"))
    jq, jqd, jqdd = (np.array(s["joints"][k]) for k in ("q", "qd", "qdd"))
    r, e_b = euler(bq[3:])
    h = 1e-6  # E_b_dot eta_dot by central differences (independent of the Rust formula)
    e_dot = (euler(bq[3:] + h * bqd[3:])[1] - euler(bq[3:] - h * bqd[3:])[1]) / (2 * h)
    v_lin = r.T @ bqd[:3]
    w = e_b @ bqd[3:]
    a_lin = r.T @ bqdd[:3] - np.cross(w, v_lin)
    a_ang = e_b @ bqdd[3:] + e_dot @ bqd[3:]
    q = np.zeros(model.nq)
    v = np.zeros(model.nv)
    a = np.zeros(model.nv)
    q[:3] = bq[:3]
    q[3:7] = pin.Quaternion(r).coeffs()
    v[:6] = np.concatenate([v_lin, w])
    a[:6] = np.concatenate([a_lin, a_ang])
    idx = []  # (q index, v index) of our 18 joints, leg-major
    for leg in LEGS:
        for j in JOINTS:
            jm = model.joints[model.getJointId(f"{leg}_{j}_joint")]
            idx.append((jm.idx_q, jm.idx_v))
    for k, (iq, iv) in enumerate(idx):
        q[iq], v[iv], a[iv] = jq[k], jqd[k], jqdd[k]
    tau_full = pin.rnea(model, data, q, v, a)
    wrench = tau_full[:6]
    tau_a = np.array([tau_full[iv] for _, iv in idx])
    tau_b = np.concatenate([r @ wrench[:3], e_b.T @ wrench[3:]])
    # (53) from Pinocchio's contact Jacobians.
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    stance = [k for k, s_ in enumerate(s["stance"]) if s_]
    tau = tau_a.copy()
    if stance:
        rows = []
        for k in stance:
            fid = model.getFrameId(f"{LEGS[k]}_foot")
            j = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
            rows.append(j)
        jc = np.vstack(rows)
        lam = np.linalg.pinv(jc[:, :6].T) @ wrench  # minimum-norm contact forces
        jj = np.array([[row[iv] for _, iv in idx] for row in jc])
        tau = tau_a - jj.T @ lam
    return tau, tau_a, tau_b


def main():
    exe, urdf = sys.argv[1], sys.argv[2]
    model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
    data = model.createData()
    rng = np.random.default_rng(5)
    states = []
    neutral = [0.0, -0.468082742560174, 1.818303094099667] * 6
    stances = [[1, 0, 1, 0, 1, 0], [0, 1, 0, 1, 0, 1], [1] * 6, [1, 1, 0, 1, 1, 0], [0] * 6]
    for n in range(200):
        body_q = rng.uniform(-0.5, 0.5, 6)
        body_q[:3] *= 2
        body_q[5] *= 6
        states.append(
            {
                "body": {
                    "q": body_q.tolist(),
                    "qd": rng.uniform(-1, 1, 6).tolist(),
                    "qdd": rng.uniform(-4, 4, 6).tolist(),
                },
                "joints": {
                    "q": (np.array(neutral) + rng.uniform(-0.6, 0.6, 18)).tolist(),
                    "qd": rng.uniform(-2, 2, 18).tolist(),
                    "qdd": rng.uniform(-8, 8, 18).tolist(),
                },
                "stance": [bool(x) for x in stances[n % len(stances)]],
            }
        )
    lines = "\n".join(json.dumps(s) for s in states)
    out = subprocess.run(
        [exe, "dynamics", "torques", "--batch", "--urdf", urdf],
        input=lines, capture_output=True, text=True, check=True,
    ).stdout.splitlines()
    worst = {"tau": 0.0, "tau_a": 0.0, "tau_b": 0.0}
    scale = {"tau": 0.0, "tau_a": 0.0, "tau_b": 0.0}
    for s, line in zip(states, out):
        ours = json.loads(line)
        ref = dict(zip(("tau", "tau_a", "tau_b"), pinocchio_torques(model, data, s)))
        for k in worst:
            worst[k] = max(worst[k], float(np.max(np.abs(np.array(ours[k]) - ref[k]))))
            scale[k] = max(scale[k], float(np.max(np.abs(ref[k]))))
    print(f"{len(states)} random states against Pinocchio {pin.__version__}:")
    for k in worst:
        print(f"  max |{k} - pinocchio| = {worst[k]:.3e}  (max |{k}| = {scale[k]:.3e})")
    ok = all(worst[k] <= 1e-9 * (1 + scale[k]) for k in worst)
    print("agree" if ok else "DISAGREE")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
