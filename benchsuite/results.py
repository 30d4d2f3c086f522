"""`RunResult`: the one validated record a run produces, and the only thing the leaderboard reads.

Records travel as JSON lines (``leaderboard/results/*.jsonl``); `read_jsonl` validates every line
against the schema and rejects a file whole, naming file and line, rather than half-import it.
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Iterable
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, StringConstraints, ValidationError

from .errors import RecordError
from .nesting import depth
from .specs import NAME_PATTERN

SCHEMA_VERSION = 1
FINGERPRINT = re.compile(r"^[0-9a-f]{8}$")  # `fingerprint`'s digits
MAX_LINE_BYTES = 32 * 2**20  # one record, one line: the largest committed one is 2.5 MB (per-step traces)
MAX_DEPTH = 64  # nesting of a record: hyper-parameters are the deepest part (YAML tables hold 32 levels at most)
# A plain file name: a record can come from anyone's results file, and its media names are joined to folders.
MediaName = Annotated[str, StringConstraints(pattern=r"^[A-Za-z0-9@+_-][A-Za-z0-9@+._-]*$", max_length=255)]
# The names of tasks, protocols, budgets, algorithms, interfaces, regimes and metrics: output paths are made of
# them (results/<task>.jsonl, plots/<task>-<budget>-...), so no separator, no leading dot, nothing to escape.
Name = Annotated[str, StringConstraints(pattern=NAME_PATTERN, max_length=100)]  # the rule registration checks too


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)  # a NaN or inf score is no score


class EpisodeRecord(_Strict):
    context: int = Field(ge=0)
    episode: int = Field(ge=0)
    ret: float
    length: int = Field(ge=0)
    trace: dict[str, list[float]] = {}  # the task's per-step traces (e.g. map_error), if it declares any


class CurvePoint(_Strict):
    step: int = Field(ge=0)
    value: float  # the task's primary metric at this curve point


class Provenance(_Strict):
    suite_version: str
    task_plugin: str  # "distribution==version"
    algorithm_plugin: str
    git_sha: str | None
    python: str
    packages: dict[str, str]
    hardware: dict[str, str]
    started_at: str  # ISO 8601, UTC
    wall_time_s: float = Field(ge=0)
    resumed_at_steps: list[int] = []  # the training steps at which a killed cell continued from its checkpoint
    curve_eval_s: float | None = Field(None, ge=0)  # of wall_time_s, the seconds the learning curve's evaluations took
    curve_wall_s: list[float] | None = None  # the cell's wall time at each curve point (earlier evaluations
    # included): the curve against wall time. None in records made before they kept it
    cpu_time_s: float | None = Field(None, ge=0)  # CPU time of the cell's processes (evaluator and plugin), over
    # all its tries: unlike wall_time_s, not the time it was paused or others ran on its core. None: not counted
    curve_contexts: int | None = Field(None, ge=1)  # evaluation contexts each curve point used, where its budget
    # takes fewer than the final score (`Budget.curve_contexts`); None: all of them


SHA256 = r"^[0-9a-f]{64}$"


class PolicyFile(_Strict):
    """The run's stored final policy (`artifacts`): ``name``.safetensors and ``name``.json in the policy folder."""
    name: MediaName
    weights_sha256: str = Field(pattern=SHA256)
    meta_sha256: str = Field(pattern=SHA256)
    bytes: int = Field(ge=0)


class RescoredFrom(_Strict):
    """The run whose stored policy a rescored record evaluated (`benchsuite rescore`): its key, the protocol
    it trained on, and its training provenance."""
    key: str
    protocol: Name
    git_sha: str | None
    started_at: str
    wall_time_s: float = Field(ge=0)


