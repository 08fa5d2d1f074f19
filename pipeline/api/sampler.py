"""moderngl.Sampler: sampling state of its own, which overrides the state of the texture on the unit it is
bound to (GL 3.3 section 3.8.2), whatever that texture is."""
import numpy as np

from ..sampling import texture_state as ts
from . import constants
from .errors import Error
from .texture_base import COMPARE_FUNCS, check_anisotropy, check_filter, check_repeat
from .strict import StrictAttributes


class Sampler(StrictAttributes):
    _PUBLIC = ("ctx", "extra", "min_lod", "max_lod", "texture")

    def __init__(self, ctx, repeat_x=True, repeat_y=True, repeat_z=True, filter=None, anisotropy=1.0,
                 compare_func="?", border_color=None, min_lod=-1000.0, max_lod=1000.0, texture=None):
        self.ctx = ctx
        self.extra = None
        self._repeat = [True, True, True]
        self._wrap = [ts.REPEAT, ts.REPEAT, ts.REPEAT]      # what GL has: border_color changes it, not _repeat
        self._border_color = (0.0, 0.0, 0.0, 0.0)
        self.repeat_x, self.repeat_y, self.repeat_z = repeat_x, repeat_y, repeat_z
        self.filter = filter or (constants.LINEAR, constants.LINEAR)
        self.anisotropy = anisotropy
        self.compare_func = compare_func
        if border_color:               # moderngl tests the tuple's truth: (0, 0, 0, 0) sets a border too
            self.border_color = border_color
        self.min_lod, self.max_lod = min_lod, max_lod
        self.texture = texture

    def _wraps(self):
        """The wrap modes in effect along s, t and r (sampling.texture_state codes)."""
        return tuple(self._wrap)

    @property
    def filter(self):
        return self._filter

    @filter.setter
    def filter(self, value):
        self._filter = check_filter(value, "sampler.filter")

    @property
    def anisotropy(self):
        return self._anisotropy

    @anisotropy.setter
    def anisotropy(self, value):
        self._anisotropy = check_anisotropy(value, "sampler.anisotropy")

    @property
    def compare_func(self):
        return self._compare_func

    @compare_func.setter
    def compare_func(self, value):
        """moderngl.cpp:3176-3198: '<=' '<' '>=' '>' '==' '!=' '0' '1' set GL_COMPARE_REF_TO_TEXTURE with that
        function; any other string turns comparison off, reported as '?' (moderngl's default); a non-string is
        refused ("invalid compare function")."""
        if not isinstance(value, str):
            raise Error(f"sampler.compare_func: invalid compare function {value!r} (give '<=', '<', '>=', '>', '==', "
                        "'!=', '0', '1', or '?' for none)")
        self._compare = COMPARE_FUNCS.get(value, ts.NO_COMPARE)
        self._compare_func = value if value in COMPARE_FUNCS else "?"

    @property
    def border_color(self):
        return self._border_color

    @border_color.setter
    def border_color(self, value):
        """Sets GL_CLAMP_TO_BORDER along s, t and r (repeat_x, _y and _z still report what they were, as in
        moderngl; setting one of them sets that axis's wrap again)."""
        try:
            color = tuple(float(np.float32(c)) for c in value)
        except (TypeError, ValueError):
            color = ()
        if len(color) != 4:
            raise Error(f"sampler.border_color: give four numbers (r, g, b, a), not {value!r}")
        self._border_color = color
        self._wrap = [ts.CLAMP_TO_BORDER] * 3

    def use(self, location=0):
        if self.texture is not None:
            self.texture.use(location)
        self.ctx._bind_sampler(location, self)

    def clear(self, location=0):
        self.ctx._bind_sampler(location, None)

    def assign(self, index):
        return self, index

    def release(self):
        self.ctx._unbind_sampler(self)


def _repeat_property(axis, k):
    def get(self):
        return self._repeat[k]

    def set(self, value):
        self._repeat[k] = check_repeat(value, f"sampler.repeat_{axis}")
        self._wrap[k] = ts.REPEAT if value else ts.CLAMP_TO_EDGE
    return property(get, set, doc=f"True: GL_REPEAT along {axis}; False: GL_CLAMP_TO_EDGE")


for _k, _axis in enumerate("xyz"):
    setattr(Sampler, f"repeat_{_axis}", _repeat_property(_axis, _k))
