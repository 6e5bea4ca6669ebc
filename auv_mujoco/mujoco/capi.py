"""The one module that reaches into MuJoCo's process-wide C state.

Two things in MuJoCo are global to a process, not to a model: the ``mjcb_passive``
callback pointer and the ``mju_user_warning`` handler. Everything auv_mujoco does with
them is here.

**Passive callback.** One compiled callback (a numba ``cfunc``) serves any number of
vehicles stepping at once, in any threads: it looks the ``mjData`` it is called with up
in :data:`TABLE`, a fixed table of rows ``(mjData address, 8 buffer addresses, Python
hook, vehicle)``: for the planar vehicle ``&qpos[yaw], &qvel[x, y, yaw],
&qfrc_passive[x, y, yaw], &coefficients[0]``, for the free vehicle (:data:`FREE`)
``&qpos[free], &qvel[free], &qfrc_passive[free]``, unused, ``&coefficients[0]``;
and leaves any other mjData
untouched (MuJoCo's compiler, for one, steps mjData of its own). A vehicle holds a row
only while it steps (:func:`passive_hook`, entered once per run); rows are claimed and
released under a lock. While at least one vehicle is active the callback is installed;
the one that was there before is put back when the last vehicle ends, and is called
meanwhile for every mjData that is not ours if it is a C function (a ``ctypes``
pointer). A *Python* callback set by other code cannot be shared that way (MuJoCo's
bindings cannot call it for mjData they did not create): stepping a vehicle then is a
clear error rather than a silent change of someone else's physics.

A vehicle with the Python reference callback (``passive="python"``) is a row whose hook
is a ``ctypes`` function; the compiled callback calls it for that mjData only. An
exception inside it (Ctrl-C included) is kept and re-raised after the step.

Why this is safe under threads: a row is written only by the thread that claims it,
before that thread's first step with it, and its mjData address is written last and
cleared first; every other thread compares the address with its own live mjData, which
no other row can hold. Installation and removal are counted under one lock, so a run
ending never removes the callback under another run. Tested on MuJoCo 4.0 and 4.1
(Python bindings 4.0.1 and 4.1.0, Linux x86_64); the callback needs only
``mujoco.set_mjcb_passive``.

**Warnings.** While any run is active MuJoCo's warnings go to :func:`_on_warning` (logged,
kept per thread for the error the run raises: :func:`last_warning`); the handler that was
there before is restored when the last run ends.

The C function ``mj_step`` that compiled loops call is found by :mod:`.library`.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import logging
import threading

import mujoco
import numpy as np

from auv_mujoco.laws.hydro import (
    COEF_NAMES,
    FREE_COEF_NAMES,
    applied_force,
    applied_force_current,
    applied_force_free,
)

__all__ = ["CAPACITY", "FREE", "HOOK", "PLANAR", "ROW", "TABLE", "active_vehicles", "address",
           "c_call", "last_warning", "passive_hook", "warnings_captured"]

CAPACITY = 256  # vehicles stepping at once in one process
ROW = 11  # int64 per row: mjData address, 8 buffer addresses, a Python hook (or 0), vehicle
# The vehicle of a row: planar joints (x, y, yaw), a free joint, planar in a current.
PLANAR, FREE, PLANAR_CURRENT = 0, 1, 2
# Row 0 is the header: [highest row index that may be in use, foreign C callback or 0].
TABLE = np.zeros((CAPACITY + 1) * ROW, dtype=np.int64)
HOOK = ctypes.CFUNCTYPE(None, ctypes.c_int64, ctypes.c_int64)  # void (*)(model, data)
_TABLE_ADDRESS = int(TABLE.ctypes.data)

_log = logging.getLogger("auv_mujoco.mujoco")
_lock = threading.Lock()
_free_rows = list(range(CAPACITY, 0, -1))  # pop() hands out row 1 first
_owners: dict[int, object] = {}  # row -> owner (keeps its buffers alive while it steps)
_state = {"active": 0, "saved": None, "installed": False}
_warn = {"active": 0, "saved": None}
_local = threading.local()


def address(obj) -> int:
    """The C address of a bindings object (``MjModel``, ``MjData``)."""
    return int(obj._address)


# --- the passive callback -------------------------------------------------------------


@contextlib.contextmanager
def passive_hook(data_address: int, owner, pointers: tuple[int, ...], hook=None,
                 vehicle: int = PLANAR):
    """While inside, MuJoCo applies ``owner``'s terms to the mjData at ``data_address``:
    the compiled terms of ``vehicle`` (:data:`PLANAR` or :data:`FREE`) reading
    ``pointers`` (the 8 buffer addresses of a row), or, with ``hook`` (a :data:`HOOK`
    ctypes function), that function. ``owner`` must own those buffers (and ``hook``);
    it is kept alive until the block ends."""
    hook_address = 0 if hook is None else int(ctypes.cast(hook, ctypes.c_void_p).value)
    if len(pointers) != 8 or vehicle not in (PLANAR, FREE, PLANAR_CURRENT):
        raise ValueError("a passive row takes 8 buffer addresses and a known vehicle")
    with _lock:
        row = _claim_row(data_address, tuple(pointers) + (hook_address, vehicle), owner)
        try:
            _install()
        except BaseException:
            _release(row)
            raise
        _state["active"] += 1
    try:
        yield
    finally:
        with _lock:
            _release(row)
            _state["active"] -= 1
            if _state["active"] == 0:
                mujoco.set_mjcb_passive(_state["saved"])
                _state.update(saved=None, installed=False)
                TABLE[1] = 0


def active_vehicles() -> int:
    """How many vehicles step with our callback right now (all threads)."""
    return _state["active"]


def _claim_row(data_address: int, fields: tuple[int, ...], owner) -> int:
    if any(TABLE[r * ROW] == data_address for r in _owners):
        raise RuntimeError("this mjData is already stepping with auv_mujoco's passive terms")
    if not _free_rows:
        raise RuntimeError(f"more than {CAPACITY} MuJoCo vehicles stepping at once in one "
                           "process")
    row = _free_rows.pop()
    base = row * ROW
    TABLE[base] = 0
    TABLE[base + 1: base + ROW] = fields
    TABLE[0] = max(int(TABLE[0]), row)
    TABLE[base] = data_address  # last: the row is live from here
    _owners[row] = owner
    return row


def _release(row: int) -> None:
    TABLE[row * ROW] = 0
    _owners.pop(row, None)
    _free_rows.append(row)
    TABLE[0] = max(_owners, default=0)


def _install() -> None:
    """Install the compiled callback if no vehicle has yet (under ``_lock``)."""
    if _state["installed"]:
        return
    callback = _compiled()[1]
    current = mujoco.get_mjcb_passive()
    foreign = 0
    if current is not None and current is not callback:
        if not isinstance(current, ctypes._CFuncPtr):
            raise RuntimeError(
                f"mjcb_passive is set to a Python callback by other code ({current!r}); "
                "auv_mujoco's MuJoCo vehicles need it while they step: unset it first "
                "(mujoco.set_mjcb_passive(None)) or set a C function (ctypes) instead")
        foreign = int(ctypes.cast(current, ctypes.c_void_p).value or 0)
    TABLE[1] = foreign
    mujoco.set_mjcb_passive(callback)
    _state.update(saved=current, installed=True)


def c_call():
    """A numba intrinsic ``call(function, a, b)``: calls the C function
    ``void (*)(void*, void*)`` at address ``function`` with two addresses (all int64)."""
    return _intrinsics()[2]


@functools.cache
def _intrinsics():
    from llvmlite import ir
    from numba import types
    from numba.extending import intrinsic

    def pointer_at(dtype):
        """An intrinsic turning an int64 address into a ``dtype*``."""
        ptr_t = types.CPointer(dtype)

        @intrinsic
        def at(typingctx, address):
            def codegen(context, builder, signature, args):
                return builder.inttoptr(args[0], context.get_value_type(ptr_t))

            return ptr_t(types.int64), codegen

        return at

    @intrinsic
    def call(typingctx, function, a, b):
        def codegen(context, builder, signature, args):
            pointer = ir.IntType(8).as_pointer()
            fn_type = ir.FunctionType(ir.VoidType(), [pointer, pointer])
            fn = builder.inttoptr(args[0], fn_type.as_pointer())
            builder.call(fn, [builder.inttoptr(args[1], pointer),
                              builder.inttoptr(args[2], pointer)])
            return context.get_dummy_value()

        return types.void(types.int64, types.int64, types.int64), codegen

    @intrinsic
    def table_slot(typingctx):
        """The address of an int64 global of the calling function's own module (zero
        when its code is loaded): where the callback keeps the table's address."""
        def codegen(context, builder, signature, args):
            module, i64 = builder.module, ir.IntType(64)
            slot = module.globals.get(_SLOT_NAME)
            if slot is None:
                slot = ir.GlobalVariable(module, i64, _SLOT_NAME)
                slot.initializer = ir.Constant(i64, 0)
                slot.linkage = "internal"
            return builder.ptrtoint(slot, i64)

        return types.int64(), codegen

    return pointer_at(types.float64), pointer_at(types.int64), call, table_slot


