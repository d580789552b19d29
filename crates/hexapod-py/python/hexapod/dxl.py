"""hexapod.dxl: the Dynamixel Protocol 1.0 bus (AX-12A servos) for scripting hardware.

``Bus(port, baud=1_000_000, timeout=0.01, retries=2)`` opens a serial port (a USB2AX,
U2D2 or FTDI adapter); ``Emulator(ids)`` runs emulated AX-12A servos on a pseudo-terminal
to try scripts without hardware. Register helpers convert to SI units (servo angle in rad
with 0 at tick 512, rad/s, N·m, V); raw access is ``read``/``write``/``read_register``.

Failures raise ``hexapod.ServoError`` subclasses naming the servo: ``ServoTimeoutError``
(also a ``TimeoutError``: no reply), ``ServoChecksumError``, ``ServoStatusError`` (the servo
refused: ``refusals``, ``alarms``). Bad arguments raise ``ValueError``.

Example::

    >>> from hexapod import dxl
    >>> with dxl.Emulator(ids=[1, 2]) as emu, dxl.Bus(emu.port) as bus:
    ...     bus.scan(range(1, 4))
    {1: 12, 2: 12}
"""

from __future__ import annotations

from ._hexapod import Bus, Emulator, ServoChecksumError, ServoError, ServoStatusError, ServoTimeoutError

__all__ = [
    "Bus",
    "Emulator",
    "ServoChecksumError",
    "ServoError",
    "ServoStatusError",
    "ServoTimeoutError",
]
