"""moderngl's constants, defined once (api/constants.py): the same values as moderngl's, on the package and
on a context (ctx.TRIANGLES, as in moderngl 5.9+)."""
import moderngl

import pipeline
from pipeline.api import constants


def test_same_values_as_moderngl_on_the_package_and_the_context():
    ctx = pipeline.create_context()
    for name in constants.FLAGS + constants.MODES:
        assert getattr(constants, name) == getattr(moderngl, name), name
        assert getattr(pipeline, name) == getattr(ctx, name) == getattr(moderngl, name), name
