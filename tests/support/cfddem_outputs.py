"""Readers of cfddem's output files for the Python tests (formats: docs/outputs.md)."""
import json
import os

import numpy as np


def read_csv(path):
    """A cfddem CSV (probes.csv, particles.csv, parcels_NNNN.csv, ...) as {column: array}."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, k] for k, name in enumerate(header)}


def read_summary(directory):
    with open(os.path.join(directory, "summary.json")) as f:
        return json.load(f)
