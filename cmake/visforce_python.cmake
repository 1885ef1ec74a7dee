# The Python package's dependencies: an interpreter with its headers and numpy, and pybind11.
# Sets VISFORCE_PYTHON_FOUND, and VISFORCE_PYTHON_INSTALL_DIR (where `cmake --install` puts the
# package `visforce`: absolute, or relative to CMAKE_INSTALL_PREFIX).

# The interpreter: Python3_EXECUTABLE when given. Otherwise the first python3 on PATH (then
# /usr/bin's) that imports numpy, and pytest when one does: a PATH may begin with an interpreter
# of its own (pyenv, a venv) that has neither, beside the system's that has both.
if(NOT Python3_EXECUTABLE)
  string(REPLACE ":" ";" path_dirs "$ENV{PATH}")
  list(APPEND path_dirs /usr/bin)
  set(with_numpy "")
  set(with_both "")
  foreach(dir IN LISTS path_dirs)
    if(NOT EXISTS "${dir}/python3")
      continue()
    endif()
    execute_process(COMMAND "${dir}/python3" -c "import numpy" RESULT_VARIABLE no_numpy OUTPUT_QUIET ERROR_QUIET)
    if(no_numpy EQUAL 0)
      if(NOT with_numpy)
        set(with_numpy "${dir}/python3")
      endif()
      execute_process(COMMAND "${dir}/python3" -c "import pytest" RESULT_VARIABLE no_pytest OUTPUT_QUIET ERROR_QUIET)
      if(no_pytest EQUAL 0 AND NOT with_both)
        set(with_both "${dir}/python3")
      endif()
    endif()
  endforeach()
  if(with_both)
    set(Python3_EXECUTABLE "${with_both}" CACHE FILEPATH "The Python interpreter of the package visforce")
  elseif(with_numpy)
    set(Python3_EXECUTABLE "${with_numpy}" CACHE FILEPATH "The Python interpreter of the package visforce")
  endif()
endif()

set(VISFORCE_PYTHON_FOUND FALSE)
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND AND Python3_NumPy_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(pybind11_FOUND)
    set(VISFORCE_PYTHON_FOUND TRUE)
  endif()
endif()

if(VISFORCE_PYTHON_FOUND AND NOT VISFORCE_PYTHON_INSTALL_DIR)
  # The interpreter's own folder for packages when it lies under the install prefix (Debian's
  # /usr/local/lib/python3.X/dist-packages for the default prefix /usr/local, on sys.path), else
  # the standard layout below the prefix, lib/python3.X/site-packages (then on PYTHONPATH).
  execute_process(
    COMMAND "${Python3_EXECUTABLE}" -c
      "import sysconfig, os, sys; p = sysconfig.get_path('platlib'); r = os.path.relpath(p, sys.argv[1]); print(r if not r.startswith('..') else os.path.relpath(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': sys.argv[1], 'base': sys.argv[1]}), sys.argv[1]))"
      "${CMAKE_INSTALL_PREFIX}"
    OUTPUT_VARIABLE python_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE status)
  if(NOT status EQUAL 0 OR NOT python_dir)
    set(python_dir "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
  endif()
  set(VISFORCE_PYTHON_INSTALL_DIR "${python_dir}" CACHE PATH
      "Where cmake --install puts the Python package visforce (absolute, or relative to CMAKE_INSTALL_PREFIX)")
endif()
