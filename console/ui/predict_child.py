"""Child process for the prediction: reads (sys.path, (profile, blocks, start, dialect)), writes a Prediction."""

from __future__ import annotations

import sys


def main() -> int:
    from console.ui.verify_child import read_frame, write_frame
    sys.path[:] = read_frame(sys.stdin.buffer)
    profile, blocks, start, dialect = read_frame(sys.stdin.buffer)
    from console.ui.prediction import predict
    write_frame(sys.stdout.buffer, predict(profile, blocks, start, dialect))
    return 0


if __name__ == "__main__":
    sys.exit(main())
