#!/usr/bin/python3
"""Axial spectra of one wear measure from several runs' `millsim wear` outputs, on one plot, with
the ratio of their amplitudes at each wavelength printed (docs/wear.md#axial-lanes-the-2d-slices).

Usage: /usr/bin/python3 tools/wear/compare_spectra.py OUT.png MODEL RUN_DIR [RUN_DIR ...]
Needs Debian's python3-matplotlib (tools/install-deps.sh).
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def spectrum(run, model):
    with open(Path(run) / "wear" / "axial_spectrum.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["model"] == model]
    return [float(r["wavelength_mm"]) for r in rows], [float(r["amplitude"]) for r in rows]


def main():
    out, model, runs = Path(sys.argv[1]), sys.argv[2], sys.argv[3:]
    fig, ax = plt.subplots(figsize=(7, 4))
    spectra = {run: spectrum(run, model) for run in runs}
    for run, (wavelength, amplitude) in spectra.items():
        ax.plot(wavelength, amplitude, "o-", ms=4, label=Path(run).name)
    ax.axvspan(50, 85, color="0.9", label="50-85 mm")
    ax.set(xscale="log", xlabel="axial wavelength (mm)", ylabel=f"{model} rate amplitude (W/m$^2$)",
           title=f"axial spectrum of the master plate's {model} rate")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    first, *others = runs
    for run in others:
        for w, a, b in zip(spectra[first][0], spectra[first][1], spectra[run][1]):
            print(f"{w:7.1f} mm  {Path(first).name} {a:9.3f}  {Path(run).name} {b:9.3f}  ratio {a / b if b else float('inf'):7.1f}")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
