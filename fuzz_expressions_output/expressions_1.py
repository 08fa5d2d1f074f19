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
        value = array(vec3, 3)((reflect(vec3(v_a.z, u_s, v_a.y), vec3(v_b, v_a.z, v_a.z)) if all(lessThan(v_a.zxy, vec3(u_s, v_b, v_a.x))) else v_a.zxy), normalize(vec3((floatBitsToUint(v_a) - uvec3(column, row, u_i) * 2654435761))), v_a.zxy)[abs((u_i - 33) % 3)]
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 1:
        return pack(int((uvec3(ivec3(v_a.zxy)) ^ (uvec3(column, row, u_i) * 2654435761 << 5)).z))
    elif which == 2:
        return pack(floatBitsToInt(distance(sin((vec3(gl_FragCoord.x, u_s, v_a.x) / u_v)), v_a.zxy)))
    elif which == 3:
        return pack(row)
    elif which == 4:
        value = array(vec3, 3)(array(vec3, 3)(faceforward(((v_a if v_a.z < v_b else v_a.zxy) / v_a.xxz), (floor(u_v) - log(v_a)), (v_a if (v_b if v_a.z < v_b else u_s) < distance(v_a, v_a.zxy) else (v_a.zxy if v_a.y < gl_FragCoord.x else v_a))), mod(log2((u_v if v_a.z < gl_FragCoord.x else v_a.zxy)), vec3(floatBitsToUint(v_a))), mix((min(v_a.zxy, u_v) + v_a.zxy.yzx), v_a.zxy, cross(min(v_a.zxy, u_v), v_a)))[abs(sign(((-u_i) - (row ^ row))) % 3)], mix((inversesqrt(v_a) if all(lessThan(v_a, u_v)) else atan(v_a.zxy, u_v)).zxy, v_a, greaterThanEqual(v_a.zxy, v_a)), v_a)[abs((column // floatBitsToInt(v_a.y)) % 3)]
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 5:
        return pack(max((row + -5), row))
    elif which == 6:
        value = v_a.zxy
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 7:
        return pack(bits_of(gl_FragCoord.x))
    elif which == 8:
        return pack((column & 7))
    elif which == 9:
        return pack(bits_of((gl_FragCoord.x + 1.5)))
    elif which == 10:
        return pack((column % row))
    elif which == 11:
        value = cross(vec3(ivec3(v_a * 1000.0)), v_a.zxy.yzx)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 12:
        return pack(bits_of((v_a.z + 0.125)))
    elif which == 13:
        return pack(((u_i // -5) << (floatBitsToInt(v_b) & (u_i | column))))
    elif which == 14:
        value = (v_a.zxy * 0.5)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 15:
        return pack((u_i & 31))
    elif which == 16:
        return pack(bits_of(step(((clamp(u_s, v_a.z, u_s) * dot(v_a, v_a.zxy)) if (pow(v_a.z, v_a.y) if float(column) < (v_b + v_b) else u_s) < dot(v_a.zxy, (v_a.zxy / gl_FragCoord.x)) else (float(column) if (v_b - u_s) < v_b else fma(v_a.x, v_a.x, v_a.z))), (u_s * 0.25))))
    elif which == 17:
        value = atan(inversesqrt(step(v_a.zxy, u_v)), v_a)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 18:
        value = fma((v_b + v_a.zxy), (v_a.zxy + 3.0), v_a.zxy.zxy)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 19:
        return pack(bits_of(gl_FragCoord.x))
    elif which == 20:
        value = v_a.zxy
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 21:
        value = intBitsToFloat((clamp(ivec3(v_a * 1000.0), -9, (floatBitsToInt(v_a.z) % (column + column))) // clamp((clamp(ivec3(v_a * 1000.0), -9, row) >> (uvec3(column, row, u_i) * 2654435761 // floatBitsToUint(v_a))), -9, (u_i >> 31))) & ivec3(0x3FFFFFFF))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 22:
        value = cross(((v_a - v_a.zxy) if float(sign(ivec3(column, row, u_i))[1] >> 3) < length((u_v if (gl_FragCoord.x if any(lessThan(v_a, u_v)) else u_s) < v_a.x else intBitsToFloat(ivec3(v_a * 1000.0) & ivec3(0x3FFFFFFF)))) else atan(v_a.zxy, (v_a + 1.5))), (v_a.zxy - 0.125).xxz)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 23:
        value = (inverse(mat3(vec3(((~floatBitsToInt(u_v) & (ivec3(v_a * 1000.0) + ivec3(column, row, u_i) * 7)) // ((ivec3(column, row, u_i) * ivec3(v_a * 1000.0)) + floatBitsToInt(u_v) * 7))), u_v, v_a.zxy)) * smoothstep(vec3(clamp(ivec3(column, row, u_i), -9, column)), faceforward((v_a.z + v_a), (v_a.zxy + 0.25), smoothstep(u_v, v_a.zxy, u_v)), reflect(reflect(u_v, u_v), (v_a * 0.5))).zxy)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    return vec4(0.0)
