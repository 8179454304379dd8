# An outside project using the installed package: find_package(vpr), link vpr::client (tests/install).
cmake_minimum_required(VERSION 3.18)
project(vpr_external_client LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(vpr 0.1 REQUIRED)
add_executable(vpr_external_client main.cc)
target_link_libraries(vpr_external_client PRIVATE vpr::client)
