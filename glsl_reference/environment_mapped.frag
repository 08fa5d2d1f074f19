#version 330
uniform samplerCube environment;
uniform vec3 eye_pos;
uniform vec3 base_color;
uniform float fresnel0;
in vec3 v_world;
in vec3 v_normal;
out vec4 f_color;

void main() {
    vec3 n = normalize(v_normal);
    vec3 view = normalize(v_world - eye_pos);
    vec3 mirrored = reflect(view, n);
    float cos_theta = max(dot(-view, n), 0.0);
    float k = fresnel0 + (1.0 - fresnel0) * pow(1.0 - cos_theta, 5.0);
    f_color = vec4(mix(base_color, texture(environment, mirrored).rgb, k), 1.0);
}
