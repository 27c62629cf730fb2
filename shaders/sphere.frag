#version 330 core
// Ray-sphere intersection for each fragment of an impostor: exact silhouette, exact depth
// (gl_FragDepth, so beads occlude each other correctly), Lambert + ambient + Blinn-Phong
// specular.  The rim coverage (fraction of the pixel inside the silhouette) goes to alpha: with
// MSAA GL_SAMPLE_ALPHA_TO_COVERAGE turns it into a sample mask; without, the renderer blends
// the beads back to front (discard alone would make every edge jagged).

in vec3 v_pos;
flat in vec3 v_centre;
flat in float v_radius;
flat in vec4 v_color;
flat in float v_pixel;

uniform vec4 u_depth;     // projection rows: ndc z = (x z + y) / (z z + w), view-space z
uniform bool u_ortho;
uniform vec3 u_light;      // unit vector towards the light, view space
uniform vec4 u_shading;    // ambient, diffuse, specular, shininess

out vec4 o_color;

void main() {
  vec3 ro = u_ortho ? vec3(v_pos.xy, 0.0) : vec3(0.0);
  vec3 rd = u_ortho ? vec3(0.0, 0.0, -1.0) : normalize(v_pos);
  vec3 oc = ro - v_centre;
  float b = dot(oc, rd);
  float miss2 = dot(oc, oc) - b * b;                 // squared distance of the ray from the centre
  float inside_px = (v_radius - sqrt(max(miss2, 0.0))) / v_pixel;
  float coverage = clamp(inside_px + 0.5, 0.0, 1.0);
  if (coverage <= 0.0) discard;
  float t = -b - sqrt(max(v_radius * v_radius - miss2, 0.0));
  vec3 hit = ro + t * rd;
  vec3 n = normalize(hit - v_centre);

  vec3 view_dir = -rd;
  float diffuse = max(dot(n, u_light), 0.0);
  vec3 half_vec = normalize(u_light + view_dir);
  float spec = diffuse > 0.0 ? pow(max(dot(n, half_vec), 0.0), u_shading.w) : 0.0;
  vec3 rgb = v_color.rgb * (u_shading.x + u_shading.y * diffuse) + vec3(u_shading.z * spec);

  gl_FragDepth = 0.5 * (u_depth.x * hit.z + u_depth.y) / (u_depth.z * hit.z + u_depth.w) + 0.5;
  o_color = vec4(min(rgb, vec3(1.0)), coverage);
}
