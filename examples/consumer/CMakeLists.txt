# A project of its own using an installed pushgrasp:
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=<pushgrasp's prefix>
#   cmake --build build/consumer && build/consumer/pushgrasp_consumer DEPTH CAMERA
cmake_minimum_required(VERSION 3.25)
project(pushgrasp_consumer C CXX)

find_package(pushgrasp CONFIG REQUIRED)

add_executable(pushgrasp_consumer main.cc)
target_link_libraries(pushgrasp_consumer PRIVATE pushgrasp::core pushgrasp::io)
