#pragma once
// Headless pictures of a MuJoCo scene (docs/mujoco.md): an EGL context on
// Mesa's surfaceless platform (no display, no window), MuJoCo's own renderer
// into its offscreen buffer, and PNG files.
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace omniwbc {

class OffscreenRenderer {
 public:
  /// The image size is the model's offscreen buffer (visual/global offwidth,
  /// offheight). Throws omniwbc::Error when no EGL/OpenGL context can be made.
  explicit OffscreenRenderer(const mjModel* model);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Renders d, the camera following body `track` from behind and above;
  /// returns RGB, rows from the top.
  const std::vector<unsigned char>& render(const mjData* d, int track);
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

 private:
  struct Gl;
  Gl* gl_ = nullptr;
  const mjModel* m_;
  int width_, height_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<unsigned char> rgb_, flipped_;
};

/// Writes 8-bit RGB rows (top first) as PNG through a temporary name; throws omniwbc::Error.
void writePng(const std::string& path, const unsigned char* rgb, int width, int height);

}  // namespace omniwbc
