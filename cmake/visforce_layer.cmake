# visforce_layer(NAME SOURCES ... [PUBLIC deps...] [PRIVATE deps...])
# One layer of the library: the target visforce_<NAME>, exported as visforce::<NAME>, with the
# public headers of include/visforce/<NAME>/ and the private ones of src/.
# Each layer goes into its own export set visforce-<NAME>, so that find_package(visforce COMPONENTS
# <NAME>) loads it and its dependencies only (cmake/visforce_package.cmake).

# Whether `dep` is a header-only library: an INTERFACE library whose own dependencies are all
# header-only. A static layer's PRIVATE dependencies reach its consumers as $<LINK_ONLY:...>; a
# header-only one has nothing to link, so it stays in the build tree and installed consumers need
# not find it (Boost.Odeint of sim).
function(_visforce_header_only dep out)
  set(result FALSE)
  if(TARGET ${dep})
    get_target_property(type ${dep} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      set(result TRUE)
      get_target_property(links ${dep} INTERFACE_LINK_LIBRARIES)
      if(links)
        foreach(link IN LISTS links)
          _visforce_header_only(${link} link_header_only)
          if(NOT link_header_only)
            set(result FALSE)
          endif()
        endforeach()
      endif()
    endif()
  endif()
  set(${out} ${result} PARENT_SCOPE)
endfunction()

function(visforce_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target visforce_${name})
  add_library(${target} ${L_SOURCES})
  add_library(visforce::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  visforce_unity(${target})
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target}
    PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  set(private_links "")
  set(installed_deps ${L_PUBLIC})
  foreach(dep IN LISTS L_PRIVATE)
    _visforce_header_only(${dep} header_only)
    if(header_only)
      list(APPEND private_links $<BUILD_INTERFACE:${dep}>)
    else()
      list(APPEND private_links ${dep})
      list(APPEND installed_deps ${dep})
    endif()
  endforeach()
  target_link_libraries(${target} PUBLIC ${L_PUBLIC} PRIVATE ${private_links})
  set_property(GLOBAL APPEND PROPERTY VISFORCE_LAYERS ${target})
  # What an installed consumer of this layer must find: visforce_install() turns it into
  # find_dependency() calls.
  set_property(GLOBAL PROPERTY VISFORCE_DEPS_${name} ${installed_deps})
endfunction()

# visforce_unity(TARGET...): the unity-build settings of the top-level CMakeLists.txt on visforce's own targets.
function(visforce_unity)
  foreach(target IN LISTS ARGN)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ${VISFORCE_UNITY_BUILD}
                                               UNITY_BUILD_BATCH_SIZE ${VISFORCE_UNITY_BATCH_SIZE})
  endforeach()
endfunction()
