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
        value = (uintBitsToFloat(uvec3(v_a.zxy * 1e9) >> 2) - log2(fma(v_a, v_a, v_a.zxy)))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 1:
        value = cross(faceforward(sign(vec3(uvec3(column, row, u_i) * 2654435761)), faceforward(v_a, min(v_a, u_v), v_a.zxy), (exp2(u_v) if fract(u_s) < (gl_FragCoord.x + 7.0) else (v_a.zxy - 3.0))), (v_a.zxy / vec3(atan(v_a.x, v_a.y), (u_s - 7.0), length(u_v))))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 2:
        value = (u_v / v_a.zxy)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 3:
        return pack(u_i)
    elif which == 4:
        return pack(bits_of((v_a.y / u_s)))
    elif which == 5:
        return pack(bits_of(dot((v_a.z + sign(log2(u_v))), v_a.zxy)))
    elif which == 6:
        return pack(bits_of(gl_FragCoord.x))
    elif which == 7:
        return pack(bits_of(atan(exp2(max((v_a.z if u_s < gl_FragCoord.x else v_a.y), u_v.y)), (min(v_a.zxy, v_a).x * atan((v_a.z if v_a.y < v_a.z else v_b), (v_a.z if v_a.x < v_a.z else gl_FragCoord.x))))))
    elif which == 8:
        return pack(bits_of(max(step((u_s * tan(v_a.z)), (float(floatBitsToUint(v_a).x) if any(isnan(v_a)) else (gl_FragCoord.x if u_s < v_a.z else v_a.y))), float(row))))
    elif which == 9:
        return pack(bits_of(mod((v_a.zxy * 0.125).x, fma(clamp(v_a.x, (trunc(u_s) / atan(v_a.x)), step(v_b, (v_a.y if gl_FragCoord.x < gl_FragCoord.x else gl_FragCoord.x))), (u_s if length((v_a * 1.5)) < v_a.y else u_s), mix(u_s, (length(v_a.zxy) * pow(u_s, v_a.z)), smoothstep(step(v_a.y, v_a.x), length(v_a), (v_a.z - gl_FragCoord.x)))))))
    elif which == 10:
        return pack(column)
    elif which == 11:
        return pack(bits_of(pow(atan(vec3(gl_FragCoord.x, (u_s + v_a.x), u_s)), (log(pow(v_a.zxy, u_v)) * vec3((v_a.z if any(lessThan(v_a, u_v)) else v_a.y), fma(v_a.z, v_b, v_a.z), atan(v_a.y, gl_FragCoord.x)))).z))
    elif which == 12:
        return pack(clamp((column if v_a.x < length(u_v) else column), u_i, ((u_i // row) - column)))
    elif which == 13:
        return pack((max((row % column), (-column)) * (-(column if v_a.z < v_a.y else u_i))))
    elif which == 14:
        value = vec3(distance(cross(cross(v_a.zxy, u_v), mix(u_v, v_a, greaterThanEqual(v_a.zxy, v_a))), ((u_v + v_a) - (v_a * u_v))), float(((-row) if float(column) < (v_a.y + 7.0) else (~column))), u_v.y)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 15:
        value = (mix((v_a.xxz / v_a.zxy), (array(vec3, 3)(u_v, v_a, v_a)[abs(column % 3)] + u_v.xxz), greaterThanEqual(v_a.zxy, v_a)) if (fma(v_a.z, pow(v_a.x, v_b), atan(u_s)) / array(float, 2)(v_a.x, u_s)[(column ^ row) & 1]) < (float((uvec3(column, row, u_i) * 2654435761 - floatBitsToUint(v_a)).x) if mod(atan(v_a.z), u_s) < pow(clamp(u_s, gl_FragCoord.x, v_a.y), u_s) else array(float, 2)(v_a.y, pow(v_b, v_b))[(u_i & u_i) & 1]) else (cross((inverse(mat3(v_a.zxy, u_v, u_v)) * v_a), (inverse(mat3(v_a, v_a.zxy, u_v)) * v_a.zxy)) if all(lessThan((u_v if all(greaterThanEqual(v_a.zxy, v_a)) else v_a.zxy), (v_a + u_v))) else (v_a.zxy if roundEven(v_b) < float(u_i) else v_a.zxy)))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 16:
        value = ((((roundEven(v_a.z) / (u_v * v_a.z)) - sign((v_a * u_v))) if min(cross(v_a, u_v).z, step(dot(u_v, u_v), (v_a.y * v_a.x))) < v_a.x else (u_v + u_v.xxz)) if length((u_v + 0.125)) < float((row - -5)) else (((gl_FragCoord.x / v_b) - (v_a.zxy * 0.125)) * v_a.zxy).yzx)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 17:
        return pack(bits_of(length((vec3(((v_a.z if v_a.x < v_a.y else v_a.z) if distance(v_a, v_a.zxy) < clamp(gl_FragCoord.x, v_a.y, gl_FragCoord.x) else (v_a.y if v_a.z < gl_FragCoord.x else v_a.x)), (float(floatBitsToUint(v_a).x) / float(floatBitsToUint(v_a).x)), (gl_FragCoord.x + v_b)) / mix(v_a, mix(v_a.yzx, (u_v * 0.75), u_v), exp(normalize(v_a.zxy)))))))
    elif which == 18:
        return pack(bits_of(smoothstep(length(tan(v_a.zxy).zxy), gl_FragCoord.x, v_a.zxy.y)))
    elif which == 19:
        return pack((-floatBitsToInt((v_a.x - u_s))))
    elif which == 20:
        return pack(bits_of((v_a.z if log(v_a.z) < atan(v_a.z, v_a.y) else v_b)))
    elif which == 21:
        return pack(bits_of(u_s))
    elif which == 22:
        return pack(u_i)
    elif which == 23:
        return pack(floatBitsToInt((v_a.x + gl_FragCoord.x)))
    return vec4(0.0)
