"""The `benchsuite` command. Bad input exits 2 with a one-line message; failed cells exit 1."""

from __future__ import annotations

import argparse
import errno
import importlib
import json
import math
import shutil
import sys
from pathlib import Path

from rich.console import Console
from rich.table import Table

from . import plugins, splits
from .errors import BenchsuiteError, UnknownIdError
from .reporting import escape

def _console(stderr: bool = False) -> Console:
    console = Console(stderr=stderr, highlight=False)
    return console if console.is_terminal else Console(stderr=stderr, highlight=False, width=200)


out, err = _console(), _console(stderr=True)
RESULTS_DIR = Path("leaderboard") / "results"
MAX_SEED = 2**32 - 1  # numpy's seeds
MAX_SEEDS = 10_000  # seeds per cell of a sweep: a plan that fits in memory
MAX_WORKERS = 256  # local processes or Ray tasks at once


def _csv(value: str) -> list[str]:
    return [v.strip() for v in value.split(",") if v.strip()]


def _names(flag: str, value: str | None) -> list[str] | None:
    """A comma-separated option's names (None: the option was not given); given, it must name one."""
    if value is None:
        return None
    names = _csv(value)
    if not names:
        raise BenchsuiteError(f"{flag} {value!r} names nothing: pass one or more names, comma-separated")
    return names


def _table(*columns: str) -> Table:
    return Table(*columns, box=None, header_style="bold", pad_edge=False)


PRELOAD = {"evaluate": ("runner", "store"), "evaluate --dry-run": ("runner",), "rescore": ("runner", "store"),
           "runs": ("store",), "export": ("store",), "import": ("store",), "store": ("store",), "compare": ("store",),
           "leaderboard": ("store", "leaderboard")}  # the slow imports of each command


def _warn_problems() -> None:
    for problem in plugins.suite().problems:
        err.print(f"[yellow]warning:[/] {escape(problem)}")


# -- commands ---------------------------------------------------------------------------------
def cmd_list(args) -> int:
    suite = plugins.suite()
    kinds = [args.kind] if args.kind != "all" else ["tasks", "algorithms", "metrics"]
    for kind in kinds:
        registry = getattr(suite, kind)
        table = _table(kind[:-1], "summary", "plugin")
        for item in registry:
            table.add_row(escape(item.id), escape(item.summary), escape(registry.plugin_of(item.id)))
        out.print(table)
        if len(kinds) > 1:
            out.print()
    return 0


def cmd_show(args) -> int:
    from .cards import task_card

    out.print(task_card(plugins.get_task(args.task)), markup=False, soft_wrap=True)  # a Markdown table row stays one line
    return 0


def cmd_plugins(args) -> int:
    table = _table("plugin", "distribution", "version", "registered", "status")
    for info in sorted(plugins.suite().plugins.values(), key=lambda p: p.name):
        registered = "; ".join(f"{kind}s: {', '.join(ids)}" for kind, ids in sorted(info.registered.items()))
        status = f"[red]disabled: {escape(info.error)}[/]" if info.error else "[green]loaded[/]"
        table.add_row(escape(info.name), escape(info.distribution), escape(info.version), escape(registered), status)
    out.print(table)
    return 0


