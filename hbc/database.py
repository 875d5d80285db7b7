"""The study's records in DuckDB: views `trials`, `frames`, `events` over the Parquet shards,
and `muscle_means` over the per-trial muscle tables (hbc/muscle_means.py) where given."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import duckdb

from .errors import HbcError
from .records import verify_parquet


def _source(files) -> str:
    if isinstance(files, (str, Path)):
        return "'" + str(files).replace("'", "''") + "'"
    items = [str(f).replace("'", "''") for f in files]
    if not items:
        raise HbcError("no Parquet files to read")
    return "[" + ", ".join(f"'{f}'" for f in items) + "]"


def create_views(con: duckdb.DuckDBPyConnection, trials, frames, muscles=None) -> duckdb.DuckDBPyConnection:
    sql = resources.files("hbc.sql").joinpath("views.sql").read_text()
    try:
        con.execute(sql.replace("{trials}", _source(trials)))
        for view, files in (("frames", frames), ("muscle_means", muscles)):
            if files:  # a script that reads no frames need not name them
                con.execute(f"CREATE OR REPLACE VIEW {view} AS SELECT * FROM "
                            f"read_parquet({_source(files)}, hive_partitioning = true, union_by_name = true)")
    except duckdb.Error as e:
        raise HbcError(f"cannot read the study's Parquet files: {str(e).splitlines()[0]}") from None
    return con


# DuckDB reads a damaged page without noticing: files given by name are checked first
REBUILD = "rm {path} && snakemake --cores 2"


def connect(trials, frames, muscles=None, database: str = ":memory:") -> duckdb.DuckDBPyConnection:
    """A connection with the views over these files (lists of paths, whose page checksums are
    verified first, once per version of each file: records.verify_parquet; or globs)."""
    for files in (trials, frames, muscles):
        if files and not isinstance(files, (str, Path)):
            verify_parquet(files, REBUILD, remember=True)
    return create_views(duckdb.connect(database), trials, frames, muscles)


def connect_results(results: str | Path = "results") -> duckdb.DuckDBPyConnection:
    """Views over every shard under a results folder (results/trials, results/frames)."""
    results = Path(results)
    for kind in ("trials", "frames"):
        if not any((results / kind).glob("**/*.parquet")):
            raise HbcError(f"no {kind} shards under {results / kind} (run the workflow first: snakemake --cores 2)")
    results = results.resolve()
    muscles = results / "muscles"
    con = connect(str(results / "trials" / "**" / "*.parquet"), str(results / "frames" / "**" / "*.parquet"),
                  str(muscles / "**" / "*.parquet") if any(muscles.glob("**/*.parquet")) else None)
    claims = results / "tables" / "claims.csv"
    if claims.is_file():  # the claims table, once the workflow has written it
        con.execute(f"CREATE VIEW claims AS SELECT * FROM read_csv({_source(claims)}, header = true)")
    return con


def run_sql_file(con: duckdb.DuckDBPyConnection, path: str | Path, params: dict | None = None):
    """A query from workflow/sql/ as a polars DataFrame."""
    sql = Path(path).read_text()
    try:
        return con.sql(sql, params=params or None).pl()
    except duckdb.Error as e:
        raise HbcError(f"query {path} failed: {str(e).splitlines()[0]}") from None


# DESCRIBE, SHOW, SUMMARIZE, WITH, VALUES and FROM-first queries all parse as SELECT
READ_STATEMENTS = (duckdb.StatementType.SELECT,)


def check_read_only(con: duckdb.DuckDBPyConnection, sql: str) -> None:
    """One read statement, or an HbcError saying why not."""
    if not sql.strip():
        raise HbcError("query: the SQL is empty")
    try:
        statements = con.extract_statements(sql)
    except duckdb.Error as e:
        raise HbcError(f"query failed: {str(e).splitlines()[0]}") from None
    if len(statements) != 1:
        raise HbcError(f"query refused: one statement at a time, got {len(statements)}")
    kind = statements[0].type
    if kind not in READ_STATEMENTS:
        raise HbcError(f"query refused: {kind.name} is not a read; only SELECT, WITH, DESCRIBE, SHOW and "
                       "SUMMARIZE run here")


def lock_down(con: duckdb.DuckDBPyConnection, readable: Path) -> None:
    """From here on the connection reads files under `readable` only, loads no extension and
    cannot change its settings back."""
    folder = str(readable.resolve()).replace("'", "''").rstrip("/") + "/"
    for setting in (f"allowed_directories = ['{folder}']", "enable_external_access = false",
                    "autoinstall_known_extensions = false", "autoload_known_extensions = false",
                    "lock_configuration = true"):
        con.execute(f"SET {setting}")


def query(sql: str, results: str | Path = "results"):
    """A read-only query over the study's views: one SELECT-like statement, reading nothing
    outside the results folder."""
    check_read_only(duckdb.connect(), sql)
    con = connect_results(results)
    lock_down(con, Path(results))
    try:
        return con.sql(sql)
    except duckdb.Error as e:
        raise HbcError(f"query failed: {str(e).splitlines()[0]}") from None


def write_database(path: str | Path, trials, frames, muscles=None) -> None:
    """A DuckDB file holding the views; their globs are relative to the folder the workflow
    runs in (the repository root), so new shards show up without rebuilding it."""
    import os

    from .records import atomic_write

    path = Path(path)
    rel = Path(os.path.relpath(path.parent))

    def write(tmp):
        os.unlink(tmp)  # duckdb creates its own file
        con = duckdb.connect(tmp)
        create_views(con, str(rel / "trials" / "**" / "*.parquet"), str(rel / "frames" / "**" / "*.parquet"),
                     str(rel / "muscles" / "**" / "*.parquet") if muscles else None)
        con.close()

    connect(trials, frames, muscles).close()  # the given shards must be readable
    atomic_write(path, write)