class RunResult(_Strict):
    schema_version: Literal[1] = SCHEMA_VERSION
    key: str
    task: Name
    task_version: int
    protocol: Name
    algorithm: Name
    budget: Name
    seed: int = Field(ge=0, le=2**32 - 1)
    status: Literal["ok", "failed", "timeout"]
    regime: Name
    interface: Name
    train_steps: int = Field(ge=0)
    eval_episodes: int = Field(ge=0)  # per evaluation context
    n_train_contexts: int = Field(ge=0)
    n_eval_contexts: int = Field(ge=0)
    train_contexts_hash: str
    eval_contexts_hash: str
    metrics: dict[Name, float] = {}
    episodes: list[EpisodeRecord] = []
    curve: list[CurvePoint] = []
    hyperparameters: dict[str, Any] = {}
    table: Name | Literal[""] | None = None  # the hyper-parameter table's name ("" its default one; None: made
    # before tables had names)
    fingerprint: str | None = Field(None, pattern=FINGERPRINT.pattern)  # of the hyper-parameters, training steps and
    # algorithm plugin's major version (`fingerprint`); None in records made before keys carried it
    eval_split: str | None = Field(None, pattern=r"^private-[0-9a-f]{12}$")  # the private evaluation split the
    # run was scored on (`splits`: a hash of its secret); None: the public one
    media: dict[str, MediaName] = {}  # e.g. {"rollout": file name of a GIF in the media folder beside the results}
    policy: PolicyFile | None = None  # the stored final policy; None: not stored (older records, fixed controllers)
    rescored_from: RescoredFrom | None = None  # a rescored record: the run it evaluated again, without training
    error: str | None = None
    provenance: Provenance


def fingerprint(hyperparameters: dict, train_steps: int, algorithm_plugin: str) -> str:
    """8 hex digits that change with the resolved hyper-parameters, the training steps or the algorithm
    plugin's major version (``algorithm_plugin`` is "distribution==version"): a leaderboard row pools
    only runs of one fingerprint, and a cell's key carries it, so a new table or budget never blends
    into the rows, or skips the cells, of an old one."""
    distribution, _, version = algorithm_plugin.partition("==")
    payload = {"hyperparameters": hyperparameters, "train_steps": train_steps,
               "plugin": f"{distribution}=={version.split('.')[0]}"}
    return hashlib.sha256(dumps(payload).encode()).hexdigest()[:8]


def record_fingerprint(record: dict) -> str:
    """The record's fingerprint: the one it carries, or for an older record the one its fields give."""
    return record.get("fingerprint") or fingerprint(record["hyperparameters"], record["train_steps"],
                                                    record["provenance"]["algorithm_plugin"])


def identity(record: dict) -> str:
    """What the record is a run of, as a cell key with its fingerprint: the key itself for records that
    carry a fingerprint, the key with its computed fingerprint inserted for older ones."""
    if record.get("fingerprint"):
        return record["key"]
    head, seed = record["key"].rsplit("/", 1)
    return f"{head}/{record_fingerprint(record)}/{seed}"


def unfingerprinted(key: str) -> str:
    """``key`` without its fingerprint segment (how a person types a key: `runs show`)."""
    parts = key.split("/")
    return "/".join(parts[:-2] + parts[-1:]) if len(parts) >= 6 and FINGERPRINT.match(parts[-2]) else key


def _without_new_nones(record: dict) -> dict:
    """Older records as they were: the fields added later stay out of them while unset."""
    for name in ("table", "fingerprint", "eval_split", "policy", "rescored_from"):
        if record[name] is None:
            del record[name]
    for name in ("curve_eval_s", "curve_wall_s", "cpu_time_s", "curve_contexts"):
        if record["provenance"][name] is None:
            del record["provenance"][name]
    return record


