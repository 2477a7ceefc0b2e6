# host_sdk/view: the server of `bsn view` (issue 11) - HTTP + WebSocket on
# Boost.Beast streaming decoded samples to the page in web/. Host C++17.
# See docs/view.md.
find_package(Threads REQUIRED)

add_library(bsn_view STATIC
  src/json_writer.cpp
  src/client_message.cpp
  src/client_queue.cpp
  src/display_model.cpp
  src/replay_player.cpp
  src/view_source.cpp
  src/view_messages.cpp
  src/static_files.cpp
  src/view_server.cpp
)
target_include_directories(bsn_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bsn_view PUBLIC bsn_host PRIVATE bsn_warnings Boost::boost Threads::Threads)
# The page built in the source tree (tools/build-web.sh), the last place
# FindWebRoot looks.
target_compile_definitions(bsn_view PRIVATE BSN_VIEW_SOURCE_WEB_DIST="${PROJECT_SOURCE_DIR}/web/dist")
