#pragma once
// The machine lacks what a scenario needs: an OpenGL context for the rendered camera, the ffmpeg
// command for its videos. The command line reports it as "error: ..." with exit 5. A type of io,
// which every build has, so that the command line can tell it without the vision layer.
#include <stdexcept>

namespace visforce {

class MachineLacks : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace visforce
