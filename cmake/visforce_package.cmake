# Installation: the layers, the umbrella target, the headers, the CLI, the CMake package
# (lib/cmake/visforce) and the pkg-config file (lib/pkgconfig/visforce.pc).
include(CMakePackageConfigHelpers)

set(VISFORCE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/visforce)

# The package each external dependency of a layer comes from, and its pkg-config name ("-" when it
# has no .pc file and is linked by name instead; "" when it needs nothing in the .pc file).
set(_visforce_package_Eigen3::Eigen Eigen3)
set(_visforce_package_nlohmann_json::nlohmann_json nlohmann_json)
set(_visforce_package_yaml-cpp yaml-cpp)
set(_visforce_package_TBB::tbb TBB)
set(_visforce_package_NLopt::nlopt_cxx NLopt)
set(_visforce_package_mujoco::mujoco mujoco)
set(_visforce_package_Boost::boost Boost)
# The vision layer's libraries: cmake/visforce_vision_deps.cmake, installed with the package.
foreach(_dep opencv_core opencv_imgproc opencv_calib3d egl_headers osmesa_headers)
  set(_visforce_package_visforce_deps::${_dep} visforce_vision_deps)
endforeach()
set(_visforce_package_dl visforce_vision_deps)
# The robot layer's: cmake/visforce_robot_deps.cmake, installed with the package.
set(_visforce_package_visforce_deps::orocos_kdl visforce_robot_deps)
set(_visforce_package_urdfdom::urdfdom_model visforce_robot_deps)  # dlopen of the GL backend (CMAKE_DL_LIBS)
set(_visforce_pc_Eigen3 "eigen3 >= 3.4")
set(_visforce_pc_nlohmann_json "nlohmann_json >= 3")
set(_visforce_pc_yaml-cpp yaml-cpp)
set(_visforce_pc_TBB tbb)
set(_visforce_pc_NLopt nlopt_cxx)
set(_visforce_pc_mujoco -)
set(_visforce_pc_Boost "")
# No .pc files either: linked by name.
set(_visforce_pc_visforce_robot_deps "orocos-kdl >= 1.5, urdfdom")
set(_visforce_pc_visforce_vision_deps "-lopencv_calib3d -lopencv_imgproc -lopencv_core -ldl")

