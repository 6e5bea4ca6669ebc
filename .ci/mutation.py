#!/usr/bin/env python3
"""Mutation testing of the control laws and the model (no dependencies).

Copies the tracked files (``git ls-files``) into temporary directories, one per job,
applies ONE mutation at a time to a chosen module there, runs a fast test subset there
(``pytest -x`` with a timeout, ``NUMBA_CACHE_DIR`` inside the copy) and reports per
module: mutants, killed, survived (line and mutation of each), timeouts, kill rate.
The checkout itself is never written to.

    nice -n 10 python .ci/mutation.py                       # every default module
    nice -n 10 python .ci/mutation.py --max-mutants 20 --seed 1 --jobs 2
    python .ci/mutation.py --modules auv_mujoco/dynamics.py --list

Mutations (AST, one node each): ``+ <-> -``, ``* <-> /``, ``** -> *``, ``+= <-> -=``,
``< <-> <=``, ``> <-> >=``, ``== <-> !=``, ``is <-> is not``, ``in <-> not in``, a
comparison or ``if`` condition negated, ``and <-> or``, unary minus removed, an assigned
or returned value negated, a number ``c -> c + 1`` (so ``0 -> 1``), ``True <-> False``,
``abs(x) -> x``, ``np.clip(x, ..) -> x``, ``sign(x) -> 1.0``, ``min <-> max``, and an early
``return`` at the top of a function that returns nothing. Docstrings, strings,
annotations, decorators and ``raise`` statements are left alone, as is a line marked
``# pragma: no mutate``. The mutated node is re-emitted with ``ast.unparse`` in place of
its source span, so the rest of the file keeps its text.

The kill rate counts a timeout as detected: (killed + timeouts) / mutants.
"""

from __future__ import annotations

import argparse
import ast
import copy
import os
import queue
import random
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_MODULES = ["auv_mujoco/controllers/*.py", "auv_mujoco/dynamics.py",
                   "auv_mujoco/fractional/*.py", "auv_mujoco/mujoco/hydrodynamics.py",
                   "auv_mujoco/laws/*.py", "auv_mujoco/mujoco/capi.py",
                   "auv_mujoco/current.py", "auv_mujoco/mujoco/free.py"]
LAWS = ["tests/test_controllers.py"]
MODEL = ["tests/test_dynamics.py", "tests/test_reference.py"]
GL = ["tests/test_fractional.py", "tests/test_fast_gl.py"]
MUJOCO = ["tests/test_hydrodynamics.py"]
# The 6-DOF laws by hand and the engines against each other (pure loops: no kernel to
# recompile per mutant).
SIX = [f"tests/test_six_dof.py::{name}" for name in (
    "test_surge_alone_is_table1_damping", "test_planar_terms_are_eq_2",
    "test_restoring_moment_is_b_bg_sin_phi_and_theta", "test_net_buoyancy_lifts_along_earth_z",
    "test_current_enters_as_relative_velocity", "test_thrust_line_below_the_cg_pitches",
    "test_attitude_regulator_by_hand", "test_euler_quaternion_round_trip_and_unwrap",
    "test_roll_oscillates_at_the_metacentric_frequency", "test_energy_decays_without_forces",
    "test_mujoco_agrees_with_the_analytic_model_open_loop",
    "test_planar_vehicle_in_a_current_agrees_across_engines",
    "test_mujoco_turns_a_free_joint_as_the_analytic_step",
    "test_gauss_markov_current_is_seeded_and_has_its_statistics",
    "test_bad_6dof_options_name_the_field", "test_quaternion_step_normalises_its_input",
    "test_fluid_mode_leaves_the_inertia_and_the_motors_to_mujoco",
    "test_fluid_mode_applies_buoyancy_at_the_centre_of_buoyancy_and_e",
    "test_current_bounds_and_the_first_steps", "test_the_observed_velocity_is_the_state_s",
    "test_gauss_markov_steps_by_hand", "test_each_axis_damps_linearly_plus_quadratically",
    "test_the_heading_stays_continuous_past_pi",
    "test_a_new_6dof_engine_holds_no_disturbance_and_no_current")]
