"""``python -m hexapod.rerun LOG.mcap [-o OUT.rrd] [--view]``: a run's log as a Rerun recording.

Prints one JSON line (the recording, its ticks, duration and entities); errors print
``{"error": {"kind": ..., "message": ...}}`` and exit 1, as the ``hexapod`` CLI does.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys

from . import convert


def main(argv: list[str] | None = None) -> int:
    """Runs the command line; returns the exit status."""
    parser = argparse.ArgumentParser(
        prog="python -m hexapod.rerun",
        description="Convert a hexapod run's MCAP log into a Rerun recording (.rrd).",
    )
    parser.add_argument("log", help="the run's MCAP log, e.g. out/flat_walk/flat_walk.mcap")
    parser.add_argument("-o", "--out", help="the recording to write (default: LOG with .rrd)")
    parser.add_argument("--view", action="store_true", help="open the recording in the Rerun viewer")
    args = parser.parse_args(argv)
    try:
        summary = convert(args.log, args.out)
    except (OSError, ValueError) as e:
        print(json.dumps({"error": {"kind": "log", "message": str(e)}}))
        print(f"hexapod.rerun: {e}", file=sys.stderr)
        return 1
    print(
        json.dumps(
            {
                "rrd": str(summary.rrd),
                "ticks": summary.ticks,
                "duration": summary.duration,
                "entities": len(summary.entities),
            }
        )
    )
    if args.view:
        viewer = shutil.which("rerun")
        if viewer is None:
            print("hexapod.rerun: the `rerun` viewer is not on PATH (pip install 'hexapod[rerun]')", file=sys.stderr)
            return 1
        return subprocess.call([viewer, str(summary.rrd)])
    return 0


if __name__ == "__main__":
    sys.exit(main())
