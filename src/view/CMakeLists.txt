# visforce view: the viewer's API on the library, its HTTP server (cpp-httplib), and the page with
# the JavaScript libraries it loads, three.js and dygraphs, from Debian's packages (found here,
# copied beside the page in the build tree and installed with it: the page fetches nothing else).
find_package(PkgConfig REQUIRED)
pkg_check_modules(VISFORCE_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_file(VISFORCE_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
find_file(VISFORCE_DYGRAPH_JS dygraph.min.js PATHS /usr/share/javascript/dygraphs NO_DEFAULT_PATH)
find_file(VISFORCE_DYGRAPH_CSS dygraph.min.css PATHS /usr/share/javascript/dygraphs NO_DEFAULT_PATH)
foreach(file IN ITEMS VISFORCE_THREE_JS VISFORCE_DYGRAPH_JS VISFORCE_DYGRAPH_CSS)
  if(NOT ${file})
    message(FATAL_ERROR "visforce view needs three.js and dygraphs: run scripts/install-deps.sh (Debian: libjs-three, "
                        "libjs-dygraphs), or configure with -DVISFORCE_WITH_VIEW=OFF")
  endif()
endforeach()

set(web_root ${PROJECT_BINARY_DIR}/share/visforce/view)
foreach(file IN ITEMS index.html view.js view.css)
  configure_file(web/${file} ${web_root}/${file} COPYONLY)
endforeach()
configure_file(${VISFORCE_THREE_JS} ${web_root}/lib/three.min.js COPYONLY)
configure_file(${VISFORCE_DYGRAPH_JS} ${web_root}/lib/dygraph.min.js COPYONLY)
configure_file(${VISFORCE_DYGRAPH_CSS} ${web_root}/lib/dygraph.min.css COPYONLY)

# The request's reading alone, on io: the fuzz target links it without the layers that compute.
add_library(visforce_view_request STATIC view_request.cpp)
visforce_unity(visforce_view_request)
set_target_properties(visforce_view_request PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(visforce_view_request PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(visforce_view_request PUBLIC visforce::io nlohmann_json::nlohmann_json)

add_library(visforce_view STATIC view_api.cpp view_controls.cpp view_server.cpp)
visforce_unity(visforce_view)
set_target_properties(visforce_view PROPERTIES POSITION_INDEPENDENT_CODE ON)  # the Python module links it
target_include_directories(visforce_view PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/generated
                                         PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(visforce_view PRIVATE VISFORCE_VIEW_BUILD_ROOT="${web_root}"
                                                 VISFORCE_VIEW_INSTALL_ROOT="${CMAKE_INSTALL_FULL_DATADIR}/visforce/view")
target_link_libraries(visforce_view PUBLIC visforce visforce_view_request nlohmann_json::nlohmann_json
                                    PRIVATE PkgConfig::VISFORCE_HTTPLIB)

if(VISFORCE_INSTALL)
  install(DIRECTORY ${web_root} DESTINATION ${CMAKE_INSTALL_DATADIR}/visforce)
endif()
