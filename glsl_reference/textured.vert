#version 330
uniform mat4 mvp;
uniform vec4 uv_transform;
in vec3 in_pos;
in vec2 in_uv;
out vec2 v_uv;

void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    v_uv = in_uv * uv_transform.xy + uv_transform.zw;
}
