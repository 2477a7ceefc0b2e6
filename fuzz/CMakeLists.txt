# fuzz/: libFuzzer targets, one subfolder per layer.
add_subdirectory(nwk)
add_subdirectory(app_profile)
add_subdirectory(mac)
add_subdirectory(crypto)
add_subdirectory(host_sdk)
add_subdirectory(coordinator)
add_subdirectory(sim)
