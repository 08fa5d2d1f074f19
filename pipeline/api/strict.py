"""moderngl's objects have a fixed set of attributes (C types with slots): assigning one they lack raises
AttributeError there, and here too, so a typo (`ctx.wirefame = True`) is never kept and silently ignored.
And a moderngl setting whose effect the emulator does not draw yet takes only its default value."""
from .errors import Error


class StrictAttributes:
    _PUBLIC = ()     # the plain attributes an object of the class has (its properties need not be listed)

    def __setattr__(self, name, value):
        if not (name.startswith("_") or name in self._PUBLIC or
                isinstance(getattr(type(self), name, None), property)):
            raise AttributeError(f"'{type(self).__name__}' object has no attribute {name!r}")
        object.__setattr__(self, name, value)


def not_drawn_yet(owner, name, default, what):
    """A property that holds `default`, moderngl's (GL's) initial value, and refuses any other value with an
    Error naming the setting: the emulator would draw as if it were not set."""
    def get(self):
        return default

    def set(self, value):
        if value != default:
            raise Error(f"{owner}.{name} = {value!r}: {what} is not supported by the "
                        f"emulator yet (only {default!r}, the default)")
    return property(get, set, doc=f"{what}: not drawn by the emulator yet; only {default!r}")
