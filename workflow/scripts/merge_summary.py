"""Rule merge_summary: merge the summary parts of every step for one reading."""

from wingrock.files import read_json, write_json
from wingrock.pipeline import run_step


def merge(into: dict, part: dict) -> dict:
    """Deep merge: nested dicts are merged key by key, anything else is set."""
    for key, value in part.items():
        if isinstance(value, dict) and isinstance(into.get(key), dict):
            merge(into[key], value)
        else:
            into[key] = value
    return into


def main(sm):
    summary = {"reading": sm.wildcards.reading}
    for path in sm.input.parts:
        merge(summary, read_json(path))
    write_json(summary, sm.output[0])


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
