# app_profile/: the BSN application profile (nanopb messages generated at
# build time from proto/), profile/endpoint/cluster ids, the frame budget,
# sample packing, and the host-link framing. Portable core.

set(BSN_APP_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR}/proto)
set(BSN_APP_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(BSN_APP_PROTOS bsn_profile bsn_host_link)

# bsn_nanopb_generate(OUT_VAR NAMES...): nanopb C code for proto/<name>.proto
# with proto/<name>.options, into the build tree. Every .proto and .options
# of the folder is a dependency, since the files import each other.
function(bsn_nanopb_generate out_var)
  file(MAKE_DIRECTORY ${BSN_APP_GENERATED_DIR})
  set(all_inputs)
  foreach(name ${BSN_APP_PROTOS})
    list(APPEND all_inputs ${BSN_APP_PROTO_DIR}/${name}.proto ${BSN_APP_PROTO_DIR}/${name}.options)
  endforeach()
  set(outputs)
  foreach(name ${ARGN})
    set(gen_c ${BSN_APP_GENERATED_DIR}/${name}.pb.c)
    set(gen_h ${BSN_APP_GENERATED_DIR}/${name}.pb.h)
    add_custom_command(
      OUTPUT ${gen_c} ${gen_h}
      COMMAND /usr/bin/python3 /usr/bin/nanopb_generator.py --quiet --cpp-descriptors
              -I ${BSN_APP_PROTO_DIR} -D ${BSN_APP_GENERATED_DIR} ${BSN_APP_PROTO_DIR}/${name}.proto
      DEPENDS ${all_inputs}
      COMMENT "nanopb: ${name}.proto"
      VERBATIM)
    list(APPEND outputs ${gen_c} ${gen_h})
  endforeach()
  set(${out_var} ${outputs} PARENT_SCOPE)
endfunction()

bsn_nanopb_generate(BSN_APP_GENERATED ${BSN_APP_PROTOS})

# Not bsn_core_library: the generated sources are C, and -fno-rtti is a
# C++-only flag.
add_library(bsn_app_profile STATIC
  src/cobs.cpp
  src/crc32.cpp
  src/delta_batch.cpp
  src/host_link_frame.cpp
  src/messages.cpp
  src/profile_ids.cpp
  src/samples.cpp
  src/slot_batch_writer.cpp
  src/worst_case.cpp
  ${BSN_APP_GENERATED})
target_include_directories(bsn_app_profile PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${BSN_APP_GENERATED_DIR}
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(bsn_app_profile PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${BSN_CORE_OPTIONS}>)
target_link_libraries(bsn_app_profile PUBLIC bsn_stack PRIVATE bsn_warnings)

# nanopb runtime. Debian ships it prebuilt for the host only, compiled
# with the default options of pb.h, so nothing here defines any PB_* macro.
# On a bare-metal build the headers are copied into the build tree (only
# pb*.h, not all of /usr/include) and pb_encode/pb_decode stay unresolved
# in libbsn_app_profile.a: the firmware image links a nanopb runtime built
# for the target (docs/app-profile.md).
if(BSN_PORTABLE_ONLY)
  set(nanopb_include ${CMAKE_CURRENT_BINARY_DIR}/nanopb_include)
  foreach(header pb.h pb_common.h pb_encode.h pb_decode.h)
    configure_file(/usr/include/${header} ${nanopb_include}/${header} COPYONLY)
  endforeach()
  target_include_directories(bsn_app_profile PUBLIC ${nanopb_include})
else()
  find_package(nanopb REQUIRED CONFIG)
  target_link_libraries(bsn_app_profile PUBLIC nanopb::protobuf-nanopb-static)
endif()

# For host tests: the proto folder and the generated folder.
set(BSN_APP_PROTO_DIR ${BSN_APP_PROTO_DIR} PARENT_SCOPE)
set(BSN_APP_PROTOS ${BSN_APP_PROTOS} PARENT_SCOPE)
