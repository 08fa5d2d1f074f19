"""moderngl's objects have a fixed set of attributes (C types with slots): assigning one they lack raises
AttributeError there, and here too, so a typo (`ctx.wirefame = True`) is never kept and silently ignored."""


class StrictAttributes:
    _PUBLIC = ()     # the plain attributes an object of the class has (its properties need not be listed)

    def __setattr__(self, name, value):
        if not (name.startswith("_") or name in self._PUBLIC or
                isinstance(getattr(type(self), name, None), property)):
            raise AttributeError(f"'{type(self).__name__}' object has no attribute {name!r}")
        object.__setattr__(self, name, value)
