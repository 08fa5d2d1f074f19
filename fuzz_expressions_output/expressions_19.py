from pipeline.glsl import *

def vertex(in_pos: vec2, in_a: vec3, in_b: float) -> {"v_a": vec3, "v_b": float}:
    return vec4(in_pos, 0.0, 1.0), in_a, in_b


def pack(bits: int) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def bits_of(x: float) -> int:
    return 2143289344 if isnan(x) else floatBitsToInt(x)


def fragment(v_a: vec3, v_b: float, gl_FragCoord: vec4, *, u_s: float, u_v: vec3, u_i: int) -> vec4:
    column, row = int(gl_FragCoord.x), int(gl_FragCoord.y)
    which = column // 8
    if which == 0:
        return pack(bits_of(v_b))
    elif which == 1:
        return pack(bits_of(v_b))
    elif which == 2:
        return pack(bits_of(v_b))
    elif which == 3:
        return pack(bits_of(v_b))
    elif which == 4:
        return pack(bits_of(v_b))
    elif which == 5:
        return pack(bits_of(v_b))
    elif which == 6:
        return pack(bits_of(v_b))
    elif which == 7:
        return pack(bits_of(v_b))
    elif which == 8:
        return pack(bits_of(v_b))
    elif which == 9:
        return pack(bits_of(v_b))
    elif which == 10:
        return pack(bits_of(v_b))
    elif which == 11:
        return pack(bits_of(v_b))
    elif which == 12:
        return pack(bits_of(v_b))
    elif which == 13:
        return pack(bits_of(v_b))
    elif which == 14:
        value = vec3(v_a.y, v_a.x, u_v.y)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    return vec4(0.0)
