#include "visforce/run/run_scenario.hpp"

#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "visforce/config.hpp"
#include "visforce/io/output.hpp"
#include "visforce/run/availability.hpp"
#include "visforce/sim/sampled_simulation.hpp"
#if VISFORCE_HAS_MUJOCO
#include "visforce/mujoco/mujoco_plant.hpp"
#endif
#if VISFORCE_HAS_VISION
#include "visforce/vision/rendered_camera.hpp"
#endif
#if VISFORCE_HAS_URDF
#include "visforce/chain/chain_scenario.hpp"
#include "visforce/io/chain_output.hpp"
#endif
#if VISFORCE_HAS_MUJOCO
#include "visforce/mujoco/mujoco_chain_plant.hpp"  // its content needs VISFORCE_HAS_URDF too
#endif

namespace visforce {

namespace {

// The rendered camera's frames: one camera per run, so the MuJoCo run and its analytic twin each
// render from their own state. Both are made before either run, so a missing GL context fails
// before any simulation. Without the layers, require_built_layers has refused what needs them.
struct Cameras {
  FrameSource* source = nullptr;
  FrameSource* twin_source = nullptr;
#if VISFORCE_HAS_VISION
  std::optional<RenderedCamera> camera, twin;
#endif

  explicit Cameras(const Scenario& sc) {
#if VISFORCE_HAS_VISION
    if (sc.vision.source != CameraSource::rendered) return;
    const GlBackend backend = gl_backend_from_environment();
    camera.emplace(sc, backend);
    if (sc.plant_kind == SimulationPlant::mujoco) twin.emplace(sc, backend);
    source = &*camera;
    if (twin) twin_source = &*twin;
#else
    (void)sc;
#endif
  }

  // summary.json's `camera`, from the run's frames and its analytic twin's (none on the analytic plant).
  template <class Record>
  void summarise(const Scenario& sc, nlohmann::ordered_json& summary, const std::vector<Record>& frames,
                 const std::vector<Record>* twin_frames) {
#if VISFORCE_HAS_VISION
    if (!camera) return;
    const GlContext& gl = camera->renderer().context();
    nlohmann::ordered_json cam = camera_summary(sc, detection_summary(frames), to_string(gl.backend()), gl.renderer());
    if (twin_frames) cam["analytic_detection"] = detection_summary(*twin_frames);
    insert_before_events(summary, "camera", std::move(cam));
#else
    (void)sc, (void)summary, (void)frames, (void)twin_frames;
#endif
  }
};

#if VISFORCE_HAS_URDF
// A URDF arm: the chain's loop on the analytic plant or MuJoCo's (which also runs the analytic one, for
// summary.json's comparison), continuous, sampled or estimated, with the model's image or the
// rendered camera's frames.
RunResult run_urdf_arm(const Scenario& sc, FrameSource* source, [[maybe_unused]] FrameSource* twin_source) {
  const ChainClosedLoop loop = make_chain_loop(sc);
  RunResult out;
#if VISFORCE_HAS_MUJOCO
  if (sc.plant_kind == SimulationPlant::mujoco) {
    MujocoChainRun run = run_on_mujoco(sc, loop, source, twin_source);
    out.chain = std::move(run.result);
    out.analytic_chain = std::move(run.analytic);
    out.summary = std::move(run.summary);
    return out;
  }
#endif
  out.chain = simulate(sc, loop, source);
  out.summary = chain_run_summary(sc, loop, *out.chain);
  return out;
}
#endif

}  // namespace

#if VISFORCE_HAS_URDF
const std::vector<Event>& RunResult::events() const { return chain ? chain->events : simulation.events; }
RunStatus RunResult::status() const { return chain ? chain->status : simulation.status; }
std::size_t RunResult::sample_count() const { return chain ? chain->samples.size() : simulation.samples.size(); }
std::uint64_t RunResult::steps() const { return chain ? chain->steps : simulation.steps; }
#else
const std::vector<Event>& RunResult::events() const { return simulation.events; }
RunStatus RunResult::status() const { return simulation.status; }
std::size_t RunResult::sample_count() const { return simulation.samples.size(); }
std::uint64_t RunResult::steps() const { return simulation.steps; }
#endif

RunResult run_scenario(const Scenario& sc) {
  RunResult out;
  const bool rendered = sc.vision.source == CameraSource::rendered;
  if (rendered && !sc.sensing) {
    throw std::invalid_argument("camera.source = rendered: needs a `sensing` section (frames are rendered at "
                                "sensing.camera.rate)");
  }
  require_built_layers(sc);
  Cameras cameras(sc);
#if VISFORCE_HAS_URDF
  if (sc.urdf_arm) {
    out = run_urdf_arm(sc, cameras.source, cameras.twin_source);
    cameras.summarise(sc, out.summary, out.chain->camera_frames,
                      out.analytic_chain ? &out.analytic_chain->camera_frames : nullptr);
    return out;
  }
#endif
  switch (sc.plant_kind) {
    case SimulationPlant::mujoco: {
#if VISFORCE_HAS_MUJOCO
      MujocoRun run = run_on_mujoco(sc, cameras.source, cameras.twin_source);
      out.simulation = std::move(run.result);
      out.summary = std::move(run.summary);
      out.analytic = std::move(run.analytic);
#endif
      break;
    }
    case SimulationPlant::analytic: {
      const ClosedLoop loop = make_closed_loop(sc);
      out.simulation = simulate(sc, loop, cameras.source);
      out.summary = run_summary(sc, loop, out.simulation);
      break;
    }
  }
  cameras.summarise(sc, out.summary, out.simulation.camera_frames, out.analytic ? &out.analytic->camera_frames : nullptr);
  return out;
}

}  // namespace visforce
