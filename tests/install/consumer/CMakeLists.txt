# A project outside kinema's tree that uses only what `cmake --install` put
# under its prefix: find_package(kinema) and the kinema::engine target.
cmake_minimum_required(VERSION 3.16)
project(kinema_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(kinema REQUIRED)

add_executable(kinema_consumer main.cpp)
target_compile_options(kinema_consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(kinema_consumer PRIVATE kinema::engine)
