"""Window averages with standard errors, shared by tools/bench/time_vs_error.py and
tools/lab-mill/averages.py.

Standard errors are batch means: the window's samples are cut into `batches` consecutive
batches and the standard error is the standard deviation of the batch means over
sqrt(batches), which allows for the correlation of neighbouring samples."""
import csv
import math

BATCHES = 10


def window_rows(path, start, end):
    """The rows of a recorder's CSV with start < time_s <= end."""
    return [r for r in csv.DictReader(open(path)) if start < float(r["time_s"]) <= end + 1e-9]


def mean_and_error(values, batches=BATCHES):
    """(mean, standard error) by batch means; NaN for fewer samples than batches."""
    size = len(values) // batches
    if size == 0:
        return float("nan"), float("nan")
    means = [sum(values[b * size:(b + 1) * size]) / size for b in range(batches)]
    mean = sum(means) / batches
    return mean, math.sqrt(sum((m - mean) ** 2 for m in means) / (batches - 1)) / math.sqrt(batches)
