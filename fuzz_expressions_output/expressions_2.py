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
        return pack((row if float((min(uvec3(column, row, u_i) * 2654435761, floatBitsToUint(v_a)) * max(floatBitsToUint(v_a), uint(7))).x) < (gl_FragCoord.x - (dot(v_a.zxy, u_v) if any(lessThan(v_a, v_a)) else fract(v_a.x))) else ((column | floatBitsToInt(v_a.y)) % (max(row, row) if (u_s * v_a.z) < dot(u_v, v_a) else int(floatBitsToUint(v_a).z)))))
    elif which == 1:
        return pack(bits_of(gl_FragCoord.x))
    elif which == 2:
        return pack(bits_of(cos(v_a.x)))
    elif which == 3:
        return pack(bits_of(distance(((v_a.zxy - 0.125) + (v_a - 0.75)), cos(atan(v_a, v_a)))))
    elif which == 4:
        return pack((-column))
    elif which == 5:
        return pack(floatBitsToInt(dot(v_a.zxy, vec3((v_a.y * gl_FragCoord.x), (v_b if any(greaterThanEqual(v_a.zxy, v_a)) else v_a.y), (u_s - 0.75)))))
    elif which == 6:
        return pack(bits_of(length(vec3(v_b, (step((u_s * 1.5), (v_a.z if v_a.x < v_a.x else v_b)) if (v_a if v_a.y < v_a.y else u_v).z < dot(v_a.zxy, intBitsToFloat(ivec3(column, row, u_i) & ivec3(0x3FFFFFFF))) else (determinant(mat3(u_v, v_a, u_v)) - (gl_FragCoord.x if gl_FragCoord.x < gl_FragCoord.x else v_a.y))), min(((gl_FragCoord.x - 1.5) / (u_s - v_a.y)), float(ivec3(uvec3(column, row, u_i) * 2654435761)[1] >> 3))))))
    elif which == 7:
        value = (clamp(gl_FragCoord.x, v_a.y, u_s) + v_a)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 8:
        return pack((((u_i - 7) + int((uvec3(column, row, u_i) * 2654435761 * floatBitsToUint(v_a)).z)) << abs((-(u_i ^ column)))))
    elif which == 9:
        return pack((row + 33))
    elif which == 10:
        return pack(u_i)
    elif which == 11:
        value = vec3(length(reflect(u_v, u_v).zxy.xxz), dot(vec3(v_a.y, ((gl_FragCoord.x * 0.125) + distance(v_a, v_a)), float((row << column))), clamp((mix(v_a, v_a.zxy, greaterThanEqual(v_a.zxy, v_a)) * (v_a.y + u_v)), (u_v if min(v_b, v_a.y) < (v_a.z if any(lessThan(v_a, u_v)) else v_b) else vec3(floatBitsToUint(v_a))), (u_v * 1.5))), length(cross(step((v_a.zxy / v_a.zxy), (v_a.zxy / v_a)), cross((u_v if gl_FragCoord.x < v_a.x else v_a), v_a.zxy))))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 12:
        return pack(bits_of(gl_FragCoord.x))
    elif which == 13:
        value = max(mix(vec3(ivec3(column, row, u_i)), cross(u_v, v_a), (v_a.zxy if v_a.z < gl_FragCoord.x else v_a)), vec3(gl_FragCoord.x, (gl_FragCoord.x + gl_FragCoord.x), determinant(mat3(v_a, v_a.zxy, u_v))))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 14:
        value = v_a.zxy
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 15:
        return pack(bits_of(exp((u_s - v_a.x))))
    elif which == 16:
        value = vec3((u_s * v_b), float(column), (u_s if any(lessThan(v_a, u_v)) else u_s))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 17:
        return pack(bits_of(u_s))
    elif which == 18:
        return pack(column)
    elif which == 19:
        value = cross(round(v_a.zxy), (inverse(mat3(v_a, u_v, u_v)) * u_v))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 20:
        return pack(bits_of(mod(gl_FragCoord.x, float(floatBitsToInt(v_a.y)))))
    elif which == 21:
        return pack(column)
    elif which == 22:
        return pack(bits_of(atan(smoothstep((v_b + v_a.z), (u_s - v_a.y), pow(gl_FragCoord.x, v_b)), float((ivec3(v_a * 1000.0) * ivec3(column, row, u_i))[1] >> 3))))
    elif which == 23:
        return pack((-u_i))
    return vec4(0.0)