# visforce_install(): call once every layer is defined.
function(visforce_install)
  get_property(layer_targets GLOBAL PROPERTY VISFORCE_LAYERS)
  set(table "set(_visforce_layers")
  set(layers "")
  set(packages_all "")
  foreach(target IN LISTS layer_targets)
    string(REGEX REPLACE "^visforce_" "" layer ${target})
    list(APPEND layers ${layer})
    string(APPEND table " ${layer}")
  endforeach()
  string(APPEND table ")\n")

  foreach(layer IN LISTS layers)
    install(TARGETS visforce_${layer} EXPORT visforce-${layer}
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(EXPORT visforce-${layer} NAMESPACE visforce:: FILE visforce-${layer}-targets.cmake
      DESTINATION ${VISFORCE_CMAKE_DIR})
    # What loading this layer needs first: the layers it links and the packages of the rest.
    get_property(deps GLOBAL PROPERTY VISFORCE_DEPS_${layer})
    set(dep_layers "")
    set(dep_packages "")
    foreach(dep IN LISTS deps)
      if(dep MATCHES "^visforce::(.+)$")
        list(APPEND dep_layers ${CMAKE_MATCH_1})
      elseif(DEFINED _visforce_package_${dep})
        list(APPEND dep_packages ${_visforce_package_${dep}})
      else()
        message(FATAL_ERROR "visforce_${layer} links ${dep}, which cmake/visforce_package.cmake does "
                            "not know: add its package there and in cmake/visforceConfig.cmake.in")
      endif()
    endforeach()
    list(REMOVE_DUPLICATES dep_packages)
    list(APPEND packages_all ${dep_packages})
    string(APPEND table "set(_visforce_${layer}_layers ${dep_layers})\n")
    string(APPEND table "set(_visforce_${layer}_packages ${dep_packages})\n")
  endforeach()
  string(STRIP "${table}" VISFORCE_COMPONENT_TABLE)

  install(TARGETS visforce EXPORT visforce-visforce)
  install(EXPORT visforce-visforce NAMESPACE visforce:: FILE visforce-visforce-targets.cmake
    DESTINATION ${VISFORCE_CMAKE_DIR})
  # The public headers of the layers built: an optional layer left out (VISFORCE_WITH_URDF,
  # VISFORCE_WITH_MUJOCO, VISFORCE_WITH_VISION) installs no header, library or component.
  # The viewer's headers are the command's (src/view), not the installed API's.
  set(unbuilt_headers PATTERN view EXCLUDE)
  foreach(optional IN ITEMS robot chain mujoco vision)
    if(NOT optional IN_LIST layers)
      list(APPEND unbuilt_headers PATTERN ${optional} EXCLUDE)
    endif()
  endforeach()
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/visforce DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.hpp" ${unbuilt_headers})
  install(FILES ${PROJECT_BINARY_DIR}/generated/visforce/version.hpp ${PROJECT_BINARY_DIR}/generated/visforce/config.hpp
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/visforce)
  install(TARGETS visforce_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The arms (URDF) and the paper's scenarios, for programs and users of the installed package.
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/scenarios
    DESTINATION ${CMAKE_INSTALL_DATADIR}/visforce)

  # Before 1.0 a minor version may break the API (0.2.0 moved every public header), so only the same
  # major.minor is compatible.
  set(NLOPT_CONFIG_DIR ${NLopt_DIR})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/visforceConfig.cmake.in
    ${PROJECT_BINARY_DIR}/visforceConfig.cmake INSTALL_DESTINATION ${VISFORCE_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/visforceConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/visforceConfig.cmake ${PROJECT_BINARY_DIR}/visforceConfigVersion.cmake
    DESTINATION ${VISFORCE_CMAKE_DIR})
  if("robot" IN_LIST layers)
    install(FILES ${PROJECT_SOURCE_DIR}/cmake/visforce_robot_deps.cmake DESTINATION ${VISFORCE_CMAKE_DIR})
  endif()
  if("vision" IN_LIST layers)
    install(FILES ${PROJECT_SOURCE_DIR}/cmake/visforce_vision_deps.cmake DESTINATION ${VISFORCE_CMAKE_DIR})
  endif()

  # pkg-config: one package for the whole library. The layers are static, so a program links their
  # dependencies too: those are in Requires (and Libs, for MuJoCo, which has no .pc file), not in
  # Requires.private, or a plain `pkg-config --libs visforce` would not link.
  list(REMOVE_DUPLICATES packages_all)
  set(requires "")
  set(extra_libs "")
  foreach(package IN LISTS packages_all)
    set(pc "${_visforce_pc_${package}}")
    if(pc STREQUAL "-")
      string(APPEND extra_libs " -l${package}")
    elseif(pc MATCHES "^-l")
      string(APPEND extra_libs " ${pc}")
    elseif(NOT pc STREQUAL "")
      list(APPEND requires "${pc}")
    endif()
  endforeach()
  list(JOIN requires ", " VISFORCE_PC_REQUIRES)
  set(libs "")
  set(reversed ${layers})
  list(REVERSE reversed)  # a layer before the layers it needs
  foreach(layer IN LISTS reversed)
    string(APPEND libs " -lvisforce_${layer}")
  endforeach()
  set(VISFORCE_PC_LIBS "-L\${libdir}${libs}${extra_libs}")
  # Relative to the .pc file, so that `cmake --install --prefix` anywhere gives a working file.
  file(RELATIVE_PATH VISFORCE_PC_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
  string(REGEX REPLACE "/$" "" VISFORCE_PC_PREFIX "${VISFORCE_PC_PREFIX}")
  configure_file(${PROJECT_SOURCE_DIR}/cmake/visforce.pc.in ${PROJECT_BINARY_DIR}/visforce.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/visforce.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endfunction()
