#version 330
uniform vec3 light_dir;
uniform vec3 eye_pos;
uniform float ambient;
uniform float shininess;
in vec3 v_normal;
in vec3 v_world;
in vec3 v_color;
out vec4 f_color;

void main() {
    vec3 n = normalize(v_normal);
    vec3 l = normalize(light_dir);
    vec3 v = normalize(eye_pos - v_world);
    vec3 h = normalize(l + v);
    float diffuse = max(dot(n, l), 0.0);
    float specular = 0.0;
    if (diffuse > 0.0)
        specular = pow(max(dot(n, h), 0.0), shininess);
    vec3 colour = mix(v_color * ambient, v_color, diffuse) + vec3(0.5 * specular);
    f_color = vec4(clamp(colour, 0.0, 1.0), 1.0);
}
