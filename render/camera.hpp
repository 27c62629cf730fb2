// Cameras as plain data: orthographic (top and side views) or perspective, in world units [m].
#pragma once

#include <glm/glm.hpp>

namespace magbeads::render {

/// Where the camera is and what it sees.  The visible window is centred on the view axis;
/// when the image aspect ratio differs from half_width/half_height the window is widened
/// (never stretched), so a pixel is always square in world units.
struct Camera {
  enum class Projection { orthographic, perspective };
  Projection projection = Projection::orthographic;  ///< orthographic or perspective
  glm::vec3 eye{0.0f, 0.0f, 1.0f};                   ///< camera position [m]
  glm::vec3 target{0.0f, 0.0f, 0.0f};                ///< point on the view axis [m]
  glm::vec3 up{0.0f, 1.0f, 0.0f};                    ///< world direction that appears up in the image
  float half_width = 0.5f;                           ///< orthographic: half of the visible width [m]
  float half_height = 0.5f;                          ///< orthographic: half of the visible height [m]
  float fovy = 0.6f;                                 ///< perspective: vertical field of view [rad]
  float near_dist = 1e-4f;                           ///< distance of the near clipping plane from the eye [m]
  float far_dist = 1.0f;                             ///< distance of the far clipping plane from the eye [m]

  /// World -> view (eye at the origin looking down -z, up = +y).
  glm::mat4 view_matrix() const;
  /// View -> clip for a w x h image (window widened to the image aspect).
  glm::mat4 projection_matrix(int w, int h) const;
  /// Visible half extents [m] of the orthographic window for a w x h image.
  glm::vec2 window_half_extent(int w, int h) const;
  /// Orthographic: world units [m] per pixel; perspective: per pixel at unit distance.
  float pixel_size(int w, int h) const;
  /// Pixel coordinates of a world point in a w x h image: x right, y down, (0.5, 0.5) the
  /// centre of the top-left pixel; z is the depth in [0, 1].
  glm::vec3 to_pixel(const glm::vec3& world, int w, int h) const;
};

}  // namespace magbeads::render
