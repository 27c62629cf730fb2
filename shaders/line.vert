#version 330 core
// Lines (cell outline, walls) as instanced screen-space quads of a given width in pixels:
// core profiles do not promise wide GL lines.

layout(location = 0) in vec2 a_corner;   // x: 0 at end a, 1 at end b; y: -1 or +1 across
layout(location = 1) in vec3 a_a;
layout(location = 2) in vec3 a_b;
layout(location = 3) in vec4 a_color;
layout(location = 4) in float a_width;   // pixels

uniform mat4 u_view_proj;
uniform vec2 u_viewport;  // pixels

out vec4 v_color;

void main() {
  vec4 ca = u_view_proj * vec4(a_a, 1.0);
  vec4 cb = u_view_proj * vec4(a_b, 1.0);
  vec2 sa = ca.xy / ca.w * u_viewport;
  vec2 sb = cb.xy / cb.w * u_viewport;
  vec2 dir = sb - sa;
  float len = length(dir);
  dir = len > 1e-6 ? dir / len : vec2(1.0, 0.0);
  vec2 normal = vec2(-dir.y, dir.x);
  vec4 c = mix(ca, cb, a_corner.x);
  // Extend by half a width at both ends so that corners close; offset across by half a width.
  vec2 offset_px = (normal * a_corner.y + dir * (2.0 * a_corner.x - 1.0)) * 0.5 * a_width;
  c.xy += offset_px * 2.0 / u_viewport * c.w;  // pixels -> NDC -> clip
  gl_Position = c;
  v_color = a_color;
}
