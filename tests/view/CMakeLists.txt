# tests/view/: the live view (issue 11) - message layer, server in process,
# and the browser end to end (chromium + playwright-core, web/).
bsn_add_test(view_messages_test SOURCES view_messages_test.cpp LIBS bsn_view)
bsn_add_test(view_server_test SOURCES view_server_test.cpp LIBS bsn_view Boost::boost)

# The browser end to end: node + playwright-core from web/node_modules
# (tools/build-web.sh), Debian's chromium; skipped (77) only without chromium.
add_test(NAME view_browser_test COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs)
set_tests_properties(view_browser_test PROPERTIES
  ENVIRONMENT "BSN_CLI=$<TARGET_FILE:bsn>;BSN_WEB=${PROJECT_SOURCE_DIR}/web;BSN_OUT=${CMAKE_CURRENT_BINARY_DIR}/browser"
  SKIP_RETURN_CODE 77 LABELS browser TIMEOUT 120 RUN_SERIAL TRUE)
