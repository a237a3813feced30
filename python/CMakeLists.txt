# The Python module `softvdb` (pybind11): build/python/softvdb is an
# importable package (PYTHONPATH=build/python), and `cmake --install`
# puts it in the interpreter's packages folder under the prefix.
pybind11_add_module(_softvdb src/Module.cpp src/Scene.cpp src/Work.cpp)
# A cast that fails names the Python and C++ types.
target_compile_definitions(_softvdb PRIVATE PYBIND11_DETAILED_ERROR_MESSAGES)
target_link_libraries(_softvdb PRIVATE softvdb TBB::tbb)
target_compile_options(_softvdb PRIVATE -Wall -Wextra)
set(SOFTVDB_PYTHON_PACKAGE ${PROJECT_BINARY_DIR}/python/softvdb)
set_target_properties(_softvdb PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SOFTVDB_PYTHON_PACKAGE})
foreach(file __init__.py __init__.pyi py.typed)
  configure_file(softvdb/${file} ${SOFTVDB_PYTHON_PACKAGE}/${file} COPYONLY)
endforeach()

# Where the interpreter looks under the prefix: Debian's python3 reads
# lib/python3.X/dist-packages (its posix_local scheme), others site-packages.
if(SKBUILD)
  set(SOFTVDB_PYTHON_INSTALL_DIR .)  # pip's wheel: the package at the root of its platlib
elseif(NOT SOFTVDB_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c "import sysconfig, sys; v = '%d.%d' % sys.version_info[:2]; print('lib/python%s/%s' % (v, 'dist-packages' if sysconfig.get_default_scheme() == 'posix_local' else 'site-packages'))"
    OUTPUT_VARIABLE SOFTVDB_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
set(SOFTVDB_PYTHON_INSTALL_DIR ${SOFTVDB_PYTHON_INSTALL_DIR} CACHE STRING "Where softvdb/ goes under the install prefix")
install(TARGETS _softvdb LIBRARY DESTINATION ${SOFTVDB_PYTHON_INSTALL_DIR}/softvdb COMPONENT python)
install(FILES softvdb/__init__.py softvdb/__init__.pyi softvdb/py.typed
        DESTINATION ${SOFTVDB_PYTHON_INSTALL_DIR}/softvdb COMPONENT python)