DEFAULT_TESTS = {  # module (prefix) -> the fast subset that should kill its mutants
    "auv_mujoco/controllers/gains.py": LAWS + ["tests/test_validation.py"],
    "auv_mujoco/controllers/": LAWS,
    "auv_mujoco/dynamics.py": MODEL + LAWS,
    "auv_mujoco/fractional/": GL,
    "auv_mujoco/mujoco/hydrodynamics.py": MUJOCO,
    "auv_mujoco/mujoco/capi.py": MUJOCO + ["tests/test_concurrency.py"],
    "auv_mujoco/laws/hydro.py": MUJOCO + SIX,  # both families' applied terms
    "auv_mujoco/laws/jit.py": ["tests/test_laws.py"],
    "auv_mujoco/laws/free.py": SIX,
    "auv_mujoco/current.py": SIX,
    "auv_mujoco/mujoco/free.py": SIX,
    "auv_mujoco/laws/": MODEL + ["tests/test_fractional.py"] + LAWS,
    "auv_mujoco/mujoco/families.py": ["tests/test_vehicle_engines.py",
                                      "tests/test_mujoco_engine.py",
                                      "tests/test_vehicle_surfaces.py"],
    "auv_mujoco/vehicles/__init__.py": ["tests/test_vehicle_identity.py",
                                        "tests/test_vehicle_engines.py", "tests/test_howto.py"],
    "auv_mujoco/vehicles/": ["tests/test_option_table.py"],
    "auv_mujoco/tune/masking.py": ["tests/test_tune_postgres.py"],
    "auv_mujoco/runconfig.py": ["tests/test_option_table.py", "tests/test_runconfig.py"],
}
FALLBACK_TESTS = MODEL + GL + LAWS + MUJOCO
SWAP = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult,
        ast.Pow: ast.Mult, ast.FloorDiv: ast.Div, ast.Lt: ast.LtE, ast.LtE: ast.Lt,
        ast.Gt: ast.GtE, ast.GtE: ast.Gt, ast.Eq: ast.NotEq, ast.NotEq: ast.Eq,
        ast.Is: ast.IsNot, ast.IsNot: ast.Is, ast.In: ast.NotIn, ast.NotIn: ast.In,
        ast.And: ast.Or, ast.Or: ast.And}
SYMBOL = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**",
          ast.FloorDiv: "//", ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">=",
          ast.Eq: "==", ast.NotEq: "!=", ast.Is: "is", ast.IsNot: "is not", ast.In: "in",
          ast.NotIn: "not in", ast.And: "and", ast.Or: "or"}
ORDERING = (ast.Lt, ast.LtE, ast.Gt, ast.GtE)
SIGN_NAMES = {"sign", "_sign"}


@dataclass
class Mutant:
    module: str
    index: int  # position of the node in ast.walk order
    kind: str
    line: int
    col: int
    description: str
    outcome: str = ""
    seconds: float = 0.0
    summary: str = ""  # pytest's last line


def _call_name(node: ast.Call) -> str:
    f = node.func
    return f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else ""


def _skipped(tree: ast.Module) -> set[int]:
    """ids of nodes never mutated: docstrings, annotations, decorators, raise, f-strings."""
    skip: set[int] = set()

    def drop(node):
        if node is not None:
            skip.update(id(n) for n in ast.walk(node))

    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) and isinstance(
                body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
            drop(body[0])
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            for d in node.decorator_list:
                drop(d)
            drop(getattr(node, "returns", None))
        if isinstance(node, ast.arg):
            drop(node.annotation)
        if isinstance(node, ast.AnnAssign):
            drop(node.annotation)
        if isinstance(node, (ast.Raise, ast.JoinedStr, ast.Assert)):
            drop(node)
        if isinstance(node, ast.Assign) and any(
                isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets):
            drop(node)
    for node in tree.body:  # index tables `A, B, C = range(3)`: a change only breaks import
        if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Tuple):
            drop(node)
    return skip


