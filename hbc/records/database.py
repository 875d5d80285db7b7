"""The study's records in DuckDB: views `trials`, `frames`, `events`, `joint_angles` and
`joint_moments` over the Parquet shards, `muscle_means` over the per-trial muscle tables
(hbc/records/muscle_means.py) where given, and `claims` and `posturography` over the
workflow's tables once written."""

from __future__ import annotations

import glob
import json
import os
import re
import sys
import threading
from contextlib import contextmanager
from importlib import resources
from pathlib import Path

import duckdb

from hbc.core.errors import HbcError
from hbc.core.limits import QUERY_MEMORY_MB, QUERY_TIMEOUT
from hbc.records.manifest import ResultFiles, rebuild_hint
from hbc.records.tables import atomic_write, file_metadata, verify_parquet


def _source(files) -> str:
    if isinstance(files, (str, Path)):
        return "'" + str(files).replace("'", "''") + "'"
    items = [str(f).replace("'", "''") for f in files]
    if not items:
        raise HbcError("no Parquet files to read")
    return "[" + ", ".join(f"'{f}'" for f in items) + "]"


def create_views(con: duckdb.DuckDBPyConnection, trials, frames, muscles=None) -> duckdb.DuckDBPyConnection:
    sql = resources.files("hbc.records.sql").joinpath("views.sql").read_text()
    try:
        con.execute(sql.replace("{trials}", _source(trials)))
        for view, files in (("frames", frames), ("muscle_means", muscles)):
            if files:  # a script that reads no frames need not name them
                con.execute(f"CREATE OR REPLACE VIEW {view} AS SELECT * FROM "
                            f"read_parquet({_source(files)}, hive_partitioning = true, union_by_name = true)")
        if frames:
            add_joint_views(con, frames)
    except duckdb.Error as e:
        raise HbcError(f"cannot read the study's Parquet files: {str(e).splitlines()[0]}") from None
    return con


def add_joint_views(con: duckdb.DuckDBPyConnection, frames) -> None:
    """The views `joint_angles` and `joint_moments`: one row per frame and hinge or slide
    joint, by the model's own joint names (the frames' metadata names each joint's type and
    place in qpos and qvel)."""
    files = sorted(glob.glob(frames)) if isinstance(frames, (str, Path)) else list(frames)
    if not files:
        return
    meta = file_metadata(files[0])
    if "qpos_address" not in meta:  # frames written before the metadata named the addresses
        return
    joints = [(name.replace("'", "''"), kind, int(qpos) + 1, int(dof) + 1) for name, kind, qpos, dof in
              zip(meta["qpos_joints"], meta["joint_type"], meta["qpos_address"],
                  meta.get("dof_address", meta["qpos_address"])) if kind in ("hinge", "slide")]
    if not joints:
        return
    values = ", ".join(f"('{name}', '{kind}', {qpos}, {dof})" for name, kind, qpos, dof in joints)
    joint_table = f"(VALUES {values}) AS j(joint, type, qpos_index, dof_index)"
    con.execute("CREATE OR REPLACE VIEW joint_angles AS "
                "SELECT f.trial_id, f.time, j.joint, j.type, f.qpos[j.qpos_index] AS angle, "
                "CASE WHEN j.type = 'hinge' THEN degrees(f.qpos[j.qpos_index]) END AS angle_deg "
                f"FROM frames f CROSS JOIN {joint_table}")
    if "dof_address" in meta:
        con.execute("CREATE OR REPLACE VIEW joint_moments AS "
                    "SELECT f.trial_id, f.time, j.joint, j.type, "
                    "f.joint_moment_muscle[j.dof_index] AS muscle, f.joint_moment_net[j.dof_index] AS net "
                    f"FROM frames f CROSS JOIN {joint_table}")


def connect(trials, frames, muscles=None, database: str = ":memory:") -> duckdb.DuckDBPyConnection:
    """A connection with the views over these files (lists of paths, whose page checksums are
    verified first, once per version of each file: records.verify_parquet; or globs). DuckDB
    reads a damaged page without noticing, so a damaged file is named here, with the command
    that rebuilds it (its results folder's study plan)."""
    for files in (trials, frames, muscles):
        if files and not isinstance(files, (str, Path)):
            verify(files)
    return create_views(duckdb.connect(database), trials, frames, muscles)


