# Attack scenarios against the secured network (issue 10 item 3): the
# shipped compositions (CoordinatorDevice, sim::NodeDevice) in virtual
# time with a rogue radio; host side decoded by host_sdk.
bsn_add_test(security_attacks_test
  SOURCES security_attacks_test.cpp
  LIBS bsn_coordinator bsn_node_app bsn_host bsn_stack_sim)
target_include_directories(security_attacks_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/include)
