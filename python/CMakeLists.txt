# The `mite` Python module (docs/PYTHON.md): the pybind11 extension `_mite` over mite's libraries
# and the pure-Python package around it, assembled in build/<preset>/python/mite so that
# `PYTHONPATH=build/<preset>/python python3 -c 'import mite'` imports it from the build tree.
#
# The interpreter is Debian's /usr/bin/python3 when there is one: Debian's python3-numpy,
# python3-pytest and python3-matplotlib install for it only, and a pyenv or virtualenv shim
# earlier on PATH lacks them. -DPython_EXECUTABLE=... chooses another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/mite)
# NO_EXTRAS: no link-time optimisation or stripping; the module's code is compiled like the
# rest of mite (../shared/DESIGN.md: the bits are the contract).
pybind11_add_module(_mite NO_EXTRAS
  src/module.cpp
  src/scenario_input.cpp
  src/run_bindings.cpp
  src/simulation.cpp
  src/simulation_bindings.cpp
  src/user_tasks.cpp
  src/robot_control.cpp
  src/control_bindings.cpp
  src/op_counts_binding.cpp
)
target_include_directories(_mite PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(_mite PRIVATE mite_scenarios mite_sweep mite_learn mite_kitti_vo mite_classify)
# mite.sweep runs each of a sweep's runs as a `mite run` process, as `mite sweep` does.
target_compile_definitions(_mite PRIVATE MITE_BINARY="$<TARGET_FILE:mite>")
set_target_properties(_mite PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
add_dependencies(_mite mite)

file(GLOB package_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/mite CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mite/*.py)
foreach(source ${package_sources})
  configure_file(mite/${source} ${package_dir}/${source} COPYONLY)
endforeach()

# Every tests/test_*.py is one ctest test (so `ctest -j` runs them side by side), run by pytest
# with the module from the build tree.
if(MITE_BUILD_TESTS)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${python_tests})
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python.${test_name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
    set_tests_properties(python.${test_name} PROPERTIES
      TIMEOUT 600 LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MITE_BINARY=$<TARGET_FILE:mite>;MITE_SOURCE_DIR=${PROJECT_SOURCE_DIR};MITE_BUILD_TYPE=${CMAKE_BUILD_TYPE};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
  endforeach()
endif()
