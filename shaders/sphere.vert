#version 330 core
// Sphere impostors: one camera-facing square per bead (instanced, a 4-vertex triangle strip:
// llvmpipe pays per triangle as much as per fragment, so two triangles beat an octagon's six),
// large enough to hold the sphere's silhouette plus an anti-aliased rim; sphere.frag ray-casts
// the sphere inside it.
// Everything is in view space (camera at the origin looking down -z).

layout(location = 0) in vec2 a_corner;   // square corner, circumscribing the unit circle
layout(location = 1) in vec3 a_centre;   // bead centre, world
layout(location = 2) in float a_radius;  // bead radius, world
layout(location = 3) in vec4 a_color;    // base colour

uniform mat4 u_view;
uniform mat4 u_proj;
uniform bool u_ortho;
uniform float u_pixel;  // ortho: world units per pixel; perspective: per pixel at unit distance

out vec3 v_pos;
flat out vec3 v_centre;
flat out float v_radius;
flat out float v_inv_radius;
flat out vec4 v_color;
flat out float v_inv_pixel;

void main() {
  vec3 c = (u_view * vec4(a_centre, 1.0)).xyz;
  float r = a_radius;
  vec3 axis;
  float half_size;
  float pixel;  // world units per pixel at the bead
  if (u_ortho) {
    axis = vec3(0.0, 0.0, 1.0);
    pixel = u_pixel;
    half_size = r;
  } else {
    // The tangent cone from the eye cuts the plane through c normal to the eye-centre axis
    // in a circle of radius r d / sqrt(d^2 - r^2).
    float d = length(c);
    axis = -c / d;
    pixel = u_pixel * d;
    half_size = r * d / sqrt(max(d * d - r * r, 1e-12 * d * d));
  }
  vec3 right = normalize(abs(axis.y) < 0.99 ? cross(vec3(0.0, 1.0, 0.0), axis) : cross(axis, vec3(1.0, 0.0, 0.0)));
  vec3 up = cross(axis, right);
  half_size += 1.0 * pixel;  // room for the anti-aliased rim
  vec3 p = c + (a_corner.x * right + a_corner.y * up) * half_size;
  v_pos = p;
  v_centre = c;
  v_inv_pixel = 1.0 / pixel;
  v_radius = r;
  v_inv_radius = 1.0 / r;
  v_color = a_color;
  gl_Position = u_proj * vec4(p, 1.0);
}
