# The Python package visforce (docs/python.md): the extension visforce._visforce, built with pybind11
# on the library's public API, and the pure-Python files beside it. The build tree's package is
# ${PROJECT_BINARY_DIR}/python/visforce, so PYTHONPATH=build/python imports it without installing.
set(package_dir ${PROJECT_BINARY_DIR}/python/visforce)
set(package_files __init__.py _scenario_arg.py _run.py _analysis.py _analysis_results.py _certificate_results.py _record.py _renamed.py
  _export.py _sweep.py _view.py _visforce.pyi py.typed)

# NO_EXTRAS: no link-time optimisation (minutes of linking on two cores for nothing measurable) and
# no stripping (the sanitizers' stack traces need the symbols).
pybind11_add_module(visforce_python MODULE NO_EXTRAS
  src/module.cpp src/convert.cpp src/scenario.cpp src/run.cpp src/analysis.cpp src/sweep.cpp src/blocks.cpp
  src/blocks_args.cpp src/blocks_controller.cpp src/renamed.cpp src/export.cpp src/spatial.cpp src/view.cpp)
set_target_properties(visforce_python PROPERTIES OUTPUT_NAME _visforce LIBRARY_OUTPUT_DIRECTORY ${package_dir})
visforce_unity(visforce_python)
target_link_libraries(visforce_python PRIVATE visforce TBB::tbb)
if(TARGET visforce_view)
  target_link_libraries(visforce_python PRIVATE visforce_view)
endif()

foreach(file IN LISTS package_files)
  configure_file(visforce/${file} ${package_dir}/${file} COPYONLY)
endforeach()

if(VISFORCE_INSTALL)
  install(TARGETS visforce_python LIBRARY DESTINATION ${VISFORCE_PYTHON_INSTALL_DIR}/visforce COMPONENT python)
  list(TRANSFORM package_files PREPEND visforce/)
  install(FILES ${package_files} DESTINATION ${VISFORCE_PYTHON_INSTALL_DIR}/visforce COMPONENT python)
endif()
