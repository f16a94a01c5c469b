"""The seed's chapter 4 measurements (Tables 4.1-4.8), in 1e-4 in, to print beside ours."""

SPEEDS_IPM = (6, 12, 18, 24)
ANGLES_DEG = (0, 30, 45, 60, 90)
RADII_IN = (0.25, 0.5, 1.0, 2.0)
PLANES = ("XY", "XZ", "YZ")

# Table 4.1: speed -> (theory, actual)
FOLLOWING_ERROR = {6: (27, 27), 12: (54, 54), 18: (81, 81), 24: (108, 108)}
# Table 4.2: speed -> final position overshoot
OVERSHOOT = {6: 0, 12: 0, 18: 1, 24: 1}


def _rows(text: str, keys) -> dict:
    """'lo hi lo hi ...' per speed row -> {speed: {key: (lo, hi)}}."""
    out = {}
    for speed, line in zip(SPEEDS_IPM, text.strip().splitlines()):
        nums = [int(v) for v in line.split()]
        out[speed] = {k: (nums[2 * n], nums[2 * n + 1]) for n, k in enumerate(keys)}
    return out


# Tables 4.3-4.5: linear contour-error ranges, plane -> speed -> angle -> (min, max)
LINEAR = {
    "XY": _rows("""
        0 1  -1 1  -1 1  -1 0  -1 0
        0 1  -1 1  -1 1  -1 0  -1 0
        0 1  -1 1  -1 1  -1 0  -1 0
        0 1  -1 1  -1 1  -1 0  -1 0""", ANGLES_DEG),
    "XZ": _rows("""
        0 1  -1 1  -1 1   0 1  -1 0
        0 1  -1 1  -1 1  -1 1  -1 0
        0 1  -1 2  -1 1  -1 1  -1 0
        0 1  -1 2  -1 2  -1 1  -1 0""", ANGLES_DEG),
    "YZ": _rows("""
        0 1   0 1  -1 1  -1 1  -1 0
        0 1  -1 2  -1 2  -1 1  -1 0
        0 1  -1 2  -1 2  -1 2  -1 0
        0 1  -1 2  -1 2  -1 2  -1 0""", ANGLES_DEG),
}

# Tables 4.6-4.8: circular contour-error ranges, plane -> speed -> radius -> (min, max)
CIRCULAR = {
    "XY": _rows("""
        -1 1  -1 1  -1 1  -1 1
        -1 1  -1 1  -1 1  -1 1
        -1 1  -1 1  -1 1  -1 1
        -1 1  -1 1  -1 1  -1 1""", RADII_IN),
    "XZ": _rows("""
        -1 1  -1 1  -1 1  -1 1
        -1 1  -1 1  -1 1  -1 1
        -1 2  -1 2  -1 1  -1 1
        -1 2  -1 2  -1 1  -1 1""", RADII_IN),
    "YZ": _rows("""
        -2 1  -2 1  -2 1  -2 1
        -2 2  -2 2  -2 2  -2 2
        -2 2  -2 2  -2 2  -2 2
        -2 2  -2 2  -2 2  -2 2""", RADII_IN),
}
