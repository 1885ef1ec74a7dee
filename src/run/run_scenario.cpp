#include "visforce/run/run_scenario.hpp"

#include <optional>
#include <stdexcept>
#include <utility>

#include "visforce/io/output.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/sim/sampled_simulation.hpp"
#include "visforce/vision/rendered_camera.hpp"

namespace visforce {

RunResult run_scenario(const Scenario& sc) {
  RunResult out;
  const bool rendered = sc.vision.source == CameraSource::rendered;
  if (rendered && !sc.sensing) {
    throw std::invalid_argument("camera.source = rendered: needs a `sensing` section (frames are rendered at "
                                "sensing.camera.rate)");
  }
  // The rendered camera's frames: one camera per run, so the MuJoCo run and its analytic twin each
  // render from their own state. Both are made before either run, so a missing GL context fails
  // before any simulation.
  std::optional<RenderedCamera> camera, twin;
  if (rendered) {
    const GlBackend backend = gl_backend_from_environment();
    camera.emplace(sc, backend);
    if (sc.plant_kind == SimulationPlant::mujoco) twin.emplace(sc, backend);
  }
  FrameSource* source = camera ? &*camera : nullptr;
  switch (sc.plant_kind) {
    case SimulationPlant::mujoco: {
      MujocoRun run = run_on_mujoco(sc, source, twin ? &*twin : nullptr);
      out.simulation = std::move(run.result);
      out.summary = std::move(run.summary);
      out.analytic = std::move(run.analytic);
      break;
    }
    case SimulationPlant::analytic: {
      const ClosedLoop loop = make_closed_loop(sc);
      out.simulation = simulate(sc, loop, source);
      out.summary = run_summary(sc, loop, out.simulation);
      break;
    }
  }
  if (camera) {
    const GlContext& gl = camera->renderer().context();
    nlohmann::ordered_json cam = camera_summary(sc, out.simulation, to_string(gl.backend()), gl.renderer());
    if (out.analytic) cam["analytic_detection"] = detection_summary(out.analytic->camera_frames);
    insert_before_events(out.summary, "camera", std::move(cam));
  }
  return out;
}

}  // namespace visforce
