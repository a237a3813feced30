# A program outside the softvdb tree that links the installed library:
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=<softvdb's install prefix>
#   cmake --build consumer-build && consumer-build/softvdb_consumer scene.yaml out.obj
cmake_minimum_required(VERSION 3.20)
project(softvdb_consumer LANGUAGES CXX)

find_package(softvdb 0.1 CONFIG REQUIRED)

add_executable(softvdb_consumer main.cpp)
target_link_libraries(softvdb_consumer PRIVATE softvdb::softvdb)