_SLOT_NAME = "auv_mujoco_passive_table"


@functools.cache
def _compiled():
    """The callback, compiled once (seconds) and then loaded from numba's on-disk cache
    (keyed like the compiled loops: an edit of this module or of the laws recompiles).
    The table's address differs in every process, so it is not in the code: the
    callback keeps it in a global of its own, set here by a call with ``model == 0``.
    Returns (cfunc, ctypes)."""
    import numba
    from numba import types

    from auv_mujoco.laws.jit import callback

    f64_at, i64_at, call, table_slot = _intrinsics()
    row_size, n_total = ROW, (CAPACITY + 1) * ROW
    n_coef, n_coef_free = len(COEF_NAMES), len(FREE_COEF_NAMES)

    @callback(types.void(types.int64, types.int64), __file__)
    def _passive(model, data):
        """Adds ``laws.hydro.applied_force`` or ``laws.hydro.applied_force_free`` (the
        functions themselves) to qfrc_passive. ``model == 0``: keep ``data`` as the
        table's address (MuJoCo never calls it so)."""
        slot = numba.carray(i64_at(table_slot()), 1)
        if model == 0:
            slot[0] = data
            return
        table = numba.carray(i64_at(slot[0]), n_total)
        b = 0
        for row in range(1, table[0] + 1):
            if table[row * row_size] == data:
                b = row * row_size
                break
        if b == 0:
            if table[1] != 0:  # not ours: the callback that was installed before
                call(table[1], model, data)
            return
        if table[b + 9] != 0:  # a Python hook for this vehicle
            call(table[b + 9], model, data)
            return
        if table[b + 10] == 1:  # FREE: the free vehicle
            applied_force_free(numba.carray(f64_at(table[b + 8]), n_coef_free),
                           numba.carray(f64_at(table[b + 1]), 7),
                           numba.carray(f64_at(table[b + 2]), 6),
                           numba.carray(f64_at(table[b + 3]), 6))
            return
        psi = numba.carray(f64_at(table[b + 1]), 1)[0]
        w_x = numba.carray(f64_at(table[b + 2]), 1)[0]
        w_y = numba.carray(f64_at(table[b + 3]), 1)[0]
        r = numba.carray(f64_at(table[b + 4]), 1)[0]
        if table[b + 10] == 2:  # PLANAR_CURRENT
            f_x, f_y, f_n = applied_force_current(
                numba.carray(f64_at(table[b + 8]), n_coef_free), psi, w_x, w_y, r)
        else:
            f_x, f_y, f_n = applied_force(numba.carray(f64_at(table[b + 8]), n_coef),
                                          psi, w_x, w_y, r)
        out_x = numba.carray(f64_at(table[b + 5]), 1)
        out_y = numba.carray(f64_at(table[b + 6]), 1)
        out_n = numba.carray(f64_at(table[b + 7]), 1)
        out_x[0] += f_x
        out_y[0] += f_y
        out_n[0] += f_n

    _passive.ctypes(0, _TABLE_ADDRESS)
    return _passive, _passive.ctypes


# --- warnings ---------------------------------------------------------------------------


def _on_warning(text: str) -> None:
    """MuJoCo's warning handler while runs are active: keep the text in this thread (the
    run that warned raises it) and log it, instead of MuJoCo printing it."""
    _local.text = " ".join(text.split())
    _log.info("MuJoCo: %s", _local.text)


def last_warning() -> str:
    """The latest MuJoCo warning text raised in this thread ('' if none)."""
    return getattr(_local, "text", "")


@contextlib.contextmanager
def warnings_captured():
    """While inside (counted across threads), MuJoCo warnings go to :func:`_on_warning`;
    this thread's last warning text starts empty."""
    _local.text = ""
    with _lock:
        if _warn["active"] == 0:
            _warn["saved"] = mujoco.get_mju_user_warning()
            mujoco.set_mju_user_warning(_on_warning)
        _warn["active"] += 1
    try:
        yield
    finally:
        with _lock:
            _warn["active"] -= 1
            if _warn["active"] == 0:
                mujoco.set_mju_user_warning(_warn["saved"])
                _warn["saved"] = None
