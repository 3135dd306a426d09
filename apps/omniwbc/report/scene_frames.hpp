#pragma once
// Pictures of a MuJoCo run for the report: the scene rendered offscreen at
// mujoco.frames_fps while the simulation runs, as PNG files, then a WebM video
// made by ffmpeg when it is installed.
#include <memory>
#include <string>
#include <vector>

#include "omniwbc/mujoco/mujoco_engine.hpp"
#include "omniwbc/mujoco/offscreen_renderer.hpp"
#include "omniwbc/sim/simulator.hpp"

namespace omniwbc::report {

class SceneFrames {
 public:
  /// Hooks onto sim (which must run on the MuJoCo engine). If no renderer can
  /// be made, warning() says why and nothing is recorded.
  SceneFrames(Simulator& sim, const std::string& dir, const std::string& stem);
  /// Makes the video from the frames (if ffmpeg is installed and mujoco.video is set).
  void finish();
  const std::vector<std::string>& frames() const { return frames_; }
  const std::string& video() const { return video_; }
  const std::string& warning() const { return warning_; }

 private:
  void onRow(double t);
  Simulator& sim_;
  const MujocoEngine* engine_ = nullptr;  // sim_'s engine when it is MuJoCo
  std::string dir_, stem_, warning_, video_;
  std::unique_ptr<OffscreenRenderer> renderer_;
  std::vector<std::string> frames_;
  double next_ = 0, period_ = 0.1;
  int track_ = 0;
};

}  // namespace omniwbc::report