def cmd_evaluate(args) -> int:
    from . import planning, runner, store_reader
    from .results import identity

    if args.seeds is not None and not 1 <= args.seeds <= MAX_SEEDS:
        raise BenchsuiteError(f"--seeds must be at least 1 and at most {MAX_SEEDS:,} (got {args.seeds})")
    for seed in args.seed or ():
        if not 0 <= seed <= MAX_SEED:
            raise BenchsuiteError(f"--seed takes integers from 0 to 2**32 - 1 (got {seed})")
    seeds = list(dict.fromkeys(args.seed)) if args.seed else list(range(args.seeds)) if args.seeds is not None else None
    for flag, value, unit in (("--timeout", args.timeout, "seconds"), ("--memory-limit", args.memory_limit, "MB"),
                              ("--checkpoint-every", args.checkpoint_every, "minutes")):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise BenchsuiteError(f"{flag} must be positive {unit}, a finite number (got {value:g})")
    if args.workers is not None and not 1 <= args.workers <= MAX_WORKERS:
        raise BenchsuiteError(f"--workers must be at least 1 and at most {MAX_WORKERS} (got {args.workers})")
    if args.executor == "local" and (args.address or args.retries is not None):
        raise BenchsuiteError("--address and --retries are for --executor ray; add it, or drop them")
    if args.executor == "local":
        runner.start_method()  # $BENCHSUITE_START_METHOD, checked before anything is planned (--dry-run too)
    split = splits.chosen(args.eval_secret)
    if split is not None and args.executor == "ray":
        raise BenchsuiteError("a private evaluation split (--eval-secret) runs with --executor local only: Ray's "
                              "workers would need its secret too")
    algorithms = _names("--algorithm", args.algorithm)
    algorithms = plugins.suite().algorithms.ids() if algorithms == [planning.ALL] else algorithms
    tasks = _names("--task", args.task)
    tasks = plugins.suite().tasks.ids() if tasks in (None, [planning.ALL]) else tasks
    if args.budget is not None and not args.budget.strip():
        raise BenchsuiteError("--budget '' names no budget: pass one, or leave --budget out for the task's default")
    if args.dry_run and (peeked := store_reader.peek(args.store)) is not None:  # quick, and writes nothing
        location, stored = peeked
    else:
        from .store import Store

        store = Store(args.store)
        location, stored = store.location, store.runs(status="ok")
    plan = planning.plan(algorithms, tasks, protocols=_names("--protocol", args.protocol), budget=args.budget,
                         seeds=seeds, interfaces=_names("--interface", args.interface),
                         regimes=_names("--regime", args.regime), table=args.table or "",
                         split=split.name if split else "", done={identity(r) for r in stored})
    for algorithm, task, reason in plan.incompatible:
        err.print(f"[yellow]skipped[/] {escape(algorithm)} on {escape(task)}: {escape(reason)}")
    if plan.recorded:
        err.print(f"{len(plan.recorded)} cell(s) already recorded in {escape(str(location))}: skipped")
    if not plan.cells and not plan.recorded:
        raise BenchsuiteError("nothing to run: no compatible algorithm x task pair (see the reasons above)")
    if not plan.cells:
        err.print("nothing to run")
        return 0
    workers = args.workers or (1 if args.executor == "local" else None)
    if args.dry_run:
        _print_plan(plan.cells, _recorded(stored, sorted({c.task for c in plan.cells})), workers)
        return 0
    from .checkpoints import CheckpointSettings
    from .reporting import RichReporter

    on = " on Ray" if args.executor == "ray" else ""
    private = f" on the private evaluation split {split.name}" if split else ""
    err.print(f"running {len(plan.cells)} cell(s) with {workers or 'as many'} worker(s){on}{private}; "
              f"results -> {escape(str(store.location))}")
    reporter = RichReporter(len(plan.cells), err)
    options = dict(workers=workers, timeout=args.timeout, memory_mb=args.memory_limit, reporter=reporter,
                   media_dir=store.media_dir if args.render else None, policy_dir=store.policy_dir,
                   checkpoints=CheckpointSettings(store.checkpoint_dir.resolve(), args.checkpoint_every * 60)
                   if args.checkpoint_every else None)
    if args.executor == "ray":
        from . import ray_executor

        return _run(lambda: ray_executor.execute(plan.cells, store.put, address=args.address,
                                                 retries=1 if args.retries is None else args.retries, **options),
                    reporter)
    return _run(lambda: runner.execute(plan.cells, store.put, **options), reporter)


def _run(execute, reporter) -> int:
    """Run a sweep (``execute()`` returns its `runner.Summary`); its summary line and exit code (130: interrupted)."""
    from . import sandbox

    unconfined = sandbox.available()
    if unconfined is not None:
        err.print(f"[yellow]warning:[/] plugin processes run without their sandbox: {escape(unconfined)}")
    try:
        summary = execute()
    except KeyboardInterrupt:
        return 130
    finally:
        reporter.close()
    err.print(f"{summary.ok} ok, {len(summary.failed)} failed" +
              (f": {escape(', '.join(summary.failed))} (see `benchsuite runs show KEY`)" if summary.failed else ""))
    return 0 if summary.all_ok else 1


def cmd_rescore(args) -> int:
    from . import planning, runner
    from .reporting import RichReporter
    from .results import read_jsonl
    from .store import Store

    protocols = _names("--protocol", args.protocol)
    store = Store(args.store)
    filters = {"task": args.task, "algorithm": args.algorithm, "budget": args.budget}
    sources = [(r, store.policy_dir) for r in store.runs(status="ok", **filters)]
    if args.results:  # committed runs: their policies lie in policies/ beside the results folder
        folder = Path(args.results)
        for path in sorted(folder.glob("*.jsonl")) if folder.is_dir() else ():
            sources += [(r, folder.parent / "policies") for r in read_jsonl(path)
                        if all(v is None or r[k] == v for k, v in filters.items())]
    if args.seed is not None:
        sources = [(r, f) for r, f in sources if r["seed"] in args.seed]
    if args.task is not None:
        plugins.get_task(args.task)  # an unknown id: did you mean
    if args.algorithm is not None:
        plugins.get_algorithm(args.algorithm)
    if args.workers is not None and not 1 <= args.workers <= MAX_WORKERS:
        raise BenchsuiteError(f"--workers must be at least 1 and at most {MAX_WORKERS} (got {args.workers})")
    plan = planning.plan_rescore(sources, protocols, done=store.done_keys())
    for algorithm, task, reason in plan.incompatible:
        err.print(f"[yellow]skipped[/] {escape(algorithm)} on {escape(task)}: {escape(reason)}")
    if not plan.cells and not plan.recorded:
        raise BenchsuiteError("nothing to rescore: no successful run with a stored policy matches (runs store their "
                              "policy since benchsuite records `policy`; --results adds committed runs)")
    if plan.recorded:
        err.print(f"{len(plan.recorded)} rescored run(s) already in {escape(str(store.location))}: skipped")
    unique = list({c.key: c for c in plan.cells}.values())  # a run both in the store and committed: once
    if args.dry_run:
        for cell in unique:
            out.print(escape(cell.key))
        out.print(f"{len(unique)} stored polic(ies) to evaluate; nothing was run (--dry-run)")
        return 0
    err.print(f"rescoring {len(unique)} stored polic(ies) with {args.workers or 1} worker(s); results -> "
              f"{escape(str(store.location))}")
    reporter = RichReporter(len(unique), err)
    return _run(lambda: runner.execute(unique, store.put, workers=args.workers or 1, reporter=reporter), reporter)


