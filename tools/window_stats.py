"""Window averages with standard errors for tools/bench/time_vs_error.py, computed as
`millsim report` computes them (framework/app/src/report/report.cpp; docs/report.md).

Standard errors are batch means: the window's samples are cut into `batches` consecutive
batches and the standard error is the standard deviation of the batch means over
sqrt(batches), which allows for the correlation of neighbouring samples."""
import csv
import math

BATCHES = 10


def window_rows(path, start, end):
    """The rows of a recorder's CSV whose record interval (previous record, this record] has its
    middle in [start, end] - as `millsim report` selects them (framework/app/src/report/report.cpp); the
    first record closes no interval and belongs to no window."""
    rows, previous = [], None
    for r in csv.DictReader(open(path)):
        t = float(r["time_s"])
        if previous is not None and start - 1e-12 <= 0.5 * (previous + t) <= end + 1e-12:
            rows.append(r)
        previous = t
    return rows


def mean_and_error(values, batches=BATCHES):
    """(mean, standard error) by batch means; NaN for fewer samples than batches."""
    size = len(values) // batches
    if size == 0:
        return float("nan"), float("nan")
    means = [sum(values[b * size:(b + 1) * size]) / size for b in range(batches)]
    mean = sum(means) / batches
    return mean, math.sqrt(sum((m - mean) ** 2 for m in means) / (batches - 1)) / math.sqrt(batches)
