"""The scenario-key reference, generated from the configuration dataclasses' docstrings.

The "Scenario keys" section of ``docs/scenarios.md`` is this module's output (a test keeps them
equal), so a key is documented exactly where it is defined. Regenerate it with
``python -m antpath.scenarios.config.keys --write docs/scenarios.md``.
"""

from __future__ import annotations

import dataclasses
import inspect
import re

from antpath.scenarios.config.scenario import ARRAYS, TABLES

_TOP = [
    ("name", "file stem", "Names the output files (`recordings/<name>.rrd`, `.json`)."),
    ("description", '""', "One line shown by `antpath list`."),
    ("seed", "0", "Seed of the run's random generators; `--seed` overrides it."),
]


def _param_docs(cls: type) -> dict[str, str]:
    """Map each documented parameter name to its one-paragraph description."""
    doc = inspect.getdoc(cls) or ""
    m = re.search(r"^Parameters\n-+\n(.*?)(?:^\w[^\n]*\n-+\n|\Z)", doc, re.S | re.M)
    if not m:
        return {}
    out: dict[str, str] = {}
    names: list[str] = []
    for line in m.group(1).splitlines():
        if line and not line.startswith(" "):
            names = [n.strip() for n in line.split(":")[0].split(",")]
            for n in names:
                out[n] = ""
        elif line.strip():
            for n in names:
                out[n] = (out[n] + " " + line.strip()).strip()
    return out


def _default(f: dataclasses.Field) -> str:  # type: ignore[type-arg]
    if f.default is not dataclasses.MISSING:
        v = f.default
        if v is None:
            return "none"
        if isinstance(v, tuple):
            return str(list(v)).replace("'", '"')
        if isinstance(v, bool):
            return str(v).lower()
        if isinstance(v, str):
            return f'"{v}"'
        return repr(v)
    return "required"


def reference_markdown() -> str:
    """Markdown tables of every scenario key: default and meaning."""
    parts = ["| key | default | meaning |", "|---|---|---|"]
    parts += [f"| `{k}` | {d} | {m} |" for k, d, m in _TOP]
    lines = ["\n".join(parts)]
    sections = [(f"[{t}]", t, c) for t, c in TABLES.items()]
    sections += [(f"[[{t}]]", t, c) for t, c in ARRAYS.items()]
    for title, table, cls in sections:
        docs = _param_docs(cls)
        rows = ["| key | default | meaning |", "|---|---|---|"]
        for f in dataclasses.fields(cls):
            if not f.init:
                continue
            meaning = docs.get(f.name, "").replace("``", "`").replace("|", "\\|")
            rows.append(f"| `{table}.{f.name}` | {_default(f)} | {meaning} |")
        lines.append(f"`{title}`\n\n" + "\n".join(rows))
    return "\n\n".join(lines) + "\n"


def undocumented() -> list[str]:
    """Keys whose dataclass docstring has no description (a test keeps this empty)."""
    missing = []
    for table, cls in {**TABLES, **ARRAYS}.items():
        docs = _param_docs(cls)
        missing += [
            f"{table}.{f.name}" for f in dataclasses.fields(cls) if f.init and not docs.get(f.name)
        ]
    return missing


_BLOCK = re.compile(r"<!-- keys:begin -->\n.*?<!-- keys:end -->", re.S)


def readme_with_reference(text: str) -> str:
    """``text`` (``docs/scenarios.md``) with its keys block replaced by the generated table."""
    block = "<!-- keys:begin -->\n" + reference_markdown() + "<!-- keys:end -->"
    return _BLOCK.sub(lambda _: block, text)


if __name__ == "__main__":
    import sys
    from pathlib import Path

    if sys.argv[1:2] == ["--write"]:
        readme = Path(sys.argv[2] if len(sys.argv) > 2 else "docs/scenarios.md")
        readme.write_text(readme_with_reference(readme.read_text()))
    else:
        print(reference_markdown(), end="")