def verify(files) -> None:
    verify_parquet(files, rebuild_hint, remember=True)


def connect_results(results: str | Path = "results", partial: bool = False) -> duckdb.DuckDBPyConnection:
    """Views over the shards of a results folder that its study plan lists (hbc/records/manifest.py);
    a folder that does not match its plan is refused unless partial, which reads the shards
    that do match."""
    files = result_files(results, partial)
    muscles = files.paths("muscles")
    con = connect(files.paths("trials"), files.paths("frames"), muscles or None)
    add_table_views(con, Path(results))
    return con


# the analysis tables that are views too, under the results folder, once the workflow wrote them
TABLE_VIEWS = {"claims": "tables/claims.csv", "posturography": "tables/posturography.parquet"}


def add_table_views(con: duckdb.DuckDBPyConnection, results: Path) -> None:
    """The views `claims` and `posturography` over the workflow's tables, where written."""
    for view, name in TABLE_VIEWS.items():
        if (results / name).is_file():
            add_table_view(con, view, results / name)


def add_table_view(con: duckdb.DuckDBPyConnection, view: str, path: str | Path) -> None:
    """A view over one CSV or Parquet table."""
    reader = "read_csv({}, header = true)" if str(path).endswith(".csv") else "read_parquet({})"
    con.execute(f"CREATE VIEW {view} AS SELECT * FROM {reader.format(_source(path))}")


def result_files(results: str | Path, partial: bool = False) -> ResultFiles:
    results = Path(results)
    if not any((results / "trials").glob("**/*.parquet")):
        raise HbcError(f"no trials shards under {results / 'trials'} (run the workflow first: snakemake --cores 2)")
    files = ResultFiles(results)
    files.check(partial)
    if partial and files.problems:
        print(f"hbc: partial: {'; '.join(files.problems)}", file=sys.stderr)
    for kind in ("trials", "frames"):
        if not files.files.get(kind):
            raise HbcError(f"no {kind} shards of the study plan under {results / kind} (rebuild: {files.command})")
    return files


def run_sql_file(con: duckdb.DuckDBPyConnection, path: str | Path, params: dict | None = None):
    """A query from workflow/sql/ as a polars DataFrame."""
    sql = Path(path).read_text()
    try:
        return con.sql(sql, params=params or None).pl()
    except duckdb.Error as e:
        raise HbcError(f"query {path} failed: {str(e).splitlines()[0]}") from None


# DESCRIBE, SHOW, SUMMARIZE, WITH, VALUES and FROM-first queries all parse as SELECT
READ_STATEMENTS = (duckdb.StatementType.SELECT,)
# functions that would show the machine's paths (the results folder's, the home folder's) or
# its environment
HIDDEN_FUNCTIONS = {"duckdb_settings", "current_setting", "duckdb_extensions", "getenv", "duckdb_secrets",
                    "which_secret"}
# the shard files each view reads
VIEW_FILES = {"trials": ("trials",), "events": ("trials",), "frames": ("frames",), "joint_angles": ("frames",),
              "joint_moments": ("frames",),
              "muscle_means": ("muscles",)}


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
    if kind == duckdb.StatementType.MULTI and sql.lstrip().upper().startswith("PIVOT"):
        raise HbcError("query refused: a PIVOT must name its values here, e.g. PIVOT trials ON outcome "
                       "IN ('stood', 'fell') USING count(*)")
    if kind not in READ_STATEMENTS:
        raise HbcError(f"query refused: {kind.name} is not a read; only SELECT, WITH, DESCRIBE, SHOW, "
                       "SUMMARIZE and PIVOT ... IN (...) run here")


def _names(node, key: str):
    """Every value of `key` in a parsed statement (json_serialize_sql's tree)."""
    if isinstance(node, dict):
        for k, v in node.items():
            if k == key and isinstance(v, str):
                yield v
            else:
                yield from _names(v, key)
    elif isinstance(node, list):
        for v in node:
            yield from _names(v, key)