def _recorded(stored: list[dict], tasks: list[str]) -> list[dict]:
    """The store's successful runs (``stored``) of ``tasks``, and the committed leaderboard's when run in a checkout."""
    from .results import load_records

    runs = [r for r in stored if r["task"] in tasks]
    records = load_records(RESULTS_DIR, runs, tasks) if RESULTS_DIR.is_dir() else runs
    return [r for r in records if not r.get("rescored_from")]  # a rescore's time says nothing of training


def _print_plan(cells, records: list[dict], workers: int | None) -> None:
    """--dry-run: each cell, its training steps, and its time on a core as recorded runs suggest (`estimates`).
    Cells the committed leaderboard already holds are marked: running them reproduces a recorded run."""
    from .estimates import Estimator
    from .planning import train_steps
    from .reporting import duration
    from .results import identity

    estimator = Estimator(records)
    table = _table("cell", "train steps", "estimate", "from", "committed")
    total_steps, total_s, unknown = 0, 0.0, 0
    recorded_keys = {identity(r) for r in records}  # the store's are not among the cells, so these are committed ones
    committed = [cell.key for cell in cells if cell.key in recorded_keys]
    for cell in cells:
        mark = "yes" if cell.key in recorded_keys else ""
        steps = train_steps(cell)
        total_steps += steps
        estimate = estimator.estimate(cell, steps)
        if estimate:
            total_s += estimate.seconds
            table.add_row(escape(cell.key), f"{steps:,}", duration(estimate.seconds),
                          f"{estimate.runs} run(s), {estimate.basis}", mark)
        else:
            unknown += 1
            table.add_row(escape(cell.key), f"{steps:,}", "?", "no recorded run alike", mark)
    out.print(table)
    known = f"about {duration(total_s)} of cell time" + (f", {duration(total_s / workers)} on {workers} worker(s)"
                                                       if workers else "")
    out.print(f"{len(cells)} cell(s) to run, {total_steps:,} training steps; {known}"
              + (f", plus {unknown} cell(s) with no estimate" if unknown else "") + "; nothing was run (--dry-run)")
    if committed:
        out.print(f"{len(committed)} of these are in {RESULTS_DIR} already (committed): running them reproduces "
                  "those runs; --seed picks the others")


def cmd_runs(args) -> int:
    from .store import Store

    store = Store(args.store, create=args.store is None)
    if args.key:
        record = store.get(args.key)
        if record is None:
            raise UnknownIdError("run", args.key, [r["key"] for r in store.runs()])
        out.print_json(json.dumps(record))
        return 0
    table = _table("key", "status", "metrics", "wall s", "started")
    filters = {f: getattr(args, f) for f in ("task", "algorithm", "status", "protocol", "budget", "regime", "interface")}
    runs = store.runs(**filters)
    if not runs:  # no run matches: say so if a filter names what neither the store nor any plugin has
        recorded = store.runs()
        for field, value in filters.items():
            if value is None or field == "status":  # a status is one of the option's choices
                continue
            known = {r[field] for r in recorded} | _registered(field)
            if value not in known:
                raise UnknownIdError(field, value, known)
    for r in runs:
        metrics = "  ".join(f"{k}={v:.2f}" for k, v in r["metrics"].items())
        table.add_row(escape(r["key"]), r["status"], escape(metrics), f"{r['provenance']['wall_time_s']:.1f}",
                      r["provenance"]["started_at"])
    out.print(table)
    return 0


def _registered(field: str) -> set[str]:
    """The names the installed plugins give a record's ``field`` (task, algorithm, protocol, ...)."""
    from .specs import REGIMES

    suite = plugins.suite()
    if field == "algorithm":
        return set(suite.algorithms.ids())
    of_task = {"task": lambda t: [t.id], "protocol": lambda t: [p.name for p in t.protocols],
               "budget": lambda t: [b.name for b in t.budgets], "regime": lambda t: t.regimes,
               "interface": lambda t: t.interfaces}[field]
    return {name for t in suite.tasks for name in of_task(t)} | (set(REGIMES) if field == "regime" else set())


