#version 330
in vec4 in_pos;
in vec3 in_color;
out vec3 v_color;

void main() {
    gl_Position = in_pos;
    v_color = in_color;
}
