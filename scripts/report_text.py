"""What the report scripts of scripts/ share: the Wilson score interval the toolkit uses for
rates (calibration/statistics.h) and writing a Markdown text to --out or stdout."""
import math
import sys

Z95 = 1.959963984540054  # two-sided 95 %


def wilson(k, n, z=Z95):
    """Wilson score interval (lower, upper) of k successes in n trials; NaNs for n = 0."""
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def write_text(text, out):
    """Writes text to the file out, or to stdout when out is empty."""
    if out:
        with open(out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
