# bench/ns3: the star preset rebuilt on ns-3's lr-wpan model, for the side by
# side comparison in tools/bench-ns3.sh (docs/scenarios.md, "Comparison with
# ns-3 lr-wpan"). Optional: built only where Debian's libns3-dev (3.37) is
# installed, so the normal build and CI do not need it.
find_path(NS3_INCLUDE_DIR ns3/lr-wpan-module.h PATHS /usr/include/ns3.37 /usr/include)
set(NS3_FOUND TRUE)
set(NS3_LIBRARIES "")
foreach(module lr-wpan spectrum propagation mobility antenna network core)
  find_library(NS3_${module}_LIBRARY NAMES ns3.37-${module} ns3-${module})
  if(NOT NS3_${module}_LIBRARY)
    set(NS3_FOUND FALSE)
  endif()
  list(APPEND NS3_LIBRARIES ${NS3_${module}_LIBRARY})
endforeach()
if(NOT NS3_INCLUDE_DIR)
  set(NS3_FOUND FALSE)
endif()
if(NOT NS3_FOUND)
  message(STATUS "bench/ns3: ns-3 lr-wpan not found (apt-get install libns3-dev), bench_ns3_star not built")
  return()
endif()

add_executable(bench_ns3_star ns3_star.cpp)
target_include_directories(bench_ns3_star SYSTEM PRIVATE ${NS3_INCLUDE_DIR})
target_link_libraries(bench_ns3_star PRIVATE ${NS3_LIBRARIES})
