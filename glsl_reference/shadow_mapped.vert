#version 330
uniform mat4 mvp;
uniform mat4 light_texture_mvp;
in vec3 in_pos;
in vec3 in_normal;
in vec3 in_color;
out vec3 v_normal;
out vec3 v_color;
out vec4 v_light;

void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    v_normal = in_normal;
    v_color = in_color;
    v_light = light_texture_mvp * vec4(in_pos, 1.0);
}
