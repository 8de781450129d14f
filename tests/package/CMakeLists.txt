# A project outside rangebrep's tree that uses the installed package
# (tests/package_test.cc configures, builds and runs it).
cmake_minimum_required(VERSION 3.18)
project(rangebrep_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(rangebrep 0.1 REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE rangebrep::rangebrep)
