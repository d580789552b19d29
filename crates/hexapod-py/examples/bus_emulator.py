"""Script a Dynamixel bus: scan, read and move AX-12A servos, here on the built-in emulator.

    python examples/bus_emulator.py [--port /dev/ttyUSB0] [--ids 1 2 3]

Without --port it starts `hexapod.dxl.Emulator` with the given IDs on a pseudo-terminal and
talks to it exactly as it would to a USB2AX or U2D2 adapter. It scans the IDs, reads each
servo's position, voltage and temperature, then moves the first servo to +0.2 rad at
1 rad/s with one SYNC_WRITE, waits for it to arrive, and turns its torque off again.
"""

from __future__ import annotations

import argparse
import contextlib
import time

from hexapod import dxl

#: Radians per position tick of the AX-12A (300° over 1024 ticks).
RAD_PER_TICK = 300.0 / 1024.0 * 3.141592653589793 / 180.0


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", help="a serial port (default: an emulator)")
    parser.add_argument("--ids", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--goal", type=float, default=0.2, help="goal of the first servo (rad)")
    parser.add_argument(
        "--timeout",
        type=float,
        help="reply margin (s); default 0.02 on a port, 1.0 on the emulator, whose thread a busy machine may delay",
    )
    args = parser.parse_args(argv)

    with contextlib.ExitStack() as stack:
        port = args.port
        if port is None:
            port = stack.enter_context(dxl.Emulator(ids=args.ids)).port
        # A reply that comes is taken at once: a wide margin costs only the absent IDs' probes.
        timeout = args.timeout if args.timeout is not None else (0.02 if args.port else 1.0)
        bus = stack.enter_context(dxl.Bus(port, timeout=timeout, retries=1))
        found = bus.scan(args.ids)
        print(f"found: {sorted(found)} (model numbers {sorted(set(found.values()))})")
        for sid in sorted(found):
            print(
                f"servo {sid}: position {bus.present_position(sid):+.4f} rad, "
                f"{bus.present_voltage(sid):.1f} V, {bus.present_temperature(sid)} °C"
            )
        if not found:
            return
        first = min(found)
        bus.set_moving_speed(first, 1.0)
        goal_ticks = round(512 + args.goal / RAD_PER_TICK)
        bus.sync_write(30, {first: goal_ticks.to_bytes(2, "little")})
        bus.set_torque_enable(first, True)
        start = time.monotonic()
        while abs(bus.present_position(first) - args.goal) > 2 * RAD_PER_TICK:
            if time.monotonic() - start > 30.0:
                raise SystemExit(f"servo {first} did not reach {args.goal} rad")
            time.sleep(0.01)
        position, speed, load = bus.feedback(first)
        print(f"servo {first}: reached {position:+.4f} rad (goal {args.goal:+.4f}) in {time.monotonic() - start:.2f} s")
        bus.set_torque_enable(first, False)
        print(f"bus: {bus.stats()['packets']} packets")


if __name__ == "__main__":
    main()
