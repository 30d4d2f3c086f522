"""Task cards: a task's own prose plus the tables its spec implies, generated from the spec.

The prose holds the choices made where the source is silent; the tables are generated so the numbers in
the card are the numbers the suite runs."""

from __future__ import annotations

from .contexts import context_sets
from .specs import TaskSpec


def task_card(task: TaskSpec) -> str:
    lines = [f"# {task.id}", "", task.summary, "", task.card.rstrip(), "", "## Protocols", "",
             "| protocol | summary | train | eval | train contexts | eval contexts | context seed | options | train hash | eval hash |",
             "|---|---|---|---|---:|---:|---:|---|---|---|"]
    for p in task.protocols:
        sets = context_sets(task, p)
        options = ", ".join(f"{k}={v}" for k, v in sorted(p.env_kwargs.items()))
        lines.append(f"| `{p.name}` | {p.summary} | {p.train} | {p.eval} | {p.n_train} | {p.n_eval} | "
                     f"{p.context_seed} | {options} | `{sets.train_hash}` | `{sets.eval_hash}` |")
    lines += ["", "## Budgets", "", "| budget | steps | seeds | eval episodes / context | curve points | timeout s | summary |",
              "|---|---|---:|---:|---:|---:|---|"]
    for b in task.budgets:
        steps = b.steps if isinstance(b.steps, int) else ", ".join(f"{k}: {v}" for k, v in b.steps.items())
        curve = f"{b.curve_points}" + ("" if b.curve_contexts is None else f" on {b.curve_contexts} contexts")
        lines.append(f"| `{b.name}` | {steps} | {b.seeds} | {b.eval_episodes} | {curve} | {b.timeout:g} | {b.summary} |")
    if task.context_space.parameters:
        lines += ["", "## Context parameters", "", "| parameter | default | train | test | unit | drawn |",
                  "|---|---:|---|---|---|---|"]
        for q in task.context_space.parameters:
            default = "nominal" if q.default is None else f"{q.default:g}"
            lines.append(f"| {q.name} | {default} | [{q.train[0]:g}, {q.train[1]:g}] | [{q.test[0]:g}, {q.test[1]:g}] | "
                         f"{q.unit} | {'yes' if q.randomized else 'no: evaluation grids only'} |")
    lines += ["", "## Interfaces, regimes, capabilities", "",
              f"- action interfaces: {', '.join(task.interfaces)}; actions: {task.actions}",
              f"- observation regimes: {', '.join(task.regimes)}",
              f"- capabilities: {', '.join(_capability(task, c) for c in sorted(task.capabilities)) or 'none'}",
              f"- metrics: {', '.join(task.metrics)} (primary: {task.primary_metric})",
              f"- references: {'; '.join(_reference(r) for r in task.references) or 'none'}"]
    if task.published:
        lines += ["", "## Published numbers", "", "| protocol | algorithm | mean | SD | seeds | episodes | source | note |",
                  "|---|---|---:|---:|---:|---:|---|---|"]
        for p in task.published:
            lines.append(f"| {p.protocol} | {p.algorithm} | {p.mean} | {'' if p.sd is None else p.sd} | "
                         f"{p.seeds or ''} | {p.episodes or ''} | {p.source} | {p.note} |")
    return "\n".join(lines) + "\n"


def _capability(task, name: str) -> str:
    served = task.capability_interfaces.get(name)
    return name if served is None else f"{name} ({'/'.join(served)} interface only)"


def _reference(r) -> str:
    where = ", ".join(filter(None, (r.protocol, r.interface))) or "every protocol"
    return f"{r.role} {r.score:g} ({r.label}; {where}; {r.source})"
