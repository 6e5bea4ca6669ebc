"""Name -> class registries (controllers, engines, references) with clear lookup errors."""

from __future__ import annotations

import importlib

from auv_mujoco.errors import ConfigError

__all__ = ["Registry"]


class _Deferred:
    """A registered class not imported yet: ``"package.module:Class"``."""

    __slots__ = ("target",)

    def __init__(self, target: str):
        self.target = target

    def load(self):
        module, _, attr = self.target.partition(":")
        return getattr(importlib.import_module(module), attr)


class Registry(dict):
    """A ``dict`` of named classes; ``register(name)`` is a class decorator that also
    sets ``cls.name``, and ``lookup(name)`` raises a :class:`ConfigError` listing the
    registered names (sorted) when ``name`` is unknown.

    ``defer(name, "module:Class")`` registers a class whose module is imported on first
    access (a heavy dependency such as MuJoCo is paid only by the runs that use it);
    the name is listed and accepted from the start."""

    def __init__(self, kind: str):
        super().__init__()
        self.kind = kind

    def register(self, name: str):
        def deco(cls):
            cls.name = name
            super(Registry, self).__setitem__(name, cls)
            return cls

        return deco

    def defer(self, name: str, target: str) -> None:
        super().__setitem__(name, _Deferred(target))

    def loaded(self, name: str) -> bool:
        """Whether ``name``'s class is imported (accessing it would not import)."""
        return not isinstance(super().get(name), _Deferred)

    def __getitem__(self, name):
        value = super().__getitem__(name)
        if isinstance(value, _Deferred):
            value = value.load()  # importing registers the class under its name
            if super().__getitem__(name) is not value:
                raise RuntimeError(f"{value!r} did not register itself as {name!r}")
        return value

    def get(self, name, default=None):
        return self[name] if name in self else default

    def values(self):
        return [self[name] for name in self]

    def items(self):
        return [(name, self[name]) for name in self]

    def lookup(self, name: str):
        if name not in self:
            raise ConfigError(self.kind, name, "one of " + ", ".join(map(repr, sorted(self))))
        return self[name]
