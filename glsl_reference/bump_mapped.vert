#version 330
uniform mat4 mvp;
uniform mat4 model;
uniform mat3 normal_matrix;
uniform float uv_scale;
in vec3 in_pos;
in vec3 in_normal;
in vec2 in_uv;
out vec3 v_world;
out vec3 v_normal;
out vec2 v_uv;

void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    v_world = (model * vec4(in_pos, 1.0)).xyz;
    v_normal = normal_matrix * in_normal;
    v_uv = in_uv * uv_scale;
}