def cmd_export(args) -> int:
    from .leaderboard import snapshot
    from .results import identity, read_jsonl, write_jsonl
    from .store import Store

    store = Store(args.store, create=args.store is None)
    records = store.runs(task=args.task, status="ok")
    if args.task is not None and not records:
        known = {r["task"] for r in store.runs()} | _registered("task")
        if args.task not in known:
            raise UnknownIdError("task", args.task, known)
    by_task: dict[str, list[dict]] = {}
    for r in records:
        by_task.setdefault(r["task"], []).append(r)
    for task, new in sorted(by_task.items()):
        path = Path(args.out) / f"{task}.jsonl"
        _copy_media(new, store.media_dir, Path(args.out).parent / "media")
        if not args.no_policies:
            _copy_policies(new, store.policy_dir, Path(args.out).parent / "policies")
        merged = {identity(r): r for r in (read_jsonl(path) if path.exists() else [])}
        merged.update((identity(r), r) for r in new)
        write_jsonl(path, merged.values())
        err.print(f"{len(new)} run(s) of {escape(task)} -> {escape(str(path))} ({len(merged)} in the file)")
    if not records:
        err.print("no successful runs in the store to export")
    refreshed = snapshot.refresh(Path(args.out), [args.task] if args.task else None)
    if refreshed:
        err.print(f"task snapshot(s) of {escape(', '.join(refreshed))} -> {escape(str(args.out))} (what the leaderboard "
                  "reads of each task)")
    return 0


def _copy_media(records: list[dict], source: Path, target: Path) -> None:
    """The records' rollout pictures, from the store's media folder to the leaderboard's."""
    for name in {n for r in records for n in r.get("media", {}).values()}:
        if (source / name).exists():
            target.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(source / name, target / name)
        else:
            err.print(f"[yellow]warning[/] {escape(name)} is not in {source}: the leaderboard will link a missing file")


POLICIES_MB = 50  # what the committed policies may take in a repository


def _copy_policies(records: list[dict], source: Path, target: Path) -> None:
    """The records' stored policies (both files, hash-checked), from the store's policy folder to the leaderboard's."""
    from .artifacts import ArtifactError, files, read

    for policy in {r["policy"]["name"]: r["policy"] for r in records if r.get("policy")}.values():
        try:
            read(source, policy)
        except ArtifactError as exc:
            err.print(f"[yellow]warning[/] {escape(str(exc))}: the committed run cannot be rescored")
            continue
        target.mkdir(parents=True, exist_ok=True)
        for path in files(source, policy).values():
            shutil.copyfile(path, target / path.name)
    if target.is_dir():
        total = sum(f.stat().st_size for f in target.iterdir()) / 2**20
        colour = "yellow" if total > POLICIES_MB else "dim"
        err.print(f"[{colour}]{escape(str(target))} holds {total:.1f} MB of stored policies (a repository keeps "
                  f"under ~{POLICIES_MB} MB: beyond that, export the runs nobody will rescore with --no-policies)[/]")


def cmd_import(args) -> int:
    from .results import read_jsonl
    from .store import Store

    batches = [(path, read_jsonl(Path(path))) for path in args.files]  # validate every file before writing any
    store = Store(args.store)
    for path, records in batches:
        written = sum(store.put(r) for r in records)
        skipped = f" ({len(records) - written} already recorded ok: kept)" if written < len(records) else ""
        err.print(f"{written} run(s) from {escape(str(path))} -> {escape(str(store.location))}{skipped}")
    return 0


def cmd_store(args) -> int:
    from .store import Store

    store = Store(args.store, check_schema=False)
    old, new = store.upgrade()
    err.print(f"{escape(str(store.location))}: schema revision {old or 'none'} -> {new}" if old != new
              else f"{escape(str(store.location))} is already at schema revision {new}")
    return 0


def cmd_leaderboard(args) -> int:
    from . import leaderboard
    from .leaderboard import snapshot
    from .results import read_folder

    folder = _results_folder(args)
    stored = _stored_runs(args.store)  # the store's errors first, as `load_records` gives them
    files = read_folder(folder) if folder else {}  # read once: for the rows and for the snapshots' check
    records = leaderboard.load_records(folder, stored, files=files)
    if args.task is not None:
        wanted = _names("--task", args.task)
        for task in wanted:
            plugins.get_task(task)  # an unknown id fails with did-you-mean
        records = [r for r in records if r["task"] in wanted]
    sources = " and ".join(([f"`{args.results}`"] if folder else [])
                           + ([f"the store `{args.store}`"] if args.store else [])) or "nothing"
    out_dir = Path(args.out)
    if not args.check:
        out_dir.mkdir(parents=True, exist_ok=True)  # a folder that cannot be made fails now, not after the render
    files = leaderboard.render(records, sources, snapshot.for_records(records, folder))
    rescored = len(records) - len(leaderboard.trained(records))
    counted = f"{len(records) - rescored} runs" + (f" and {rescored} rescores of stored policies" if rescored else "")
    if args.check:
        if outdated := snapshot.stale(folder, files) if folder else []:
            err.print(f"stale task snapshot(s) in {escape(str(folder))}: {escape(', '.join(outdated))} differ from the "
                      "installed tasks; run `benchsuite export` (it refreshes them) and commit")
            return 1
        differing = leaderboard.stale(files, out_dir)
        if differing:
            for line in leaderboard.diff_summary(files, out_dir, differing):
                err.print(escape(line), soft_wrap=True, highlight=False)
            err.print(f"stale leaderboard: {escape(', '.join(differing))} in {escape(str(out_dir))} differ from what the "
                      f"{counted} produce; run `benchsuite leaderboard` and commit")
            return 1
        err.print(f"leaderboard in {escape(str(out_dir))} is up to date ({counted})")
        return 0
    leaderboard.write(files, out_dir)
    err.print(f"leaderboard from {counted} -> {escape(', '.join(str(out_dir / name) for name in files))}")
    return 0


