# A project outside Kinema that uses the installed engine package.
cmake_minimum_required(VERSION 3.25)
project(KinemaConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Kinema 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE Kinema::engine)