def _returns_nothing(fn) -> bool:
    """A procedure with a body to skip (not only a docstring or ``pass``)."""
    real = [st for st in fn.body if not isinstance(st, ast.Pass) and st is not _docstring(fn)]
    nodes = list(ast.walk(fn))
    return bool(real) and not any(
        isinstance(n, ast.Return) and n.value is not None or isinstance(
            n, (ast.Yield, ast.YieldFrom)) for n in nodes)


def _kinds(node, parent) -> list[tuple[str, str]]:
    """(kind, description) of each mutation that applies to ``node``."""
    out = []
    if isinstance(node, ast.BinOp) and type(node.op) in SWAP:
        a, b = SYMBOL[type(node.op)], SYMBOL[SWAP[type(node.op)]]
        out.append(("op", f"{a} -> {b}"))
    elif isinstance(node, ast.AugAssign) and type(node.op) in (ast.Add, ast.Sub):
        a, b = SYMBOL[type(node.op)], SYMBOL[SWAP[type(node.op)]]
        out.append(("op", f"{a}= -> {b}="))
    elif isinstance(node, ast.BoolOp):
        out.append(("op", f"{SYMBOL[type(node.op)]} -> {SYMBOL[SWAP[type(node.op)]]}"))
    elif isinstance(node, ast.Compare) and len(node.ops) == 1 and type(node.ops[0]) in SWAP:
        op = type(node.ops[0])
        out.append(("op", f"{SYMBOL[op]} -> {SYMBOL[SWAP[op]]}"))
        if op in ORDERING:
            out.append(("negate", "comparison negated"))
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        out.append(("unary", "unary minus removed"))
    elif isinstance(node, ast.Constant) and type(node.value) in (int, float):
        out.append(("const", f"{node.value!r} -> {node.value + 1!r}"))
    elif isinstance(node, ast.Constant) and type(node.value) is bool:
        out.append(("const", f"{node.value} -> {not node.value}"))
    elif isinstance(node, ast.Call) and node.args:
        name = _call_name(node)
        if name in ("abs", "clip"):
            out.append(("call", f"{name}(x, ..) -> x"))
        elif name in SIGN_NAMES:
            out.append(("sign", f"{name}(x) -> 1.0"))
        elif name in ("min", "max") and isinstance(node.func, ast.Name):
            out.append(("minmax", f"{name} -> {'max' if name == 'min' else 'min'}"))
    if isinstance(node, (ast.If, ast.IfExp, ast.While)):
        out.append(("cond", "condition negated"))
    if isinstance(node, (ast.Assign, ast.Return)) and isinstance(node.value, ast.BinOp):
        out.append(("neg", "value negated"))
    if isinstance(node, ast.Return) and isinstance(node.value, ast.Tuple):
        out += [(f"elt{i}", f"returned element {i} negated")
                for i, e in enumerate(node.value.elts) if isinstance(e, ast.BinOp)]
    if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name != "__init__" \
            and _returns_nothing(node):
        out.append(("return", f"early return in {node.name}()"))
    return out


def _mutate(node, kind: str):
    """(node to replace, its replacement text) for mutation ``kind`` of ``node``."""
    new = copy.deepcopy(node)
    if kind == "cond":
        return node.test, f"(not ({ast.unparse(node.test)}))"
    if kind == "neg":
        return node.value, f"(-({ast.unparse(node.value)}))"
    if kind.startswith("elt"):
        element = node.value.elts[int(kind[3:])]
        return element, f"(-({ast.unparse(element)}))"
    if kind == "op":
        if isinstance(new, ast.Compare):
            new.ops = [SWAP[type(new.ops[0])]()]
        else:
            new.op = SWAP[type(new.op)]()
    elif kind == "negate":
        new = ast.UnaryOp(ast.Not(), new)
    elif kind == "unary":
        new = new.operand
    elif kind == "const":
        new.value = (not new.value) if type(new.value) is bool else new.value + 1
    elif kind == "call":
        new = new.args[0]
    elif kind == "sign":
        new = ast.Constant(1.0)
    elif kind == "minmax":
        new.func = ast.Name("max" if new.func.id == "min" else "min", ast.Load())
    if isinstance(node, ast.stmt):  # an augmented assignment: one line, no parentheses
        return node, ast.unparse(new)
    return node, f"({ast.unparse(new)})"


