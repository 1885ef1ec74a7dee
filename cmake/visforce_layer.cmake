# visforce_layer(NAME SOURCES ... [PUBLIC deps...] [PRIVATE deps...])
# One layer of the library: the target visforce_<NAME>, exported as visforce::<NAME>, with the
# public headers of include/visforce/<NAME>/ and the private ones of src/.
function(visforce_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target visforce_${name})
  add_library(${target} ${L_SOURCES})
  add_library(visforce::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target}
    PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  set_property(GLOBAL APPEND PROPERTY VISFORCE_LAYERS ${target})
endfunction()
