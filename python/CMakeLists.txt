# The Python module (`import icedem`): the package python/icedem/ with its compiled core _core
# (module.cpp, pybind11), assembled in the build folder's python/ (put that folder on sys.path:
# PYTHONPATH, or tools/install-python.sh). Its tests (pytest) are in python/tests/.
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)
set(package_dir ${CMAKE_BINARY_DIR}/python/icedem)
# NO_EXTRAS: no link-time optimisation of the module (the library is built without it)
pybind11_add_module(icedem_python MODULE NO_EXTRAS module.cpp)
set_target_properties(icedem_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(icedem_python PRIVATE icedem_core)
target_compile_options(icedem_python PRIVATE -Wall -Wextra $<$<BOOL:${ICEDEM_WERROR}>:-Werror>)

set(package_files __init__.py)
set(copied "")
foreach(f ${package_files})
  add_custom_command(OUTPUT ${package_dir}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/icedem/${f}
                             ${package_dir}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/icedem/${f})
  list(APPEND copied ${package_dir}/${f})
endforeach()
add_custom_target(icedem_python_package ALL DEPENDS ${copied})
add_dependencies(icedem_python icedem_python_package)
