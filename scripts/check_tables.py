#!/usr/bin/env python3
"""Check that every results folder under REPORTS_DIR reads the same in other tools.

For each `*/results.parquet`: pyarrow, pandas and DuckDB see the same columns, in the CSV's
order, with the same kind of type (integer, float, bool, string), and the CSV read by pandas
and by DuckDB agrees with it; float values agree with the CSV's. For each `*/summary.csv`: the
count columns are integers. Columns with no value at all are listed, not counted: a CSV cannot
carry their type.

Needs pyarrow, pandas and duckdb (`pip install pyarrow pandas duckdb`); the project does not.
Exit code 1 when a problem is found.
"""
import glob
import os
import sys

import duckdb
import pandas as pd
import pyarrow.parquet as pq

INTEGER = ("int", "uint", "Int", "UInt")


def kind_arrow(t):
    s = str(t)
    if s.startswith(INTEGER):
        return "int"
    if s in ("double", "float"):
        return "float"
    if s == "bool":
        return "bool"
    return "str" if "string" in s else s


def kind_pandas(dtype):
    s = str(dtype)
    if s.startswith(INTEGER):
        return "int"
    if s.startswith(("float", "Float")):
        return "float"
    if s in ("bool", "boolean"):
        return "bool"
    return "str" if s in ("object", "str", "string") else s


def kind_duckdb(t):
    s = str(t).upper()
    if s.endswith("INT") or s.endswith("INTEGER"):
        return "int"
    if s in ("DOUBLE", "FLOAT"):
        return "float"
    if s == "BOOLEAN":
        return "bool"
    return "str" if s == "VARCHAR" else s


def describe(con, relation):
    return {row[0]: row[1] for row in con.execute(f"DESCRIBE SELECT * FROM {relation}").fetchall()}


def main(root):
    problems = 0
    con = duckdb.connect()
    for parquet in sorted(glob.glob(os.path.join(root, "*/results.parquet"))):
        folder = os.path.dirname(parquet)
        csv_path = os.path.join(folder, "results.csv")
        table = pq.read_table(parquet)
        frame = pd.read_parquet(parquet)
        csv = pd.read_csv(csv_path)
        duck_parquet = describe(con, f"read_parquet('{parquet}')")
        duck_csv = describe(con, f"read_csv_auto('{csv_path}')")
        if list(table.schema.names) != list(csv.columns) or len(frame) != len(csv):
            print(f"{folder}: Parquet and CSV differ in columns or rows")
            problems += 1
            continue
        for field in table.schema:
            c = field.name
            arrow = kind_arrow(field.type)
            kinds = {
                "pandas (Parquet)": kind_pandas(frame[c].dtype),
                "DuckDB (Parquet)": kind_duckdb(duck_parquet[c]),
                "pandas (CSV)": kind_pandas(csv[c].dtype),
                "DuckDB (CSV)": kind_duckdb(duck_csv[c]),
            }
            if any(k != arrow for k in kinds.values()):
                if csv[c].isna().all():
                    print(f"{folder}: {c} has no value; its type ({field.type}) is in Parquet only")
                else:
                    print(f"{folder}: {c} is {field.type} in pyarrow but {kinds}")
                    problems += 1
            if arrow == "float":
                a, b = frame[c], csv[c]
                same = ((a - b).abs() <= 1e-9 * (1 + a.abs())) | (a.isna() & b.isna())
                if not same.all():
                    print(f"{folder}: {c} values differ between Parquet and CSV")
                    problems += 1
        print(f"{folder}: {table.num_rows} rows, {table.num_columns} columns checked")
    for summary in sorted(glob.glob(os.path.join(root, "*/summary.csv"))):
        frame = pd.read_csv(summary)
        for c in ("cell", "uavs", "locations", "resource_types", "n", "incomplete"):
            if c in frame.columns and kind_pandas(frame[c].dtype) != "int":
                print(f"{summary}: {c} is {frame[c].dtype}, not an integer")
                problems += 1
    import pyarrow
    print(f"pyarrow {pyarrow.__version__}, pandas {pd.__version__}, duckdb {duckdb.__version__}: {problems} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: check_tables.py REPORTS_DIR")
    sys.exit(main(sys.argv[1]))
