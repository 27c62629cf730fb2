#version 330 core
// Ray-sphere intersection for each fragment of an impostor: exact silhouette, exact depth
// (gl_FragDepth, so beads occlude each other correctly) when the renderer defines EXACT_DEPTH,
// Lambert + ambient + Blinn-Phong specular.  Without EXACT_DEPTH (orthographic views with one
// sample, where the beads are drawn back to front and the order alone decides what is seen)
// the impostor's own depth, the bead centre's, is kept.  ORTHO (defined for orthographic
// views) specialises the ray set-up; the renderer compiles each variant it needs: llvmpipe then tests depth before
// shading and skips the per-fragment depth write.  The rim coverage (fraction of the pixel inside the silhouette) goes to alpha: with
// MSAA GL_SAMPLE_ALPHA_TO_COVERAGE turns it into a sample mask; without, the renderer blends
// the beads back to front (discard alone would make every edge jagged).

in vec3 v_pos;
flat in vec3 v_centre;
flat in float v_radius;
flat in float v_inv_radius;
flat in vec4 v_color;
flat in float v_inv_pixel;

uniform vec4 u_depth;     // projection rows: ndc z = (x z + y) / (z z + w), view-space z
uniform vec3 u_light;      // unit vector towards the light, view space
uniform vec3 u_half;       // orthographic views: the Blinn-Phong half vector, the same everywhere
uniform vec4 u_shading;    // ambient, diffuse, specular, shininess

out vec4 o_color;

// The Blinn-Phong lobe x^s as (1 - s (1 - x) / 8)^8, which tends to exp(-s (1 - x)) ~ x^s near
// the highlight (x = 1) and to 0 away from it: three squarings instead of pow(), whose log2 and
// exp2 cost llvmpipe a sixth of a 1080p frame.  render::shade() uses the same formula.
float specular_lobe(float x, float s) {
  float t = max(1.0 - s * (1.0 - x) * 0.125, 0.0);
  t *= t;
  t *= t;
  return t * t;
}

void main() {
#ifdef ORTHO
  // Rays parallel to -z from the impostor's point: the miss distance is the in-plane offset.
  vec3 ro = vec3(v_pos.xy, 0.0);
  const vec3 rd = vec3(0.0, 0.0, -1.0);
  vec3 oc = ro - v_centre;
  float b = -oc.z;
  float miss2 = dot(oc.xy, oc.xy);                   // squared distance of the ray from the centre
  vec3 half_vec = u_half;
#else
  vec3 ro = vec3(0.0);
  vec3 rd = normalize(v_pos);
  vec3 oc = ro - v_centre;
  float b = dot(oc, rd);
  float miss2 = dot(oc, oc) - b * b;                 // squared distance of the ray from the centre
  vec3 half_vec = normalize(u_light - rd);
#endif
  float inside_px = (v_radius - sqrt(max(miss2, 0.0))) * v_inv_pixel;
  float coverage = clamp(inside_px + 0.5, 0.0, 1.0);
  if (coverage <= 0.0) discard;
  float t = -b - sqrt(max(v_radius * v_radius - miss2, 0.0));
  vec3 hit = ro + t * rd;
  vec3 n = (hit - v_centre) * v_inv_radius;

  float diffuse = max(dot(n, u_light), 0.0);
  float spec = diffuse > 0.0 ? specular_lobe(max(dot(n, half_vec), 0.0), u_shading.w) : 0.0;
  vec3 rgb = v_color.rgb * (u_shading.x + u_shading.y * diffuse) + vec3(u_shading.z * spec);

#ifdef EXACT_DEPTH
  gl_FragDepth = 0.5 * (u_depth.x * hit.z + u_depth.y) / (u_depth.z * hit.z + u_depth.w) + 0.5;
#endif
  o_color = vec4(min(rgb, vec3(1.0)), coverage);
}
