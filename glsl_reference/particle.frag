#version 330
in vec2 v_uv;
in vec4 v_color;
out vec4 f_color;

void main() {
    float falloff = clamp(1.0 - dot(v_uv, v_uv), 0.0, 1.0);
    f_color = vec4(v_color.rgb, v_color.a * falloff * falloff);
}
