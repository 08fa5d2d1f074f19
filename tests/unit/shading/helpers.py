"""What the dialect's tests share: bit-level comparison of values, and a fragment shader run on llvmpipe."""
import numpy as np

f32 = np.float32


def bits(x):
    return np.asarray(x, np.float32).view(np.int32)


def same(a, b):
    """Bit identity of two dialect values / scalars (NaN == NaN)."""
    if isinstance(a, tuple):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if hasattr(a, "_c") != hasattr(b, "_c") or (hasattr(a, "_c") and type(a) is not type(b)):
        return False
    ca = a._c if hasattr(a, "_c") else (a,)
    cb = b._c if hasattr(b, "_c") else (b,)
    return len(ca) == len(cb) and all(
        bits(x) == bits(y) or (np.isnan(x) and np.isnan(y)) for x, y in zip(ca, cb))


W = H = 64


def run_on_llvmpipe(body, inputs):
    """Run a GLSL fragment-shader `body` on llvmpipe over a WxH float32 framebuffer: inputs are (W*H, 4)
    float32 arrays, read per pixel into vec4 i0, i1, ...; the body writes vec4 o. Returns (W*H, 4)."""
    import moderngl
    ctx = moderngl.create_standalone_context(backend="egl", require=330)
    try:
        k = len(inputs)
        fs = ("#version 330\n" + "".join(f"uniform sampler2D t{j};\n" for j in range(k)) +
              "out vec4 o;\nvoid main(){ ivec2 q = ivec2(gl_FragCoord.xy);\n" +
              "".join(f"vec4 i{j} = texelFetch(t{j}, q, 0);\n" for j in range(k)) + body + "\n}")
        prog = ctx.program(vertex_shader="#version 330\nin vec2 p; void main(){ gl_Position = "
                           "vec4(p, 0.0, 1.0); }", fragment_shader=fs)
        for j, a in enumerate(inputs):
            t = ctx.texture((W, H), 4, np.ascontiguousarray(a, np.float32).tobytes(), dtype="f4")
            t.use(j)
            if f"t{j}" in prog:
                prog[f"t{j}"].value = j
        vbo = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], dtype="f4").tobytes())
        vao = ctx.vertex_array(prog, [(vbo, "2f", "p")])
        rb = ctx.renderbuffer((W, H), components=4, dtype="f4")
        fbo = ctx.framebuffer([rb])
        fbo.use()
        fbo.clear(0, 0, 0, 0)
        vao.render(moderngl.TRIANGLES)
        return np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32).reshape(W * H, 4)
    finally:
        ctx.release()
