#include "scene_frames.hpp"

#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/run_files.hpp"

namespace omniwbc::report {

namespace fs = std::filesystem;

SceneFrames::SceneFrames(Simulator& sim, const std::string& dir, const std::string& stem)
    : sim_(sim), dir_(dir), stem_(stem), period_(1.0 / sim.scenario().mujoco.frames_fps) {
  engine_ = dynamic_cast<const MujocoEngine*>(&sim.engine());
  if (!engine_ || !sim.scenario().mujoco.frames) return;
  try {
    renderer_ = std::make_unique<OffscreenRenderer>(engine_->mjModelPtr());
  } catch (const Error& e) {
    warning_ = e.what();
    return;
  }
  track_ = mj_name2id(engine_->mjModelPtr(), mjOBJ_BODY, sim.model().body_names[Model::kChassisBody].c_str());
  fs::remove_all(fs::path(dir_) / (stem_ + "_frames"));
  fs::create_directories(fs::path(dir_) / (stem_ + "_frames"));
  sim.on_row = [this](double t) { onRow(t); };
}

void SceneFrames::onRow(double t) {
  if (t + 1e-9 < next_) return;
  next_ += period_;
  const std::vector<unsigned char>& rgb = renderer_->render(engine_->mjDataPtr(), track_);
  const std::string rel = fmt::format("{}_frames/frame_{:04d}.png", stem_, frames_.size());
  try {
    writePng((fs::path(dir_) / rel).string(), rgb.data(), renderer_->width(), renderer_->height());
  } catch (const Error& e) {  // a full disk: the run's files cannot be written (exit 3)
    throw WriteError(e.where(), e.problem());
  }
  frames_.push_back(rel);
}

void SceneFrames::finish() {
  sim_.on_row = nullptr;
  if (frames_.size() < 2 || !sim_.scenario().mujoco.video) return;
  if (std::system("ffmpeg -version > /dev/null 2>&1") != 0) {
    warning_ = "ffmpeg is not installed: no video (the frames are in " + stem_ + "_frames/)";
    return;
  }
  const fs::path out = fs::path(dir_) / (stem_ + ".webm"), tmp = fs::path(dir_) / (stem_ + ".partial.webm");
  const std::string cmd = fmt::format(
      "ffmpeg -y -loglevel error -framerate {} -i '{}' -c:v libvpx -b:v 2M -deadline realtime -cpu-used 8 '{}' "
      "> /dev/null 2>&1",
      sim_.scenario().mujoco.frames_fps, (fs::path(dir_) / (stem_ + "_frames") / "frame_%04d.png").string(),
      tmp.string());
  if (std::system(cmd.c_str()) != 0 || !fs::exists(tmp)) {
    fs::remove(tmp);
    warning_ = "ffmpeg could not make the video";
    return;
  }
  fs::rename(tmp, out);
  video_ = stem_ + ".webm";
}

}  // namespace omniwbc::report
