# The Python module `koopctl`: the package python/koopctl/ with the extension _koopctl, laid out
# in the build tree as build/python/koopctl/ (PYTHONPATH=build/python) and installed under the
# prefix's site-packages.
# NO_EXTRAS: no link-time optimization (it would recompile the whole static library serially).
pybind11_add_module(_koopctl MODULE NO_EXTRAS module.cpp)
target_link_libraries(_koopctl PRIVATE koopctl::koopctl koopctl_warnings)
set(KOOPCTL_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/koopctl)
set_target_properties(_koopctl PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${KOOPCTL_PYTHON_DIR})
configure_file(koopctl/__init__.py ${KOOPCTL_PYTHON_DIR}/__init__.py COPYONLY)

set(KOOPCTL_PYTHON_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages/koopctl
    CACHE STRING "Where `cmake --install` puts the koopctl Python package (relative to the prefix)")
install(TARGETS _koopctl LIBRARY DESTINATION ${KOOPCTL_PYTHON_INSTALL_DIR})
install(FILES koopctl/__init__.py DESTINATION ${KOOPCTL_PYTHON_INSTALL_DIR})
