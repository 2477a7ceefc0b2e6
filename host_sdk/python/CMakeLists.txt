# The Python module `bsn` (pybind11), built against Debian's /usr/bin/python3
# so that python3-numpy and python3-matplotlib are the ones it meets.
set(Python3_EXECUTABLE /usr/bin/python3)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(bsn_python MODULE bsn_module.cpp)
set_target_properties(bsn_python PROPERTIES OUTPUT_NAME bsn)
target_link_libraries(bsn_python PRIVATE bsn_host bsn_warnings)
# sim: URIs (bsn.open("sim:lower-body-7")): the simulator's transport, registered at import.
target_link_libraries(bsn_python PRIVATE bsn_sim_serve)
set(BSN_PYTHON_MODULE_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "Folder of the built bsn Python module")
