"""Reads the per-run CSV logs of idlearn (`log_csv: true`) for the plotting scripts."""
import csv


def read_csv(path):
    """The columns of an idlearn run log: {column name: [values]}; exits naming `path` if it has no rows."""
    with open(path, newline="") as stream:
        rows = list(csv.DictReader(stream))
    if not rows:
        raise SystemExit(f"{path} has no rows")
    return {key: [float(row[key]) for row in rows] for key in rows[0]}
