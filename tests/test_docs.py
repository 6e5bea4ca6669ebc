"""The documents' figures against docs/figures.json, and the file against fresh runs.

Three layers, so a drift says where it is:

1. every generated table and sentence of README.md, models/README.md and docs/*.md is
   exactly what ``docs/figures.py`` renders from the stored values (no runs);
2. a fresh measurement of every deterministic figure agrees with the stored value
   within the tolerance stored beside it (``rel_tol``: 2 % by default, 10 % for
   differences at rounding level); the 60 s open-loop fluid rows and the package's own
   commands (``comparison``, ``calibration``) are re-run under ``-m slow``;
3. every timing figure is listed with a benchmark that exists and prints that
   quantity, and the day it was measured; extrapolated figures say so.

When a check fails after a change of the code: ``python docs/figures.py --write``
re-measures, stores and rewrites the documents (then review the diff).
"""

from __future__ import annotations

import ast
import importlib.util
import math
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("auv_docs_figures", ROOT / "docs" / "figures.py")
figures = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = figures
_spec.loader.exec_module(figures)

DATA = figures.load()
STORED = {k: e["value"] for k, e in DATA["figures"].items()}
# Re-run under -m slow: the 60 s fluid open loops, and the 6-DOF agreement (~50 s; the
# same bounds are asserted by tests/test_six_dof.py in the default run).
SLOW_GROUPS = ("fluid-open-loop", "six_dof")
DEFAULT_GROUPS = tuple(g for g in figures.GROUPS if g not in SLOW_GROUPS)
DOCUMENTS = ["README.md", "models/README.md", *sorted(
    str(p.relative_to(ROOT)) for p in (ROOT / "docs").glob("*.md"))]


def _text(path: str) -> str:
    return (ROOT / path).read_text(encoding="utf-8")


def _flat(value) -> list[float]:
    return [float(x) for x in (value if isinstance(value, list) else [value])]


def _disagreements(fresh: dict, names) -> list[str]:
    bad = []
    for name in names:
        entry = DATA["figures"][name]
        new, old = _flat(fresh[name]), _flat(entry["value"])
        if len(new) != len(old):
            bad.append(f"{name}: {len(new)} values, {len(old)} stored")
            continue
        tol = entry["rel_tol"]
        for i, (a, b) in enumerate(zip(new, old, strict=True)):
            if not abs(a - b) <= tol * abs(b):
                bad.append(f"{name}[{i}]: measured {a:.6g}, stored {b:.6g} (rel_tol {tol:g}; "
                           f"printed by {entry['command']})")
    return bad


# --- 1. the documents against the stored figures (no runs) ---------------------------
@pytest.mark.parametrize("name", sorted(figures.TABLES))
def test_generated_table_is_the_stored_figures(name):
    doc, render = figures.TABLES[name]
    block = figures.read_block(_text(doc), name)
    assert block is not None, f"{doc} has no <!-- figures:{name} --> block"
    assert block == render(STORED), (
        f"{doc}, block {name}, differs from docs/figures.json: python docs/figures.py --render")


@pytest.mark.parametrize("name", sorted(figures.SENTENCES))
def test_sentence_carries_the_stored_figures(name):
    doc, render = figures.SENTENCES[name]
    text = render(STORED)
    assert figures.find_sentence(_text(doc), text), f"{doc} no longer says {text!r}"


def test_every_stored_figure_has_a_tolerance_and_a_command():
    for name, entry in DATA["figures"].items():
        assert figures.group_of(name) in figures.GROUPS, name
        assert entry["rel_tol"] == figures.tolerance_of(name), name
        assert entry["command"] == figures.COMMANDS[figures.group_of(name)], name