def validate(record: dict, where: str = "record") -> dict:
    """The record as the schema normalizes it, or a RecordError naming where it came from. A record that
    carries a fingerprint must carry the one its fields give: a row cannot be joined by editing
    hyper-parameters or steps and keeping the fingerprint."""
    try:
        valid = _without_new_nones(RunResult.model_validate(record).model_dump(mode="json"))
    except ValidationError as exc:
        first = exc.errors()[0]
        loc = ".".join(str(p) for p in first["loc"]) or "(root)"
        raise RecordError(f"{where}: invalid run record at {loc}: {first['msg']} "
                          f"({exc.error_count()} error(s); see leaderboard/schema.json)") from None
    if "fingerprint" in valid:
        computed = fingerprint(valid["hyperparameters"], valid["train_steps"], valid["provenance"]["algorithm_plugin"])
        if computed != valid["fingerprint"]:
            raise RecordError(f"{where}: run record {valid['key']!r} carries fingerprint {valid['fingerprint']} but its "
                              f"hyper-parameters, steps and plugin give {computed}; the record was edited: re-run it")
    return valid


def dumps(record: dict) -> str:
    return json.dumps(record, sort_keys=True, separators=(",", ":"))


def _no_duplicate_keys(pairs: list[tuple[str, Any]]) -> dict:
    """A JSON object whose keys are unique: with two ``"return"``s, parsers disagree on which one counts."""
    obj = dict(pairs)
    if len(obj) < len(pairs):
        seen = set()
        twice = next(k for k, _ in pairs if k in seen or seen.add(k))
        raise ValueError(f"the key {twice!r} appears twice in one object")
    return obj


EXPORTED = "each line must be one run record as benchsuite export writes it"


def parse_line(line: bytes, where: str, fix: str = EXPORTED) -> Any:
    """One JSON-lines line as JSON, or a RecordError naming ``where`` ("file:line"), what is wrong, and ``fix``."""
    if len(line) > MAX_LINE_BYTES:
        raise RecordError(f"{where}: a line of over {MAX_LINE_BYTES // 2**20} MB, too long for a run record; {fix}")
    try:
        text = line.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise RecordError(f"{where}: not UTF-8 text (byte {line[exc.start]:#04x} at column {exc.start + 1}); "
                          f"{fix}") from None
    too_deep = False
    try:
        raw = json.loads(text, object_pairs_hook=_no_duplicate_keys)
    except json.JSONDecodeError as exc:
        raise RecordError(f"{where}: not JSON ({exc.msg}); {fix}") from None
    except RecursionError:  # nested far deeper than MAX_DEPTH
        too_deep = True
    except ValueError as exc:  # a duplicate key; an integer of thousands of digits
        why = "a number of thousands of digits" if "digits" in str(exc) else str(exc)
        raise RecordError(f"{where}: not a run record: {why}; {fix}") from None
    if too_deep or depth(raw) > MAX_DEPTH:
        raise RecordError(f"{where}: not a run record: nested more than {MAX_DEPTH} levels deep; {fix}")
    return raw


def run_key(task: str, protocol: str, algorithm: str, budget: str, fingerprint: str | None, seed: int,
            split: str = "") -> str:
    """A cell's key (`planning.Cell.key`): ``algorithm`` with the interface (``@``) and regime (``+``) the cell
    named, ``fingerprint`` None in keys made before they carried one, ``split`` a private evaluation split."""
    return "/".join([task, protocol, algorithm, budget, *([fingerprint] if fingerprint else []),
                     f"seed{seed}" + (f"@{split}" if split else "")])


def expected_key(record: dict) -> str | None:
    """Whether the record's key is the key its fields give (`run_key`): its task, protocol, algorithm (with the
    interface and regime a cell named, if it named them), budget, fingerprint, seed and evaluation split. None
    if it is, else what it should be."""
    parts = record["key"].split("/")
    algorithms = {record["algorithm"] + interface + regime for interface in ("", f"@{record['interface']}")
                  for regime in ("", f"+{record['regime']}")}
    algorithm = parts[2] if len(parts) > 2 and parts[2] in algorithms else record["algorithm"]
    expected = run_key(record["task"], record["protocol"], algorithm, record["budget"], record.get("fingerprint"),
                       record["seed"], record.get("eval_split", ""))
    if record.get("rescored_from"):
        expected += f"/from-{record['rescored_from']['protocol']}"
    return None if record["key"] == expected else expected


