# A project outside the idlearn tree: it needs nothing but the installed package.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<idlearn prefix> && cmake --build build && build/low_pass_example
cmake_minimum_required(VERSION 3.22)
project(low_pass_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(idlearn CONFIG REQUIRED)
add_executable(low_pass_example main.cpp)
target_link_libraries(low_pass_example PRIVATE idlearn::idlearn)
