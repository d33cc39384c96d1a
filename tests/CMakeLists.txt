find_package(GTest REQUIRED)
add_executable(test_numerics test_kernel_lattice.cpp)
target_link_libraries(test_numerics PRIVATE mpsdem_numerics GTest::gtest_main)
add_test(NAME numerics COMMAND test_numerics)