def cmd_compare(args) -> int:
    """Two algorithms' recorded seeds on one task x protocol x budget: intervals, difference, P(A > B)."""
    from . import leaderboard, stats
    from .leaderboard.rows import seeds_claim

    task = plugins.get_task(args.task)
    protocol = task.protocol(args.protocol or task.main_protocol or task.protocols[0].name).name
    if args.a == args.b:
        raise BenchsuiteError(f"compare needs two different algorithms (got {args.a!r} twice)")
    if args.budget:
        task.budget(args.budget)  # an unknown name fails with did-you-mean
    for kind, value, names in (("interface", args.interface, task.interfaces), ("regime", args.regime, task.regimes)):
        if value and value not in names:
            raise UnknownIdError(kind, value, names, task.id)
    records = [r for r in leaderboard.load_records(_results_folder(args), _stored_runs(args.store))
               if r["task"] == task.id and r["protocol"] == protocol and (not args.budget or r["budget"] == args.budget)
               and r.get("eval_split", "") == (args.split or "")]
    recorded = sorted({r["algorithm"] for r in records})
    for name in (args.a, args.b):
        if name not in recorded:
            raise UnknownIdError("recorded algorithm", name, recorded, f"{task.id}/{protocol}")

    def own(r: dict) -> bool:  # the algorithm's own interface and regime, unless --interface / --regime say
        spec = plugins.get_algorithm(r["algorithm"]) if r["algorithm"] in plugins.suite().algorithms else None
        interface = args.interface or (spec.default_interface(task) if spec else r["interface"])
        return r["interface"] == interface and r["regime"] == (args.regime or (spec.regime if spec else r["regime"]))

    records = [r for r in records if own(r)]
    for name in (args.a, args.b):
        if not any(r["algorithm"] == name for r in records):
            raise BenchsuiteError(f"{name} has no recorded runs on {task.id}/{protocol} through that interface and "
                                  "regime; pass --interface or --regime")
    budgets = sorted({r["budget"] for r in records if r["algorithm"] == args.a} & {r["budget"] for r in records
                                                                                   if r["algorithm"] == args.b})
    if not budgets:
        raise BenchsuiteError(f"{args.a} and {args.b} share no budget on {task.id}/{protocol}; pass --budget")
    budget = args.budget or max(budgets, key=[b.name for b in task.budgets].index)
    metric = plugins.suite().metrics.get(task.primary_metric)
    sign = 1.0 if metric.higher_is_better else -1.0
    scores = {name: sorted(r["metrics"][metric.id] for r in records if r["algorithm"] == name and r["budget"] == budget)
              for name in (args.a, args.b)}
    a, b = scores[args.a], scores[args.b]
    table = _table("", "seeds", f"{metric.id} {'↑' if metric.higher_is_better else '↓'} mean [95% CI]", "IQM [95% CI]")
    for name, values in scores.items():
        mean, iqm = stats.interval([values], stats.mean), stats.interval([values], stats.iqm)
        table.add_row(escape(name), str(len(values)), _fmt_interval(mean), _fmt_interval(iqm))
    out.print(f"{escape(task.id)} · {escape(protocol)} · budget {escape(str(budget))}"
              + (f" · evaluation split {escape(args.split)}" if args.split else ""))
    out.print(table)
    better = stats.probability_of_improvement([[sign * x for x in a]], [[sign * x for x in b]])
    difference, n = stats.difference(a, b), min(len(a), len(b))
    out.print(f"difference of means {escape(args.a)} − {escape(args.b)}: {_fmt_interval(difference)}; seeds per "
              f"algorithm for its 95% interval to exclude 0: {seeds_claim(stats.seeds_needed(difference, n), n)}")
    out.print(f"P({escape(args.a)} better than {escape(args.b)}) = {_fmt_interval(better)}"
              f"  (rliable's probability of improvement; {len(a)} x {len(b)} seeds)")
    return 0