def check_record(record: dict, where: str) -> dict:
    """A validated record that can join a leaderboard: its key is the one its fields give (else one seed
    could count twice, under two keys), and, if it is ok, it holds the metrics its task's rows show."""
    expected = expected_key(record)
    if expected is not None:
        raise RecordError(f"{where}: run record key {record['key']!r} disagrees with its fields, which give "
                          f"{expected!r}; the record was edited: re-run it")
    if record["status"] == "ok":
        missing = [m for m in required_metrics(record["task"]) if m not in record["metrics"]]
        if missing:
            raise RecordError(f"{where}: run record {record['key']!r} is ok but has no {missing[0]!r} metric, which "
                              f"{record['task']}'s rows show; re-run it with the installed task plugin")
    return record


def required_metrics(task_id: str) -> list[str]:
    """The metrics a leaderboard row of ``task_id`` reads: its primary and shown metrics (``return`` for
    a task that no installed plugin registers)."""
    from . import plugins
    from .errors import UnknownIdError

    try:
        task = plugins.get_task(task_id)
    except UnknownIdError:
        return ["return"]
    return [task.primary_metric, *task.shown]


def read_jsonl(path: Path) -> list[dict]:
    """Every record of a JSON-lines results file, each validated (`validate`, `check_record`); a RecordError
    naming file and line at the first bad one."""
    records = []
    try:
        with open(path, "rb") as f:
            for n, line in enumerate(iter(lambda: f.readline(MAX_LINE_BYTES + 1), b""), 1):
                if line.strip():
                    where = f"{path}:{n}"
                    records.append(check_record(validate(parse_line(line, where), where), where))
    except OSError as exc:
        raise RecordError(f"cannot read results file {path}: {exc.strerror}; pass the path of a *.jsonl "
                          "file (benchsuite export writes them)") from None
    return records


def read_folder(results_dir: Path, tasks: Iterable[str] | None = None) -> dict[Path, list[dict]]:
    """Every ``*.jsonl`` under ``results_dir`` (with ``tasks``: only those tasks' files, ``<task>.jsonl``),
    each file's records, as read: for a command that reads them more than once."""
    if not Path(results_dir).is_dir():
        raise RecordError(f"results folder {results_dir} does not exist; pass --results DIR (the folder of *.jsonl)")
    paths = sorted(Path(results_dir).glob("*.jsonl")) if tasks is None else \
        [p for p in (Path(results_dir) / f"{t}.jsonl" for t in sorted(set(tasks))) if p.exists()]
    return {path: read_jsonl(path) for path in paths}


def load_records(results_dir: Path | None, extra: Iterable[dict] = (), tasks: Iterable[str] | None = None, *,
                 files: dict[Path, list[dict]] | None = None) -> list[dict]:
    """Successful runs from every ``*.jsonl`` under ``results_dir`` (None: no folder; with ``tasks``: only
    those tasks' files; ``files``: those files as `read_folder` read them), then ``extra`` (which wins), one
    per `identity`: a run of an older record's cell made again with the same fingerprint replaces it."""
    if files is None:
        files = {} if results_dir is None else read_folder(results_dir, tasks)
    by_identity = {}
    for records in files.values():
        by_identity.update((identity(r), r) for r in records)
    by_identity.update((identity(r), check_record(r, f"run {r['key']!r}")) for r in extra)
    return [by_identity[k] for k in sorted(by_identity) if by_identity[k]["status"] == "ok"]


def write_jsonl(path: Path, records: Iterable[dict]) -> None:
    write_whole(path, "".join(dumps(r) + "\n" for r in sorted(records, key=lambda r: r["key"])))


def write_whole(path: Path, text: str) -> None:
    """``path`` holds ``text``, or, after a kill or a full disk, what it held before."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_text(text)
        tmp.replace(path)
    finally:  # a full disk: the old file stays, and no half-written temp file beside it
        tmp.unlink(missing_ok=True)


def schema() -> dict:
    return RunResult.model_json_schema()
