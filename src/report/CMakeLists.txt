# Figures (gnuplot) and report.md / report.html from run folders; a URDF arm's figure draws it with the
# robot layer.
set(report_private "")
if(VISFORCE_WITH_URDF)
  list(APPEND report_private visforce::robot)
endif()
visforce_layer(report
  SOURCES child_process.cpp gnuplot.cpp plot.cpp plot_detail.cpp plot_arm.cpp plot_gamma_map.cpp plot_sampling_map.cpp plot_stability_map.cpp plot_tradeoff.cpp plot_observer.cpp plot_camera.cpp plot_image_plane.cpp report.cpp report_camera.cpp report_observer.cpp report_vision.cpp report_render.cpp report_verdicts.cpp report_tune.cpp report_names.cpp report_runs.cpp report_claims.cpp report_figures.cpp report_loose_ends.cpp report_parameters.cpp report_timings.cpp report_spatial.cpp
  PUBLIC visforce::io
  PRIVATE ${report_private})