def _nodes(tree):
    parents = {}
    for node in ast.walk(tree):
        for child in ast.iter_child_nodes(node):
            parents[id(child)] = node
    return list(ast.walk(tree)), parents


def discover(module: str, source: str) -> list[Mutant]:
    tree = ast.parse(source)
    skip = _skipped(tree)
    lines = source.splitlines()
    nodes, parents = _nodes(tree)
    found = []
    for index, node in enumerate(nodes):
        if id(node) in skip or not hasattr(node, "lineno"):
            continue
        if "pragma: no mutate" in lines[node.lineno - 1]:
            continue
        for kind, description in _kinds(node, parents.get(id(node))):
            found.append(Mutant(module, index, kind, node.lineno, node.col_offset + 1,
                                description))
    return found


def apply(source: str, mutant: Mutant) -> str:
    """``source`` with the mutant's node replaced by its mutated, unparsed copy."""
    tree = ast.parse(source)
    node = _nodes(tree)[0][mutant.index]
    data = source.encode()  # AST column offsets count UTF-8 bytes
    starts = [0]
    for line in data.splitlines(keepends=True):
        starts.append(starts[-1] + len(line))
    if mutant.kind == "return":  # a bare `return` first (after the docstring)
        body, doc = node.body, _docstring(node)
        if doc is not None and len(body) == 1:
            at, indent = starts[doc.end_lineno], doc.col_offset
        else:
            first = body[1] if doc is not None else body[0]
            line = min([first.lineno] + [d.lineno for d in getattr(first, "decorator_list", [])])
            at, indent = starts[line - 1], first.col_offset
        mutated = data[:at] + (" " * indent + "return\n").encode() + data[at:]
    else:
        target, text = _mutate(node, mutant.kind)
        begin = starts[target.lineno - 1] + target.col_offset
        end = starts[target.end_lineno - 1] + target.end_col_offset
        mutated = data[:begin] + text.encode() + data[end:]
    mutated = mutated.decode()
    ast.parse(mutated)  # fails loudly on a bad splice
    return mutated


def _docstring(fn):
    first = fn.body[0]
    if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(
            first.value.value, str):
        return first
    return None


def tests_for(module: str, override: list[str] | None) -> list[str]:
    if override:
        return override
    for prefix, tests in DEFAULT_TESTS.items():
        if module.startswith(prefix):
            return tests
    return FALLBACK_TESTS


