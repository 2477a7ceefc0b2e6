# Attack scenarios against the secured network (issue 10 item 3): the
# shipped compositions (CoordinatorDevice, sim::NodeDevice) in virtual
# time with a rogue radio; host side decoded by host_sdk.
bsn_add_test(security_attacks_test
  SOURCES security_attacks_test.cpp
  LIBS bsn_coordinator bsn_node_app bsn_host bsn_stack_sim)
target_include_directories(security_attacks_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/include)

# bsn node commission / remove against a served lower-body-7 run, and
# their argument errors.
add_test(NAME node_commission_cli_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/node_commission_cli_test.py $<TARGET_FILE:bsn>)
set_tests_properties(node_commission_cli_test PROPERTIES LABELS unit)
