#include "visforce/run/run_spatial.hpp"

#include <optional>
#include <stdexcept>

#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/io/spatial_output.hpp"
#include "visforce/run/availability.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/spatial/spatial_sampled_simulation.hpp"
#endif
#if VISFORCE_HAS_MUJOCO
#include "visforce/mujoco/mujoco_spatial_plant.hpp"
#endif
#if VISFORCE_HAS_VISION
#include "visforce/vision/spatial_rendered_camera.hpp"
#endif

namespace visforce {

SpatialRunResult run_spatial_scenario(const SpatialScenario& sc, const SpatialClosedLoop& loop) {
  SpatialRunResult out;
  const bool rendered = sc.camera_source == CameraSource::rendered;
  if (rendered && !VISFORCE_HAS_VISION) {
    throw ScenarioError({"camera.source = rendered: this build has no vision layer (VISFORCE_WITH_VISION)"});
  }
  if (rendered && !sc.sensing) {
    throw std::invalid_argument("camera.source = rendered: needs a `sensing` section (frames are rendered at "
                                "sensing.camera.rate)");
  }
  // One camera per run: the MuJoCo run and its analytic twin each render their own frames.
#if VISFORCE_HAS_VISION
  std::optional<SpatialRenderedCamera> camera, twin;
  if (rendered) camera.emplace(sc);
  if (rendered && sc.plant_kind == SimulationPlant::mujoco) twin.emplace(sc);
  FrameSource* source = camera ? &*camera : nullptr;
  FrameSource* twin_source = twin ? &*twin : nullptr;
#else
  FrameSource* source = nullptr;
  FrameSource* twin_source = nullptr;
#endif
  if (sc.plant_kind == SimulationPlant::mujoco) {
    require_mujoco_layer("simulation.plant = mujoco", "the three-dimensional loop's MuJoCo plant");
#if VISFORCE_HAS_MUJOCO
    MujocoSpatialRun run = run_on_mujoco(sc, loop, source, twin_source);
    out.simulation = std::move(run.result);
    out.analytic = std::move(run.analytic);
    out.summary = std::move(run.summary);
#endif
  } else if (source) {
    out.simulation = simulate_sampled(loop, spatial_initial_state(sc, loop), sc.simulation, *sc.sensing,
                                      sc.torque_limit, source);
    out.summary = spatial_run_summary(sc, loop, out.simulation);
  } else {
    out.simulation = simulate(sc, loop);
    out.summary = spatial_run_summary(sc, loop, out.simulation);
  }
#if VISFORCE_HAS_VISION
  if (camera) {
    nlohmann::ordered_json c;
    c["source"] = to_string(sc.camera_source);
    c["image_size"] = {sc.image_size[0], sc.image_size[1]};
    c["gl"] = to_string(camera->renderer().context().backend());
    c["renderer"] = camera->renderer().context().renderer();
    c["detection"] = detection_summary(out.simulation.camera_frames);
    insert_before_events(out.summary, "camera", std::move(c));
  }
#endif
  (void)twin_source;
  return out;
}

void write_spatial_run_folder(const SpatialScenario& sc, const SpatialClosedLoop& loop, const SpatialRunResult& result,
                              const std::filesystem::path& dir, bool save_frames) {
  write_spatial_run(result.simulation, loop.dof(), result.summary, dir);
#if VISFORCE_HAS_VISION
  if (!result.simulation.camera_frames.empty()) write_spatial_camera_video(sc, result.simulation.camera_frames, dir, save_frames);
#else
  (void)sc, (void)save_frames;  // no rendered run without the vision layer: run_spatial_scenario refuses it
#endif
}

}  // namespace visforce
