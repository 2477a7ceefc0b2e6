// Compiles GoogleTest's header once into the precompiled header every test
// executable reuses (tests/CMakeLists.txt, BSN_TEST_PCH): parsing gtest.h is
// most of a small test file's compile time, and CI builds the suite twice.
#include <gtest/gtest.h>