def cmd_reproduce(args) -> int:
    """Each source's published numbers and claims beside our rows, with their verdicts (`leaderboard.reproduction`)."""
    from . import leaderboard
    from .leaderboard import reproduction, snapshot

    folder = _results_folder(args)
    records = leaderboard.load_records(folder, _stored_runs(args.store))
    if args.missing:
        return _plan_missing(args.source, records)
    with snapshot.using(snapshot.for_records(records, folder)):
        report = reproduction.lines(leaderboard.build_rows(records), records)
    sources = sorted({line.source for line in report})
    if args.source is not None and args.source not in sources:
        raise UnknownIdError("source", args.source, sources, "the reproduction report")
    report = [line for line in report if args.source in (None, line.source)]
    table = _table("source", "claim", "published", "ours", "verdict")
    for line in report:
        table.add_row(escape(line.source), escape(line.claim), escape(line.published), escape(line.ours),
                      escape(line.verdict + (f" (why: {line.why})" if line.why else "")))
    out.print(table)
    out.print(", ".join(f"{n} {verdict}" for verdict, n in reproduction.counts(report).items()) + f" ({len(report)} lines)")
    return 0


def _plan_missing(source: str | None, records: list[dict]) -> int:
    """`reproduce --missing`: the cells the report's rows still lack at their budget's seeds, with `--dry-run`'s
    estimates, and the `evaluate` commands that run them (a command run twice skips what it recorded)."""
    from .leaderboard import reproduction
    from .planning import plan
    from .results import identity

    reported = {t.id: reproduction.source_of(t) for t in plugins.suite().tasks if reproduction.reports(t)}
    if source is not None and source not in reported.values():
        raise UnknownIdError("source", source, sorted(set(reported.values())), "the reproduction report")
    done, cells, commands = {identity(r) for r in records}, [], []
    for need in reproduction.needs([t for t, of in reported.items() if source in (None, of)]):
        try:
            planned = plan([need.algorithm], [need.task], protocols=[need.protocol], budget=need.budget,
                           interfaces=[need.interface] if need.interface else None,
                           regimes=[need.regime] if need.regime else None, table=need.table, done=done)
        except UnknownIdError as exc:  # a row of an algorithm (or a name) this installation lacks
            err.print(f"[yellow]skipped[/] {escape(need.algorithm)} on {escape(need.task)}: {escape(str(exc))}")
            continue
        for algorithm, task, reason in planned.incompatible:
            err.print(f"[yellow]skipped[/] {escape(algorithm)} on {escape(task)}: {escape(reason)}")
        missing = planned.cells
        cells += missing
        if missing:  # the cells' own interface and regime: "" where it is the algorithm's
            first = missing[0]
            flags = "".join(f" --{flag} {value}" for flag, value in (("interface", first.interface),
                                                                     ("regime", first.regime), ("table", need.table))
                            if value)
            commands.append(f"benchsuite evaluate -p {need.algorithm} -t {need.task} --protocol {need.protocol} "
                            f"-b {need.budget}{flags}" + "".join(f" --seed {c.seed}" for c in missing))
    if not cells:
        out.print("every row the report reads has its budget's seeds recorded")
        return 0
    _print_plan(cells, [r for r in records if not r.get("rescored_from")], 1)
    out.print("to run them (add --checkpoint-every 10 for long cells):")
    for command in commands:
        out.print("  " + escape(command), soft_wrap=True)
    return 0


def _results_folder(args) -> Path | None:
    """``--results``; None for the default folder where there is none (outside a checkout: no committed runs)."""
    folder = Path(args.results)
    return None if args.results == str(RESULTS_DIR) and not folder.is_dir() else folder


def _stored_runs(location: str | None) -> list[dict]:
    from .store import Store

    return Store(location, create=False).runs(status="ok") if location else []


def _fmt_interval(interval) -> str:
    return f"{interval.point:.3f} [{interval.low:.3f}, {interval.high:.3f}]"


def cmd_new_plugin(args) -> int:
    from .scaffold import new_plugin, task_id

    if (args.name is None) == (args.task is None):
        raise BenchsuiteError("new-plugin scaffolds an algorithm (`new-plugin NAME`) or a task (`new-plugin --task NAME`): "
                              "give one of them")
    kind, name = ("task", args.task) if args.task else ("algorithm", args.name)
    registry, item_id = (plugins.suite().tasks, task_id(name)) if args.task else (plugins.suite().algorithms, name)
    if item_id in registry:  # installed, the new plugin would be disabled as a duplicate
        raise BenchsuiteError(f"{kind} id {item_id!r} is taken by plugin {registry.plugin_of(item_id)!r}; "
                              "choose another name")
    path = new_plugin(name, Path(args.dir), kind)
    err.print(escape(f"created {path}: `pip install -e {path}` then `pytest {path}`"))
    return 0


# -- parser -----------------------------------------------------------------------------------
class _Parser(argparse.ArgumentParser):
    """Usage errors as one line, like every other error (argparse prints the usage first)."""

    def error(self, message: str):
        err.print(f"[red]error:[/] {escape(message)} (see `{self.prog} --help`)", soft_wrap=True, highlight=False)
        raise SystemExit(2)


