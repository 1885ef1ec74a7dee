#include "visforce/run/run_spatial.hpp"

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
  if (sc.plant_kind == SimulationPlant::mujoco) {
    require_mujoco_layer("simulation.plant = mujoco", "the three-dimensional loop's MuJoCo plant");
    if (rendered) {
      throw std::invalid_argument("camera.source = rendered: the three-dimensional rendered camera runs on the analytic "
                                  "plant so far (simulation.plant: analytic)");
    }
#if VISFORCE_HAS_MUJOCO
    MujocoSpatialRun run = run_on_mujoco(sc, loop);
    out.simulation = std::move(run.result);
    out.analytic = std::move(run.analytic);
    out.summary = std::move(run.summary);
#endif
    return out;
  }
#if VISFORCE_HAS_VISION
  if (rendered) {
    SpatialRenderedCamera camera(sc);
    out.simulation = simulate_sampled(loop, spatial_initial_state(sc, loop), sc.simulation, *sc.sensing,
                                      sc.torque_limit, &camera);
    out.summary = spatial_run_summary(sc, loop, out.simulation);
    nlohmann::ordered_json c;
    c["source"] = to_string(sc.camera_source);
    c["image_size"] = {sc.image_size[0], sc.image_size[1]};
    c["gl"] = to_string(camera.renderer().context().backend());
    c["renderer"] = camera.renderer().context().renderer();
    c["detection"] = detection_summary(out.simulation.camera_frames);
    insert_before_events(out.summary, "camera", std::move(c));
    return out;
  }
#endif
  out.simulation = simulate(sc, loop);
  out.summary = spatial_run_summary(sc, loop, out.simulation);
  return out;
}

}  // namespace visforce
