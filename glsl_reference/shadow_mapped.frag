#version 330
uniform sampler2DShadow shadow_map;
uniform vec3 light_dir;
uniform float depth_bias;
uniform float ambient;
in vec3 v_normal;
in vec3 v_color;
in vec4 v_light;
out vec4 f_color;

void main() {
    vec4 where = v_light - vec4(0.0, 0.0, depth_bias * v_light.w, 0.0);
    float visible = 0.25 * (textureProjOffset(shadow_map, where, ivec2(-1, -1)) +
                            textureProjOffset(shadow_map, where, ivec2(1, -1)) +
                            textureProjOffset(shadow_map, where, ivec2(-1, 1)) +
                            textureProjOffset(shadow_map, where, ivec2(1, 1)));
    float diffuse = max(dot(normalize(v_normal), normalize(light_dir)), 0.0);
    f_color = vec4(v_color * (ambient + (1.0 - ambient) * diffuse * visible), 1.0);
}
