"""`python -m pipeline view SCENE.py`: the emulator's image, OpenGL's and their difference side by side in a
window (glfw), scaled up with nearest filtering.

- Edit and see: the scene is drawn again whenever its file, a Python file beside it, or a library shader
  (shaders/, glsl_reference/) changes; a scene that fails shows its error in the panel until it is fixed.
- Under the mouse: the pixel's coordinates (GL window coordinates, y up), both colours, and, once the mouse
  rests, its pixel history (every fragment that reached it; `python -m pipeline explain` prints the same).
- Tab (or 1, 2, 3, 0) shows the emulator's image, OpenGL's, the difference, or all three, full size.
- The title bar: the frame time and the emulator's draw time.
- `--frames N --screenshot FILE.png` draws N frames, saves the window and exits (the test suite runs that
  under a virtual X display, xvfb-run).

Exit codes: 0 done, 2 error."""
from __future__ import annotations

import sys
import time
import traceback
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

import numpy as np

PANEL_HEIGHT = 168        # the text panel under the images
MAX_WIDTH = 1600          # the three images side by side are scaled to fit this width
REST_SECONDS = 0.15       # the mouse rests this long on a pixel before its history is drawn
VIEWS = ("all", "emulator", "opengl", "difference")

_QUAD_VERTEX = """#version 330
in vec2 in_pos;
out vec2 v_uv;
void main() { gl_Position = vec4(in_pos * 2.0 - 1.0, 0.0, 1.0); v_uv = in_pos; }
"""
_QUAD_FRAGMENT = """#version 330
uniform sampler2D image;
in vec2 v_uv;
out vec4 colour;
void main() { colour = vec4(texture(image, v_uv).rgb, 1.0); }
"""


class SceneImages:
    """The scene's two images and their difference, drawn again when its files change, and pixel histories.
    They are drawn on a thread of their own: the reference's EGL context is current there, the window's GLX
    one on the main thread (one thread's GL calls go to the context made current last on it, and GLX through
    glvnd does not take them back from EGL), and the window stays responsive while a scene draws."""

    def __init__(self, path):
        from pipeline.tools.scene import REPO_ROOT
        self.path = Path(path).resolve()
        self.watched_folders = [self.path.parent, REPO_ROOT / "shaders", REPO_ROOT / "glsl_reference"]
        self.stamps = None
        self.error = None
        self.emulator = self.reference = self.difference = None
        self.draw_seconds = 0.0
        self.worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="pipeline-view")
        self.drawing = None            # the draw in flight
        self.history = (None, None)    # (pixel, its history's lines or the job drawing them)

    @property
    def busy(self):
        return self.drawing is not None

    def update(self, wait=False):
        """Start drawing again if the files changed; take a finished draw (`wait`: wait for it)."""
        if self.drawing is None:
            edited = self.changed()
            if edited:
                self.drawing = self.worker.submit(self.draw, edited)
                self.history = (None, None)
        if self.drawing is not None and (wait or self.drawing.done()):
            self.drawing.result()
            self.drawing = None

    def history_of(self, pixel, wait=False):
        """The lines of pixel's history once drawn (None until then), drawn on the worker."""
        if self.history[0] != pixel:
            self.history = (pixel, self.worker.submit(self.history_lines, *pixel))
        job = self.history[1]
        if isinstance(job, Future):
            if not (wait or job.done()):
                return None
            self.history = (pixel, job.result())
        return self.history[1]

    def _files(self):
        files = {self.path}
        for folder in self.watched_folders:
            files.update(p for p in folder.glob("*") if p.suffix in (".py", ".vert", ".frag"))
        return files

    def changed(self):
        """The watched files changed (or new, or gone) since the last call: all of them at the first."""
        stamps = {}
        for file in self._files():
            try:
                stamps[file] = file.stat().st_mtime_ns
            except OSError:
                pass
        before, self.stamps = self.stamps or {}, stamps
        return {file for file in stamps.keys() | before.keys() if stamps.get(file) != before.get(file)}

    def draw(self, edited=()):
        """Draw both sides again, the imported modules among the `edited` files imported anew; on failure keep
        the last images and set `error`."""
        import gc
        import importlib

        import pipeline
        from pipeline.tools import compare, scene

        try:
            for name, module in list(sys.modules.items()):   # edited helpers and shaders are imported anew
                file = getattr(module, "__file__", None)
                if file and Path(file).resolve() in edited and not name.startswith("_scene_"):
                    importlib.reload(module)
            module = scene.load_scene(self.path, reload=True)
            background = scene.background_of(module)
            ctx = scene._reference_context()
            with ctx:
                reference = scene.framebuffer_to_array(module.render(ctx))
                gc.collect()
            start = time.perf_counter()
            emulator = scene.framebuffer_to_array(module.render(pipeline.create_context()))
            self.draw_seconds = time.perf_counter() - start
            difference = compare.diff_image(emulator, reference, background)
        except Exception as error:
            self.error = "".join(traceback.format_exception_only(error)).strip()
            return
        self.error = None
        self.emulator, self.reference, self.difference = emulator, reference, difference

    def history_lines(self, x, y):
        from pipeline.tools import explain
        try:
            return explain.format_report(explain.explain_pixel(self.path, x, y)).splitlines()
        except Exception as error:
            return [f"pixel history: {error}"]


