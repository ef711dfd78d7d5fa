"""wingrock.files, the one reader and writer of the pipeline's tables: a table without rows reads back as empty
columns, quietly (a figure notebook reading one must not record a warning naming the machine's paths)."""

import warnings

import numpy as np

from wingrock.files import read_table, write_table


def test_a_table_without_rows_reads_back_as_empty_columns_without_a_warning(tmp_path):
    path = tmp_path / "empty.csv"
    write_table(path, {"alpha0_deg": [], "beta_amp": []})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        table = read_table(path)
    assert list(table) == ["alpha0_deg", "beta_amp"] and all(len(v) == 0 for v in table.values())


def test_a_table_reads_back_what_was_written(tmp_path):
    path = tmp_path / "t.csv"
    write_table(path, {"x": [1.0, 2.5], "y": [np.nan, -3.0]}, exact=True)
    table = read_table(path)
    np.testing.assert_array_equal(table["x"], [1.0, 2.5])
    assert np.isnan(table["y"][0]) and table["y"][1] == -3.0
