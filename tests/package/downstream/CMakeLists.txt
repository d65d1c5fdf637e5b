# A tiny project outside the koopctl tree: it finds the installed package and links the library,
# as a controller project would.
cmake_minimum_required(VERSION 3.25)
project(koopctl_downstream LANGUAGES CXX)
find_package(koopctl 0.2 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE koopctl::koopctl)
