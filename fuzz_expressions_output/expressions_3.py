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
        value = mix(vec3(v_b, u_s, gl_FragCoord.x), u_v.xxz, lessThan(ivec3(v_a * 1000.0), ivec3(column, row, u_i)))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 1:
        return pack(u_i)
    elif which == 2:
        return pack(((row // column) if exp(v_a.x) < clamp(v_a.x, v_b, u_s) else (u_i | u_i)))
    elif which == 3:
        return pack(bits_of(float(min(floatBitsToUint(v_a.zxy), floatBitsToUint(v_a)).x)))
    elif which == 4:
        value = atan(cross(pow(vec3((v_a.z if v_b < gl_FragCoord.x else v_a.y), length(v_a), determinant(mat3(v_a, u_v, v_a))), (u_v - 0.75)), vec3(determinant(mat3(round(v_a), cross(u_v, v_a), (v_a if v_a.z < gl_FragCoord.x else v_a.zxy))), float((column % column)), (v_a.x - (v_a.x / v_a.y)))), fma(((v_a * 1.5) / (u_v - 0.25)), pow(vec3(sin(v_b), u_v.x, v_a.x), (pow(v_a, v_a) if all(greaterThanEqual(v_a.zxy, v_a)) else v_a)), (u_v - 7.0)))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 5:
        return pack(((column | 7) | (column << column)))
    elif which == 6:
        value = array(vec3, 3)((float((uvec3(column, row, u_i) * 2654435761 >> ivec3(column, row, u_i)).x) + u_v), u_v.xxz, (v_a.zxy - mod(v_a, u_v).yzx))[abs(floatBitsToInt(v_b) % 3)]
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 7:
        return pack(bits_of((v_a.y * 3.0)))
    elif which == 8:
        return pack((column << int(floatBitsToUint(v_a).z)))
    elif which == 9:
        return pack(bits_of(u_s))
    elif which == 10:
        value = (pow(v_a, fma((u_s * u_v), v_a, atan(v_a.zxy, u_v))) + (gl_FragCoord.x - float((u_i if u_s < v_a.z else u_i))))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 11:
        value = mix(faceforward(v_a.zxy, (v_a.zxy + 7.0), atan(u_v, u_v)), v_a, (smoothstep(v_a, v_a.zxy, u_v) if u_s < fma(gl_FragCoord.x, v_a.x, v_a.x) else v_a.zxy)).yzx
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 12:
        return pack((row + 255))
    elif which == 13:
        value = (atan(uintBitsToFloat(uvec3(v_a * 1e9) >> 2), v_a) if u_s < ((fract(v_a.x) - (u_s * v_b)) if any(not_(greaterThanEqual(v_a.zxy, v_a))) else v_b) else v_a.zxy)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 14:
        value = vec3(clamp(v_a.y, v_a.y, v_a.x), (v_a.z if any(lessThan(v_a, u_v)) else u_s), mod(v_a.x, v_a.z))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 15:
        value = ((u_v - 0.5).xxz / v_a.zxy)
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 16:
        return pack(row)
    elif which == 17:
        return pack(bits_of(v_a.x))
    elif which == 18:
        value = cross((((v_a if all(greaterThanEqual(v_a.zxy, v_a)) else v_a.zxy) - vec3(floatBitsToUint(v_a))) * u_v.xxz).xxz, cross(array(vec3, 3)(clamp(v_a.zxy, faceforward(v_a, v_a.zxy, v_a), (v_a + 0.75)), max((v_a.zxy if v_a.x < gl_FragCoord.x else u_v), v_a), u_v)[abs(floatBitsToInt(length(v_a.zxy)) % 3)], vec3(vec3(v_a.y, gl_FragCoord.x, v_a.z).y, distance(u_v, v_a.zxy), v_a.x)))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 19:
        value = (faceforward(u_v, (v_a + 0.75), (v_a.zxy + 0.75)) - (u_v + cross(reflect(u_v, u_v), (u_v if v_a.y < v_b else v_a))))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 20:
        value = vec3((dot(v_a, u_v) - step(v_a.x, v_a.z)), (u_v.x / length(u_v)), mod(u_v.z, length(u_v)))
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 21:
        return pack(floatBitsToInt(dot(vec3(v_a.z, u_s, v_a.z), vec3(u_s, v_a.x, v_b))))
    elif which == 22:
        value = v_a
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    elif which == 23:
        value = u_v
        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)
        return pack(bits_of(part))
    return vec4(0.0)