class Worker:
    """One copy of the tracked tree, reused for mutant after mutant."""

    def __init__(self, base: Path, files: list[str]):
        self.repo = base / "repo"
        for name in files:
            target = self.repo / name
            target.parent.mkdir(parents=True, exist_ok=True)
            if (ROOT / name).is_file():
                shutil.copy2(ROOT / name, target)
        self.cache = base / "numba-cache"  # valid while the numba modules are unmutated
        self.scratch = base / "numba-mutant"  # fresh for a mutant of a numba module

    def env(self, numba_cache: Path, bytecode: bool) -> dict:
        env = dict(os.environ, PYTHONPATH=str(self.repo), NUMBA_CACHE_DIR=str(numba_cache))
        env.setdefault("MUJOCO_GL", "egl")
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        if not bytecode:
            env["PYTHONDONTWRITEBYTECODE"] = "1"
        return env

    def pytest(self, tests, env, timeout) -> tuple[str, float, str]:
        # -n 0: one process per mutant (the default run's two xdist workers and their
        # loop warm-up would multiply the cost of every mutant)
        cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-n", "0", "-p",
               "no:cacheprovider", *tests]
        start = time.monotonic()
        try:
            proc = subprocess.run(cmd, cwd=self.repo, env=env, timeout=timeout,
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        except subprocess.TimeoutExpired:
            return "timeout", time.monotonic() - start, ""
        outcome = {0: "survived", 5: "no tests"}.get(proc.returncode, "killed")
        lines = proc.stdout.decode(errors="replace").strip().splitlines() or [""]
        return outcome, time.monotonic() - start, lines[-1].strip("= ")

    def baseline(self, tests) -> float:
        env = self.env(self.cache, bytecode=True)
        probe = subprocess.run(
            [sys.executable, "-c", "import auv_mujoco; print(auv_mujoco.__file__)"],
            cwd=self.repo, env=env, capture_output=True, text=True)
        if not probe.stdout.strip().startswith(str(self.repo)):
            sys.exit(f"the copy's package is not the one imported: {probe.stdout}{probe.stderr}")
        outcome, seconds, summary = self.pytest(tests, env, timeout=1800)
        if outcome != "survived":
            sys.exit(f"the unmutated copy fails its tests ({outcome}, {summary}): "
                     + " ".join(tests))
        return seconds

    def run(self, mutant: Mutant, source: str, numba_module: bool, tests, timeout) -> None:
        path = self.repo / mutant.module
        stat = path.stat()
        original = path.read_bytes()
        try:
            path.write_text(apply(source, mutant))
            cache = self.scratch if numba_module else self.cache
            if numba_module:
                shutil.rmtree(self.scratch, ignore_errors=True)
            mutant.outcome, mutant.seconds, mutant.summary = self.pytest(
                tests, self.env(cache, False), timeout)
        finally:
            path.write_bytes(original)
            os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))


