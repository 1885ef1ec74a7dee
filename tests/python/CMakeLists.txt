# The Python package's tests: each tests/python/test_*.py is one ctest test, run by pytest on the
# build tree's package (build/python) with the interpreter the package was built for.
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file IN LISTS python_tests)
  get_filename_component(stem ${file} NAME_WE)
  string(REGEX REPLACE "^test_" "" name ${stem})
  add_test(NAME python.${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -c ${CMAKE_CURRENT_SOURCE_DIR}/pytest.ini
            --confcutdir=${CMAKE_CURRENT_SOURCE_DIR} ${file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${name} PROPERTIES
    LABELS python TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;VISFORCE_CLI=$<TARGET_FILE:visforce_cli>;VISFORCE_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;VISFORCE_WITH_MUJOCO=$<IF:$<BOOL:${VISFORCE_WITH_MUJOCO}>,ON,OFF>;VISFORCE_WITH_VISION=$<IF:$<BOOL:${VISFORCE_WITH_VISION}>,ON,OFF>;VISFORCE_WITH_URDF=$<IF:$<BOOL:${VISFORCE_WITH_URDF}>,ON,OFF>")
endforeach()
