# BSN stack: IEEE 802.15.4 MAC, ZigBee NWK/APS, MARG node, coordinator, host SDK.
cmake_minimum_required(VERSION 3.25)
project(bsn VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# BSN_PORTABLE_ONLY: build only the portable core (stack/ mac802154/ nwk/
# app_profile/ node/ coordinator/) as static libraries, as for a bare-metal
# target. Set by the arm-none-eabi preset.
option(BSN_PORTABLE_ONLY "Build only the portable core libraries" OFF)
option(BSN_FUZZ "Build libFuzzer targets (clang)" OFF)
option(BSN_BUILD_TESTS "Build tests" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(BsnWarnings)

# The portable core never uses exceptions or RTTI (DEVELOPERS.md).
set(BSN_CORE_OPTIONS -fno-exceptions -fno-rtti)

if(BSN_PORTABLE_ONLY)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
else()
  # The host libraries also go into the Python extension module.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # -fPIC alone makes every function with external linkage interposable, so
  # GCC does not inline a library's own small functions into their callers
  # (the simulator's scheduler heap and Medium spent a fifth of a busy run in
  # such calls). Nothing here interposes a symbol.
  add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-fno-semantic-interposition>
                      $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-fno-semantic-interposition>)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(nanopb REQUIRED CONFIG)
  find_package(Boost 1.74 REQUIRED)
  find_package(MbedTLS REQUIRED)
  if(BSN_BUILD_TESTS)
    find_package(GTest REQUIRED)
    enable_testing()
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
endif()

# Dependency direction of DESIGN.md, enforced by target links:
#   stack <- mac802154 <- nwk <- coordinator
#   stack <- app_profile;  node <- {nwk, app_profile}
#   host_sdk <- {stack, app_profile};  sim <- everything;  tools <- sim, host_sdk
add_subdirectory(stack)
add_subdirectory(mac802154)
add_subdirectory(nwk)
add_subdirectory(app_profile)
add_subdirectory(node)
add_subdirectory(coordinator)

if(NOT BSN_PORTABLE_ONLY)
  add_subdirectory(host_sdk)
  add_subdirectory(sim)
  add_subdirectory(tools)
  add_subdirectory(bench)
  if(BSN_FUZZ)
    add_subdirectory(fuzz)
  endif()
  if(BSN_BUILD_TESTS)
    add_subdirectory(tests)
  endif()
endif()
