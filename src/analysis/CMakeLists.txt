# Theorems 1 and 2 checked over runs and regions, the worst-case search and gain tuning; with
# VISFORCE_WITH_URDF the worst-case search and the margins also run a URDF arm's chain, and the
# three-dimensional loop's certificate is searched over a joint box. The two linearisations share one
# unity batch: their monodromies instantiate the same Eigen templates (the matrix exponential, the
# eigensolver), which a second batch would compile again.
set(analysis_private TBB::tbb NLopt::nlopt_cxx)
if(VISFORCE_WITH_URDF)
  list(APPEND analysis_private visforce::chain visforce::spatial)
endif()
visforce_layer(analysis
  SOURCES dissipation.cpp two_channel.cpp certificate.cpp worst_case.cpp certify.cpp tune.cpp gamma_map.cpp equilibrium.cpp
          monodromy.cpp chain_linearisation.cpp spatial_linearisation.cpp margins.cpp margins_output.cpp tune_margin.cpp
          tune_json.cpp observer_steady_state.cpp spatial_region_search.cpp spatial_certify.cpp
  PUBLIC visforce::core visforce::sim nlohmann_json::nlohmann_json
  PRIVATE ${analysis_private})