def test_every_stored_figure_is_printed_in_a_document():
    used = set()

    class Spy(dict):
        def __getitem__(self, key):
            used.add(key)
            return super().__getitem__(key)

    spy = Spy(STORED)
    for _, render in [*figures.TABLES.values(), *figures.SENTENCES.values()]:
        render(spy)
    internal = {"study.boundary_layer", "fluid.calibration.iterations", "study.pd.final_error",
                "study.sat.final_error"}
    assert set(STORED) - used - internal == set()


@pytest.mark.parametrize("doc", DOCUMENTS)
def test_documents_stay_inside_the_repository(doc):
    text = _text(doc)
    design_note = r"\bS" + r"PEC\b"  # the internal design note's name, spelt apart here
    for pattern in (design_note, r"shared/", r"/work/", r"[Ii]ssue \d", r"#\d{2,}"):
        assert not re.search(pattern, text), f"{doc} mentions {pattern!r}"


def test_linked_documents_exist():
    for doc in DOCUMENTS:
        base = (ROOT / doc).parent
        for target in re.findall(r"\]\(([^)#\s]+)\)", _text(doc)):
            if "://" not in target:
                assert (base / target).exists(), f"{doc} links to missing {target}"


# --- 2. the stored figures against fresh runs ----------------------------------------
@pytest.fixture(scope="module")
def fresh() -> dict:
    return figures.measure(DEFAULT_GROUPS)  # ~15 s on an idle 2-core machine


def test_fresh_measurements_agree_with_the_stored_figures(fresh):
    expected = {k for k in STORED if figures.group_of(k) in DEFAULT_GROUPS}
    assert set(fresh) == expected
    names = [k for k in sorted(fresh) if math.isfinite(DATA["figures"][k]["rel_tol"])]
    bad = _disagreements(fresh, names)
    assert not bad, "figures drifted (python docs/figures.py --write):\n" + "\n".join(bad)


def test_coriolis_power_is_rounding(fresh):
    coriolis, damping = fresh["readings.coriolis_power"]
    assert coriolis <= 1e-12 * damping


def test_cross_validation_within_the_stated_tolerances(fresh):
    assert max(fresh["crossval.open loop"][:2]) < 1e-9
    assert max(fresh["crossval.hybrid"][:2] + fresh["crossval.fsmc"][:2]) < 1e-6


@pytest.mark.slow
def test_fluid_open_loop_rows_agree():
    fresh = figures.measure(("fluid-open-loop",))
    bad = _disagreements(fresh, sorted(fresh))
    assert not bad, "\n".join(bad)


def _rows(markdown: str) -> dict[str, list[float]]:
    rows = {}
    for line in markdown.splitlines():
        if not line.startswith("| "):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        try:
            rows[cells[0]] = [float(c) for c in cells[1:]]
        except ValueError:
            continue
    return rows


@pytest.mark.slow
def test_the_package_commands_print_the_documented_tables(capsys):
    """The literal commands the documents name (the default run uses the same calls)."""
    from auv_mujoco.studies import comparison, fluid_table

    comparison.main([])
    printed = _rows(capsys.readouterr().out)
    documented = _rows(figures.read_block(_text("docs/mujoco.md"), "crossval-detail"))
    for label, values in printed.items():
        doc_label = next(k for k in documented if k.split()[:2] == label.split()[:2])
        for a, b in zip(values[1:], documented[doc_label][1:], strict=True):
            assert abs(a - b) <= figures.ROUNDING_REL_TOL * abs(b), (label, a, b)
    printed = _rows(fluid_table.measure())
    documented = _rows(figures.read_block(_text("docs/mujoco.md"), "fluid"))
    assert set(printed) == set(documented)
    for label, values in printed.items():
        for a, b in zip(values, documented[label], strict=True):
            assert abs(a - b) <= figures.REL_TOL * abs(b) + 1e-12, (label, a, b)


# --- 3. timing figures ---------------------------------------------------------------
def _printed_strings(path: Path) -> str:
    """The literal text of every ``print(...)`` call of a benchmark (f-string parts too)."""
    parts = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "print":
            parts += [n.value for n in ast.walk(node)
                      if isinstance(n, ast.Constant) and isinstance(n.value, str)]
    return "\n".join(parts)