class Viewer:
    def __init__(self, images, window, ctx, pinned=None):
        self.images, self.window, self.ctx = images, window, ctx
        self.pinned = pinned         # a pixel shown as if the mouse rested on it (--pixel)
        self.view = 0
        self.textures = {}
        self.program = ctx.program(vertex_shader=_QUAD_VERTEX, fragment_shader=_QUAD_FRAGMENT)
        quad = np.array([0, 0, 1, 0, 0, 1, 1, 1], np.float32)
        self.quad = ctx.vertex_array(self.program, [(ctx.buffer(quad.tobytes()), "2f", "in_pos")])
        self.hovered = None          # (x, y) under the mouse, and since when

    @property
    def size(self):
        height, width = self.images.emulator.shape[:2]
        return width, height

    def layout(self):
        """(scale, the panels shown: (name, image) each)."""
        width, height = self.size
        panels = [("emulator", self.images.emulator), ("opengl", self.images.reference),
                  ("difference", self.images.difference)]
        if VIEWS[self.view] != "all":
            panels = [p for p in panels if p[0] == VIEWS[self.view]]
        scale = max(1, min(8, MAX_WIDTH // (width * len(panels))))
        return scale, panels

    def pixel_under(self, cursor_x, cursor_y):
        """The image pixel under the cursor (window coordinates, y down), or None."""
        if self.images.emulator is None:
            return None
        scale, panels = self.layout()
        width, height = self.size
        column, row = int(cursor_x) // scale, int(cursor_y) // scale
        x, y = column % width, height - 1 - row
        if not (0 <= column < width * len(panels) and 0 <= y < height):
            return None
        return x, y

    def texture(self, name, image):
        rgba = image if image.shape[2] == 4 else np.concatenate([image, np.full(image.shape[:2] + (1,), 255, np.uint8)], 2)
        height, width = rgba.shape[:2]
        texture = self.textures.get(name)
        if texture is None or texture.size != (width, height):
            texture = self.textures[name] = self.ctx.texture((width, height), 4)
            texture.filter = (self.ctx.NEAREST, self.ctx.NEAREST)
        texture.write(np.ascontiguousarray(rgba).tobytes())
        return texture

    def panel_text(self):
        lines = ["drawing the scene..."] if self.images.busy else []
        if self.images.emulator is not None:
            scale, panels = self.layout()
            differing = (self.images.emulator != self.images.reference).any(axis=2)
            verdict = "identical" if not differing.any() else \
                f"{int(differing.sum())} of {differing.size} pixels differ (largest difference " \
                f"{int(np.abs(self.images.emulator.astype(int) - self.images.reference).max())})"
            lines.append(f"{' | '.join(name for name, _ in panels)} (x{scale}): {verdict}")
        if self.images.error:
            lines += ["the scene failed (fix it and save; the last good images are shown):"]
            lines += self.images.error.splitlines()[-6:]
        pixel = self.pinned or (self.hovered[0] if self.hovered else None)
        if pixel is not None and self.images.emulator is not None:
            x, y = pixel
            lines.append(f"pixel ({x}, {y}): emulator {tuple(int(v) for v in self.images.emulator[y, x])}, "
                         f"OpenGL {tuple(int(v) for v in self.images.reference[y, x])}")
            rested = self.pinned is not None or time.perf_counter() - self.hovered[1] >= REST_SECONDS
            history = self.images.history_of(pixel, wait=self.pinned is not None) if rested else None
            lines += history[:9] if history else []
        lines.append("Tab / 1 2 3 0: emulator, OpenGL, difference, all three   (edit the scene and save to redraw)")
        return lines

    def panel_image(self, width):
        from PIL import Image, ImageDraw
        image = Image.new("RGB", (width, PANEL_HEIGHT), (24, 24, 28))
        draw = ImageDraw.Draw(image)
        font = _monospace()
        for i, line in enumerate(self.panel_text()[:13]):
            draw.text((6, 4 + 12 * i), line[:width // 7], fill=(230, 230, 230), font=font)
        return np.flipud(np.asarray(image))

    def frame(self, wait=False):
        """One frame: draw again if the files changed (`wait`: wait for it), follow the mouse, draw the window."""
        import glfw
        self.images.update(wait)
        if self.images.emulator is None:
            scale, panels, width, height = 1, [], 640, 64
        else:
            scale, panels = self.layout()
            width, height = self.size
        window_width, window_height = max(width * scale * len(panels), 640), height * scale + PANEL_HEIGHT
        if glfw.get_window_size(self.window) != (window_width, window_height):
            glfw.set_window_size(self.window, window_width, window_height)
        pixel = self.pixel_under(*glfw.get_cursor_pos(self.window))
        if self.hovered is None or self.hovered[0] != pixel:
            self.hovered = (pixel, time.perf_counter())
        self.ctx.detect_framebuffer().use()
        self.ctx.clear(0.0, 0.0, 0.0, 1.0)
        shown = self.pinned or (self.hovered[0] if self.hovered else None)
        for k, (name, image) in enumerate(panels):
            self.ctx.viewport = (k * width * scale, PANEL_HEIGHT, width * scale, height * scale)
            if shown is not None:   # the pixel shown in the panel, inverted
                image = image.copy()
                image[shown[1], shown[0], :3] = 255 - image[shown[1], shown[0], :3]
            self.texture(name, image).use(0)
            self.quad.render(self.ctx.TRIANGLE_STRIP)
        self.ctx.viewport = (0, 0, window_width, PANEL_HEIGHT)
        self.texture("panel", self.panel_image(window_width)).use(0)
        self.quad.render(self.ctx.TRIANGLE_STRIP)
        return window_width, window_height

    def on_key(self, window, key, scancode, action, mods):
        import glfw
        if action != glfw.PRESS:
            return
        if key == glfw.KEY_TAB:
            self.view = (self.view + 1) % len(VIEWS)
        elif key in (glfw.KEY_1, glfw.KEY_2, glfw.KEY_3, glfw.KEY_0):
            self.view = {glfw.KEY_1: 1, glfw.KEY_2: 2, glfw.KEY_3: 3, glfw.KEY_0: 0}[key]
        elif key in (glfw.KEY_ESCAPE, glfw.KEY_Q):
            glfw.set_window_should_close(window, True)


def _monospace():
    """matplotlib's DejaVu Sans Mono (a pinned dependency, so always there): the history table lines up."""
    import matplotlib
    from PIL import ImageFont
    return ImageFont.truetype(str(Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSansMono.ttf"), 11)


def view(scene_path, frames=None, screenshot=None, pixel=None):
    """Open the viewer on a scene; with `frames`, draw that many frames (and save `screenshot`) and return;
    `pixel` (x, y): show that pixel's colours and history as if the mouse rested on it."""
    import glfw
    import moderngl
    from PIL import Image

    images = SceneImages(scene_path)
    if not images.path.is_file():
        raise FileNotFoundError(f"scene file not found: {images.path}")
    if not glfw.init():
        raise RuntimeError("glfw cannot open a window here (no display? run it under xvfb-run)")
    try:
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        window = glfw.create_window(640, 240, f"pipeline view {images.path.name}", None, None)
        if not window:
            raise RuntimeError("glfw could not create an OpenGL 3.3 window")
        glfw.make_context_current(window)
        ctx = moderngl.create_context()
        viewer = Viewer(images, window, ctx, pixel)
        glfw.set_key_callback(window, viewer.on_key)
        drawn = 0
        last = time.perf_counter()
        while not glfw.window_should_close(window) and (frames is None or drawn < frames):
            glfw.poll_events()
            size = viewer.frame(wait=frames is not None)
            glfw.swap_buffers(window)
            drawn += 1
            now = time.perf_counter()
            glfw.set_window_title(window, f"pipeline view {images.path.name} - frame {1000 * (now - last):.1f} ms, "
                                          f"emulator draw {1000 * images.draw_seconds:.1f} ms")
            last = now
            if frames is None:
                time.sleep(1 / 120)
        if screenshot is not None:
            pixels = ctx.detect_framebuffer().read(viewport=(0, 0, *size), components=3)
            image = np.frombuffer(pixels, np.uint8).reshape(size[1], size[0], 3)
            Image.fromarray(np.ascontiguousarray(np.flipud(image)), "RGB").save(screenshot)
        if images.error:
            raise RuntimeError(images.error)
    finally:
        images.worker.shutdown(wait=True, cancel_futures=True)
        glfw.terminate()


def configure_parser(p) -> None:
    p.epilog = "exit status: 0 done, 2 error"
    p.add_argument("scene", help="scene file (a .py defining render(ctx))")
    p.add_argument("--frames", type=int, metavar="N", help="draw N frames, then exit")
    p.add_argument("--screenshot", metavar="FILE.png", help="with --frames: save the window at the end")
    p.add_argument("--pixel", type=int, nargs=2, metavar=("X", "Y"),
                   help="show this pixel's colours and history as if the mouse rested on it")


def run(args) -> int:
    if args.screenshot and args.frames is None:
        print("pipeline view: error: --screenshot needs --frames N", file=sys.stderr)
        return 2
    try:
        view(args.scene, args.frames, args.screenshot, tuple(args.pixel) if args.pixel else None)
    except Exception as exc:
        print(f"pipeline view: error: {exc}", file=sys.stderr)
        return 2
    return 0
