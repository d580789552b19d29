"""Print the PhantomX neutral stance: every foot (body frame, mm) and its joints (degrees).

    python examples/neutral_stance.py [--body-height M] [--foot-radius M]

The API is SI (metres, radians); this script converts for reading only.
"""

from __future__ import annotations

import argparse

import numpy as np

import hexapod


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--body-height", type=float, help="coxa plane above the ground (m)")
    parser.add_argument("--foot-radius", type=float, help="coxa axis to foot (m)")
    args = parser.parse_args(argv)

    robot = hexapod.Robot().with_stance(foot_radius=args.foot_radius, body_height=args.body_height)
    feet, joints = robot.neutral_feet(), robot.neutral_joints()
    print(f"{robot!r}")
    print(f"{'leg':<4}{'x mm':>9}{'y mm':>9}{'z mm':>9}{'coxa °':>10}{'femur °':>10}{'tibia °':>10}")
    for leg, p, q in zip(hexapod.LEGS, feet * 1e3, np.degrees(joints)):
        print(f"{leg:<4}{p[0]:9.2f}{p[1]:9.2f}{p[2]:9.2f}{q[0]:10.2f}{q[1]:10.2f}{q[2]:10.2f}")
    error = np.abs(robot.fk(joints) - feet).max()
    print(f"fk(neutral_joints) - neutral_feet: {error:.1e} m")


if __name__ == "__main__":
    main()