def parser() -> argparse.ArgumentParser:
    p = _Parser(prog="benchsuite", description="Benchmark RL agents that must adapt.")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def command(name, func, help):
        c = sub.add_parser(name, help=help, description=help)
        c.set_defaults(func=func)
        return c

    def store_option(c):
        c.add_argument("--store", help="results database: an SQLite file path or sqlite:///PATH, or a shared "
                                        "postgresql://USER@HOST/DB (default .benchsuite/results.sqlite or "
                                        "$BENCHSUITE_STORE)")

    c = command("list", cmd_list, "list registered tasks, algorithms and metrics")
    c.add_argument("kind", nargs="?", default="all", choices=["all", "tasks", "algorithms", "metrics"])
    c = command("show", cmd_show, "print a task's card: protocols, budgets, published numbers, choices")
    c.add_argument("task")
    command("plugins", cmd_plugins, "list loaded plugins, their versions and what each registered")

    c = command("evaluate", cmd_evaluate, "train and evaluate algorithms on tasks; record every cell")
    c.add_argument("--algorithm", "--plugin", "-p", dest="algorithm", required=True,
                   help="algorithm id(s), comma-separated, or all (--plugin: the same, as in `evaluate --plugin rma`)")
    c.add_argument("--task", "-t", help="task id(s), comma-separated, or all (default: every task)")
    c.add_argument("--protocol", help="protocol name(s), comma-separated (default: all of the task's)")
    c.add_argument("--budget", "-b", help="budget name (default: the task's default budget)")
    c.add_argument("--seeds", type=int, help="number of seeds 0..N-1 (default: the budget's)")
    c.add_argument("--seed", type=int, action="append", help="run exactly this seed (repeatable)")
    c.add_argument("--interface", help="action interface(s), comma-separated, or all: each task's every one "
                                       "(default: each algorithm's own)")
    c.add_argument("--regime", help="observation regime(s), comma-separated: the task's own ablations such as "
                                    "no-obstacle-obs (default: each algorithm's own)")
    c.add_argument("--table", help="a named hyper-parameter table instead of each algorithm's default (e.g. zoo: "
                                   "rl-baselines3-zoo's PPO on cheetah); its rows are labelled 'ppo (zoo)'")
    c.add_argument("--workers", "-w", type=int, help="cells run in parallel, one process each (default 1; with "
                                                     "--executor ray: as many as the cluster has CPUs for)")
    c.add_argument("--executor", choices=["local", "ray"], default="local",
                   help="local: worker processes on this machine; ray: one Ray task per cell (pip install "
                        "'benchsuite[ray]'), on a local Ray instance or the cluster at --address")
    c.add_argument("--address", help="with --executor ray: the cluster (auto, HOST:6379 or ray://HOST:10001)")
    c.add_argument("--retries", type=int, help="with --executor ray: tries again for a cell whose worker died "
                                               "(default 1)")
    c.add_argument("--timeout", type=float, help="seconds per cell before it is killed (default: the budget's)")
    c.add_argument("--memory-limit", type=float, metavar="MB", help="address-space limit per cell; a cell beyond it "
                                                                   "fails with that reason (default: the budget's, else none)")
    c.add_argument("--render", action="store_true", help="also save a GIF of one evaluation episode per run, for "
                                                         "tasks that render (into media/ beside the store)")
    c.add_argument("--checkpoint-every", type=float, metavar="MIN",
                   help="save each cell's training state every MIN minutes (beside the store), so that a cell "
                        "killed mid-training continues from there when rerun (plugins that save through their "
                        "TrainContext: those built on benchsuite.sb3.train, and rma)")
    c.add_argument("--dry-run", action="store_true", help="print the cells that would run, their training steps "
                                                          "and a time estimate from recorded runs; run nothing")
    c.add_argument("--eval-secret", metavar="FILE", help="score on a private evaluation split: the secret in FILE "
                   f"(or ${splits.VARIABLE}) is mixed into every protocol's evaluation contexts and episode seeds; "
                   "records name the split by a hash of it (see docs/security.md)")
    store_option(c)

    c = command("rescore", cmd_rescore, "evaluate recorded runs' stored policies on another protocol of their task, "
                                        "without retraining; the new records name the run they rescored")
    c.add_argument("--protocol", required=True, help="protocol name(s) to evaluate on, comma-separated")
    c.add_argument("--task", "-t", help="only runs of this task")
    c.add_argument("--algorithm", "--plugin", "-p", dest="algorithm", help="only runs of this algorithm")
    c.add_argument("--budget", "-b", help="only runs at this budget")
    c.add_argument("--seed", type=int, action="append", help="only runs of this seed (repeatable)")
    c.add_argument("--results", help="also rescore the committed runs in this folder of JSON lines (their policies "
                                     "in policies/ beside it), e.g. leaderboard/results")
    c.add_argument("--workers", "-w", type=int, help="policies evaluated in parallel, one process each (default 1)")
    c.add_argument("--dry-run", action="store_true", help="list the runs that would be rescored; run nothing")
    store_option(c)

    c = command("runs", cmd_runs, "list recorded runs, or show one in full")
    c.add_argument("action", nargs="?", choices=["list", "show"], default="list")
    c.add_argument("key", nargs="?", help="with `show`: the run's key (its fingerprint segment may be left out "
                                          "where one run matches)")
    c.add_argument("--task")
    c.add_argument("--algorithm")
    c.add_argument("--status", choices=["ok", "failed", "timeout"])
    for name in ("protocol", "budget", "regime", "interface"):
        c.add_argument(f"--{name}")
    store_option(c)

    c = command("export", cmd_export, "write the store's successful runs to JSON lines, one file per task")
    c.add_argument("--out", default=str(RESULTS_DIR), help=f"folder (default {RESULTS_DIR})")
    c.add_argument("--task")
    c.add_argument("--no-policies", action="store_true", help="leave the runs' stored policies in the store (the "
                   "exported runs then cannot be rescored from the leaderboard's folder)")
    store_option(c)
    c = command("import", cmd_import, "validate JSON-lines results and add them to the store")
    c.add_argument("files", nargs="+")
    store_option(c)

    c = command("store", cmd_store, "upgrade a results database to this benchsuite's schema (Alembic migrations)")
    c.add_argument("action", choices=["upgrade"])
    store_option(c)

    c = command("leaderboard", cmd_leaderboard, "render the leaderboard from recorded results")
    c.add_argument("--results", default=str(RESULTS_DIR), help=f"recorded JSON lines (default {RESULTS_DIR})")
    c.add_argument("--store", help="also include this store's successful runs")
    c.add_argument("--out", default="leaderboard", help="output folder (default leaderboard)")
    c.add_argument("--check", action="store_true", help="exit 1 if the files in --out are stale (with a diff summary)")
    c.add_argument("--task", help="only these task(s), comma-separated (e.g. a page of one task into another --out)")

    c = command("compare", cmd_compare, "compare two algorithms' recorded runs on a task: intervals, difference, "
                                        "probability of improvement")
    c.add_argument("a", help="algorithm id")
    c.add_argument("b", help="algorithm id")
    c.add_argument("--task", "-t", required=True)
    c.add_argument("--protocol", help="default: the task's main protocol")
    c.add_argument("--budget", "-b", help="default: the largest budget both have recorded")
    c.add_argument("--interface", help="default: each algorithm's own")
    c.add_argument("--regime", help="default: each algorithm's own (e.g. no-obstacle-obs for an ablation)")
    c.add_argument("--split", help="a private evaluation split's runs (private-…, as their records name it) "
                                   "instead of the public split's")
    c.add_argument("--results", default=str(RESULTS_DIR), help=f"recorded JSON lines (default {RESULTS_DIR})")
    c.add_argument("--store", help="also include this store's successful runs")

    c = command("reproduce", cmd_reproduce, "each source's published numbers and claims beside our recorded rows, "
                                            "with a verdict computed from the records")
    c.add_argument("--source", help="only this source document's lines (000, 001, 002 or 003)")
    c.add_argument("--results", default=str(RESULTS_DIR), help=f"recorded JSON lines (default {RESULTS_DIR})")
    c.add_argument("--store", help="also include this store's successful runs")
    c.add_argument("--missing", action="store_true", help="instead: the cells its rows still lack at their budget's "
                                                         "seeds, their estimated time, and the commands that run them")

    c = command("new-plugin", cmd_new_plugin, "scaffold a third-party algorithm (or --task) plugin package")
    c.add_argument("name", nargs="?", help="algorithm id, e.g. my-algo")
    c.add_argument("--task", metavar="NAME", help="scaffold a task plugin instead (a randomized Pendulum), its id "
                                                  "NAME-v0, e.g. my-pendulum")
    c.add_argument("--dir", default=".", help="parent folder (default: here)")
    return p


