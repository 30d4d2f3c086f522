"""`RunResult`: the one validated record a run produces, and the only thing the leaderboard reads.

Records travel as JSON lines (``leaderboard/results/*.jsonl``); `read_jsonl` validates every line
against the schema and rejects a file whole, naming file and line, rather than half-import it.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, StringConstraints, ValidationError

from .errors import RecordError

SCHEMA_VERSION = 1
# A plain file name: a record can come from anyone's results file, and its media names are joined to folders.
MediaName = Annotated[str, StringConstraints(pattern=r"^[A-Za-z0-9@+_-][A-Za-z0-9@+._-]*$", max_length=255)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class EpisodeRecord(_Strict):
    context: int = Field(ge=0)
    episode: int = Field(ge=0)
    ret: float
    length: int = Field(ge=0)
    trace: dict[str, list[float]] = {}  # the task's per-step traces (e.g. map_error), if it declares any


class CurvePoint(_Strict):
    step: int = Field(ge=0)
    value: float  # the task's primary metric at this checkpoint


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


class RunResult(_Strict):
    schema_version: Literal[1] = SCHEMA_VERSION
    key: str
    task: str
    task_version: int
    protocol: str
    algorithm: str
    budget: str
    seed: int = Field(ge=0)
    status: Literal["ok", "failed", "timeout"]
    regime: str
    interface: str
    train_steps: int = Field(ge=0)
    eval_episodes: int = Field(ge=0)  # per evaluation context
    n_train_contexts: int = Field(ge=0)
    n_eval_contexts: int = Field(ge=0)
    train_contexts_hash: str
    eval_contexts_hash: str
    metrics: dict[str, float] = {}
    episodes: list[EpisodeRecord] = []
    curve: list[CurvePoint] = []
    hyperparameters: dict[str, Any] = {}
    media: dict[str, MediaName] = {}  # e.g. {"rollout": file name of a GIF in the media folder beside the results}
    error: str | None = None
    provenance: Provenance


def validate(record: dict, where: str = "record") -> dict:
    """The record as the schema normalizes it, or a RecordError naming where it came from."""
    try:
        return RunResult.model_validate(record).model_dump(mode="json")
    except ValidationError as exc:
        first = exc.errors()[0]
        loc = ".".join(str(p) for p in first["loc"]) or "(root)"
        raise RecordError(f"{where}: invalid run record at {loc}: {first['msg']} "
                          f"({exc.error_count()} error(s); see leaderboard/schema.json)") from None


def dumps(record: dict) -> str:
    return json.dumps(record, sort_keys=True, separators=(",", ":"))


def read_jsonl(path: Path) -> list[dict]:
    try:
        text = Path(path).read_text()
    except OSError as exc:
        raise RecordError(f"cannot read results file {path}: {exc.strerror}; pass the path of a *.jsonl "
                          "file (benchsuite export writes them)") from None
    records = []
    for n, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            raw = json.loads(line)
        except json.JSONDecodeError as exc:
            raise RecordError(f"{path}:{n}: not JSON ({exc.msg}); each line must be one run record") from None
        records.append(validate(raw, f"{path}:{n}"))
    return records


def write_jsonl(path: Path, records: Iterable[dict]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    text = "".join(dumps(r) + "\n" for r in sorted(records, key=lambda r: r["key"]))
    tmp = path.with_suffix(".tmp")
    tmp.write_text(text)
    tmp.replace(path)


def schema() -> dict:
    return RunResult.model_json_schema()