def _paragraph(text: str, span: tuple[int, int]) -> str:
    start = text.rfind("\n\n", 0, span[0])
    end = text.find("\n\n", span[1])
    return text[start + 1 if start >= 0 else 0: end if end >= 0 else len(text)]


@pytest.mark.parametrize("entry", DATA["timings"], ids=lambda e: e["text"][:40])
def test_timing_figure_names_a_benchmark_that_prints_it(entry):
    text = _text(entry["doc"])
    span = figures.find_sentence(text, entry["text"])
    assert span, f"{entry['doc']} no longer says {entry['text']!r}"
    bench = ROOT / entry["benchmark"]
    assert bench.is_file(), entry["benchmark"]
    assert entry["prints"] in _printed_strings(bench), (
        f"{entry['benchmark']} prints no {entry['prints']!r}")
    assert re.fullmatch(r"\d{4}-\d{2}-\d{2}", entry["measured"])
    assert entry["measured"] in _paragraph(text, span) or entry["measured"] in text
    if entry["extrapolated"]:
        assert "extrapolat" in _paragraph(text, span), f"{entry['text']!r} not labelled"
        assert "extrapolat" in bench.read_text(encoding="utf-8")


def _numbers(text: str) -> set[str]:
    return set(re.findall(r"\d+(?:[.,]\d+)*", text))


def test_every_speed_table_figure_is_listed():
    """Each row of the README's speed table: an existing benchmark, the day it was
    measured, and every number of its measurement listed in docs/figures.json."""
    section = _text("README.md").split("## Speed", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| `benchmarks/")]
    assert len(rows) >= 6
    for line in rows:
        bench, _, measured, when = (c.strip() for c in line.strip().strip("|").split(" | "))
        bench = bench.strip("`")
        assert (ROOT / bench).is_file(), bench
        entries = [e for e in DATA["timings"] if e["benchmark"] == bench
                   and e["doc"] == "README.md"]
        assert entries and {e["measured"] for e in entries} == {when}, bench
        listed = set().union(*(_numbers(e["text"]) for e in entries))
        assert _numbers(measured) - listed == set(), f"{bench}: unlisted figures"


def test_mujoco_speed_section_is_dated_and_listed():
    section = _text("docs/mujoco.md").split("## Speed", 1)[1].split("\n## ", 1)[0]
    prose = re.sub(r"```.*?```", "", section, flags=re.S)
    entries = [e for e in DATA["timings"] if e["doc"] == "docs/mujoco.md"]
    assert all(e["measured"] in section for e in entries)
    listed = set().union(*(_numbers(e["text"]) for e in entries))
    allowed = {"3", "1", "20000", "256", "2", "0.7"} | _numbers("2026-12-13 4.0.1 RK4")
    assert _numbers(prose) - listed - allowed == set()
    out = _printed_strings(ROOT / "benchmarks" / "bench_mujoco.py")
    assert "compiled closed loop / raw mj_step" in out and "steps per loop" in out


@pytest.mark.slow
def test_six_dof_agreement_agrees_with_the_stored_figures():
    fresh = figures.measure(("six_dof",))
    bad = _disagreements(fresh, sorted(fresh))
    assert not bad, "figures drifted (python docs/figures.py --write):\n" + "\n".join(bad)


def test_the_testing_reference_lists_every_test_file():
    """docs/testing.md's table names each test file with its docstring's first paragraph."""
    import ast

    text = _text("docs/testing.md")
    for path in sorted((ROOT / "tests").glob("test_*.py")):
        doc = ast.get_docstring(ast.parse(path.read_text())) or ""
        first = " ".join(doc.split("\n\n")[0].split())
        assert f"| `tests/{path.name}` | {first} |" in text, path.name