def referenced_kinds(sql: str) -> set[str]:
    """The kinds of shard file (trials, frames, muscles) a read statement reads, from its parse
    tree; refuses a function that would show the machine's paths."""
    con = duckdb.connect()
    tree = json.loads(con.sql("SELECT json_serialize_sql($q)", params={"q": sql}).fetchall()[0][0])
    if tree.get("error"):  # a statement the serialiser does not cover: judged by its words
        functions = tables = set(re.findall(r"[a-z_]+", sql.lower()))
    else:
        functions = {name.lower() for name in _names(tree, "function_name")}
        tables = {name.lower() for name in _names(tree, "table_name")}
    hidden = sorted(functions & HIDDEN_FUNCTIONS)
    if hidden:
        raise HbcError(f"query refused: {hidden[0]}() is not available here (it shows the machine's paths)")
    return {kind for name in tables for kind in VIEW_FILES.get(name, ())}


def lock_down(con: duckdb.DuckDBPyConnection, memory_limit_mb: int) -> None:
    """From here on the connection reads files under the working directory only (the results
    folder, by relative paths), spills nothing to disk, loads no extension and cannot change
    its settings back."""
    for setting in ("allowed_directories = ['./']", "temp_directory = ''", "secret_directory = ''",
                    "extension_directory = ''", f"memory_limit = '{int(memory_limit_mb)}MB'",
                    "enable_external_access = false", "autoinstall_known_extensions = false",
                    "autoload_known_extensions = false", "lock_configuration = true"):
        con.execute(f"SET {setting}")


@contextmanager
def _working_directory(path: Path):
    old = os.getcwd()
    os.chdir(path)
    try:
        yield
    finally:
        os.chdir(old)


def _stop(con: duckdb.DuckDBPyConnection, worker: threading.Thread) -> None:
    """Interrupt the query and wait for its thread: a thread still inside DuckDB when the
    interpreter exits aborts the process."""
    while worker.is_alive():
        con.interrupt()
        worker.join(0.1)


def query(sql: str, results: str | Path = "results", emit=None, *, partial: bool = False,
          timeout: float = QUERY_TIMEOUT, memory_limit_mb: int = QUERY_MEMORY_MB) -> None:
    """A read-only query over the study's views: one SELECT-like statement, reading nothing
    outside the results folder, seeing it by relative paths only. emit(relation) consumes the
    result (prints it); it runs in a worker thread, stopped after `timeout` seconds or at
    Ctrl-C (KeyboardInterrupt) by interrupting DuckDB."""
    check_read_only(duckdb.connect(), sql)
    kinds = referenced_kinds(sql)
    results = Path(results)
    files = result_files(results, partial)
    for kind in kinds:  # what the query reads, its pages checked once per file version
        verify(files.paths(kind))
    with _working_directory(results):
        con = duckdb.connect()
        create_views(con, files.files["trials"], files.files["frames"], files.files.get("muscles") or None)
        add_table_views(con, Path("."))
        lock_down(con, memory_limit_mb)
        outcome = {}

        def work():
            try:
                (emit or (lambda r: r.show()))(con.sql(sql))
            except BaseException as e:  # handed to the main thread
                outcome["error"] = e

        worker = threading.Thread(target=work)
        worker.start()
        try:
            worker.join(timeout)
        except KeyboardInterrupt:
            _stop(con, worker)
            outcome.clear()
            raise
        if worker.is_alive():
            _stop(con, worker)
            outcome.clear()
            raise HbcError(f"query stopped after {timeout:g} s (--timeout S allows it longer)")
    error = outcome.get("error")
    if isinstance(error, duckdb.OutOfMemoryException):
        raise HbcError(f"query stopped: it needs more than --memory-limit {memory_limit_mb} MB") from None
    if isinstance(error, duckdb.Error):
        raise HbcError(f"query failed: {str(error).splitlines()[0]}") from None
    if error is not None:
        raise error


def write_database(path: str | Path, trials, frames, muscles=None, posturography=None) -> None:
    """A DuckDB file holding the views over exactly these shards (and the posturography
    table), by paths relative to the folder the workflow runs in (the repository root: open
    it from there). A shard that goes missing is an error when the database is read, not a
    trial silently left out; the workflow rebuilds the file whenever its shards change."""
    path = Path(path)

    def relative(files):
        return [os.path.relpath(f) for f in files] if files else None

    def write(tmp):
        os.unlink(tmp)  # duckdb creates its own file
        con = duckdb.connect(tmp)
        create_views(con, relative(trials), relative(frames), relative(muscles))
        if posturography:
            add_table_view(con, "posturography", os.path.relpath(posturography))
        con.close()

    connect(trials, frames, muscles).close()  # the given shards must be readable
    atomic_write(path, write)