def main(argv: list[str] | None = None) -> int:
    splits.take_from_environment()  # before any child process (the plugins' registration) could inherit it
    args = parser().parse_args(argv)
    if args.command == "runs" and args.action == "show" and not args.key:
        err.print("error: `benchsuite runs show` needs a KEY; `benchsuite runs` lists them")
        return 2
    try:
        if args.command != "new-plugin":
            plugins.start()  # the plugins load in a process of their own, on another core, while
            command = f"{args.command} --dry-run" if args.command == "evaluate" and args.dry_run else args.command
            for module in PRELOAD.get(command, ()):  # this one imports what its command needs
                importlib.import_module(f"benchsuite.{module}")
        if args.command not in ("plugins", "new-plugin"):
            _warn_problems()
        with plugins.sealed_while():  # no plugin's code runs in the process that writes the store
            return args.func(args)
    except BenchsuiteError as exc:
        err.print(f"[red]error:[/] {escape(str(exc))}", soft_wrap=True)  # one line, however long
        return 2
    except OSError as exc:  # a folder we were told to write into that cannot be written, a full disk
        if exc.errno == errno.ENOSPC:
            err.print("[red]error:[/] no space left on device; the file being written keeps its previous content: "
                      "free some space and run the command again", soft_wrap=True)
            return 2
        if exc.filename is None:
            raise
        flag = "--dir" if args.command == "new-plugin" else "--out"
        err.print(f"[red]error:[/] cannot write {escape(str(exc.filename))}: {escape(exc.strerror or str(exc))}; "
                  f"choose a writable {flag}", soft_wrap=True)
        return 2


if __name__ == "__main__":
    sys.exit(main())
