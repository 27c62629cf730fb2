#include "render/camera.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace magbeads::render {

glm::mat4 Camera::view_matrix() const { return glm::lookAt(eye, target, up); }

glm::vec2 Camera::window_half_extent(int w, int h) const {
  const float aspect = static_cast<float>(w) / static_cast<float>(h);
  float hw = half_width, hh = half_height;
  if (hw / hh < aspect)
    hw = hh * aspect;
  else
    hh = hw / aspect;
  return {hw, hh};
}

glm::mat4 Camera::projection_matrix(int w, int h) const {
  if (projection == Projection::orthographic) {
    const glm::vec2 e = window_half_extent(w, h);
    return glm::ortho(-e.x, e.x, -e.y, e.y, near_dist, far_dist);
  }
  return glm::perspective(fovy, static_cast<float>(w) / static_cast<float>(h), near_dist, far_dist);
}

float Camera::pixel_size(int w, int h) const {
  if (projection == Projection::orthographic) return 2.0f * window_half_extent(w, h).y / static_cast<float>(h);
  return 2.0f * std::tan(0.5f * fovy) / static_cast<float>(h);
}

glm::vec3 Camera::to_pixel(const glm::vec3& world, int w, int h) const {
  const glm::vec4 clip = projection_matrix(w, h) * view_matrix() * glm::vec4(world, 1.0f);
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  return {(0.5f * ndc.x + 0.5f) * static_cast<float>(w), (0.5f - 0.5f * ndc.y) * static_cast<float>(h),
          0.5f * ndc.z + 0.5f};
}

}  // namespace magbeads::render
