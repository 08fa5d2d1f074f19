#version 330
uniform mat4 mvp;
uniform mat4 model;
uniform mat3 normal_matrix;
in vec3 in_pos;
in vec3 in_normal;
out vec3 v_world;
out vec3 v_normal;

void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    v_world = (model * vec4(in_pos, 1.0)).xyz;
    v_normal = normal_matrix * in_normal;
}