def _survivors(log: Path) -> set[tuple]:
    """(module, line, column or None, description) of the survivors an output lists."""
    found, inside = set(), False
    for line in log.read_text().splitlines():
        inside = inside or line.startswith("survivors:")
        head = line.strip().split("   | ")[0]
        parts = head.split(": ", 1)
        if not inside or len(parts) != 2 or ":" not in parts[0]:
            continue
        place = parts[0].split(":")
        col = int(place[2]) if len(place) > 2 else None
        found.add((place[0], int(place[1]), col, parts[1]))
    return found


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--modules", nargs="+", default=DEFAULT_MODULES,
                    help="module paths or globs, relative to the repository root")
    ap.add_argument("--tests", nargs="+", help="test files for every module "
                    "(default: a fast subset per module)")
    ap.add_argument("--max-mutants", type=int, help="sample at most N mutants per module "
                    "(the sample depends on --seed and the module only)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the sample (default 0)")
    ap.add_argument("--jobs", type=int, default=2, help="parallel copies (default 2)")
    ap.add_argument("--timeout", type=float, help="seconds per mutant "
                    "(default: 3x the unmutated run + 30)")
    ap.add_argument("--only", metavar="LOG", help="run only the sampled mutants listed as "
                    "survivors in LOG, an earlier output of this script (same --seed and "
                    "--max-mutants), e.g. after adding tests")
    ap.add_argument("--list", action="store_true", help="list the mutants, run nothing")
    args = ap.parse_args(argv)
    if os.getpriority(os.PRIO_PROCESS, 0) < 10:
        os.setpriority(os.PRIO_PROCESS, 0, 10)

    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                           check=True).stdout.split()
    modules = sorted({str(p.relative_to(ROOT)) for pattern in args.modules
                      for p in ROOT.glob(pattern) if p.suffix == ".py"})
    sources = {m: (ROOT / m).read_text() for m in modules}
    only = None if args.only is None else _survivors(Path(args.only))
    plan: dict[str, list[Mutant]] = {}
    for m in modules:
        found = discover(m, sources[m])
        rng = random.Random(f"{args.seed}:{m}")  # a module's sample ignores the others
        plan[m] = (sorted(rng.sample(found, args.max_mutants), key=lambda x: x.index)
                   if args.max_mutants and len(found) > args.max_mutants else found)
        if only is not None:
            plan[m] = [x for x in plan[m] if (m, x.line, x.col, x.description) in only
                       or (m, x.line, None, x.description) in only]
        print(f"{m}: {len(plan[m])} of {len(found)} mutants")
    if args.list:
        for m, mutants in plan.items():
            for x in mutants:
                print(f"  {m}:{x.line}:{x.col}: {x.description}")
        return 0

    todo = [x for mutants in plan.values() for x in mutants]
    test_sets = {m: tests_for(m, args.tests) for m in modules}
    union = list(dict.fromkeys(t for m in modules for t in test_sets[m]))
    numba_modules = {m for m in modules if "cache=True" in sources[m]}
    with tempfile.TemporaryDirectory(prefix="mutation-") as tmp:
        workers = [Worker(Path(tmp) / f"w{k}", files) for k in range(max(1, args.jobs))]
        print(f"baseline (unmutated copies): {' '.join(union)}", flush=True)
        times: list = [None] * len(workers)

        def warm(k):  # also fills each copy's numba cache and bytecode
            try:
                times[k] = workers[k].baseline(union)
            except SystemExit as exc:  # a thread cannot end the process: report below
                times[k] = exc

        warmers = [threading.Thread(target=warm, args=(k,)) for k in range(len(workers))]
        for t in warmers:
            t.start()
        for t in warmers:
            t.join()
        for result in times:
            if not isinstance(result, float):
                sys.exit(str(result))
        base = max(times)
        timeout = args.timeout or 3 * base + 30
        print(f"baseline {base:.1f} s; timeout {timeout:.0f} s; {len(todo)} mutants", flush=True)
        free: queue.Queue[Worker] = queue.Queue()
        for w in workers:
            free.put(w)
        lock, done = threading.Lock(), [0]

        def job(x: Mutant):
            w = free.get()
            try:
                w.run(x, sources[x.module], x.module in numba_modules, test_sets[x.module],
                      timeout)
            finally:
                free.put(w)
            with lock:
                done[0] += 1
                print(f"[{done[0]}/{len(todo)}] {x.outcome:8s} {x.seconds:5.1f} s  "
                      f"{x.module}:{x.line}:{x.col}: {x.description}  [{x.summary}]",
                      flush=True)

        threads = []
        pending: queue.Queue[Mutant] = queue.Queue()
        for x in todo:
            pending.put(x)

        def loop():
            while True:
                try:
                    x = pending.get_nowait()
                except queue.Empty:
                    return
                job(x)

        for _ in workers:
            threads.append(threading.Thread(target=loop))
            threads[-1].start()
        for t in threads:
            t.join()

    print("\nmodule                                  mutants  killed  survived  timeouts  rate")
    total = {"n": 0, "k": 0, "s": 0, "t": 0}
    for m, mutants in plan.items():
        n = len(mutants)
        k = sum(x.outcome == "killed" for x in mutants)
        s = sum(x.outcome == "survived" for x in mutants)
        t = sum(x.outcome == "timeout" for x in mutants)
        for key, v in zip("nkst", (n, k, s, t), strict=True):
            total[key] += v
        rate = f"{100 * (k + t) / n:5.1f}%" if n else "    -"
        print(f"{m:40s} {n:7d} {k:7d} {s:9d} {t:9d}  {rate}")
    n = total["n"]
    rate = f"{100 * (total['k'] + total['t']) / n:5.1f}%" if n else "-"
    print(f"{'total':40s} {n:7d} {total['k']:7d} {total['s']:9d} {total['t']:9d}  {rate}")
    survivors = [x for x in todo if x.outcome in ("survived", "no tests")]
    if survivors:
        print("\nsurvivors:")
        for x in survivors:
            text = sources[x.module].splitlines()[x.line - 1].strip()
            print(f"  {x.module}:{x.line}:{x.col}: {x.description}   | {text}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
