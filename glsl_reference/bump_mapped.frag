#version 330
uniform sampler2D heights;
uniform float bump_height;
uniform vec3 light_dir;
uniform vec3 eye_pos;
uniform float shininess;
in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
out vec4 f_color;

vec3 perturbed_normal(vec3 p, vec3 n, float height) {
    vec3 sigma_s = dFdx(p);
    vec3 sigma_t = dFdy(p);
    vec3 r1 = cross(sigma_t, n);
    vec3 r2 = cross(n, sigma_s);
    float det = dot(sigma_s, r1);
    vec3 gradient = sign(det) * (dFdx(height) * r1 + dFdy(height) * r2);
    return normalize(abs(det) * n - gradient);
}

void main() {
    vec4 texel = texture(heights, v_uv);
    vec3 n = perturbed_normal(v_world, normalize(v_normal), bump_height * texel.r);
    vec3 l = normalize(light_dir);
    vec3 h = normalize(l + normalize(eye_pos - v_world));
    float diffuse = max(dot(n, l), 0.0);
    float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), shininess) : 0.0;
    vec3 colour = vec3(0.55, 0.35 + 0.4 * texel.g, 0.25 + 0.5 * texel.b);
    f_color = vec4(clamp(colour * (0.15 + 0.85 * diffuse) + vec3(0.4 * specular), 0.0, 1.0), 1.0);
}
