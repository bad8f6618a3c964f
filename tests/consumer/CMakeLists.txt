# A project outside this tree that uses the installed controller library through
# find_package: proof that hosm::controller works without the app.
cmake_minimum_required(VERSION 3.22)
project(hosm_consumer LANGUAGES CXX)
find_package(hosm_controller CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hosm::controller)
